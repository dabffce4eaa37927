// The distance-map traversal of traverse_distance_map.h for W rays at once, one ray per lane
// (the SIMD kernels only; the shared machinery is lane_rays.h). A step advances every live lane
// by one map lookup (a gather of the byte of its lattice point's cell), by the leap its last run
// made wait, or notes that its lattice has ended. Each lane performs DistanceMapRuns::next()'s
// operations in its order, so leaps, runs and counters are the scalar traversal's.
// The map is indexed with 32-bit lanes: volumes of 2^31 cells or more use the scalar traversal
// (render.cpp, lane_tile).
#pragma once

#include <cstdint>

#include "traverse/lane_rays.h"
#include "traverse/traverse_distance_map.h"

namespace hso {

template <class L>
struct DistanceMapLanes : LaneRays<L, DistanceMapLanes<L>> {
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    static constexpr int W = L::W;
    using B = LaneRays<L, DistanceMapLanes<L>>;

    HSO_INLINE DistanceMapLanes(const PreparedRender &p, IntegrateRun f, IntegrateBatch across, unsigned char *px,
                                Ray *rays, WorkerCounters &c, PixelRect r)
        : B(p, f, across, px, rays, c, r, trace_long_ray, true) {}   // no own state beyond the ray's

    static void trace_long_ray(const PreparedRender &p, LaneRay &lr, IntegrateRun integrate, WorkerCounters &counters) {
        trace_distance_map_scalar(p.setup, lr.ray, lr.acc, integrate, counters);
    }

    // One step of every live lane (see OctreeLanes::step). Returns false when no lane has a ray.
    HSO_INLINE bool step(int o, uint32_t *runs, uint32_t *ended_lanes) {
        const M alive_m = L::loadi(B::alive + o) == L::seti(1);
        if (bits(alive_m) == 0) return false;
        I kk = L::loadi(B::k + o), bg = L::loadi(B::begin + o), vis = L::loadi(B::visits + o), lps = L::loadi(B::leaps + o);
        const I cnt = L::loadi(B::count + o);
        F pend = L::load(B::pending + o);

        const auto [leaping, ended, testing] = B::phases(alive_m, kk, cnt, pend);

        F p[3];
        I c[3];
        this->point(o, kk, p, c);
        const int32_t *dim = this->rs.volume.dim;
        const I cell = c[0] + L::seti(dim[0]) * (c[1] + L::seti(dim[1]) * c[2]);
        const I d = L::gather(this->rs.distance_map, zero_outside(testing, cell)) & L::seti(0xff);
        vis = increment_where(testing, vis);
        const F reach = select(d == L::seti(0), L::set(0.0f), ball_reach<L>(dim, this->rs.margin, p, c, d));

        const M found = testing & (reach > L::set(0.0f));
        const M run_waits = found & !(bg < L::seti(0));    // the run ends here; leap after it
        const M leap_now = (found & (bg < L::seti(0))) | leaping;
        if (bits(leap_now)) {
            const F t = select(leaping, pend, reach) * L::load(B::inv_length + o);
            kk = add_where(leap_now, kk, leap_points<L>(t, L::set(1.0f / this->rs.step), kk, cnt));
            lps = increment_where(leap_now, lps);
        }
        pend = select(leaping, L::set(-1.0f), select(run_waits, reach, pend));

        // A point the map cannot leap over joins the run.
        const M visible = testing & !found;
        const I run_stop = kk;
        bg = select(visible & (bg < L::seti(0)), kk, bg);
        kk = increment_where(visible, kk);
        const M full = visible & !(kk - bg < L::loadi(B::run_points + o));

        L::storei(B::k + o, kk);
        L::storei(B::begin + o, bg);
        L::storei(B::visits + o, vis);
        L::storei(B::leaps + o, lps);
        L::store(B::pending + o, pend);
        L::storei(B::run_end + o, select(run_waits, run_stop, kk));
        *runs = bits(run_waits | full);
        *ended_lanes = bits(ended);
        return true;
    }
};

// The kernel entry (kernel.h, LaneTile): a tile of pixels through DistanceMapLanes.
template <class L>
void render_rect_distance_map_lanes(const PreparedRender &pr, PixelRect rect, unsigned char *pixels, Ray *rays,
                                    IntegrateRun integrate, IntegrateBatch across, WorkerCounters &counters) {
    DistanceMapLanes<L> lanes(pr, integrate, across, pixels, rays, counters, rect);
    lanes.run_tile();
}

}  // namespace hso
