// The deterministic counters of a render (hso_render_stats without the clock), kept per worker
// and per ray so that totals never depend on which worker traced which ray.
#pragma once

#include <cstdint>

namespace hso {

struct WorkerCounters {
    uint64_t rays_hit, lattice_points, samples, node_visits, shifts_down, shifts_up, leaps,
        skipped, runs, terminated;

    WorkerCounters &operator+=(const WorkerCounters &o) {
        rays_hit += o.rays_hit;
        lattice_points += o.lattice_points;
        samples += o.samples;
        node_visits += o.node_visits;
        shifts_down += o.shifts_down;
        shifts_up += o.shifts_up;
        leaps += o.leaps;
        skipped += o.skipped;
        runs += o.runs;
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

}  // namespace hso
