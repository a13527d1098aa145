// Whether this test program is built with AddressSanitizer (CI's sanitized tree, which runs
// every test a second time at a tenth of the speed). The heaviest tests run a share of their
// cases there, the whole of them in the release tree: the sanitizers look for memory and
// undefined-behaviour errors, which the share reaches through the same code.
#pragma once

namespace sightline::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

// n in the release tree, about n / divisor (at least 1) under the sanitizers.
template <class N>
constexpr N sanitized_share(N n, N divisor) {
  return kSanitized ? (n / divisor > 0 ? n / divisor : N(1)) : n;
}

}  // namespace sightline::test
