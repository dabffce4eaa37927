// The body of every kernel (kernel.h): integrate_run() over the lane type L, for each voxel type
// and shading, compiled once per instruction set by kernel_<level>.cpp. Every function it calls
// is either a template on L (so each instruction set gets its own symbol) or forced inline; see
// compiler.h.
#pragma once

#include <cstdint>

#include "integrate/integrate.h"
#include "integrate/integrate_batch.h"
#include "integrate/integrate_extreme.h"
#include "integrate/integrate_labels.h"
#include "integrate/integrate_segments.h"
#include "kernel/kernel.h"
#include "traverse/traverse_distance_map_lanes.h"
#include "traverse/traverse_octree_lanes.h"

namespace hso {

template <class L>
constexpr Kernel make_kernel(hso_simd level) {
    Kernel k{};
    k.level = level;
    k.lanes = uint32_t(L::W);
    k.integrate[uint32_t(VoxelKind::Uint8)][0] = integrate_run<L, uint8_t, false>;
    k.integrate[uint32_t(VoxelKind::Uint8)][1] = integrate_run<L, uint8_t, true>;
    k.integrate[uint32_t(VoxelKind::Uint16)][0] = integrate_run<L, uint16_t, false>;
    k.integrate[uint32_t(VoxelKind::Uint16)][1] = integrate_run<L, uint16_t, true>;
    k.integrate[uint32_t(VoxelKind::Int16)][0] = integrate_run<L, int16_t, false>;
    k.integrate[uint32_t(VoxelKind::Int16)][1] = integrate_run<L, int16_t, true>;
    k.integrate_segments[uint32_t(VoxelKind::Uint8)][0] = integrate_segments<L, uint8_t, false>;
    k.integrate_segments[uint32_t(VoxelKind::Uint8)][1] = integrate_segments<L, uint8_t, true>;
    k.integrate_segments[uint32_t(VoxelKind::Uint16)][0] = integrate_segments<L, uint16_t, false>;
    k.integrate_segments[uint32_t(VoxelKind::Uint16)][1] = integrate_segments<L, uint16_t, true>;
    k.integrate_segments[uint32_t(VoxelKind::Int16)][0] = integrate_segments<L, int16_t, false>;
    k.integrate_segments[uint32_t(VoxelKind::Int16)][1] = integrate_segments<L, int16_t, true>;
    k.integrate[uint32_t(VoxelKind::Float32)][0] = integrate_run<L, float, false>;
    k.integrate[uint32_t(VoxelKind::Float32)][1] = integrate_run<L, float, true>;
    k.integrate_segments[uint32_t(VoxelKind::Float32)][0] = integrate_segments<L, float, false>;
    k.integrate_segments[uint32_t(VoxelKind::Float32)][1] = integrate_segments<L, float, true>;
    k.integrate_extreme[uint32_t(VoxelKind::Uint8)][0] = integrate_extreme<L, uint8_t, true>;
    k.integrate_extreme[uint32_t(VoxelKind::Uint8)][1] = integrate_extreme<L, uint8_t, false>;
    k.integrate_extreme[uint32_t(VoxelKind::Uint16)][0] = integrate_extreme<L, uint16_t, true>;
    k.integrate_extreme[uint32_t(VoxelKind::Uint16)][1] = integrate_extreme<L, uint16_t, false>;
    k.integrate_extreme[uint32_t(VoxelKind::Int16)][0] = integrate_extreme<L, int16_t, true>;
    k.integrate_extreme[uint32_t(VoxelKind::Int16)][1] = integrate_extreme<L, int16_t, false>;
    k.integrate_extreme[uint32_t(VoxelKind::Float32)][0] = integrate_extreme<L, float, true>;
    k.integrate_extreme[uint32_t(VoxelKind::Float32)][1] = integrate_extreme<L, float, false>;
    k.integrate_labels[uint32_t(VoxelKind::Uint8)][0] = integrate_labels<L, uint8_t, false>;
    k.integrate_labels[uint32_t(VoxelKind::Uint8)][1] = integrate_labels<L, uint8_t, true>;
    k.integrate_labels[uint32_t(VoxelKind::Uint16)][0] = integrate_labels<L, uint16_t, false>;
    k.integrate_labels[uint32_t(VoxelKind::Uint16)][1] = integrate_labels<L, uint16_t, true>;
    k.integrate_labels[uint32_t(VoxelKind::Int16)][0] = integrate_labels<L, int16_t, false>;
    k.integrate_labels[uint32_t(VoxelKind::Int16)][1] = integrate_labels<L, int16_t, true>;
    k.integrate_labels[uint32_t(VoxelKind::Float32)][0] = integrate_labels<L, float, false>;
    k.integrate_labels[uint32_t(VoxelKind::Float32)][1] = integrate_labels<L, float, true>;
    k.rays = row_rays<L>;
    if constexpr (L::W > 1) {
        k.integrate_batch[uint32_t(VoxelKind::Uint8)][0] = integrate_batch<L, uint8_t, false>;
        k.integrate_batch[uint32_t(VoxelKind::Uint8)][1] = integrate_batch<L, uint8_t, true>;
        k.integrate_batch[uint32_t(VoxelKind::Uint16)][0] = integrate_batch<L, uint16_t, false>;
        k.integrate_batch[uint32_t(VoxelKind::Uint16)][1] = integrate_batch<L, uint16_t, true>;
        k.integrate_batch[uint32_t(VoxelKind::Int16)][0] = integrate_batch<L, int16_t, false>;
        k.integrate_batch[uint32_t(VoxelKind::Int16)][1] = integrate_batch<L, int16_t, true>;
        k.integrate_batch[uint32_t(VoxelKind::Float32)][0] = integrate_batch<L, float, false>;
        k.integrate_batch[uint32_t(VoxelKind::Float32)][1] = integrate_batch<L, float, true>;
        k.octree[0][0] = render_rect_lanes<L, false, false>;
        k.octree[0][1] = render_rect_lanes<L, false, true>;
        k.octree[1][0] = render_rect_lanes<L, true, false>;
        k.octree[1][1] = render_rect_lanes<L, true, true>;
        k.distance_map = render_rect_distance_map_lanes<L>;
    }
    return k;
}

}  // namespace hso
