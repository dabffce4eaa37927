// Job system: see job_system.h.
#include "arena/job_system.h"

#include <new>

namespace hso {
namespace {

void work(JobSystem *jobs, JobFunction function, void *context, uint32_t count, uint32_t worker) {
    for (;;) {
        const uint32_t item = jobs->next_item.fetch_add(1, std::memory_order_relaxed);
        if (item >= count) return;
        function(context, item, worker);
    }
}

void worker_main(void *raw) {
    WorkerSlot *slot = static_cast<WorkerSlot *>(raw);
    JobSystem *jobs = slot->system;
    uint64_t seen = 0;
    platform::mutex_lock(&jobs->mutex);
    for (;;) {
        while (jobs->generation == seen && !jobs->quit) platform::condvar_wait(&jobs->wake, &jobs->mutex);
        if (jobs->quit) break;
        seen = jobs->generation;
        const JobFunction function = jobs->function;
        void *const context = jobs->context;
        const uint32_t count = jobs->item_count;
        platform::mutex_unlock(&jobs->mutex);

        work(jobs, function, context, count, slot->index);

        platform::mutex_lock(&jobs->mutex);
        if (--jobs->busy_workers == 0) platform::condvar_broadcast(&jobs->idle);
    }
    platform::mutex_unlock(&jobs->mutex);
}

}  // namespace

bool jobs_start(JobSystem *jobs, uint32_t worker_count) {
    new (jobs) JobSystem{};
    platform::mutex_init(&jobs->mutex);
    platform::condvar_init(&jobs->wake);
    platform::condvar_init(&jobs->idle);
    jobs->worker_count = 1;
    for (uint32_t w = 1; w < worker_count; ++w) {
        WorkerSlot &slot = jobs->slots[w];
        slot.system = jobs;
        slot.index = w;
        if (!platform::thread_start(&slot.thread, worker_main, &slot)) {
            jobs_stop(jobs);
            return false;
        }
        jobs->worker_count = w + 1;
    }
    return true;
}

void jobs_stop(JobSystem *jobs) {
    platform::mutex_lock(&jobs->mutex);
    jobs->quit = true;
    platform::condvar_broadcast(&jobs->wake);
    platform::mutex_unlock(&jobs->mutex);
    for (uint32_t w = 1; w < jobs->worker_count; ++w) platform::thread_join(&jobs->slots[w].thread);
    platform::condvar_destroy(&jobs->idle);
    platform::condvar_destroy(&jobs->wake);
    platform::mutex_destroy(&jobs->mutex);
    jobs->worker_count = 0;
}

void jobs_run(JobSystem *jobs, JobFunction function, void *context, uint32_t item_count) {
    jobs->next_item.store(0, std::memory_order_relaxed);
    if (jobs->worker_count == 1 || item_count <= 1) {
        work(jobs, function, context, item_count, 0);
        return;
    }
    platform::mutex_lock(&jobs->mutex);
    jobs->function = function;
    jobs->context = context;
    jobs->item_count = item_count;
    jobs->busy_workers = jobs->worker_count - 1;
    ++jobs->generation;
    platform::condvar_broadcast(&jobs->wake);
    platform::mutex_unlock(&jobs->mutex);

    work(jobs, function, context, item_count, 0);

    platform::mutex_lock(&jobs->mutex);
    while (jobs->busy_workers != 0) platform::condvar_wait(&jobs->idle, &jobs->mutex);
    platform::mutex_unlock(&jobs->mutex);
}

}  // namespace hso
