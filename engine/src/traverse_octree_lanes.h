// The octree traversal of traverse_octree.h for W rays at once, one ray per lane (the SIMD
// kernels only). Each lane performs exactly the operations OctreeRuns::next() performs for its
// ray, in the same order, with the same float arithmetic: the same octant tests, leaps, level
// shifts and runs, so images and counters are those of the scalar traversal. What changes is
// the schedule: a step advances every lane by one octant test (or one pending leap), and when a
// lane's run is complete the lane stops while the level's integrator samples it. A lane whose
// ray has ended takes the tile's next pixel, so lanes stay busy until the tile runs dry.
//
// Lane arithmetic is 32-bit: rays of more than kMaxLaneRay lattice points go through the scalar
// traversal inside the lane loop, and octrees whose nodes do not fit 31-bit byte offsets
// (LaneOctree::usable, octree_lanes.h) through the scalar tile loop (render.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "camera.h"
#include "counters.h"
#include "ray_lanes.h"
#include "kernel.h"
#include "leap.h"
#include "octree_index.h"
#include "octree_lanes.h"
#include "pixel.h"
#include "render_setup.h"
#include "run.h"
#include "trace.h"
#include "traverse_octree.h"

namespace hso {

// One lane's ray besides what the step vectors hold: what the integrator and the pixel need.
struct LaneRay {
    Ray ray;
    RayAccum acc;
    WorkerCounters counters;   // the integrator's samples for this ray
    uint32_t x, y;
};

template <class L, bool Skewed, bool Exact>
struct OctreeLanes {
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    static constexpr int W = L::W;

    const PreparedRender &pr;
    const RenderSetup &rs;
    const LaneOctree &tree;
    IntegrateRun integrate;
    unsigned char *pixels;
    WorkerCounters &totals;
    PixelRect rect;
    uint32_t next_x, next_y;   // the tile's next pixel
    Ray rays[kTileSize][kTileSize];   // the tile's rays, [y - y0][x - x0]

    // Lane state, one entry per lane (structure of arrays; loaded and stored around each step).
    alignas(64) int32_t k[W], count[W], level[W], begin[W], alive[W];
    alignas(64) float pending[W];                      // < 0: no leap waiting
    alignas(64) float entry[3][W], dir[3][W];
    alignas(64) float inv_abs_dir[3][W], never[3][W], sign[3][W], inv_max_abs[W];
    alignas(64) int32_t upper[3][W];
    alignas(64) int32_t visits[W], shifts_down[W], shifts_up[W], leaps[W];
    alignas(64) int32_t run_end[W];                    // where a run a step completed ends
    LaneRay lane[W];

    HSO_INLINE OctreeLanes(const PreparedRender &p, const LaneOctree &t, IntegrateRun f, unsigned char *px,
                           WorkerCounters &c, PixelRect r)
        : pr(p), rs(p.setup), tree(t), integrate(f), pixels(px), totals(c), rect(r), next_x(r.x0), next_y(r.y0) {}

    HSO_INLINE void run_tile() {
        for (uint32_t y = rect.y0; y < rect.y1; ++y) row_rays<L>(pr, rect.x0, rect.x1 - rect.x0, y, rays[y - rect.y0]);
        for (int j = 0; j < W; ++j) refill(j);
        uint32_t runs, ended;
        while (step(&runs, &ended)) serve(runs, ended);
    }

   private:
    // Takes the tile's next pixels into lane j until one hits the volume (misses and rays the
    // lanes cannot hold are finished on the spot), or marks the lane idle.
    HSO_INLINE void refill(int j) {
        alive[j] = 0;
        while (next_y < rect.y1) {
            const uint32_t x = next_x, y = next_y;
            if (++next_x == rect.x1) {
                next_x = rect.x0;
                ++next_y;
            }
            LaneRay &lr = lane[j];
            lr.ray = rays[y - rect.y0][x - rect.x0];
            lr.acc = RayAccum{{0.0f, 0.0f, 0.0f, 0.0f}};
            lr.x = x;
            lr.y = y;
            if (lr.ray.count == 0) {
                store(lr);
                continue;
            }
            if (lr.ray.count > kMaxLaneRay) {  // the scalar traversal, start to end
                RayCounters counters(totals);
                ++counters.rays_hit;
                OctreeRuns<Skewed, Exact> source(rs, lr.ray);
                trace_ray(rs, lr.ray, source, integrate, lr.acc, counters);
                store(lr);
                continue;
            }
            const LeapRay leap = make_leap_ray(lr.ray, rs.step);
            for (int a = 0; a < 3; ++a) {
                entry[a][j] = lr.ray.entry[a];
                dir[a][j] = lr.ray.dir[a];
                inv_abs_dir[a][j] = leap.inv_abs_dir[a];
                never[a][j] = leap.never[a];
                sign[a][j] = leap.sign[a];
                upper[a][j] = leap.upper[a];
            }
            inv_max_abs[j] = leap.inv_max_abs;
            k[j] = 0;
            count[j] = int32_t(lr.ray.count);
            level[j] = int32_t(rs.top);
            begin[j] = -1;
            pending[j] = -1.0f;
            visits[j] = shifts_down[j] = shifts_up[j] = leaps[j] = 0;
            lr.counters = WorkerCounters{};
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
        totals.shifts_down += uint64_t(shifts_down[j]);
        totals.shifts_up += uint64_t(shifts_up[j]);
        totals.leaps += uint64_t(leaps[j]);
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
        return true;
    }

    // The runs and ends one step produced, lane by lane in lane order (each lane's events are
    // its own ray's, so the order between lanes does not matter).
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

    // The C (or H) node of the octant at `lv` whose index per axis is (i, j, kk): true if empty.
    HSO_INLINE M node_empty(M active, const int32_t *n0, const int32_t *n1, const int32_t *offset, I lv, I i, I jj,
                            I kk, const uint64_t *bits) const {
        const I idx = lv - L::seti(1);
        const I linear = i + L::lookup16(n0, idx) * (jj + L::lookup16(n1, idx) * kk);
        const I byte = zero_outside(active, L::lookup16(offset, idx) + linear + linear);
        const I key = L::gather(tree.nodes, byte) & L::seti(0xffff);   // lo | hi << 8
        const I word = L::gather(bits, shift_right_logical(key, 5) * L::seti(4));
        const M empty = (shift_right_logical(word, key & L::seti(31)) & L::seti(1)) == L::seti(1);
        return active & empty;
    }

    // octant_reach<true>(): the ray's exit from the octant whose first cells are `first`.
    HSO_INLINE F exact_reach(const F p[3], const I first[3], I width) const {
        constexpr float kFar = 1e9f;
        F t = L::set(__builtin_inff());
        for (int a = 0; a < 3; ++a) {
            const I face = first[a] + width * L::loadi(upper[a]);
            const M low = face < L::seti(1), high = face > L::seti(rs.volume.dim[a] - 1);
            const F at = select(low, L::set(-kFar), select(high, L::set(kFar), to_float(face)));
            const F gap = (at - p[a]) * L::load(sign[a]) - L::set(rs.margin);
            const F ta = max(gap, L::set(0.0f)) * L::load(inv_abs_dir[a]) + L::load(never[a]);
            t = min(ta, t);
        }
        return t;
    }

    // octant_reach<false>(): the paper's template.
    HSO_INLINE F template_reach(M active, const I c[3], const I first[3], I lv) const {
        const I base = zero_outside(active, L::lookup16(tree.template_offset, lv - L::seti(1)));
        I d;
        for (int a = 0; a < 3; ++a) {
            const I off = base + (c[a] - first[a]) * L::seti(2);
            const I da = L::gather(tree.templates, zero_outside(active, off)) & L::seti(0xffff);
            d = a == 0 ? da : min(da, d);
        }
        const F reach = to_float(d) * L::set(0.1f) - L::set(rs.margin);
        return select(reach > L::set(0.0f), reach * L::load(inv_max_abs), L::set(0.0f));
    }

    template <bool E>
    HSO_INLINE F reach_of(M active, const F p[3], const I c[3], const I first[3], I lv) const {
        if (E) return exact_reach(p, first, shift_left(L::seti(1), lv));
        return template_reach(active, c, first, lv);
    }

    // leap_points(): lattice points to advance for a reach t from point k.
    HSO_INLINE I leap_points_lanes(F t, I kk, I cnt) const {
        const I remaining = cnt - kk;
        const F m = t * L::set(1.0f / rs.step) * L::set(0.99999905f);
        const I n = truncate(m) + L::seti(1);
        return select(!(m >= L::set(0.0f)), L::seti(1), select(!(m < to_float(remaining)), remaining, n));
    }

    // One step of every live lane. Returns false when no lane has a ray left.
    HSO_INLINE bool step(uint32_t *runs, uint32_t *ended_lanes) {
        const M alive_m = L::loadi(alive) == L::seti(1);
        if (bits(alive_m) == 0) return false;
        I kk = L::loadi(k), lv = L::loadi(level), bg = L::loadi(begin), vis = L::loadi(visits),
          sdown = L::loadi(shifts_down), sup = L::loadi(shifts_up), lps = L::loadi(leaps);
        const I cnt = L::loadi(count);
        F pend = L::load(pending);
        const I top = L::seti(int32_t(rs.top)), one = L::seti(1);

        const M leaping = alive_m & (pend >= L::set(0.0f));
        const M ended = alive_m & !leaping & !(kk < cnt);
        const M testing = alive_m & !leaping & (kk < cnt);

        // The point: lattice_position() and cell_of().
        const F t = to_float(kk) * L::set(rs.step);
        F p[3];
        I c[3];
        for (int a = 0; a < 3; ++a) {
            p[a] = L::load(entry[a]) + L::load(dir[a]) * t;
            c[a] = min(max(truncate(p[a]), L::seti(0)), L::seti(rs.volume.dim[a] - 1));
        }

        // Octant tests at the lane's level (cases 1-4 of the paper's Table 1).
        const uint64_t *bits64 = rs.transparent.words;
        M c_empty = node_empty(testing, tree.c_n0, tree.c_n1, tree.c_offset, lv, shift_right_arithmetic(c[0], lv),
                               shift_right_arithmetic(c[1], lv), shift_right_arithmetic(c[2], lv), bits64);
        vis = increment_where(testing, vis);
        if (rs.resume == HSO_RESUME_CLIMB) {
            M climbing = c_empty & (lv < top);
            while (bits(climbing)) {
                const I up = lv + one;
                const M parent_empty = node_empty(climbing, tree.c_n0, tree.c_n1, tree.c_offset, up,
                                                  shift_right_arithmetic(c[0], up), shift_right_arithmetic(c[1], up),
                                                  shift_right_arithmetic(c[2], up), bits64);
                vis = increment_where(climbing, vis);
                lv = increment_where(parent_empty, lv);
                sup = increment_where(parent_empty, sup);
                climbing = parent_empty & (lv < top);
            }
        }
        I first[3];
        for (int a = 0; a < 3; ++a) first[a] = shift_left(shift_right_arithmetic(c[a], lv), lv);
        F reach = L::set(-1.0f);
        if (bits(c_empty)) reach = select(c_empty, reach_of<Exact>(c_empty, p, c, first, lv), reach);
        if (Skewed) {
            const I half = shift_left(one, lv - one);
            M has = testing & (lv > one);
            I hi[3], hf[3];
            for (int a = 0; a < 3; ++a) {
                has = has & !(c[a] < half);
                hi[a] = shift_right_arithmetic(c[a] - half, lv);
                hf[a] = shift_left(hi[a], lv) + half;
            }
            if (bits(has)) {
                const F h_reach = reach_of<Exact>(has, p, c, hf, lv);
                const M read = has & (h_reach > reach);
                if (bits(read)) {
                    const M h_empty = node_empty(read, tree.h_n0, tree.h_n1, tree.h_offset, lv, hi[0], hi[1], hi[2], bits64);
                    vis = increment_where(read, vis);
                    reach = select(h_empty, h_reach, reach);
                }
            }
        }

        const M found = testing & (reach >= L::set(0.0f));
        const M run_waits = found & !(bg < L::seti(0));    // the run ends here; leap after it
        const M leap_now = (found & (bg < L::seti(0))) | leaping;
        const M descend = testing & !found & (lv > one);
        const M leaf = testing & !found & !(lv > one);

        // Leaps: now, or the one that waited for its run.
        if (bits(leap_now)) {
            const F leap_reach = select(leaping, pend, reach);
            const I n = leap_points_lanes(leap_reach, kk, cnt);
            kk = add_where(leap_now, kk, n);
            lps = increment_where(leap_now, lps);
            if (rs.resume == HSO_RESUME_TOP) {
                sup = add_where(leap_now, sup, top - lv);
                lv = select(leap_now, top, lv);
            } else if (rs.resume == HSO_RESUME_UP_ONE) {
                const M up = leap_now & (lv < top);
                lv = increment_where(up, lv);
                sup = increment_where(up, sup);
            }
        }
        pend = select(leaping, L::set(-1.0f), select(run_waits, reach, pend));

        // Descents.
        lv = decrement_where(descend, lv);
        sdown = increment_where(descend, sdown);

        // Visible leaves: every lattice point of the leaf joins the run.
        const I run_stop = kk;                 // where a waiting run ends
        M full = leaf;
        if (bits(leaf)) {
            I leaf_first[3];
            for (int a = 0; a < 3; ++a) leaf_first[a] = c[a] & L::seti(~1);
            const I leaf_n = leap_points_lanes(exact_reach(p, leaf_first, L::seti(2)), kk, cnt);
            bg = select(leaf & (bg < L::seti(0)), kk, bg);
            kk = add_where(leaf, kk, leaf_n);
            if (rs.resume == HSO_RESUME_TOP) {
                sup = add_where(leaf, sup, top - lv);
                lv = select(leaf, top, lv);
            }
            full = leaf & !(kk - bg < L::seti(int32_t(kRunPoints)));
        }

        L::storei(k, kk);
        L::storei(level, lv);
        L::storei(begin, bg);
        L::storei(visits, vis);
        L::storei(shifts_down, sdown);
        L::storei(shifts_up, sup);
        L::storei(leaps, lps);
        L::store(pending, pend);
        L::storei(run_end, select(run_waits, run_stop, kk));
        *runs = bits(run_waits | full);
        *ended_lanes = bits(ended);
        return true;
    }
};

// The kernel entry (kernel.h, LaneTile): a tile of pixels through OctreeLanes.
template <class L, bool Skewed, bool Exact>
void render_rect_lanes(const PreparedRender &pr, PixelRect rect, unsigned char *pixels, IntegrateRun integrate,
                       WorkerCounters &counters) {
    OctreeLanes<L, Skewed, Exact> lanes(pr, pr.lane_octree, integrate, pixels, counters, rect);
    lanes.run_tile();
}

}  // namespace hso
