// Threads, mutexes and condition variables: the only OS threading the engine touches.
// The types are opaque, fixed-size storage so they can live inside the engine's arena and the
// engine never sees an OS header. Every call is allocation-free except thread_start (the OS
// allocates the new thread's stack), which the engine calls only while an engine is created.
#pragma once

#include <cstdint>

namespace hso::platform {

struct alignas(16) Thread {
    unsigned char storage[32];
    bool started;
};

struct alignas(16) Mutex {
    unsigned char storage[64];
};

struct alignas(16) CondVar {
    unsigned char storage[64];
};

using ThreadEntry = void (*)(void *argument);

// Starts a thread running entry(argument). Returns false (and leaves thread->started false)
// if the OS refuses.
bool thread_start(Thread *thread, ThreadEntry entry, void *argument);
// Waits for a started thread to return. No-op on a thread that did not start.
void thread_join(Thread *thread);

void mutex_init(Mutex *mutex);
void mutex_destroy(Mutex *mutex);
void mutex_lock(Mutex *mutex);
void mutex_unlock(Mutex *mutex);

void condvar_init(CondVar *condvar);
void condvar_destroy(CondVar *condvar);
// Atomically unlocks mutex and waits; the mutex is locked again on return. Spurious wake-ups
// happen: callers wait in a loop on their own predicate.
void condvar_wait(CondVar *condvar, Mutex *mutex);
void condvar_broadcast(CondVar *condvar);

}  // namespace hso::platform
