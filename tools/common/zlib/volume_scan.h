// The pass over a whole volume that brick rendering makes before any brick: the voxels read in
// z-slabs of bounded size (or, for a compressed payload, decoded once into a stored temporary
// copy) and folded into a WorkGrid, which gives the volume's value range and where its work is.
#pragma once

#include <cstdint>

#include "common/core/payload_copy.h"
#include "common/core/work_grid.h"
#include "common/zlib/box_source.h"

namespace hso_tools {

// The stored voxels of slices z_first .. z_end - 1 into `grid`, read in slabs of whole slices
// of at most `slab_bytes` (at least one slice). Returns the bytes read from the file.
uint64_t scan_slices(const BoxSource &source, WorkGrid *grid, uint32_t z_first, uint32_t z_end, uint64_t slab_bytes);

// Decodes the compressed payload once into `copy` (then source reads boxes from it) and folds
// every slice into `grid` on the way (may be null), holding at most `slab_bytes` of slices.
// Returns the compressed bytes read.
uint64_t decode_to_copy(BoxSource *source, PayloadCopy *copy, WorkGrid *grid, uint64_t slab_bytes);

}  // namespace hso_tools
