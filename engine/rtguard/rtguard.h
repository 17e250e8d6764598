/*
 * vfix_rtguard: the C interface of the allocation/lock/throw interposer.
 *
 * The interposer is a static library linked (whole archive) into an
 * executable: only there can it replace malloc and operator new for the whole
 * process. libvfix finds these functions at run time with
 * dlsym(RTLD_DEFAULT, ...) (see core/rt_guard.hpp), so an executable without
 * the interposer still runs, with counting reported as unavailable.
 *
 * All counts are per thread: a thread counts only its own calls, and only
 * while it is armed. Arming nests (arm twice, disarm twice).
 * Every function is [thread-safe, real-time safe]: a TLS access, no lock.
 */
#ifndef VFIX_RTGUARD_H
#define VFIX_RTGUARD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define VFIX_RTGUARD_API __attribute__((visibility("default")))

/* Bits of vfix_rtguard_features(): what this build can count. */
#define VFIX_RTGUARD_ALLOCATIONS 1u /* malloc family and operator new/delete */
#define VFIX_RTGUARD_LOCKS 2u       /* pthread mutex/rwlock locks, sem_wait */
#define VFIX_RTGUARD_THROWS 4u      /* __cxa_throw, __cxa_rethrow */

typedef struct vfix_rtguard_counts_t {
  uint64_t allocations; /* malloc, calloc, realloc (non-null result), aligned, new */
  uint64_t frees;       /* free and delete of a non-null pointer; realloc that moves or frees */
  uint64_t locks;       /* lock, trylock and timedlock calls, successful or not */
  uint64_t throws;      /* throw expressions, including rethrow */
} vfix_rtguard_counts_t;

VFIX_RTGUARD_API uint32_t vfix_rtguard_features(void);
VFIX_RTGUARD_API void vfix_rtguard_arm(void);
VFIX_RTGUARD_API void vfix_rtguard_disarm(void);
/* Zeroes the calling thread's counts (not its arming depth). */
VFIX_RTGUARD_API void vfix_rtguard_reset(void);
/* The calling thread's counts since its last reset. */
VFIX_RTGUARD_API void vfix_rtguard_counts(vfix_rtguard_counts_t *out);

#ifdef __cplusplus
}
#endif

#endif /* VFIX_RTGUARD_H */
