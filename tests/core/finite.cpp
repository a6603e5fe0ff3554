// is_finite_bits() (what is_finite() is under -ffast-math) against std::isfinite, exact in this
// build (no -ffast-math; the guards under -ffast-math are tests/engine_builds/fast_math.cpp):
// every special value, and random bit patterns of every kind (NaNs with any payload,
// infinities, subnormals, normals).
#include <doctest/doctest.h>

#include <netsketch/core/finite.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

namespace {

template <typename T, typename Bits>
T from_bits(Bits bits) {
  static_assert(sizeof(T) == sizeof(Bits));
  T value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

}  // namespace

TEST_CASE_TEMPLATE("finite: is_finite_bits is std::isfinite on the special values", T, float, double,
                   long double) {
  using L = std::numeric_limits<T>;
  for (const T v : {T(0), -T(0), T(1), -T(2.5), L::max(), L::lowest(), L::min(), L::denorm_min(),
                    L::epsilon()}) {
    CAPTURE(v);
    CHECK(netsketch::is_finite_bits(v));
  }
  for (const T v : {L::infinity(), -L::infinity(), L::quiet_NaN(), -L::quiet_NaN(),
                    L::signaling_NaN()}) {
    CHECK_FALSE(netsketch::is_finite_bits(v));
  }
}

TEST_CASE("finite: is_finite_bits is std::isfinite on random bit patterns") {
  std::mt19937_64 rng(20261217);
  int finite64 = 0, finite32 = 0;
  for (int i = 0; i < 200000; ++i) {
    std::uint64_t bits = rng();
    // Every fourth pattern gets an all-ones exponent: NaNs and infinities would be rare otherwise.
    if (i % 4 == 0) bits |= 0x7ff0000000000000u;
    if (i % 8 == 1) bits &= 0x800fffffffffffffu;  // subnormals and zeros
    const double d = from_bits<double>(bits);
    const bool expected = std::isfinite(d);
    finite64 += expected;
    if (netsketch::is_finite_bits(d) != expected) FAIL_CHECK("double bits " << bits);

    auto bits32 = static_cast<std::uint32_t>(bits >> 32);
    if (i % 4 == 0) bits32 |= 0x7f800000u;
    const float f = from_bits<float>(bits32);
    finite32 += std::isfinite(f);
    if (netsketch::is_finite_bits(f) != static_cast<bool>(std::isfinite(f)))
      FAIL_CHECK("float bits " << bits32);
  }
  // Both kinds were drawn: about three quarters finite.
  CHECK(finite64 > 100000);
  CHECK(finite64 < 190000);
  CHECK(finite32 > 100000);
  CHECK(finite32 < 190000);
}

TEST_CASE("finite: integers are finite; is_finite agrees with the bit test here") {
  CHECK(netsketch::is_finite_bits(0));
  CHECK(netsketch::is_finite_bits(std::numeric_limits<long>::min()));
  CHECK(netsketch::is_finite(7));
  for (const double v : {0.0, 1e308, std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()})
    CHECK(netsketch::is_finite(v) == netsketch::is_finite_bits(v));
}
