// One ray from start to end: a traversal (a source of runs, run.h) feeds the level's integrator
// (kernel.h) until the ray ends or terminates. Compiled once, for every SIMD level.
#pragma once

#include <cstdint>

#include "base/counters.h"
#include "base/ray.h"
#include "base/run.h"
#include "setup/kernel_types.h"
#include "setup/render_setup.h"

namespace hso {

// A ray that crosses the volume, before its first run: a projection's extreme starts (the
// accumulator is otherwise zero).
HSO_INLINE void start_ray(const RenderSetup &rs, RayAccum &acc) {
    if (rs.projection != Projection::Composite)
        start_extreme(rs.extreme, rs.classifier, rs.projection == Projection::Maximum, acc);
}

// The points a source leaves out before ray.first and from ray.end on (ray_bounds.h) count as
// skipped, as its leaps do.
template <class Source>
HSO_INLINE void trace_ray(const RenderSetup &rs, const Ray &ray, Source &source, IntegrateRun integrate,
                          RayAccum &acc, WorkerCounters &counters) {
    Run run;
    counters.skipped += uint64_t(ray.first);
    while (source.next(run, counters)) {
        ++counters.runs;
        int64_t stop;
        if (integrate(rs, ray, run, acc, counters, &stop)) {
            ++counters.terminated;
            counters.lattice_points += uint64_t(stop + 1);
            return;
        }
    }
    counters.skipped += uint64_t(ray.count - ray.end);
    counters.lattice_points += uint64_t(ray.count);
}

}  // namespace hso
