// The engine object as it sits at the start of the caller's block, and the views of the arena
// that the builders and renderer share. Plain data; every part is placed by plan_layout(). The
// ray kernels never see it: they read a RenderSetup (render_setup.h).
#pragma once

#include <atomic>
#include <cstdint>

#include "arena/job_system.h"
#include "arena/layout.h"
#include "base/config.h"
#include "base/counters.h"
#include "base/ray.h"
#include "classify/classify_segment.h"
#include "octree/octree.h"
#include "octree/octree_lanes.h"

namespace hso {

struct Kernel;

// The fixed part of a worker's scratch (line buffers for the distance transform follow it).
struct alignas(64) WorkerScratch {
    WorkerCounters counters;
    int32_t value_min, value_max;  // partial results of the value-range scan
    float float_min, float_max;    // the same for float32 voxels (finite ones; min > max: none)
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
    bool labels;        // a label table (hso.h LABEL MAPS): entry v is the value v exactly
    float lo, hi;
    float baked_step;   // step the baked table was corrected for; 0 = stale
    uint32_t segment_nodes;  // pre-integration grid nodes (segment_table.h); 0 without it
    float segment_step;      // step the segment rows were built for; 0 = stale
    // The first bins of the first kSegmentIntervalStarts transparent intervals
    // (segment_table.cpp numbers them in bin order) and how many intervals there are.
    int32_t segment_interval_start[kSegmentIntervalStarts];
    uint32_t segment_intervals;
    // [MinIP]: the octree is the faster traversal for a projection that leaves the accelerator
    // to the engine (render_plan.cpp, decided when the function is set).
    bool octree_pays[2];
};

struct Engine {
    uint64_t magic;            // first: hso_engine_create looks for a live engine at a block's start
    EngineConfig config;
    Layout layout;
    unsigned char *base;       // start of the caller's block (the engine itself sits there)
    JobSystem jobs;
    const Kernel *kernel;        // the SIMD level's ray kernels (simd_level.cpp)
    std::atomic<uint32_t> busy;  // 1 while a call runs; overlapping calls get HSO_ERROR_BUSY

    int32_t value_min, value_max;  // integer voxel types
    float float_min, float_max;    // float32: the finite voxels' range (0, 0 if none)
    Quantizer quantizer;
    TransferFunctionState tf;
    LaneOctree lane_octree;    // the octrees as the SIMD traversals index them (octree_build.h)
    bool dm_building_segments; // the distance map being built is pre-integration's (distance_map.cpp)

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
    // A worker's room for the rays of the tile it renders (the traversals across rays).
    Ray *tile_rays(uint32_t worker) const {
        return reinterpret_cast<Ray *>(reinterpret_cast<unsigned char *>(scratch(worker)) + layout.tile_rays);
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
