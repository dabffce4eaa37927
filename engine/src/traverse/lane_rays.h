// What every traversal across rays shares (the SIMD kernels only): W rays of a tile at once, one
// per lane. A traversal (traverse_octree_lanes.h, traverse_distance_map_lanes.h) derives from
// LaneRays and supplies one step, in which every live lane performs the next operation its
// scalar twin (OctreeRuns::next, DistanceMapRuns::next) would perform, in the same order and
// with the same float arithmetic: the same tests, leaps and runs, so images and counters are the
// scalar traversal's. LaneRays makes the tile's rays (a row at a time, ray_lanes.h), feeds idle
// lanes, samples the runs the steps complete, and finishes each ray: counters, pixel.
//
// Every ray in flight has a record (RayRecord). A ray waits while its run is sampled, so it is
// traversed and sampled in the scalar traversal's order. With an integrator across rays
// (integrate_batch.h for plain classification, integrate_batch_segments.h for pre-integration)
// a ray whose run is complete leaves its lane for a slot of the batch, and the lane takes
// another ray at once: one the batch has returned, else the tile's next pixel. A full batch (W
// runs, one per ray) is sampled across rays, and the rays that go on wait for a lane. So the
// steps keep their lanes full, and so does the integrator. Without one (labels, projections)
// each run is sampled on the spot by the level's integrator, along its ray.
//
// A derived traversal provides
//   bool step(int o, uint32_t *runs, uint32_t *ended)  see OctreeLanes::step (lanes o .. o + W - 1)
// and sets a new ray's own state (LaneRayPool::own_start) and, through the pool's constructor,
// the scalar traversal of a ray too long for the lanes and which leaps it takes. Everything
// else is the pool's, one copy per SIMD level for every traversal (issue 26: half the code);
// only the step loop is per traversal.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/counters.h"
#include "base/pixel.h"
#include "base/run.h"
#include "octree/leap.h"
#include "octree/octree_lanes.h"
#include "setup/camera.h"
#include "setup/kernel_types.h"
#include "setup/ray_batch.h"
#include "setup/render_setup.h"
#include "traverse/ray_lanes.h"
#include "traverse/trace.h"

namespace hso {

// A ray too long for the lanes, traced by the scalar traversal (Derived::trace_scalar).
struct LaneRay {
    Ray ray;
    RayAccum acc;
    WorkerCounters counters;
    uint32_t x, y;
};

// int32 words of a traversal's own per-ray state; words 1 and 2 count its level shifts down and
// up (the totals' shifts_down, shifts_up; 0 for a traversal without levels).
constexpr int kOwnState = 4;

// The scalar traversal of a ray too long for the lanes (its counters into `counters`).
using LongRay = void (*)(const PreparedRender &pr, LaneRay &ray, IntegrateRun integrate, WorkerCounters &counters);

// A ray in flight: what the integrator and the pixel need, and its lane state while it is out
// of a lane (in the batch, or waiting for a lane).
struct RayRecord {
    const Ray *ray;                          // in the tile's rays
    RayAccum acc;
    uint64_t samples;                        // its samples so far
    uint32_t runs;                           // and runs
    uint32_t x, y;
    int32_t k, begin, visits, leaps, end;    // end: its run's end while in the batch
    float pending;
    int32_t own[kOwnState];
    bool last;                               // the run ends the lattice: finish after it
};

// The rays of a tile in flight, their lanes and records, the batch: every traversal's.
template <class L>
struct LaneRayPool {
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    static constexpr int W = L::W;
    // Two groups of W lanes step one after the other, independent of each other: while one
    // waits on its node gather the core works on the other.
    static constexpr int kGroups = 2;
    static constexpr int kLanes = kGroups * W;
    // Rays in flight: kLanes in lanes, W in the batch, at most W + kLanes waiting for a lane.
    static constexpr int kRecords = 2 * kLanes + W;
    // A batch stops once fewer lanes than this are still sampling: their runs go on in the next
    // batch, beside new ones (fewer idle lanes per sample: 5% fewer instructions on bonsai at
    // AVX2 than sampling every run out, with 3 of 4 lanes as the bar).
    static constexpr uint32_t kBatchLanesLeft = uint32_t(W) * 3 / 4;

    const PreparedRender &pr;
    const RenderSetup &rs;
    IntegrateRun integrate;
    IntegrateBatch integrate_across;  // nullptr: runs are sampled along their rays
    unsigned char *pixels;
    WorkerCounters &totals;
    PixelRect rect;
    Ray *const rays;                  // the tile's rays, [(y - y0) * kTileSize + x - x0]
    uint16_t hits[kTileRays];         // the rays with lattice points to trace, in pixel order
    uint32_t hit_count = 0, next_hit = 0;
    RayGate gate;                     // asked before each ray whether the render goes on

    // Lane state every traversal has (structure of arrays, loaded and stored around each step).
    // Lane j of group g is at j = g * W + lane; a step of group g sees the W lanes from g * W.
    alignas(64) int32_t k[kLanes], count[kLanes], begin[kLanes], alive[kLanes];
    alignas(64) float pending[kLanes];                 // < 0: no leap waiting for a run
    alignas(64) float entry[3][kLanes], dir[3][kLanes];
    alignas(64) int32_t visits[kLanes], leaps[kLanes];
    alignas(64) int32_t run_end[kLanes];               // where a run a step completed ends
    alignas(64) int32_t run_points[kLanes];            // where the run being built is complete (run.h)
    alignas(64) int32_t bound[kLanes];                 // projections: RayAccum::bound
    alignas(64) int32_t own[kOwnState][kLanes];        // the traversal's own state (kOwnState)
    // The ray's leap geometry (LeapRay), as the lane bodies of leap.h read it: inv_length for
    // ball leaps (the distance map), the rest for octant leaps.
    alignas(64) float inv_abs_dir[3][kLanes], never[3][kLanes], sign[3][kLanes];
    alignas(64) int32_t upper[3][kLanes];
    alignas(64) float inv_max_abs[kLanes], inv_length[kLanes];
    int32_t record_of[kLanes];                         // the record of lane j's ray
    int32_t own_start[kOwnState] = {};                 // a new ray's own state (the traversal's)
    LongRay trace_long;
    const bool ball_leaps;
    // The batch walks segments (integrate_batch_segments.h): a pre-integrated render, the only
    // other integrator with a batch (render_plan.cpp).
    const bool segments;
    // The rays are parallel (an orthographic camera): one direction for the tile.
    const bool parallel;

    RayRecord records[kRecords];
    int32_t free_records[kRecords], free_count = 0;
    int32_t waiting[kRecords], waiting_first = 0, waiting_count = 0;   // a ring: rays for a lane
    RayBatch batch;
    int32_t batch_record[RayBatch::kLanes];
    uint32_t batch_used = 0;                           // bit s: slot s of the batch holds a run
    static constexpr uint32_t kBatchFull = W == 32 ? ~uint32_t(0) : (uint32_t(1) << W) - 1;

    // Where each live lane's ray stands at the start of a step: a leap waiting for the run it
    // ended (leaping), its lattice exhausted (ended), or a lattice point to test (testing).
    struct Phases {
        M leaping, ended, testing;
    };
    HSO_INLINE static Phases phases(M alive, I kk, I cnt, F pending_reach) {
        const M leaping = alive & (pending_reach >= L::set(0.0f));
        return Phases{leaping, alive & !leaping & !(kk < cnt), alive & !leaping & (kk < cnt)};
    }

    HSO_INLINE LaneRayPool(const PreparedRender &p, IntegrateRun f, IntegrateBatch across, unsigned char *px,
                           Ray *tile_rays, WorkerCounters &c, PixelRect r, LongRay long_ray, bool balls)
        : pr(p), rs(p.setup), integrate(f), integrate_across(across), pixels(px), totals(c), rect(r), rays(tile_rays),
          gate(p.control, c.samples), trace_long(long_ray), ball_leaps(balls),
          segments(p.options.preintegrate), parallel(p.camera.orthographic) {
        for (int i = kRecords - 1; i >= 0; --i) free_records[free_count++] = i;
        // The batch's unused lanes still take part in its arithmetic (masked out): keep them
        // harmless numbers.
        __builtin_memset(static_cast<void *>(&batch), 0, sizeof batch);
    }

    // The tile's rays, and the hits among them (a miss's pixel, the background, is stored now).
    HSO_NOINLINE void set_up_tile() {
        for (uint32_t y = rect.y0; y < rect.y1; ++y) {
            Ray *row = rays + (y - rect.y0) * kTileSize;
            row_rays<L>(pr, rect.x0, rect.x1 - rect.x0, y, row);  // bounded where pr.bounds is active
            for (uint32_t x = rect.x0; x < rect.x1; ++x) {
                Ray &ray = row[x - rect.x0];
                if (ray.count == 0) {  // a miss: the background
                    store_background(x, y);
                    continue;
                }
                if (ray.first >= ray.end) {  // no visible space on its path (ray_bounds.h)
                    ++totals.rays_hit;
                    totals.lattice_points += uint64_t(ray.count);
                    totals.skipped += uint64_t(ray.count);
                    store_background(x, y);
                    continue;
                }
                hits[hit_count++] = uint16_t((y - rect.y0) * kTileSize + (x - rect.x0));
            }
        }
        // An orthographic camera's rays all have the view's direction (make_rays), so every
        // lane and batch slot gets it, and the lanes its leap constants, once.
        if (parallel && hit_count > 0) {
            for (int j = 0; j < kLanes; ++j) place_direction(j, rays[hits[0]]);
            for (int s = 0; s < RayBatch::kLanes; ++s) batch_direction(s, rays[hits[0]]);
        }
        for (int j = 0; j < kLanes; ++j) take(j);
    }

    // The lattice point of every lane of the group at lane o, lattice_position() and cell_of() as
    // the scalar code does.
    HSO_INLINE void point(int o, I kk, F p[3], I c[3]) const {
        const F t = to_float(kk) * L::set(rs.step);
        for (int a = 0; a < 3; ++a) {
            p[a] = L::load(entry[a] + o) + L::load(dir[a] + o) * t;
            c[a] = min(max(truncate(p[a]), L::seti(0)), L::seti(rs.volume.dim[a] - 1));
        }
    }

    // Lane j's ray direction and what the traversal's leaps derive from it (only what they read:
    // a division or a square root fewer per ray).
    HSO_INLINE void place_direction(int j, const Ray &ray) {
        for (int a = 0; a < 3; ++a) dir[a][j] = ray.dir[a];
        if (ball_leaps) {
            inv_length[j] = inverse_length(ray);
        } else {
            const LeapRay leap = make_leap_ray(ray, rs.step);
            for (int a = 0; a < 3; ++a) {
                inv_abs_dir[a][j] = leap.inv_abs_dir[a];
                never[a][j] = leap.never[a];
                sign[a][j] = leap.sign[a];
                upper[a][j] = leap.upper[a];
            }
            inv_max_abs[j] = leap.inv_max_abs;
        }
    }

    // Batch slot s's ray direction, and the view its shading reads.
    HSO_INLINE void batch_direction(int s, const Ray &ray) {
        for (int a = 0; a < 3; ++a) {
            batch.dir[a][s] = ray.dir[a];
            batch.view[a][s] = ray.view[a];
        }
    }

    // Lane j's ray geometry, for point() and the leaps, and its own state. Parallel rays share
    // their direction, which set_up_tile gave every lane.
    HSO_INLINE void place(int j, const Ray &ray, const int32_t own_state[kOwnState]) {
        for (int a = 0; a < 3; ++a) entry[a][j] = ray.entry[a];
        if (!parallel) place_direction(j, ray);
        for (int s = 0; s < kOwnState; ++s) own[s][j] = own_state[s];
        count[j] = int32_t(ray.end);   // where the traversal ends (ray_bounds.h)
        alive[j] = 1;
    }

    // Lane j takes a ray: one waiting for a lane, else the tile's next ray with points to trace
    // (rays too long for the lanes are traced on the spot). Idle if neither.
    // Once per run: kept out of line, as are the other per-run and per-ray steps below.
    HSO_NOINLINE void take(int j) {
        alive[j] = 0;
        if (waiting_count > 0) {
            const int32_t r = waiting[waiting_first];
            waiting_first = waiting_first + 1 == kRecords ? 0 : waiting_first + 1;
            --waiting_count;
            const RayRecord &rec = records[r];
            record_of[j] = r;
            place(j, *rec.ray, rec.own);
            k[j] = rec.k;
            begin[j] = rec.begin;
            pending[j] = rec.pending;
            visits[j] = rec.visits;
            leaps[j] = rec.leaps;
            bound[j] = rec.acc.bound;
            run_points[j] = int32_t(later_run_points(rec.acc.rgba[3]));   // back from the batch
            return;
        }
        while (next_hit < hit_count && free_count > 0) {
            if (!gate.open(totals.samples)) {  // no more rays (render_image overwrites the image)
                next_hit = hit_count;
                return;
            }
            const uint32_t i = hits[next_hit++], x = rect.x0 + i % kTileSize, y = rect.y0 + i / kTileSize;
            const Ray &ray = rays[i];
            if (ray.count > kMaxLaneRay) {
                LaneRay lr{ray, RayAccum{}, WorkerCounters{}, x, y};
                start_ray(rs, lr.acc);
                RayCounters counters(totals);
                ++counters.rays_hit;
                trace_long(pr, lr, integrate, counters);
                store(lr.acc.rgba, x, y);
                continue;
            }
            const int32_t r = free_records[--free_count];
            RayRecord &rec = records[r];
            rec.ray = &ray;
            rec.acc = RayAccum{};
            start_ray(rs, rec.acc);
            rec.samples = 0;
            rec.runs = 0;
            rec.x = x;
            rec.y = y;
            record_of[j] = r;
            place(j, ray, own_start);
            k[j] = int32_t(ray.first);
            begin[j] = -1;
            pending[j] = -1.0f;
            visits[j] = leaps[j] = 0;
            bound[j] = rec.acc.bound;
            run_points[j] = int32_t(kRunPoints);
            ++totals.rays_hit;
            return;
        }
    }

    HSO_INLINE void store(const float rgba[4], uint32_t x, uint32_t y) {
        const size_t pixel = pr.float_pixels ? 16 : 4;
        store_pixel(rgba, pr.options.background, pr.float_pixels, pixels + size_t(y) * pr.stride + x * pixel);
    }

    // A ray that misses the volume: the background.
    HSO_INLINE void store_background(uint32_t x, uint32_t y) {
        const float none[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        store(none, x, y);
    }

    // Lane j's state into its ray's record.
    HSO_INLINE RayRecord &save(int j) {
        RayRecord &rec = records[record_of[j]];
        rec.k = k[j];
        rec.begin = begin[j];
        rec.pending = pending[j];
        rec.visits = visits[j];
        rec.leaps = leaps[j];
        for (int s = 0; s < kOwnState; ++s) rec.own[s] = own[s][j];
        return rec;
    }

    // A ray is over: its counters join the totals, its pixel is stored, its record is freed.
    HSO_NOINLINE void finish(int32_t r, int64_t lattice_points, bool terminated) {
        const RayRecord &rec = records[r];
        totals.lattice_points += uint64_t(lattice_points);
        totals.samples += rec.samples;
        totals.runs += rec.runs;
        // Every lattice point before the end is sampled or leapt over (samples + skipped ==
        // lattice_points, as the scalar traversal counts them).
        totals.skipped += uint64_t(lattice_points) - rec.samples;
        totals.terminated += terminated ? 1 : 0;
        totals.node_visits += uint64_t(rec.visits);
        totals.leaps += uint64_t(rec.leaps);
        totals.shifts_down += uint64_t(rec.own[1]);
        totals.shifts_up += uint64_t(rec.own[2]);
        store(rec.acc.rgba, rec.x, rec.y);
        free_records[free_count++] = r;
    }

    // Lane j's ray is over; the lane takes another.
    HSO_NOINLINE void finish_lane(int j, int64_t lattice_points, bool terminated) {
        save(j);
        finish(record_of[j], lattice_points, terminated);
        take(j);
    }

    // Runs the integrator on lane j's run [begin, end). False when the ray terminated (the lane
    // has been finished).
    HSO_INLINE bool sample(int j, int32_t end) {
        RayRecord &rec = records[record_of[j]];
        ++rec.runs;
        int64_t stop;
        WorkerCounters counters{};
        const bool terminated = integrate(rs, *rec.ray, Run{begin[j], end}, rec.acc, counters, &stop);
        rec.samples += counters.samples;
        if (terminated) {
            finish_lane(j, stop + 1, true);
            return false;
        }
        begin[j] = -1;
        bound[j] = rec.acc.bound;
        run_points[j] = int32_t(later_run_points(rec.acc.rgba[3]));
        return true;
    }

    // The runs and ends one step of the group at lane o produced, sampled on the spot, lane by
    // lane (each lane's events are its own ray's, so the order between lanes does not matter).
    HSO_NOINLINE void serve(int o, uint32_t runs, uint32_t ended) {
        while (runs) {
            const int j = o + __builtin_ctz(runs);
            runs &= runs - 1;
            sample(j, run_end[j]);
        }
        while (ended) {  // the lattice is exhausted: the last run, if any, then the pixel
            const int j = o + __builtin_ctz(ended);
            ended &= ended - 1;
            if (begin[j] >= 0 && !sample(j, count[j])) continue;
            finish_lane(j, records[record_of[j]].ray->count, false);
        }
    }

    // Lane j's ray, whose run [begin, end) is complete, leaves for the batch; the lane takes
    // another ray.
    HSO_NOINLINE void to_batch(int j, int32_t end, bool last) {
        RayRecord &rec = save(j);
        rec.end = end;
        rec.last = last;
        const int s = __builtin_ctz(~batch_used);   // a free slot (a run not done keeps its own)
        batch_used |= uint32_t(1) << s;
        batch_record[s] = record_of[j];
        if (segments) {  // the points of the run's segments (Segments::start)
            int64_t first, last;
            bool fronted = false;
            const bool walk = segment_walk(*rec.ray, Run{rec.begin, end}, rec.acc, &first, &last, &fronted);
            batch.k[s] = walk ? int32_t(fronted ? first + 1 : first) : 0;
            batch.end[s] = walk ? int32_t(last) + 1 : 0;   // none: the run is done at once
            batch.front[s] = rec.acc.back;
            batch.fronted = (batch.fronted & ~(uint32_t(1) << s)) | uint32_t(walk && fronted) << s;
        } else {
            batch.k[s] = rec.begin;
            batch.end[s] = end;
        }
        for (int a = 0; a < 3; ++a) batch.entry[a][s] = rec.ray->entry[a];
        if (!parallel) batch_direction(s, *rec.ray);
        for (int c = 0; c < 4; ++c) batch.rgba[c][s] = rec.acc.rgba[c];
        take(j);
    }

    // The runs and ends one step of the group at lane o produced, handed to the batch (a lane
    // whose lattice ended with no run open is finished); a full batch is sampled at once.
    HSO_INLINE void hand_over(int o, uint32_t runs, uint32_t ended) {
        for (; runs; runs &= runs - 1) {
            const int j = o + __builtin_ctz(runs);
            if (batch_used == kBatchFull) sample_batch();
            to_batch(j, run_end[j], false);
        }
        for (; ended; ended &= ended - 1) {
            const int j = o + __builtin_ctz(ended);
            if (begin[j] < 0) {
                finish_lane(j, records[record_of[j]].ray->count, false);
                continue;
            }
            if (batch_used == kBatchFull) sample_batch();
            to_batch(j, count[j], true);
        }
    }

    // The batch's runs across rays, until few lanes are left sampling (or, with `drain`, to the
    // end); each ray whose run is done then waits for a lane, or is finished where it terminated
    // or its lattice ended. Runs not done keep their slots. Idle lanes take the waiting rays.
    HSO_NOINLINE void sample_batch(bool drain = false) {
        batch.lanes = batch_used;
        batch.min_lanes = drain ? 0 : kBatchLanesLeft;
        integrate_across(rs, batch);
        batch_used &= ~batch.done;   // a run not done keeps its slot
        for (uint32_t m = batch.done; m; m &= m - 1) {
            const int s = __builtin_ctz(m);
            const int32_t r = batch_record[s];
            RayRecord &rec = records[r];
            for (int c = 0; c < 4; ++c) rec.acc.rgba[c] = batch.rgba[c][s];
            ++rec.runs;
            if (batch.terminated >> s & 1) {
                rec.samples += uint64_t(batch.stop[s] - rec.begin + 1);
                finish(r, int64_t(batch.stop[s]) + 1, true);
                continue;
            }
            rec.samples += uint64_t(rec.end - rec.begin);
            // A walk that ended sampled its last point: the scalar there is kept for the next run.
            if (segments && batch.end[s] > 0) keep_back(rec.acc, batch.end[s] - 1, batch.front[s]);
            if (rec.last) {
                finish(r, rec.ray->count, false);
                continue;
            }
            rec.begin = -1;
            const int w = waiting_first + waiting_count;
            waiting[w >= kRecords ? w - kRecords : w] = r;
            ++waiting_count;
        }
        for (int j = 0; j < kLanes && waiting_count > 0; ++j)
            if (alive[j] == 0) take(j);
    }
};

// A traversal across rays: the pool, and the loop that steps its lanes.
template <class L, class Derived>
struct LaneRays : LaneRayPool<L> {
    using LaneRayPool<L>::LaneRayPool;

    HSO_INLINE void run_tile() {
        using P = LaneRayPool<L>;
        constexpr int W = L::W;
        this->set_up_tile();
        uint32_t runs[P::kGroups], ended[P::kGroups];
        for (;;) {
            bool stepped = false;
            for (int g = 0; g < P::kGroups; ++g) {
                runs[g] = ended[g] = 0;
                stepped |= static_cast<Derived *>(this)->step(g * W, &runs[g], &ended[g]);
            }
            if (!stepped) {  // no lane steps: sample the batch, or the tile is done
                if (this->batch_used == 0) break;
                this->sample_batch(true);
                continue;
            }
            for (int g = 0; g < P::kGroups; ++g) {
                if (this->integrate_across) {
                    this->hand_over(g * W, runs[g], ended[g]);
                } else {
                    this->serve(g * W, runs[g], ended[g]);
                }
            }
        }
        this->gate.flush(this->totals.samples);
    }
};

}  // namespace hso
