/// @file
/// is_finite(x): a finiteness test that -ffast-math cannot remove.
///
/// Under -ffast-math (its -ffinite-math-only part) GCC and Clang may assume that no value is NaN
/// or infinite, and they fold std::isfinite(x) to true, `x != x` to false and Eigen's
/// allFinite() to true. Engines do build with -ffast-math, and then every guard that keeps a lost
/// face's NaN landmarks out of the transfer (and keeps the last good output on screen) would
/// vanish. is_finite() then reads the number's bits instead (is_finite_bits): an IEEE 754 value
/// is NaN or infinite exactly when its exponent bits are all ones, and no floating-point
/// assumption applies to an integer. Every finiteness check in netsketch's headers goes through
/// is_finite().
#pragma once

#include <netsketch/config.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// True when x is neither NaN nor infinite, read from its bits: exact whatever the
/// floating-point flags. Integers are always finite. Never allocates, never throws.
template <typename T>
bool is_finite_bits(T x) noexcept {
  static_assert(std::is_arithmetic_v<T>, "is_finite_bits: expected an arithmetic type");
  if constexpr (std::is_integral_v<T>) {
    return true;
  } else if constexpr (sizeof(T) == 4 && std::numeric_limits<T>::digits == 24) {  // binary32
    std::uint32_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    return (bits & 0x7f800000u) != 0x7f800000u;
  } else if constexpr (sizeof(T) == 8 && std::numeric_limits<T>::digits == 53) {  // binary64
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    return (bits & 0x7ff0000000000000u) != 0x7ff0000000000000u;
  } else if constexpr (std::numeric_limits<T>::digits == 64 && sizeof(T) >= 10) {
    // x87 extended (long double on x86, little-endian): 64 significand bits, then the sign and
    // the 15 exponent bits.
    std::uint16_t top = 0;
    std::memcpy(&top, reinterpret_cast<const unsigned char*>(&x) + 8, sizeof top);
    return (top & 0x7fffu) != 0x7fffu;
  } else if constexpr (std::numeric_limits<T>::digits == 113 && sizeof(T) == 16) {
    // binary128 (long double on AArch64 and others): the sign and 15 exponent bits lead.
    std::uint16_t top = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    std::memcpy(&top, &x, sizeof top);
#else
    std::memcpy(&top, reinterpret_cast<const unsigned char*>(&x) + 14, sizeof top);
#endif
    return (top & 0x7fffu) != 0x7fffu;
  } else {
    static_assert(sizeof(T) == 0, "is_finite_bits: unsupported floating-point format");
    return false;
  }
}

/// True when x is neither NaN nor infinite, whatever the floating-point flags: the bit test
/// where -ffinite-math-only (part of -ffast-math) is on, std::isfinite otherwise, where it is
/// exact and about 4% of a following step faster (bench_frame BM_Step, docs/benchmarks.md).
/// Either version is correct wherever the linker takes it from. The choice follows the
/// command line's flags (__FINITE_MATH_ONLY__): code that turns fast-math on for one function
/// (`#pragma GCC optimize("fast-math")`, `__attribute__((optimize(...)))`) and checks there
/// should call is_finite_bits. Never allocates, never throws.
template <typename T>
bool is_finite(T x) noexcept {
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
  return is_finite_bits(x);
#else
  if constexpr (std::is_integral_v<T>) {
    return true;
  } else {
    return std::isfinite(x);
  }
#endif
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
