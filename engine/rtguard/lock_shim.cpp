// Lock and semaphore-wait entry points, replaced in the executable: each
// counts and forwards to libc's. Only calls through the dynamic symbol are
// seen (std::mutex, std::shared_mutex, plugins, pthread users); libc's
// internal locks (malloc arenas, stdio) are not, and need not be: the calls
// that take them are counted as what they are. std::atomic::wait and C++20
// semaphores use futexes directly and are not counted. Not built under
// sanitizers: TSan intercepts these same symbols.
#ifndef VFIX_RTGUARD_HOOKS

#include <pthread.h>
#include <semaphore.h>
#include <time.h>

#include <atomic>

#include "rtguard/next_symbol.hpp"
#include "rtguard/thread_state.hpp"

using vfix::rtguard::count_lock;
using vfix::rtguard::next_symbol;

namespace {

using MutexFn = int (*)(pthread_mutex_t*);
using MutexTimedFn = int (*)(pthread_mutex_t*, const struct timespec*);
using RwFn = int (*)(pthread_rwlock_t*);
using RwTimedFn = int (*)(pthread_rwlock_t*, const struct timespec*);
using SemFn = int (*)(sem_t*);
using SemTimedFn = int (*)(sem_t*, const struct timespec*);

std::atomic<MutexFn> next_mutex_lock{nullptr};
std::atomic<MutexFn> next_mutex_trylock{nullptr};
std::atomic<MutexTimedFn> next_mutex_timedlock{nullptr};
std::atomic<RwFn> next_rdlock{nullptr};
std::atomic<RwFn> next_wrlock{nullptr};
std::atomic<RwFn> next_tryrdlock{nullptr};
std::atomic<RwFn> next_trywrlock{nullptr};
std::atomic<RwTimedFn> next_timedrdlock{nullptr};
std::atomic<RwTimedFn> next_timedwrlock{nullptr};
std::atomic<SemFn> next_sem_wait{nullptr};
std::atomic<SemFn> next_sem_trywait{nullptr};
std::atomic<SemTimedFn> next_sem_timedwait{nullptr};

// Resolve before main(): dlsym may allocate, which must not happen later
// inside an armed thread's first lock.
__attribute__((constructor)) void resolve_lock_symbols() {
  next_symbol(next_mutex_lock, "pthread_mutex_lock");
  next_symbol(next_mutex_trylock, "pthread_mutex_trylock");
  next_symbol(next_mutex_timedlock, "pthread_mutex_timedlock");
  next_symbol(next_rdlock, "pthread_rwlock_rdlock");
  next_symbol(next_wrlock, "pthread_rwlock_wrlock");
  next_symbol(next_tryrdlock, "pthread_rwlock_tryrdlock");
  next_symbol(next_trywrlock, "pthread_rwlock_trywrlock");
  next_symbol(next_timedrdlock, "pthread_rwlock_timedrdlock");
  next_symbol(next_timedwrlock, "pthread_rwlock_timedwrlock");
  next_symbol(next_sem_wait, "sem_wait");
  next_symbol(next_sem_trywait, "sem_trywait");
  next_symbol(next_sem_timedwait, "sem_timedwait");
}

}  // namespace

extern "C" {

int pthread_mutex_lock(pthread_mutex_t* m) noexcept {
  count_lock();
  return next_symbol(next_mutex_lock, "pthread_mutex_lock")(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) noexcept {
  count_lock();
  return next_symbol(next_mutex_trylock, "pthread_mutex_trylock")(m);
}
int pthread_mutex_timedlock(pthread_mutex_t* m, const struct timespec* t) noexcept {
  count_lock();
  return next_symbol(next_mutex_timedlock, "pthread_mutex_timedlock")(m, t);
}
int pthread_rwlock_rdlock(pthread_rwlock_t* l) noexcept {
  count_lock();
  return next_symbol(next_rdlock, "pthread_rwlock_rdlock")(l);
}
int pthread_rwlock_wrlock(pthread_rwlock_t* l) noexcept {
  count_lock();
  return next_symbol(next_wrlock, "pthread_rwlock_wrlock")(l);
}
int pthread_rwlock_tryrdlock(pthread_rwlock_t* l) noexcept {
  count_lock();
  return next_symbol(next_tryrdlock, "pthread_rwlock_tryrdlock")(l);
}
int pthread_rwlock_trywrlock(pthread_rwlock_t* l) noexcept {
  count_lock();
  return next_symbol(next_trywrlock, "pthread_rwlock_trywrlock")(l);
}
int pthread_rwlock_timedrdlock(pthread_rwlock_t* l, const struct timespec* t) noexcept {
  count_lock();
  return next_symbol(next_timedrdlock, "pthread_rwlock_timedrdlock")(l, t);
}
int pthread_rwlock_timedwrlock(pthread_rwlock_t* l, const struct timespec* t) noexcept {
  count_lock();
  return next_symbol(next_timedwrlock, "pthread_rwlock_timedwrlock")(l, t);
}
// sem_wait and sem_timedwait are cancellation points: glibc declares them
// without __THROW, so they are not noexcept here either.
int sem_wait(sem_t* s) {
  count_lock();
  return next_symbol(next_sem_wait, "sem_wait")(s);
}
int sem_trywait(sem_t* s) noexcept {
  count_lock();
  return next_symbol(next_sem_trywait, "sem_trywait")(s);
}
int sem_timedwait(sem_t* s, const struct timespec* t) {
  count_lock();
  return next_symbol(next_sem_timedwait, "sem_timedwait")(s, t);
}

}  // extern "C"

#endif  // VFIX_RTGUARD_HOOKS
