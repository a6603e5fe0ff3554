// Tests for core/random.hpp. With libstdc++ (64-bit) every function must give the standard library's own
// values bit for bit (std::generate_canonical, normal_distribution, uniform_int_distribution,
// shuffle: the algorithms it writes out), over every path (64-bit, 32-bit and other generators,
// ranges below, at and above the generator's). With any library: the standard's fixed
// mt19937_64 value, the 128-bit product against a wide multiply, permutations, the moments of the
// normal values and the spread of the integers.
#include <doctest/doctest.h>

#include <netsketch/core/random.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "test_errors.hpp"

namespace {

constexpr std::uint64_t two_to_32 = std::uint64_t(1) << 32;

// The three generator kinds the functions treat apart: exactly 64 bits, exactly 32 bits (as
// std::mt19937, whose values are 64-bit integers on most platforms), and another range.
template <typename F>
void for_each_generator_kind(F&& f) {
  f(std::mt19937_64(11), "mt19937_64");
  f(std::mt19937(12), "mt19937");
  f(std::minstd_rand(13), "minstd_rand");
}

}  // namespace

TEST_CASE("core/random: the standard's fixed mt19937_64 value, as a canonical double") {
  // [rand.predef]: the 10000th value of a default-constructed mt19937_64 is 9981545732273789042.
  std::mt19937_64 g;
  g.discard(9999);
  const double u = netsketch::uniform_canonical(g);
  CHECK(u == static_cast<double>(9981545732273789042ull) / 18446744073709551616.0);
}

TEST_CASE("core/random: the 128-bit product of two 64-bit values") {
  std::mt19937_64 g(3);
  std::vector<std::pair<std::uint64_t, std::uint64_t>> cases{
      {0, 0}, {1, ~0ull}, {~0ull, ~0ull}, {two_to_32, two_to_32}, {two_to_32 - 1, two_to_32 + 1}};
  for (int i = 0; i < 1000; ++i) cases.push_back({g(), g()});
  for (const auto& [a, b] : cases) {
    std::uint64_t high = 0, low = 0;
    netsketch::detail::multiply_wide(a, b, high, low);
    CHECK(low == a * b);  // the low half is the wrapped product
    // The high half, by long multiplication in 16-bit digits (no 128-bit type needed).
    std::uint64_t digits[8] = {};
    for (int p = 0; p < 4; ++p)
      for (int q = 0; q < 4; ++q) {
        std::uint64_t carry = ((a >> (16 * p)) & 0xffff) * ((b >> (16 * q)) & 0xffff);
        for (int k = p + q; carry != 0 && k < 8; ++k) {
          carry += digits[k];
          digits[k] = carry & 0xffff;
          carry >>= 16;
        }
      }
    const std::uint64_t expected_high = digits[4] | (digits[5] << 16) | (digits[6] << 32) | (digits[7] << 48);
    CHECK(high == expected_high);
  }
}

TEST_CASE("core/random: normal values have mean 0 and deviation 1, integers spread evenly") {
  for_each_generator_kind([](auto g, const char* name) {
    CAPTURE(name);
    netsketch::NormalSource normal;
    const int n = 200000;
    double sum = 0, squares = 0, fourth = 0;
    for (int i = 0; i < n; ++i) {
      const double x = normal(g);
      sum += x, squares += x * x, fourth += x * x * x * x;
    }
    const double mean = sum / n, variance = squares / n - mean * mean;
    CHECK(std::abs(mean) < 5 / std::sqrt(double(n)));               // 5 standard errors
    CHECK(std::abs(variance - 1) < 5 * std::sqrt(2.0 / n));
    CHECK(std::abs(fourth / n - 3) < 5 * std::sqrt(96.0 / n));      // Gaussian kurtosis 3
    // 10 buckets of [0, 10): chi-square with 9 degrees of freedom, far beyond its 99.9% point (27.9)
    // for a biased draw.
    std::vector<double> count(10, 0);
    for (int i = 0; i < n; ++i) ++count[netsketch::uniform_below(g, 10)];
    double chi2 = 0;
    for (double c : count) chi2 += (c - n / 10.0) * (c - n / 10.0) / (n / 10.0);
    CHECK(chi2 < 27.9);
    for (int i = 0; i < 1000; ++i) {
      const double u = netsketch::uniform_canonical(g);
      CHECK((u >= 0 && u < 1));
    }
  });
}

TEST_CASE("core/random: shuffle permutes; uniform_below refuses an empty range") {
  for_each_generator_kind([](auto g, const char* name) {
    CAPTURE(name);
    for (const int size : {0, 1, 2, 3, 10, 11, 1000}) {
      std::vector<int> v(static_cast<std::size_t>(size));
      std::iota(v.begin(), v.end(), 0);
      netsketch::shuffle(v.begin(), v.end(), g);
      std::vector<int> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      std::vector<int> identity(static_cast<std::size_t>(size));
      std::iota(identity.begin(), identity.end(), 0);
      CHECK(sorted == identity);
      if (size >= 10) CHECK(v != identity);  // 1 in 10! to fail by chance
    }
    CHECK(netsketch_test::message_of([&] { (void)netsketch::uniform_below(g, 0); },
                                     netsketch::Status::invalid_parameter)
              .find("uniform_below: n") != std::string::npos);
  });
}

// libstdc++ uses Lemire's method for a 64-bit generator only where it has a 128-bit integer
// (64-bit platforms); on the others its integers and shuffles are another algorithm's.
#if defined(__GLIBCXX__) && defined(__SIZEOF_INT128__)
TEST_CASE("core/random: with libstdc++, the standard library's own values bit for bit") {
  for_each_generator_kind([](auto g, const char* name) {
    CAPTURE(name);
    auto ours = g, theirs = g;  // the same state
    for (int i = 0; i < 20000; ++i)
      REQUIRE(netsketch::uniform_canonical(ours) == std::generate_canonical<double, 53>(theirs));

    netsketch::NormalSource normal;
    std::normal_distribution<double> standard(0.0, 1.0);
    for (int i = 0; i < 20000; ++i) REQUIRE(normal(ours) == standard(theirs));

    // Below, at and above 2^32 (the 32-bit generator's range) and near 2^64.
    const std::vector<std::uint64_t> ranges{1, 2, 3, 7, 1000, two_to_32 - 1, two_to_32, two_to_32 + 1,
                                            (std::uint64_t(1) << 63) + 5, ~std::uint64_t(0)};
    for (const std::uint64_t n : ranges) {
      CAPTURE(n);
      std::uniform_int_distribution<std::uint64_t> pick(0, n - 1);
      for (int i = 0; i < 2000; ++i) REQUIRE(netsketch::uniform_below(ours, n) == pick(theirs));
    }
    std::uniform_int_distribution<std::uint64_t> all(0, ~std::uint64_t(0));
    for (int i = 0; i < 2000; ++i)
      REQUIRE(netsketch::detail::uniform_through(ours, ~std::uint64_t(0)) == all(theirs));

    // Sizes with one or two positions per draw (a 32-bit generator places two only below 2^16).
    for (const int size : {1, 2, 3, 10, 11, 1000, 70001}) {
      CAPTURE(size);
      std::vector<int> a(static_cast<std::size_t>(size));
      std::iota(a.begin(), a.end(), 0);
      std::vector<int> b = a;
      netsketch::shuffle(a.begin(), a.end(), ours);
      std::shuffle(b.begin(), b.end(), theirs);
      REQUIRE(a == b);
    }
    CHECK(ours() == theirs());  // and the same number of draws in all
  });
}
#endif
