// The caller's voxels, read in place, and the trilinear filter every sample goes through.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/config.h"
#include "base/octree_index.h"

namespace hso {

// Voxel types in table order.
enum class VoxelKind : uint32_t { Uint8, Uint16, Int16, Float32, Count };

// The table row of voxel type T (for kernels that borrow another level's copy of a function).
template <class T>
constexpr VoxelKind voxel_kind_of() {
    return __is_same(T, float) ? VoxelKind::Float32
           : sizeof(T) == 1    ? VoxelKind::Uint8
           : T(-1) < T(0)      ? VoxelKind::Int16
                               : VoxelKind::Uint16;
}

// The kind of an hso_voxel_type (never DEFAULT).
constexpr VoxelKind voxel_kind(hso_voxel_type t) {
    return t == HSO_VOXEL_UINT16 ? VoxelKind::Uint16
           : t == HSO_VOXEL_INT16 ? VoxelKind::Int16
           : t == HSO_VOXEL_FLOAT32 ? VoxelKind::Float32
                                    : VoxelKind::Uint8;
}

struct VolumeView {
    alignas(16) int32_t dim[4] = {0, 0, 0, 0};  // [3] pads it for 4-lane loads; never used
    const unsigned char *voxels = nullptr;
    ptrdiff_t row = 0, slice = 0;  // bytes
    VoxelKind kind = VoxelKind::Uint8;  // the type every kernel entry was chosen by

    VolumeView() = default;
    explicit VolumeView(const VolumeConfig &v)
        : dim{int32_t(v.dims[0]), int32_t(v.dims[1]), int32_t(v.dims[2]), 0},
          voxels(v.voxels),
          row(ptrdiff_t(v.row_stride)),
          slice(ptrdiff_t(v.slice_stride)),
          kind(voxel_kind(v.type)) {}

    template <class T>
    const T *row_at(int32_t y, int32_t z) const {
        return reinterpret_cast<const T *>(voxels + y * row + z * slice);
    }
    template <class T>
    int32_t voxel(int32_t x, int32_t y, int32_t z) const {
        return int32_t(row_at<T>(y, z)[x]);
    }
};

// How the SIMD kernels read voxels. Pair mode loads the x-adjacent voxels a sample blends as one
// value, with 32-bit byte offsets from `voxels`; it needs rows at least 2 voxels long and a volume
// that spans less than 2 GiB, and 8- or 16-bit voxels (float samples are read one voxel at a
// time: a pair of them is 8 bytes and would need its own unpacking). Otherwise the kernels read one voxel at a time with 64-bit
// addresses. Both read exactly the voxels sample_trilinear reads, so the values, and hence the
// bits, are the same; no read ever leaves [voxels, voxels + span).
struct VoxelFetch {
    bool pairs;
    size_t span;      // bytes from the first voxel to the end of the last
};

HSO_INLINE VoxelFetch voxel_fetch(const VolumeConfig &v) {
    const size_t span = size_t(v.dims[0] - 1) * v.voxel_bytes + size_t(v.dims[1] - 1) * v.row_stride +
                        size_t(v.dims[2] - 1) * v.slice_stride + v.voxel_bytes;
    return VoxelFetch{v.voxel_bytes <= 2 && v.dims[0] >= 2 && span < (size_t(1) << 31), span};
}

// One axis of the filter: the cell a coordinate lies in, the neighbour it blends with, and the
// weight. Outside [0, dim - 1] the weight is 0 or the neighbour is the voxel itself, which
// clamps the field to the edge voxels.
struct FilterAxis {
    int32_t c0, c1;
    float f;
};

HSO_INLINE FilterAxis filter_axis(float p, int32_t dim) {
    FilterAxis a;
    a.c0 = cell_of(p, dim);
    a.c1 = a.c0 + 1 < dim ? a.c0 + 1 : a.c0;
    const float f = p - float(a.c0);
    a.f = f > 0.0f ? f : 0.0f;
    return a;
}

HSO_INLINE float lerp(float a, float b, float t) { return a + t * (b - a); }

// The trilinear blend at index-space position p of value(voxel) (the voxel itself for
// sample_trilinear, a label's indicator for integrate_labels.h). Reads only voxels c0 and c1 of
// each axis; every caller gets the same filter and operation order.
template <class T, class Value>
HSO_INLINE float blend_trilinear(const VolumeView &v, const float p[3], Value value) {
    const FilterAxis x = filter_axis(p[0], v.dim[0]);
    const FilterAxis y = filter_axis(p[1], v.dim[1]);
    const FilterAxis z = filter_axis(p[2], v.dim[2]);
    // One base offset and the (possibly zero) steps to the neighbours, instead of four rows.
    const unsigned char *base = v.voxels + y.c0 * v.row + z.c0 * v.slice;
    const ptrdiff_t dy = (y.c1 - y.c0) * v.row, dz = (z.c1 - z.c0) * v.slice;
    const T *r00 = reinterpret_cast<const T *>(base), *r10 = reinterpret_cast<const T *>(base + dy);
    const T *r01 = reinterpret_cast<const T *>(base + dz), *r11 = reinterpret_cast<const T *>(base + dy + dz);
    const float a = lerp(value(r00[x.c0]), value(r00[x.c1]), x.f);
    const float b = lerp(value(r10[x.c0]), value(r10[x.c1]), x.f);
    const float c = lerp(value(r01[x.c0]), value(r01[x.c1]), x.f);
    const float d = lerp(value(r11[x.c0]), value(r11[x.c1]), x.f);
    return lerp(lerp(a, b, y.f), lerp(c, d, y.f), z.f);
}

// The trilinear sample at index-space position p.
template <class T>
HSO_INLINE float sample_trilinear(const VolumeView &v, const float p[3]) {
    return blend_trilinear<T>(v, p, [](T voxel) { return float(voxel); });
}

}  // namespace hso
