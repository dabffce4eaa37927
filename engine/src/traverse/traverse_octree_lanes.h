// The octree traversal of traverse_octree.h for W rays at once, one ray per lane (the SIMD
// kernels only; the machinery every traversal across rays shares is lane_rays.h). A step
// advances every live lane by one octant test at its level (C, then H where H's leap would be
// the longer one; in the conventional octree, also the child where the octant is not empty),
// by the leap its last run made wait, or notes that its lattice has ended;
// nodes come by gathers through the per-level tables of octree_lanes.h. Each lane performs
// OctreeRuns::next()'s operations in its order, so leaps, level shifts, runs and counters are
// the scalar traversal's.
//
// Lane arithmetic is 32-bit: rays of more than kMaxLaneRay lattice points go through the scalar
// traversal inside the lane loop, and octrees whose nodes do not fit 31-bit byte offsets
// (LaneOctree::usable) through the scalar tile loop (render.cpp).
//
// The default (the conventional octree, exact leaps) is compiled as such; the three other
// combinations of half-skewed and the leap rule share one copy that reads them as flags, one
// uniform branch per step of W lanes (issue 26: half the code). As flags for the default too,
// they cost its traversal 1.6% more instructions (instruction_budget's octree.avx2 scene).
#pragma once

#include <cstdint>

#include "traverse/lane_rays.h"
#include "traverse/trace.h"
#include "traverse/traverse_octree.h"

namespace hso {

template <class L, bool Flags>
struct OctreeLanes : LaneRays<L, OctreeLanes<L, Flags>> {
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    static constexpr int W = L::W;
    static constexpr int N = LaneRays<L, OctreeLanes>::kLanes;

    const LaneOctree &tree;
    // Half-skewed octree; exact leaps (else the paper's template). Without Flags: false, true.
    const bool skewed, exact;
    // The pool's own state words: the level, shifts down, shifts up, and OctreeRuns'
    // skipped_interval.
    static constexpr int kLevel = 0, kShiftsDown = 1, kShiftsUp = 2, kSkippedInterval = 3;

    HSO_INLINE OctreeLanes(const PreparedRender &p, IntegrateRun f, IntegrateBatch across, unsigned char *px,
                           Ray *rays, WorkerCounters &c, PixelRect r)
        : LaneRays<L, OctreeLanes>(p, f, across, px, rays, c, r, trace_long_ray, false),
          tree(p.lane_octree),
          skewed(Flags && p.options.accel == HSO_ACCEL_HALF_SKEWED),
          exact(!Flags || p.options.exact) {
        this->own_start[kLevel] = int32_t(p.setup.top);   // OctreeRuns' start
        this->own_start[kSkippedInterval] = -1;
    }

    // A ray too long for the lanes: the scalar traversal, on the same octree with the same leaps.
    static void trace_long_ray(const PreparedRender &p, LaneRay &lr, IntegrateRun integrate, WorkerCounters &counters) {
        trace_octree_scalar(p.setup, lr.ray, lr.acc, integrate, counters, p.options.accel == HSO_ACCEL_HALF_SKEWED,
                            p.options.exact);
    }

    // The C (or H) node of the octant at `lv` whose index per axis is (i, j, kk): true if the
    // traversal may skip it (skippable(): transparent, or, for projections, unable to beat the
    // lane's extreme: `limit` as projection_limit() gives it). *node_key (if given) receives
    // the node as lo | hi << 8.
    HSO_INLINE M node_empty(M active, const int32_t *n0, const int32_t *n1, const int32_t *offset, I lv, I i, I jj,
                            I kk, const uint64_t *bits, I limit, I *node_key = nullptr) const {
        const I idx = lv - L::seti(1);
        const I linear = i + L::lookup16(n0, idx) * (jj + L::lookup16(n1, idx) * kk);
        const I byte = zero_outside(active, L::lookup16(offset, idx) + linear + linear);
        const I key = L::gather(tree.nodes, byte) & L::seti(0xffff);   // lo | hi << 8
        if (node_key) *node_key = key;
        M empty;
        if (this->rs.projection == Projection::Composite && this->rs.visible_intervals >= 0) {
            // Transparent: [lo, hi] meets no visible interval (no second gather after the node's).
            const I lo = key & L::seti(0xff), hi = shift_right_logical(key, 8);
            empty = !(hi < lo);
            for (int32_t v = 0; v < this->rs.visible_intervals; ++v)
                empty = empty & ((hi < L::seti(this->rs.visible_lo[v])) | (lo > L::seti(this->rs.visible_hi[v])));
        } else if (this->rs.projection == Projection::Composite) {
            empty = transparent_key<L>(bits, key);
        } else {
            empty = beaten_key<L>(this->rs.projection == Projection::Maximum, key, limit);
        }
        return active & empty;
    }

    // The lanes' bounds (RayAccum::bound) as node_empty() compares them.
    HSO_INLINE I projection_limit(int o) const {
        const I bound = L::loadi(this->bound + o);
        return this->rs.projection == Projection::Minimum ? L::seti(255) - bound : bound;
    }

    // The lanes' leap geometry, for the lane bodies of leap.h.
    HSO_INLINE LeapAxes axes(int o) const {
        return LeapAxes{this->inv_abs_dir[0] + o, this->never[0] + o, this->sign[0] + o, this->upper[0] + o, N};
    }

    HSO_INLINE F exact_reach_of(int o, const F p[3], const I first[3], I width) const {
        return exact_reach<L>(axes(o), this->rs.volume.dim, this->rs.margin, p, first, width);
    }

    // The paper's template: the three distances gathered from the level's template.
    HSO_INLINE F template_reach_of(int o, M active, const I c[3], const I first[3], I lv) const {
        const I base = zero_outside(active, L::lookup16(tree.template_offset, lv - L::seti(1)));
        I d[3];
        for (int a = 0; a < 3; ++a) {
            const I off = base + (c[a] - first[a]) * L::seti(2);
            d[a] = L::gather(tree.templates, zero_outside(active, off)) & L::seti(0xffff);
        }
        return template_reach<L>(d, this->rs.margin, L::load(this->inv_max_abs + o));
    }

    HSO_INLINE F reach_of(int o, M active, const F p[3], const I c[3], const I first[3], I lv) const {
        if (!Flags || exact) return exact_reach_of(o, p, first, shift_left(L::seti(1), lv));
        return template_reach_of(o, active, c, first, lv);
    }

    // One step of every live lane of the group at lane o. Returns false when none has a ray.
    HSO_INLINE bool step(int o, uint32_t *runs, uint32_t *ended_lanes) {
        using B = LaneRays<L, OctreeLanes>;
        int32_t *k = B::k + o, *alive = B::alive + o, *begin = B::begin + o, *visits = B::visits + o,
                *leaps = B::leaps + o, *count = B::count + o, *run_end = B::run_end + o;
        int32_t *level = this->own[kLevel] + o, *shifts_down = this->own[kShiftsDown] + o,
                *shifts_up = this->own[kShiftsUp] + o, *skipped_interval = this->own[kSkippedInterval] + o;
        float *pending = B::pending + o;
        const M alive_m = L::loadi(alive) == L::seti(1);
        if (bits(alive_m) == 0) return false;
        I kk = L::loadi(k), lv = L::loadi(level), bg = L::loadi(begin), vis = L::loadi(visits),
          sdown = L::loadi(shifts_down), sup = L::loadi(shifts_up), lps = L::loadi(leaps);
        const I cnt = L::loadi(count), run_points = L::loadi(B::run_points + o);
        F pend = L::load(pending);
        const I top = L::seti(int32_t(this->rs.top)), one = L::seti(1);
        const I bnd = projection_limit(o);

        const auto [leaping, ended, testing] = B::phases(alive_m, kk, cnt, pend);

        F p[3];
        I c[3];
        this->point(o, kk, p, c);

        // Octant tests at the lane's level (cases 1-4 of the paper's Table 1).
        const uint64_t *bits64 = this->rs.transparent.words;
        I empty_key = L::seti(0);  // the empty octant's node, where one is found
        M c_empty;
        const bool highest = !Flags && this->rs.leaf_levels;
        if (highest) {
            // HSO_RESUME_HIGHEST: the level of the largest transparent octant holding the point,
            // one gather (leaf_levels.h); the lane's level moves straight there, or to the leaf.
            const I leaf = shift_right_arithmetic(c[0], 1) +
                           L::seti(int32_t(this->rs.conventional[1].n[0])) *
                               (shift_right_arithmetic(c[1], 1) +
                                L::seti(int32_t(this->rs.conventional[1].n[1])) * shift_right_arithmetic(c[2], 1));
            const I v = L::gather(this->rs.leaf_levels, zero_outside(testing, leaf)) & L::seti(0xff);
            c_empty = testing & (v > L::seti(int32_t(kTransparent - 1)));
            if (this->rs.interval_of_bin) {
                // Pre-integration's interval: the leaf's node, one more visit where the point is
                // transparent (OctreeRuns::next), gathered for every testing lane so that it does
                // not wait for the byte.
                const I byte = zero_outside(testing, L::seti(tree.c_offset[0]) + leaf + leaf);
                empty_key = L::gather(tree.nodes, byte) & L::seti(0xffff);
                vis = increment_where(c_empty, vis);
            }
            // Not transparent: the largest octant without a transparent leaf, whose points all
            // join the run (one exit serves both below).
            const I to = select(testing, v & L::seti(int32_t(kTransparent - 1)), lv);
            sdown = sdown + max(lv - to, L::seti(0));
            sup = sup + max(to - lv, L::seti(0));
            lv = to;
        } else {
            c_empty = node_empty(testing, tree.c_n0, tree.c_n1, tree.c_offset, lv, shift_right_arithmetic(c[0], lv),
                                 shift_right_arithmetic(c[1], lv), shift_right_arithmetic(c[2], lv), bits64, bnd,
                                 &empty_key);
        }
        vis = increment_where(testing, vis);
        if (!highest && (!Flags || !skewed)) {
            // Case 4 above the leaves, one level sooner: the child octant holding the point is
            // read beside the octant itself (an independent gather: the latency of one), and a
            // lane whose octant is not empty tests it in this step, as the next step would (same
            // point, visits and shifts). (With H each level also tests its H octant.)
            const M below = testing & (lv > one);
            const I lc = lv - one;
            I key;
            const M child_empty = node_empty(below, tree.c_n0, tree.c_n1, tree.c_offset, select(below, lc, one),
                                             shift_right_arithmetic(c[0], lc), shift_right_arithmetic(c[1], lc),
                                             shift_right_arithmetic(c[2], lc), bits64, bnd, &key);
            const M down = below & !c_empty;
            lv = decrement_where(down, lv);
            sdown = increment_where(down, sdown);
            vis = increment_where(down, vis);
            c_empty = c_empty | (down & child_empty);
            empty_key = select(down & child_empty, key, empty_key);
        }
        if (this->rs.resume == HSO_RESUME_CLIMB) {
            M climbing = c_empty & (lv < top);
            while (bits(climbing)) {
                const I up = lv + one;
                const M parent_empty = node_empty(climbing, tree.c_n0, tree.c_n1, tree.c_offset, up,
                                                  shift_right_arithmetic(c[0], up), shift_right_arithmetic(c[1], up),
                                                  shift_right_arithmetic(c[2], up), bits64, bnd);
                vis = increment_where(climbing, vis);
                lv = increment_where(parent_empty, lv);
                sup = increment_where(parent_empty, sup);
                climbing = parent_empty & (lv < top);
            }
        }
        I first[3];
        for (int a = 0; a < 3; ++a) first[a] = shift_left(shift_right_arithmetic(c[a], lv), lv);
        F leaf_reach, reach = L::set(-1.0f);
        if (highest) {
            // One exit serves both: a lane whose point is not transparent is at the octant of
            // visible leaves it adds (lv = 1: its leaf), the scalar traversal's exit bit for bit.
            const F exit = exact_reach_of(o, p, first, shift_left(one, lv));
            leaf_reach = exit;
            reach = select(c_empty, exit, reach);
        } else {
            // Both exits, out of the lane's C octant and out of its leaf: the leaf's depends only
            // on the point, so computed whatever the node says it overlaps the gather's latency.
            const I leaf_first[3] = {c[0] & L::seti(~1), c[1] & L::seti(~1), c[2] & L::seti(~1)};
            leaf_reach = exact_reach_of(o, p, leaf_first, L::seti(2));
            if (!Flags || exact) {
                reach = select(c_empty, exact_reach_of(o, p, first, shift_left(one, lv)), reach);
            } else if (bits(c_empty)) {
                reach = select(c_empty, template_reach_of(o, c_empty, c, first, lv), reach);
            }
        }
        if (Flags && skewed) {
            const I half = shift_left(one, lv - one);
            M has = testing & (lv > one);
            I hi[3], hf[3];
            for (int a = 0; a < 3; ++a) {
                has = has & !(c[a] < half);
                hi[a] = shift_right_arithmetic(c[a] - half, lv);
                hf[a] = shift_left(hi[a], lv) + half;
            }
            if (bits(has)) {
                const F h_reach = reach_of(o, has, p, c, hf, lv);
                const M read = has & (h_reach > reach);
                if (bits(read)) {
                    I h_key;
                    const M h_empty = node_empty(read, tree.h_n0, tree.h_n1, tree.h_offset, lv, hi[0], hi[1], hi[2], bits64, bnd, &h_key);
                    vis = increment_where(read, vis);
                    reach = select(h_empty, h_reach, reach);
                    empty_key = select(h_empty, h_key, empty_key);
                }
            }
        }

        M found = testing & (reach >= L::set(0.0f));
        // Pre-integration: a point in another transparent interval than the skipped one before
        // it joins the run (OctreeRuns::next).
        M forced = found & !found;
        I si = L::loadi(skipped_interval);
        if (this->rs.interval_of_bin && bits(found)) {
            const I bin = empty_key & L::seti(0xff);  // a bin of one interval: the octant is empty
            I interval = L::seti(-1);
            if (this->rs.interval_count > 0) {
                for (int32_t m = 0; m < this->rs.interval_count; ++m)
                    interval = increment_where(bin > L::seti(this->rs.interval_start[m] - 1), interval);
            } else {
                interval = L::gather(this->rs.interval_of_bin, zero_outside(found, bin * L::seti(4)));
            }
            forced = found & !(si < L::seti(0)) & !(interval == si);
            found = found & !forced;
            si = select(found, interval, select(forced, L::seti(-1), si));
        }
        const M run_waits = found & !(bg < L::seti(0));    // the run ends here; leap after it
        const M leap_now = (found & (bg < L::seti(0))) | leaping;
        // (HSO_RESUME_HIGHEST never descends: a point not transparent is in visible leaves.)
        const M descend = highest ? (found & !found) : testing & !found & !forced & (lv > one);
        const M leaf = testing & !found & !forced & !descend;

        // Leaps (now, or the one that waited for its run) and visible leaves or octants of them
        // (every lattice point they hold joins the run): the lanes of each advance by one count
        // of points.
        const M advance = leap_now | leaf;
        if (bits(advance)) {
            F t = select(leaping, pend, reach);
            t = select(leaf, leaf_reach, t);
            bg = select(leaf & (bg < L::seti(0)), kk, bg);
            // An octant above the leaves adds no more points than the run has room for.
            const I stop_at = highest ? select(leaf & (lv > one), min(cnt, bg + run_points), cnt) : cnt;
            const I n = leap_points<L>(t, L::set(1.0f / this->rs.step), kk, stop_at);
            lps = increment_where(leap_now, lps);
            if (this->rs.resume == HSO_RESUME_TOP) {
                sup = add_where(advance, sup, top - lv);
                lv = select(advance, top, lv);
            } else if (this->rs.resume == HSO_RESUME_UP_ONE) {
                const M up = leap_now & (lv < top);
                lv = increment_where(up, lv);
                sup = increment_where(up, sup);
            }
            si = select(leaf, L::seti(-1), si);
            kk = add_where(advance, kk, n);
        }
        pend = select(leaping, L::set(-1.0f), select(run_waits, reach, pend));

        // Descents.
        lv = decrement_where(descend, lv);
        sdown = increment_where(descend, sdown);

        if (bits(forced)) {  // one point joins the run
            bg = select(forced & (bg < L::seti(0)), kk, bg);
            kk = increment_where(forced, kk);
        }
        // A run is complete where an empty octant ends it (run_waits: those lanes did not move,
        // so their k is where it ends) or where it reached the lane's run_points.
        const M full = (leaf | forced) & !(kk - bg < run_points);

        L::storei(k, kk);
        L::storei(level, lv);
        L::storei(begin, bg);
        L::storei(visits, vis);
        L::storei(shifts_down, sdown);
        L::storei(shifts_up, sup);
        L::storei(leaps, lps);
        L::storei(skipped_interval, si);
        L::store(pending, pend);
        L::storei(run_end, kk);
        *runs = bits(run_waits | full);
        *ended_lanes = bits(ended);
        return true;
    }
};

// The kernel entry (kernel.h, LaneTile): a tile of pixels through OctreeLanes, on the octree and
// with the leaps pr.options name.
template <class L>
void render_rect_lanes(const PreparedRender &pr, PixelRect rect, unsigned char *pixels, Ray *rays,
                       IntegrateRun integrate, IntegrateBatch across, WorkerCounters &counters) {
    if (pr.options.accel == HSO_ACCEL_OCTREE && pr.options.exact) {
        OctreeLanes<L, false> lanes(pr, integrate, across, pixels, rays, counters, rect);
        lanes.run_tile();
    } else {
        OctreeLanes<L, true> lanes(pr, integrate, across, pixels, rays, counters, rect);
        lanes.run_tile();
    }
}

}  // namespace hso
