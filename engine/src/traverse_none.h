// HSO_ACCEL_NONE: every lattice point is sampled. The reference all accelerators must equal.
#pragma once

#include "integrate.h"

namespace hso {

template <class T, bool Shade>
void trace_none(const RenderSetup &rs, const Ray &ray, RayAccum &acc, WorkerCounters &totals) {
    RayCounters counters(totals);
    int64_t k = 0;
    for (; k < ray.count; ++k) {
        float p[3];
        lattice_position(ray, k, rs.step, p);
        if (integrate_sample<T, Shade>(rs, ray, p, acc, counters)) {
            ++counters.terminated;
            ++k;
            break;
        }
    }
    counters.lattice_points += uint64_t(k);
}

}  // namespace hso
