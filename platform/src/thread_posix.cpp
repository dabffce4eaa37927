// POSIX implementation of hso_platform/thread.h.
#include "hso_platform/thread.h"

#include <pthread.h>

#include <new>

namespace hso::platform {
namespace {

static_assert(sizeof(pthread_t) <= sizeof(Thread::storage), "Thread storage too small");
static_assert(sizeof(pthread_mutex_t) <= sizeof(Mutex::storage), "Mutex storage too small");
static_assert(sizeof(pthread_cond_t) <= sizeof(CondVar::storage), "CondVar storage too small");

pthread_t *native(Thread *t) { return reinterpret_cast<pthread_t *>(t->storage); }
pthread_mutex_t *native(Mutex *m) { return reinterpret_cast<pthread_mutex_t *>(m->storage); }
pthread_cond_t *native(CondVar *c) { return reinterpret_cast<pthread_cond_t *>(c->storage); }

struct Trampoline {
    ThreadEntry entry;
    void *argument;
};

// pthread wants void *(*)(void *); the argument pair lives in the Thread's caller-owned memory
// for as long as the thread runs, so nothing is allocated here.
void *run(void *raw) {
    const Trampoline *t = static_cast<const Trampoline *>(raw);
    t->entry(t->argument);
    return nullptr;
}

}  // namespace

bool thread_start(Thread *thread, ThreadEntry entry, void *argument) {
    static_assert(sizeof(pthread_t) + sizeof(Trampoline) <= sizeof(Thread::storage),
                  "Thread storage too small for handle and trampoline");
    thread->started = false;
    Trampoline *t = reinterpret_cast<Trampoline *>(thread->storage + sizeof(pthread_t));
    t->entry = entry;
    t->argument = argument;
    if (pthread_create(native(thread), nullptr, run, t) != 0) return false;
    thread->started = true;
    return true;
}

void thread_join(Thread *thread) {
    if (!thread->started) return;
    pthread_join(*native(thread), nullptr);
    thread->started = false;
}

void mutex_init(Mutex *m) { pthread_mutex_init(native(m), nullptr); }
void mutex_destroy(Mutex *m) { pthread_mutex_destroy(native(m)); }
void mutex_lock(Mutex *m) { pthread_mutex_lock(native(m)); }
void mutex_unlock(Mutex *m) { pthread_mutex_unlock(native(m)); }

void condvar_init(CondVar *c) { pthread_cond_init(native(c), nullptr); }
void condvar_destroy(CondVar *c) { pthread_cond_destroy(native(c)); }
void condvar_wait(CondVar *c, Mutex *m) { pthread_cond_wait(native(c), native(m)); }
void condvar_broadcast(CondVar *c) { pthread_cond_broadcast(native(c)); }

}  // namespace hso::platform
