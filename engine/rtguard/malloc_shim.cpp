// The C allocation functions, replaced in the executable (glibc documents
// this as supported: "Replacing malloc"; libc's own internal allocations go
// through these too). Each one counts and forwards to glibc's allocator
// under its __libc_* name, so the heap, its tuning and malloc_usable_size
// stay glibc's. Not built under ASan/TSan, whose runtimes own malloc; see
// sanitizer_hooks.cpp.
#ifndef VFIX_RTGUARD_HOOKS

#include <errno.h>
#include <malloc.h>
#include <stdlib.h>

#include <cstddef>

#include "rtguard/thread_state.hpp"

extern "C" {
void* __libc_malloc(size_t size);
void __libc_free(void* ptr);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* ptr, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void* __libc_valloc(size_t size);
void* __libc_pvalloc(size_t size);
}

using vfix::rtguard::count_allocation;
using vfix::rtguard::count_free;

namespace {

bool valid_alignment(size_t a) noexcept { return a != 0 && (a & (a - 1)) == 0; }

// A realloc can allocate, free, or both; counted as what it may do to the
// heap, the way the sanitizer hooks count it.
void count_realloc(void* ptr, size_t size) noexcept {
  if (ptr == nullptr) {
    count_allocation();
  } else if (size == 0) {
    count_free();
  } else {
    count_allocation();
    count_free();
  }
}

}  // namespace

extern "C" {

void* malloc(size_t size) noexcept {
  count_allocation();
  return __libc_malloc(size);
}

void free(void* ptr) noexcept {
  if (ptr != nullptr) count_free();
  __libc_free(ptr);
}

void* calloc(size_t n, size_t size) noexcept {
  count_allocation();
  return __libc_calloc(n, size);
}

void* realloc(void* ptr, size_t size) noexcept {
  count_realloc(ptr, size);
  return __libc_realloc(ptr, size);
}

void* reallocarray(void* ptr, size_t n, size_t size) noexcept {
  size_t bytes = 0;
  if (__builtin_mul_overflow(n, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  count_realloc(ptr, bytes);
  return __libc_realloc(ptr, bytes);
}

void* memalign(size_t alignment, size_t size) noexcept {
  count_allocation();
  return __libc_memalign(alignment, size);
}

void* aligned_alloc(size_t alignment, size_t size) noexcept {
  count_allocation();
  if (!valid_alignment(alignment)) {
    errno = EINVAL;
    return nullptr;
  }
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, size_t alignment, size_t size) noexcept {
  count_allocation();
  if (!valid_alignment(alignment) || alignment % sizeof(void*) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}

void* valloc(size_t size) noexcept {
  count_allocation();
  return __libc_valloc(size);
}

void* pvalloc(size_t size) noexcept {
  count_allocation();
  return __libc_pvalloc(size);
}

}  // extern "C"

#endif  // VFIX_RTGUARD_HOOKS
