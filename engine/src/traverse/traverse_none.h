// HSO_ACCEL_NONE: the whole lattice is one run. The reference all accelerators must equal.
#pragma once

#include "base/counters.h"
#include "base/ray.h"
#include "base/run.h"
#include "setup/render_setup.h"

namespace hso {

struct NoneRuns {
    int64_t count;
    HSO_INLINE NoneRuns(const RenderSetup &, const Ray &ray, const RayAccum &) : count(ray.count) {}
    HSO_INLINE bool next(Run &run, WorkerCounters &) {
        if (count == 0) return false;
        run = Run{0, count};
        count = 0;
        return true;
    }
};

}  // namespace hso
