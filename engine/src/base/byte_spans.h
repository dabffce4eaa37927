// The byte ranges of the caller's buffers, so the API can refuse buffers that overlap: an engine
// block over the voxels would overwrite them while the octrees are built from them, an image
// inside the block would overwrite the engine while it renders, and an image over the voxels
// would change what later rays read.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/config.h"

namespace hso {

// [begin, end) in address order; empty when begin == end.
struct ByteSpan {
    uintptr_t begin, end;

    static ByteSpan of(const void *p, size_t bytes) {
        const uintptr_t b = reinterpret_cast<uintptr_t>(p);
        return {b, bytes > UINTPTR_MAX - b ? UINTPTR_MAX : b + bytes};
    }
    bool overlaps(const ByteSpan &o) const { return begin < o.end && o.begin < end; }
};

// From the first voxel to the last voxel's last byte (padding between rows and slices included:
// it lies inside the caller's array). resolve_engine_desc has checked that this cannot overflow.
inline ByteSpan voxel_span(const VolumeConfig &v) {
    const size_t last = size_t(v.dims[2] - 1) * v.slice_stride + size_t(v.dims[1] - 1) * v.row_stride +
                        size_t(v.dims[0]) * v.voxel_bytes;
    return ByteSpan::of(v.voxels, last);
}

// The rows of an image: height - 1 strides and one row of pixels (check_image has bounded it).
inline ByteSpan image_span(const void *pixels, size_t stride, uint32_t width, uint32_t height, size_t pixel_bytes) {
    return ByteSpan::of(pixels, size_t(height - 1) * stride + size_t(width) * pixel_bytes);
}

}  // namespace hso
