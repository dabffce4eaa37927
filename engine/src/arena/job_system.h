// The two-worker job system (any count up to HSO_MAX_WORKERS works; two is the design point).
// The calling thread is worker 0; workers 1.. are threads started once, when the engine is
// created. A job is a function over items 0 .. count - 1, handed out one at a time by an
// atomic counter; run() returns when every item is done. Nothing here allocates after start().
// The mutex and condition variables below are the only locks the engine takes.
#pragma once

#include <atomic>
#include <cstdint>

#include "hso/hso.h"
#include "hso_platform/thread.h"

namespace hso {

using JobFunction = void (*)(void *context, uint32_t item, uint32_t worker);

struct JobSystem;

struct WorkerSlot {
    JobSystem *system;
    uint32_t index;
    platform::Thread thread;
};

struct JobSystem {
    platform::Mutex mutex;
    platform::CondVar wake;   // workers wait here for a new generation
    platform::CondVar idle;   // run() waits here for workers to finish the generation
    uint32_t worker_count;

    // Published under mutex.
    uint64_t generation;
    bool quit;
    JobFunction function;
    void *context;
    uint32_t item_count;
    uint32_t busy_workers;    // helper workers still inside the current generation

    std::atomic<uint32_t> next_item;
    WorkerSlot slots[HSO_MAX_WORKERS];
};

// Initialises *jobs in place and starts worker_count - 1 threads. On failure joins what it
// started and returns false.
bool jobs_start(JobSystem *jobs, uint32_t worker_count);
// Wakes and joins every worker thread.
void jobs_stop(JobSystem *jobs);
// Runs function(context, item, worker) for every item on all workers, the caller included.
void jobs_run(JobSystem *jobs, JobFunction function, void *context, uint32_t item_count);

}  // namespace hso
