// Everything the ray kernels read during one render, gathered once per hso_render call: views of
// the volume, the octree levels, templates, the classifier, the distance map, the camera and
// the image. Plain data; the kernels see nothing of the engine object or the job system.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/volume.h"
#include "classify/classify.h"
#include "classify/classify_segment.h"
#include "classify/projection.h"
#include "octree/octree.h"
#include "octree/octree_lanes.h"
#include "setup/camera.h"
#include "setup/ray_bounds.h"
#include "setup/render_control.h"

namespace hso {

constexpr int32_t kVisibleIntervals = 4;

struct RenderSetup {
    VolumeView volume;
    VoxelFetch fetch;           // how the SIMD kernels may read the voxels (volume.h)
    Classifier classifier;
    SegmentClassifier segments; // pre-integrated renders only
    TransparencyBits transparent;  // what the traversals may skip (the render's classification)
    // Pre-integration only (else null): the transparent interval of values each 8-bit bin lies
    // in. The octree traversals sample a point whose octant is transparent in another interval
    // than the point skipped before it (segment_table.h).
    const int32_t *interval_of_bin;
    // With at most kSegmentIntervalStarts intervals (a thin shell has
    // two, below and above it), the SIMD traversals count the starts at or below a bin instead
    // of gathering interval_of_bin: the same number, without a gather in the traversal's loop.
    // interval_count 0: gather.
    int32_t interval_start[kSegmentIntervalStarts];
    int32_t interval_count;
    // Plain classification: the visible bins as at most kVisibleIntervals intervals
    // [visible_lo[i], visible_hi[i]], so the SIMD traversals test a node against them instead of
    // gathering from `transparent` (the same answer: a node is transparent when it meets none).
    // visible_intervals -1: more of them, or another classification (gather).
    int32_t visible_lo[kVisibleIntervals], visible_hi[kVisibleIntervals];
    int32_t visible_intervals;
    Projection projection;      // what rays make of their samples
    ExtremeSetup extreme;       // projections only
    float step;
    float termination;          // early ray termination opacity
    bool shade;                 // headlight shading (the integrators test it per visible sample)
    float gradient_scale[3];    // reference / spacing: turns index-space differences into world
    hso_resume resume;

    uint32_t top;               // top octree level
    OctreeLevel conventional[HSO_MAX_OCTREE_LEVELS + 1];
    OctreeLevel skewed[HSO_MAX_OCTREE_LEVELS + 1];
    const uint8_t *distance_map;
    // HSO_RESUME_HIGHEST (else null): per leaf of C, kTransparent | the level of the largest
    // transparent octant holding it, or the level of the largest octant without a transparent
    // leaf (leaf_levels.h); transparent as the render classifies, plain or pre-integrated.
    const uint8_t *leaf_levels;

    // Margin (index units) by which a leap stops short of an octant face, so float rounding of
    // later lattice positions can never carry a skipped sample across it. Bounded by the
    // rounding of entry + dir * (k * step) at the volume's size (see leap.h).
    float margin;
};

// The render desc with defaults applied.
struct RenderOptions {
    float step, termination, background[4];
    bool shade;
    hso_accelerator accel;   // HSO_ACCEL_DEFAULT resolved to the octree
    bool accel_default;      // the caller left it to the engine (a projection's may differ)
    bool exact;
    hso_resume resume;
    bool jitter;
    bool preintegrate;
    bool labels;             // the transfer function is a label table (integrate_labels.h)
    Projection projection;
};

// Everything one render needs, checked and resolved; shared with the benchmark's oracle.
struct PreparedRender {
    RenderOptions options;
    RenderSetup setup;
    CameraFrame camera;
    RaySpace space;
    PixelRect footprint;     // the pixels whose rays can reach the volume (or a brick's share)
    size_t stride;           // image row stride in bytes
    bool float_pixels;
    LaneOctree lane_octree;  // for the SIMD kernels' traversal across rays
    RayBounds bounds;        // where each pixel block's rays may meet visible space
    RenderControl *control = nullptr;  // cancel flag and sample budget; null: never stop
};

}  // namespace hso
