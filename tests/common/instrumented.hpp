#pragma once
// Whether this test binary is built with a sanitizer (scripts/test.sh's instrumented suite, or
// --sanitize). Tests use it to run fewer repetitions of the same work there: instrumented code is
// several times slower, and the Release suite runs everything.

namespace dcgplan::test {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kInstrumented = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(undefined_behavior_sanitizer)
inline constexpr bool kInstrumented = true;
#else
inline constexpr bool kInstrumented = false;
#endif
#else
inline constexpr bool kInstrumented = false;
#endif

}  // namespace dcgplan::test
