// Ranks that disagree stop. Each rank parses its own command line and reads its own file, so a
// launcher that hands ranks different options (a different --frames: a rank waits forever in a
// frame the others never render) or a path that names different files on different nodes (the
// bricks of two volumes composited into one picture) must be caught before any collective call
// that depends on them. Both checks broadcast rank 0's side and compare it on every rank; each
// is one collective call that every rank reaches whatever it holds, so a disagreement ends in
// a ToolError on the ranks that differ (collectively() in hso_render_mpi.cpp stops them all).
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

#include "common/core/volume.h"

namespace hso_mpi {

// Throws hso_tools::ToolError naming the first argument that differs from rank 0's (the
// option it belongs to, or the volume path) and both values.
void check_same_arguments(const std::vector<std::string> &args, MPI_Comm comm);

// Throws hso_tools::ToolError naming the file and the first field that differs from rank 0's:
// dims, type, spacing, orientation, the file's size, or a hash of its first 64 KiB (the
// header, and for raw files the first voxels).
void check_same_volume(const hso_tools::VolumeFile &info, MPI_Comm comm);

}  // namespace hso_mpi
