// The engine object as it sits at the start of the caller's block, and the views of the arena
// that the builders and renderer share. Plain data; every part is placed by plan_layout().
#pragma once

#include <atomic>
#include <cstdint>

#include "config.h"
#include "job_system.h"
#include "layout.h"

namespace hso {

// A min/max pair over the 8-bit quantised value domain (see Quantizer).
struct RangeNode {
    uint8_t lo, hi;
};
static_assert(sizeof(RangeNode) == 2 && alignof(RangeNode) == 1, "RangeNode must stay 2 bytes");

// Maps voxel values onto 256 bins so octants can store 8-bit ranges of any voxel type.
// bin(v) = floor((v - base) * 256 / span): bin q holds [base + q span/256, base + (q+1) span/256).
// A node stores bin(min) and bin(max), so its bins always cover every value it holds (min
// rounded down, max rounded to the bin containing it). uint8 data uses base 0, span 256: bins
// are the values themselves.
struct Quantizer {
    int32_t base;
    uint32_t span;  // >= 1
    uint8_t bin(int32_t v) const { return uint8_t((uint32_t(v - base) * 256u) / span); }
    // Lower edge of bin q in voxel units (q = 256 gives the upper edge of the last bin).
    double edge(uint32_t q) const { return double(base) + double(q) * double(span) / 256.0; }
};

// Counters one worker accumulates during a render; summed afterwards, so the totals do not
// depend on which worker rendered which tile.
struct WorkerCounters {
    uint64_t rays_hit, lattice_points, samples, node_visits, shifts_down, shifts_up, leaps,
        skipped, terminated;

    WorkerCounters &operator+=(const WorkerCounters &o) {
        rays_hit += o.rays_hit;
        lattice_points += o.lattice_points;
        samples += o.samples;
        node_visits += o.node_visits;
        shifts_down += o.shifts_down;
        shifts_up += o.shifts_up;
        leaps += o.leaps;
        skipped += o.skipped;
        terminated += o.terminated;
        return *this;
    }
};

// A ray's counters, kept in locals (registers) while it is traced and added to the worker's
// totals once, when the trace returns.
struct RayCounters : WorkerCounters {
    WorkerCounters &total;
    explicit RayCounters(WorkerCounters &t) : WorkerCounters{}, total(t) {}
    ~RayCounters() { total += *this; }
    RayCounters(const RayCounters &) = delete;
    RayCounters &operator=(const RayCounters &) = delete;
};

// The fixed part of a worker's scratch (line buffers for the distance transform follow it).
struct alignas(64) WorkerScratch {
    WorkerCounters counters;
    int32_t value_min, value_max;  // partial results of the value-range scan
};

// Line buffers of the Felzenszwalb-Huttenlocher transform (one set per worker).
struct EdtBuffers {
    double *z;     // parabola boundaries (double: float would misplace them, see distance_map.cpp)
    uint32_t *f;   // input line
    int32_t *v;    // parabola vertices
    uint32_t *d;   // output line
};
constexpr size_t kEdtBytesPerEntry = sizeof(double) + 3 * sizeof(uint32_t);

struct TransferFunctionState {
    bool set;
    uint32_t entries;
    float lo, hi;
    float baked_step;   // step the baked table was corrected for; 0 = stale
};

struct Engine {
    uint64_t magic;
    EngineConfig config;
    Layout layout;
    unsigned char *base;       // start of the caller's block (the engine itself sits there)
    JobSystem jobs;
    std::atomic<uint32_t> busy;  // 1 while a call runs; overlapping calls get HSO_ERROR_BUSY

    int32_t value_min, value_max;
    Quantizer quantizer;
    TransferFunctionState tf;

    uint64_t octree_build_ns, skewed_build_ns, tf_ns, dm_ns;

    template <class T>
    T *at(size_t offset) const { return reinterpret_cast<T *>(base + offset); }
    WorkerScratch *scratch(uint32_t worker) const {
        return at<WorkerScratch>(layout.workers + worker * layout.worker_stride);
    }
    // A worker's scratch rows for the leaf builder (room for two int32 rows of dims[0]).
    int32_t *build_rows(uint32_t worker) const {
        return reinterpret_cast<int32_t *>(reinterpret_cast<unsigned char *>(scratch(worker)) + layout.build_line);
    }
    // A worker's line buffers for the distance transform, layout.edt_line entries each.
    EdtBuffers edt_buffers(uint32_t worker) const {
        unsigned char *p = reinterpret_cast<unsigned char *>(scratch(worker) + 1);
        const size_t n = layout.edt_line;
        EdtBuffers b;
        b.z = reinterpret_cast<double *>(p);
        b.f = reinterpret_cast<uint32_t *>(p + n * sizeof(double));
        b.v = reinterpret_cast<int32_t *>(p + n * (sizeof(double) + sizeof(uint32_t)));
        b.d = reinterpret_cast<uint32_t *>(p + n * (sizeof(double) + 2 * sizeof(uint32_t)));
        return b;
    }
    RangeNode *conventional(uint32_t level) const {
        return at<RangeNode>(layout.conventional[level].offset);
    }
    RangeNode *skewed(uint32_t level) const { return at<RangeNode>(layout.skewed[level].offset); }
};

constexpr uint64_t kEngineMagic = 0x68736f2d656e6731ull;  // "hso-eng1"

}  // namespace hso
