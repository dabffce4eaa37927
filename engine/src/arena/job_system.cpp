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

// How long a thread watches for what it waits on before it sleeps on a condition variable:
// 4096 PAUSEs, some 50-200 us depending on the processor. Waking a sleeping thread costs tens
// of microseconds on a virtual machine, and a render runs its jobs back to back (the ray
// bounds' projection, then the tiles): a worker that has just finished one usually finds the
// next within this time, and run() its helpers' last items.
constexpr uint32_t kSpins = 4096;

template <class Done>
void spin_until(Done done) {
    for (uint32_t i = 0; i < kSpins && !done(); ++i) platform::cpu_relax();
}

void worker_main(void *raw) {
    WorkerSlot *slot = static_cast<WorkerSlot *>(raw);
    JobSystem *jobs = slot->system;
    uint64_t seen = 0;
    for (;;) {
        // The spin only looks: the job is taken under the mutex, as after a wake-up.
        spin_until([&] { return jobs->generation.load(std::memory_order_relaxed) != seen; });
        platform::mutex_lock(&jobs->mutex);
        while (jobs->generation.load(std::memory_order_relaxed) == seen && !jobs->quit)
            platform::condvar_wait(&jobs->wake, &jobs->mutex);
        if (jobs->quit) break;
        seen = jobs->generation.load(std::memory_order_relaxed);
        const JobFunction function = jobs->function;
        void *const context = jobs->context;
        const uint32_t count = jobs->item_count;
        platform::mutex_unlock(&jobs->mutex);

        work(jobs, function, context, count, slot->index);

        platform::mutex_lock(&jobs->mutex);
        if (jobs->busy_workers.fetch_sub(1, std::memory_order_relaxed) == 1) platform::condvar_broadcast(&jobs->idle);
        platform::mutex_unlock(&jobs->mutex);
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
    jobs->busy_workers.store(jobs->worker_count - 1, std::memory_order_relaxed);
    jobs->generation.fetch_add(1, std::memory_order_relaxed);
    platform::condvar_broadcast(&jobs->wake);
    platform::mutex_unlock(&jobs->mutex);

    work(jobs, function, context, item_count, 0);

    // As the workers: watch, then make sure under the mutex (which orders their items' writes
    // before what the caller reads next).
    spin_until([&] { return jobs->busy_workers.load(std::memory_order_relaxed) == 0; });
    platform::mutex_lock(&jobs->mutex);
    while (jobs->busy_workers.load(std::memory_order_relaxed) != 0) platform::condvar_wait(&jobs->idle, &jobs->mutex);
    platform::mutex_unlock(&jobs->mutex);
}

}  // namespace hso
