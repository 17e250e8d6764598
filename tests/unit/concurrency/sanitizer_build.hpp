// Whether this test binary is built with a sanitizer that owns malloc and
// slows everything down: stress sizes shrink, and the rt guard counts
// allocations only.
#pragma once

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define VFIX_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define VFIX_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define VFIX_TEST_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define VFIX_TEST_TSAN 1
#endif
#endif

namespace vfix::test {
#ifdef VFIX_TEST_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#ifdef VFIX_TEST_TSAN
inline constexpr bool kTsan = true;
#else
inline constexpr bool kTsan = false;
#endif
// Stress sizes: full in plain builds, reduced where each atomic costs ~50x.
inline constexpr unsigned long long scaled(unsigned long long plain) {
  return kSanitized ? plain / 20 : plain;
}
}  // namespace vfix::test
