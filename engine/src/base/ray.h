// A ray in voxel-index space and its sample lattice. Positions are always computed from the
// lattice index k, never accumulated, so every traversal lands on the same points bit for bit.
#pragma once

#include <cstdint>

#include "base/octree_index.h"
#include "base/run.h"

namespace hso {

struct Ray {
    float entry[3];   // index-space position of lattice point 0 (where the ray enters the box)
    float dir[3];     // index-space displacement per reference voxel of t; |dir| <= 1
    float view[3];    // unit direction in the volume frame (index * spacing), for shading
    uint32_t pixel;   // y * image width + x
    int64_t count;    // lattice points inside the box; 0 for a ray that misses it
    // The octree traversals consider lattice points first .. end - 1 only (0 .. count unless
    // ray_bounds.h narrows them): the points outside lie in transparent space.
    int64_t first, end;
};

// Pixels per side of the square tiles the workers take. The traversals across rays keep a tile's
// rays in the worker's scratch (64 KiB at 32: too much for a caller's stack), and a larger tile
// drains its lanes less often (tried 8 / 16 / 32 / 64: docs/DESIGN.md, "Tiles").
constexpr uint32_t kTileSize = 32;
constexpr uint32_t kTileRays = kTileSize * kTileSize;

// What a ray has gathered so far: premultiplied colour and opacity, front to back.
struct RayAccum {
    float rgba[4];
    // Pre-integration only (integrate_segments.h): segments 0 .. next_segment - 1 are done, and
    // when has_back is set, `back` is the scalar at lattice point next_segment.
    float back;
    uint32_t has_back;
    int64_t next_segment;
    // Projections only (projection.h): the ray's largest (MIP) or smallest (MinIP) sample so
    // far, and the octree bin bound that follows from it.
    float extreme;
    int32_t bound;
};

// Pre-integration's walk over a run (integrate_segments.h, along one ray and across rays):
// the segments [first, last) to composite for `run`, after those already done.
HSO_INLINE bool segment_span(const Ray &ray, Run run, const RayAccum &acc, int64_t *first, int64_t *last) {
    const int64_t before = run.begin - 1;
    *first = before > acc.next_segment ? before : acc.next_segment;
    *last = run.end < ray.count - 1 ? run.end : ray.count - 1;
    return *first < *last;
}

// segment_span(), and whether the kept scalar is the front of its first segment (the point
// `first` need not be read again): the walk then starts at point first + 1, else at `first`,
// whose scalar only fronts the next segment. Segments::start and the pool's to_batch (across
// rays) both start a run's walk here.
HSO_INLINE bool segment_walk(const Ray &ray, Run run, const RayAccum &acc, int64_t *first, int64_t *last,
                             bool *fronted) {
    if (!segment_span(ray, run, acc, first, last)) return false;
    *fronted = acc.has_back && acc.next_segment == *first;
    return true;
}

// What a walk that ends at point `last` keeps for the ray's next run: `back`, the scalar there.
HSO_INLINE void keep_back(RayAccum &acc, int64_t last, float back) {
    acc.back = back;
    acc.has_back = 1;
    acc.next_segment = last;
}

// Position of lattice point k: t_k - t_entry = k * step, measured from the entry point so
// that coordinates stay small (a camera 10^6 voxels away loses no precision).
HSO_INLINE void lattice_position(const Ray &r, int64_t k, float step, float p[3]) {
    const float t = float(k) * step;
    p[0] = r.entry[0] + r.dir[0] * t;
    p[1] = r.entry[1] + r.dir[1] * t;
    p[2] = r.entry[2] + r.dir[2] * t;
}

}  // namespace hso
