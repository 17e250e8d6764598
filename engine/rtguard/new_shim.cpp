// Every replaceable operator new and delete, replaced in the executable and
// allocating straight from glibc, so one `new` counts once (the library
// versions would count again in malloc). Not built under ASan/TSan.
#ifndef VFIX_RTGUARD_HOOKS

#include <cstddef>
#include <new>

#include "rtguard/thread_state.hpp"

extern "C" {
void* __libc_malloc(size_t size);
void __libc_free(void* ptr);
void* __libc_memalign(size_t alignment, size_t size);
}

using vfix::rtguard::count_allocation;
using vfix::rtguard::count_free;

namespace {

void* raw_alloc(std::size_t size, std::size_t alignment) noexcept {
  if (size == 0) size = 1;  // distinct non-null pointers for empty objects
  return alignment <= alignof(std::max_align_t) ? __libc_malloc(size)
                                                 : __libc_memalign(alignment, size);
}

// The standard's loop: retry through the new-handler, else bad_alloc.
void* alloc_or_throw(std::size_t size, std::size_t alignment) {
  count_allocation();
  for (;;) {
    if (void* p = raw_alloc(size, alignment)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void* alloc_or_null(std::size_t size, std::size_t alignment) noexcept {
  try {
    return alloc_or_throw(size, alignment);
  } catch (...) {
    return nullptr;
  }
}

void release(void* p) noexcept {
  if (p == nullptr) return;
  count_free();
  __libc_free(p);
}

constexpr std::size_t kDefault = alignof(std::max_align_t);
std::size_t al(std::align_val_t a) noexcept { return static_cast<std::size_t>(a); }

}  // namespace

void* operator new(std::size_t n) { return alloc_or_throw(n, kDefault); }
void* operator new[](std::size_t n) { return alloc_or_throw(n, kDefault); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return alloc_or_null(n, kDefault); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return alloc_or_null(n, kDefault); }
void* operator new(std::size_t n, std::align_val_t a) { return alloc_or_throw(n, al(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return alloc_or_throw(n, al(a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return alloc_or_null(n, al(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return alloc_or_null(n, al(a));
}

void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }

#endif  // VFIX_RTGUARD_HOOKS
