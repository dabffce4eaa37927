// The body of every kernel (kernel.h): the integrators over the lane type L, for each voxel type
// (and projection or, across rays, shading for plain classification), compiled once per
// instruction set by kernel_<level>.cpp. Every function it calls is either a template on L (so
// each instruction set gets its own symbol) or forced inline; see compiler.h.
#pragma once

#include <cstdint>

#include "integrate/integrate.h"
#include "integrate/integrate_batch.h"
#include "integrate/integrate_batch_segments.h"
#include "integrate/integrate_extreme.h"
#include "integrate/integrate_labels.h"
#include "integrate/integrate_segments.h"
#include "kernel/kernel.h"
#include "traverse/traverse_distance_map_lanes.h"
#include "traverse/traverse_octree_lanes.h"

namespace hso {

// One voxel type's row of every integrator table.
template <class L, class T>
constexpr void add_voxel_type(Kernel &k) {
    constexpr uint32_t t = uint32_t(voxel_kind_of<T>());
    k.integrate[uint32_t(IntegratorKind::Points)][t] = integrate_run<L, T>;
    k.integrate[uint32_t(IntegratorKind::Segments)][t] = integrate_segments<L, T>;
    k.integrate[uint32_t(IntegratorKind::Extreme)][t] = integrate_extreme<L, T>;
    k.integrate[uint32_t(IntegratorKind::Labels)][t] = integrate_labels<L>;  // one copy, any type
    if constexpr (L::W == 1) k.shade_point[t] = shade_point<T>;
    if constexpr (L::W > 1) {
        k.integrate_batch[t][0] = integrate_batch<L, T, false>;
        k.integrate_batch[t][1] = integrate_batch<L, T, true>;
        k.integrate_batch_segments[t] = integrate_batch_segments<L, T>;
    }
}

template <class L>
constexpr Kernel make_kernel(hso_simd level) {
    Kernel k{};
    k.level = level;
    k.lanes = uint32_t(L::W);
    add_voxel_type<L, uint8_t>(k);
    add_voxel_type<L, uint16_t>(k);
    add_voxel_type<L, int16_t>(k);
    add_voxel_type<L, float>(k);
    k.rays = row_rays<L>;
    if constexpr (L::W > 1) {
        k.octree = render_rect_lanes<L>;
        k.distance_map = render_rect_distance_map_lanes<L>;
    }
    return k;
}

}  // namespace hso
