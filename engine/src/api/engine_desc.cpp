// Validation of hso_engine_desc and its defaults.
#include <cmath>

#include "base/config.h"
#include "base/defaults.h"
#include "base/octree_index.h"
#include "kernel/simd_level.h"

namespace hso {
namespace {

// ORIENTATION in hso.h: the tolerance admits the 6-7 digits files store direction cosines with.
constexpr double kOrthonormalTolerance = 1e-3;

hso_status resolve_orientation(const hso_volume_desc &v, VolumeConfig *out) {
    bool zero = true, finite = true;
    for (float d : v.direction) {
        zero = zero && d == 0.0f;
        finite = finite && std::isfinite(d);
    }
    for (float o : v.origin) finite = finite && std::isfinite(o);
    if (!finite) return HSO_ERROR_INVALID_ORIENTATION;
    bool identity = true;
    for (int r = 0; r < 3; ++r) {
        out->origin[r] = v.origin[r];
        identity = identity && v.origin[r] == 0.0f;
        for (int c = 0; c < 3; ++c) {
            out->direction[r][c] = zero ? double(r == c) : double(v.direction[3 * r + c]);
            identity = identity && out->direction[r][c] == double(r == c);
        }
    }
    for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) {
            double dot = 0.0;
            for (int r = 0; r < 3; ++r) dot += out->direction[r][a] * out->direction[r][b];
            if (std::fabs(dot - double(a == b)) > kOrthonormalTolerance) return HSO_ERROR_INVALID_ORIENTATION;
        }
    out->oriented = !identity;
    return HSO_OK;
}

// BRICKS in hso.h.
hso_status resolve_brick(const hso_volume_desc &v, VolumeConfig *out) {
    const bool brick = v.global_dims[0] || v.global_dims[1] || v.global_dims[2];
    out->brick = brick;
    out->shading_ghosts = true;
    for (int a = 0; a < 3; ++a) {
        if (!brick) {
            // Brick fields without global_dims would be ignored: the caller meant a brick.
            if (v.brick_offset[a] || v.owned_first[a] || v.owned_end[a]) return HSO_ERROR_INVALID_BRICK;
            out->global_dims[a] = out->owned_end[a] = out->dims[a];
            out->offset[a] = out->owned_first[a] = 0;
            continue;
        }
        const uint64_t g = v.global_dims[a], o = v.brick_offset[a], first = v.owned_first[a], end = v.owned_end[a];
        const uint64_t held_end = o + out->dims[a];
        if (g < 1 || g > HSO_MAX_DIM || held_end > g || first < o || first >= end || end > held_end)
            return HSO_ERROR_INVALID_BRICK;
        if ((first > 0 && first < o + 1) || (end < g && end + 1 > held_end)) return HSO_ERROR_INVALID_BRICK;
        // Shading's gradients read one voxel further: a second ghost layer (checked per render).
        if ((first > 0 && first < o + 2) || (end < g && end + 2 > held_end)) out->shading_ghosts = false;
        out->global_dims[a] = uint32_t(g);
        out->offset[a] = uint32_t(o);
        out->owned_first[a] = uint32_t(first);
        out->owned_end[a] = uint32_t(end);
    }
    return HSO_OK;
}

hso_status resolve_volume(const hso_volume_desc &v, VolumeConfig *out) {
    if (!v.voxels) return HSO_ERROR_NULL_POINTER;
    switch (enum_bits(v.type)) {
        case HSO_VOXEL_DEFAULT:
        case HSO_VOXEL_UINT8: out->type = HSO_VOXEL_UINT8; out->voxel_bytes = 1; break;
        case HSO_VOXEL_UINT16: out->type = HSO_VOXEL_UINT16; out->voxel_bytes = 2; break;
        case HSO_VOXEL_INT16: out->type = HSO_VOXEL_INT16; out->voxel_bytes = 2; break;
        case HSO_VOXEL_FLOAT32: out->type = HSO_VOXEL_FLOAT32; out->voxel_bytes = 4; break;
        default: return HSO_ERROR_INVALID_ENUM;
    }
    for (int a = 0; a < 3; ++a) {
        if (v.dims[a] < 1 || v.dims[a] > HSO_MAX_DIM) return HSO_ERROR_INVALID_DIMS;
        out->dims[a] = v.dims[a];
    }
    float smin = INFINITY, smax = 0.0f;
    for (int a = 0; a < 3; ++a) {
        const float s = v.spacing[a] == 0.0f ? 1.0f : v.spacing[a];
        if (!std::isfinite(s) || s <= 0.0f) return HSO_ERROR_INVALID_SPACING;
        out->spacing[a] = s;
        smin = s < smin ? s : smin;
        smax = s > smax ? s : smax;
    }
    if (smax > smin * kMaxSpacingRatio) return HSO_ERROR_INVALID_SPACING;

    const size_t bpv = out->voxel_bytes;
    if (reinterpret_cast<uintptr_t>(v.voxels) % bpv != 0) return HSO_ERROR_INVALID_STRIDE;
    // dims <= 65535 each, so dims[0] * bpv and the row stride products below fit in 64 bits
    // only when checked; size_t is 64-bit on every supported target but check anyway.
    const size_t tight_row = size_t(out->dims[0]) * bpv;
    const size_t row = v.row_stride ? v.row_stride : tight_row;
    if (row < tight_row || row % bpv != 0) return HSO_ERROR_INVALID_STRIDE;
    if (row > SIZE_MAX / out->dims[1]) return HSO_ERROR_SIZE_OVERFLOW;
    const size_t tight_slice = row * out->dims[1];
    const size_t slice = v.slice_stride ? v.slice_stride : tight_slice;
    // A slice must hold its rows: (dims[1] - 1) rows of stride plus one tight row.
    const size_t min_slice = row * (out->dims[1] - 1) + tight_row;
    if (slice < min_slice || slice % bpv != 0) return HSO_ERROR_INVALID_STRIDE;
    if (slice > SIZE_MAX / out->dims[2]) return HSO_ERROR_SIZE_OVERFLOW;
    out->row_stride = row;
    out->slice_stride = slice;
    out->voxels = static_cast<const unsigned char *>(v.voxels);
    if (hso_status s = resolve_brick(v, out); s != HSO_OK) return s;
    return resolve_orientation(v, out);
}

}  // namespace

hso_status resolve_engine_desc(const hso_engine_desc *desc, EngineConfig *out) {
    *out = EngineConfig{};
    if (!desc) return HSO_ERROR_NULL_POINTER;
    EngineConfig c{};
    if (hso_status s = resolve_volume(desc->volume, &c.volume); s != HSO_OK) return s;
    c.workers = desc->worker_count ? desc->worker_count : kDefaultWorkers;
    if (c.workers > HSO_MAX_WORKERS) return HSO_ERROR_INVALID_ARGUMENT;
    const uint32_t levels = desc->octree_levels ? desc->octree_levels : HSO_DEFAULT_OCTREE_LEVELS;
    if (levels > HSO_MAX_OCTREE_LEVELS) return HSO_ERROR_INVALID_ARGUMENT;
    c.levels = useful_levels(c.volume.dims, levels);
    if (desc->build_distance_map > 1) return HSO_ERROR_INVALID_ARGUMENT;
    c.distance_map = desc->build_distance_map == 1;
    if (desc->preintegration > 1) return HSO_ERROR_INVALID_ARGUMENT;
    c.preintegration = desc->preintegration == 1;
    if (hso_status s = resolve_simd(enum_bits(desc->simd), &c.simd); s != HSO_OK) return s;
    *out = c;
    return HSO_OK;
}

}  // namespace hso
