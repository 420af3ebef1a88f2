#pragma once
// Whether this test program is built with AddressSanitizer (the sanitizer job of .ci/run: Debug,
// -O1, ASan + UBSan, about 20-50x slower per step than Release). The few long tests run a shorter
// or smaller case there, on the same code paths: that job looks for memory and undefined-behaviour
// errors; the full-size numbers are asserted by the Release build. Each use says what it shortens.
// Defining SBFDEM_TEST_AS_SANITIZED runs the shortened cases in any build (to check them quickly).
namespace sbfdem_test {

#if defined(__SANITIZE_ADDRESS__) || defined(SBFDEM_TEST_AS_SANITIZED)
inline constexpr bool sanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool sanitized = true;
#else
inline constexpr bool sanitized = false;
#endif
#else
inline constexpr bool sanitized = false;
#endif

}  // namespace sbfdem_test
