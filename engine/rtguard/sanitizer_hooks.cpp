// Allocation counting under ASan/TSan, whose runtimes define malloc and
// operator new themselves: their allocator calls these hooks on every
// allocation and deallocation. A realloc shows up as an allocation plus a
// free, as in malloc_shim.cpp. Blind spot: gcc 12's TSan runtime calls no
// malloc hook for aligned_alloc/posix_memalign/memalign (their frees are
// seen); operator new, aligned or not, is seen. Locks and throws are not
// counted in these builds at all (see backend.cpp).
#ifdef VFIX_RTGUARD_HOOKS

#include <cstddef>

#include "rtguard/thread_state.hpp"

// gcc ships no <sanitizer/allocator_interface.h>; the runtime exports this.
// Weak, so that a runtime without it leaves counting unavailable instead of
// failing the link.
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t),
    void (*free_hook)(const volatile void*)) __attribute__((weak));

namespace vfix::rtguard {
namespace {

bool installed = false;

void on_malloc(const volatile void*, std::size_t) { count_allocation(); }
void on_free(const volatile void* p) {
  if (p != nullptr) count_free();
}

__attribute__((constructor)) void install_hooks() {
  if (&__sanitizer_install_malloc_and_free_hooks != nullptr)
    installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) != 0;
}

}  // namespace

bool hooks_installed() noexcept { return installed; }

}  // namespace vfix::rtguard

#endif  // VFIX_RTGUARD_HOOKS
