// Stopping a render early (hso_render_desc.cancel and .max_samples). Workers ask before each ray
// whether to go on, so a render stops within one ray per worker. The sample budget is checked
// against a shared total that each worker adds to every kPublishSamples samples (and at the end
// of each tile), not per ray, so the workers do not contend for one cache line; the final
// decision is taken on the exact total once every worker has stopped (render.cpp), which makes
// HSO_ERROR_WORK_LIMIT independent of the schedule.
#pragma once

#include <atomic>
#include <cstdint>

#include "base/compiler.h"

namespace hso {

// Bits of RenderControl::stop: why workers stopped taking rays (both may be set).
constexpr uint32_t kStopCancelled = 1, kStopOverBudget = 2;

struct RenderControl {
    const uint32_t *cancel;            // the caller's flag, or nullptr
    uint64_t max_samples;              // 0: no budget
    std::atomic<uint64_t> published;   // samples the workers have reported so far
    std::atomic<uint32_t> stop;        // kStop* bits, set by the first worker to see each reason

    static constexpr uint64_t kPublishSamples = uint64_t(1) << 16;

    // Adds the samples a worker took since it last reported; sets the stop once the shared total
    // exceeds the budget (the whole render then exceeds it too).
    HSO_INLINE void publish(uint64_t fresh) {
        if (fresh == 0) return;
        if (published.fetch_add(fresh, std::memory_order_relaxed) + fresh > max_samples)
            stop.fetch_or(kStopOverBudget, std::memory_order_relaxed);
    }
};

// One worker's view of the control for one tile: `samples` is the worker's running total
// (WorkerCounters::samples), which only grows.
struct RayGate {
    RenderControl *control;
    uint64_t reported;

    HSO_INLINE RayGate(RenderControl *c, uint64_t samples) : control(c), reported(samples) {}

    // Before each ray: false once the render is to stop.
    HSO_INLINE bool open(uint64_t samples) {
        if (!control) return true;
        if (control->max_samples && samples - reported >= RenderControl::kPublishSamples) flush(samples);
        if (control->cancel && __atomic_load_n(control->cancel, __ATOMIC_RELAXED) != 0)
            control->stop.fetch_or(kStopCancelled, std::memory_order_relaxed);
        return control->stop.load(std::memory_order_relaxed) == 0;
    }
    // At the end of a tile.
    HSO_INLINE void flush(uint64_t samples) {
        if (!control || !control->max_samples) return;
        control->publish(samples - reported);
        reported = samples;
    }
};

}  // namespace hso
