// What every traversal across rays shares (the SIMD kernels only): W rays of a tile at once, one
// per lane. A traversal (traverse_octree_lanes.h, traverse_distance_map_lanes.h) derives from
// LaneRays and supplies one step, in which every live lane performs the next operation its
// scalar twin (OctreeRuns::next, DistanceMapRuns::next) would perform, in the same order and
// with the same float arithmetic: the same tests, leaps and runs, so images and counters are the
// scalar traversal's. LaneRays makes the tile's rays (a row at a time, ray_lanes.h), feeds idle
// lanes the tile's next pixels, samples a lane's run with the level's integrator when a step
// completes it (the lane waits meanwhile), and finishes a lane's ray: counters, pixel, refill.
//
// A derived traversal provides
//   void start(int j, const LeapRay &leap)   its own state for the ray just placed in lane j
//   void trace_scalar(LaneRay &lr, WorkerCounters &counters)   a ray too long for the lanes
//   void add_counters(int j)                 its own counters of lane j's ray, into totals
//   bool step(uint32_t *runs, uint32_t *ended)   see OctreeLanes::step
#pragma once

#include <cstddef>
#include <cstdint>

#include "camera.h"
#include "counters.h"
#include "kernel.h"
#include "leap.h"
#include "octree_lanes.h"
#include "pixel.h"
#include "ray_lanes.h"
#include "render_setup.h"
#include "run.h"
#include "trace.h"

namespace hso {

// One lane's ray besides what the step vectors hold: what the integrator and the pixel need.
struct LaneRay {
    Ray ray;
    RayAccum acc;
    WorkerCounters counters;   // the integrator's samples and runs for this ray
    uint32_t x, y;
};

template <class L, class Derived>
struct LaneRays {
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    static constexpr int W = L::W;

    const PreparedRender &pr;
    const RenderSetup &rs;
    IntegrateRun integrate;
    unsigned char *pixels;
    WorkerCounters &totals;
    PixelRect rect;
    uint32_t next_x, next_y;          // the tile's next pixel
    Ray rays[kTileSize][kTileSize];   // the tile's rays, [y - y0][x - x0]
    RayGate gate;                     // asked before each ray whether the render goes on

    // Lane state every traversal has (structure of arrays, loaded and stored around each step).
    alignas(64) int32_t k[W], count[W], begin[W], alive[W];
    alignas(64) float pending[W];                      // < 0: no leap waiting for a run
    alignas(64) float entry[3][W], dir[3][W];
    alignas(64) int32_t visits[W], leaps[W];
    alignas(64) int32_t run_end[W];                    // where a run a step completed ends
    alignas(64) int32_t bound[W];                      // projections: RayAccum::bound
    LaneRay lane[W];

    // Where each live lane's ray stands at the start of a step: a leap waiting for the run it
    // ended (leaping), its lattice exhausted (ended), or a lattice point to test (testing).
    struct Phases {
        M leaping, ended, testing;
    };
    HSO_INLINE static Phases phases(M alive, I kk, I cnt, F pending_reach) {
        const M leaping = alive & (pending_reach >= L::set(0.0f));
        return Phases{leaping, alive & !leaping & !(kk < cnt), alive & !leaping & (kk < cnt)};
    }

    HSO_INLINE LaneRays(const PreparedRender &p, IntegrateRun f, unsigned char *px, WorkerCounters &c, PixelRect r)
        : pr(p), rs(p.setup), integrate(f), pixels(px), totals(c), rect(r), next_x(r.x0), next_y(r.y0),
          gate(p.control, c.samples) {}

    HSO_INLINE void run_tile() {
        for (uint32_t y = rect.y0; y < rect.y1; ++y) row_rays<L>(pr, rect.x0, rect.x1 - rect.x0, y, rays[y - rect.y0]);
        for (int j = 0; j < W; ++j) refill(j);
        uint32_t runs, ended;
        while (self().step(&runs, &ended)) serve(runs, ended);
        gate.flush(totals.samples);
    }

   protected:
    HSO_INLINE Derived &self() { return *static_cast<Derived *>(this); }

    // The lattice point of every lane, lattice_position() and cell_of() as the scalar code does.
    HSO_INLINE void point(I kk, F p[3], I c[3]) const {
        const F t = to_float(kk) * L::set(rs.step);
        for (int a = 0; a < 3; ++a) {
            p[a] = L::load(entry[a]) + L::load(dir[a]) * t;
            c[a] = min(max(truncate(p[a]), L::seti(0)), L::seti(rs.volume.dim[a] - 1));
        }
    }

    // leap_points(): lattice points to advance for a reach t from point k.
    HSO_INLINE I leap_points_lanes(F t, I kk, I cnt) const {
        const I remaining = cnt - kk;
        const F m = t * L::set(1.0f / rs.step) * L::set(0.99999905f);
        const I n = truncate(m) + L::seti(1);
        return select(!(m >= L::set(0.0f)), L::seti(1), select(!(m < to_float(remaining)), remaining, n));
    }

   private:
    // Takes the tile's next pixels into lane j until one hits the volume (misses, and rays too
    // long for the lanes, are finished on the spot), or marks the lane idle.
    HSO_INLINE void refill(int j) {
        alive[j] = 0;
        while (next_y < rect.y1) {
            if (!gate.open(totals.samples)) {  // no more rays (render_image overwrites the image)
                next_y = rect.y1;
                return;
            }
            const uint32_t x = next_x, y = next_y;
            if (++next_x == rect.x1) {
                next_x = rect.x0;
                ++next_y;
            }
            LaneRay &lr = lane[j];
            lr.ray = rays[y - rect.y0][x - rect.x0];
            lr.acc = RayAccum{};
            lr.x = x;
            lr.y = y;
            if (lr.ray.count == 0) {
                store(lr);
                continue;
            }
            start_ray(rs, lr.acc);
            if (lr.ray.count > kMaxLaneRay) {
                RayCounters counters(totals);
                ++counters.rays_hit;
                self().trace_scalar(lr, counters);
                store(lr);
                continue;
            }
            for (int a = 0; a < 3; ++a) {
                entry[a][j] = lr.ray.entry[a];
                dir[a][j] = lr.ray.dir[a];
            }
            k[j] = 0;
            count[j] = int32_t(lr.ray.count);
            begin[j] = -1;
            pending[j] = -1.0f;
            visits[j] = leaps[j] = 0;
            bound[j] = lr.acc.bound;
            lr.counters = WorkerCounters{};
            self().start(j, make_leap_ray(lr.ray, rs.step));
            ++totals.rays_hit;
            alive[j] = 1;
            return;
        }
    }

    HSO_INLINE void store(const LaneRay &lr) {
        const size_t pixel = pr.float_pixels ? 16 : 4;
        store_pixel(lr.acc.rgba, pr.options.background, pr.float_pixels,
                    pixels + size_t(lr.y) * pr.stride + lr.x * pixel);
    }

    // Lane j's ray is over: its counters join the totals, its pixel is stored, and the lane
    // takes the next pixel.
    HSO_INLINE void finish(int j, int64_t lattice_points, bool terminated) {
        LaneRay &lr = lane[j];
        totals.lattice_points += uint64_t(lattice_points);
        totals.samples += lr.counters.samples;
        totals.runs += lr.counters.runs;
        // Every lattice point before the end is sampled or leapt over (samples + skipped ==
        // lattice_points, as the scalar traversal counts them).
        totals.skipped += uint64_t(lattice_points) - lr.counters.samples;
        totals.terminated += terminated ? 1 : 0;
        totals.node_visits += uint64_t(visits[j]);
        totals.leaps += uint64_t(leaps[j]);
        self().add_counters(j);
        store(lr);
        refill(j);
    }

    // Runs the integrator on lane j's run [begin, end). False when the ray terminated (the lane
    // has been finished).
    HSO_INLINE bool sample(int j, int32_t end) {
        LaneRay &lr = lane[j];
        ++lr.counters.runs;
        int64_t stop;
        if (integrate(rs, lr.ray, Run{begin[j], end}, lr.acc, lr.counters, &stop)) {
            finish(j, stop + 1, true);
            return false;
        }
        begin[j] = -1;
        bound[j] = lr.acc.bound;
        return true;
    }

    // The runs and ends one step produced, lane by lane (each lane's events are its own ray's,
    // so the order between lanes does not matter).
    HSO_INLINE void serve(uint32_t runs, uint32_t ended) {
        while (runs) {
            const int j = __builtin_ctz(runs);
            runs &= runs - 1;
            sample(j, run_end[j]);
        }
        while (ended) {  // the lattice is exhausted: the last run, if any, then the pixel
            const int j = __builtin_ctz(ended);
            ended &= ended - 1;
            if (begin[j] >= 0 && !sample(j, count[j])) continue;
            finish(j, count[j], false);
        }
    }
};

}  // namespace hso
