/// @file
/// Random numbers whose values this library defines, from any standard uniform random bit
/// generator (std::mt19937_64, whose output sequence the standard fixes): a seed gives the same
/// noise, the same cross-validated K and lambda and the same tables under libstdc++, libc++ and
/// MSVC's library. The standard's distributions and std::shuffle do not: each library has its
/// own algorithms (docs/design.md, "Random numbers").
///
/// The algorithms are those of libstdc++ 12 (GCC's standard library, Debian 12's) on a 64-bit
/// platform, written out here: every result the project has published was drawn with them, and
/// there these functions give the same values bit for bit (tests/core/random.cpp compares them).
///   uniform_canonical   std::generate_canonical<double, 53>
///   NormalSource        std::normal_distribution<double> (Marsaglia's polar method)
///   uniform_below       std::uniform_int_distribution<std::uint64_t> (Lemire's method)
///   shuffle             std::shuffle (Fisher-Yates, two positions per draw when they fit)
/// "The same" assumes the same floating-point evaluation: std::sqrt is exact (IEEE 754), std::log
/// is rounded alike by the common C libraries, and a compiler that fuses a multiply and an add
/// (-ffp-contract=fast with FMA instructions: aarch64, or x86-64 built for v3 and above) rounds
/// x * x + y * y differently; build with -ffp-contract=off there to draw x86-64's values.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <utility>

namespace netsketch {
inline namespace NETSKETCH_ABI {

namespace detail {

template <typename Urbg>
constexpr std::uint64_t generator_range() noexcept {
  static_assert(std::is_unsigned_v<typename Urbg::result_type> &&
                    sizeof(typename Urbg::result_type) <= sizeof(std::uint64_t),
                "netsketch random: expected a generator of unsigned values of at most 64 bits");
  static_assert(Urbg::min() < Urbg::max(), "netsketch random: expected min() < max()");
  return static_cast<std::uint64_t>(Urbg::max()) - static_cast<std::uint64_t>(Urbg::min());
}

/// The 128-bit product a * b as its two halves (portable: no __int128).
inline void multiply_wide(std::uint64_t a, std::uint64_t b, std::uint64_t& high,
                          std::uint64_t& low) noexcept {
  constexpr std::uint64_t half = 0xffffffffu;
  const std::uint64_t p0 = (a & half) * (b & half), p1 = (a & half) * (b >> 32);
  const std::uint64_t p2 = (a >> 32) * (b & half), p3 = (a >> 32) * (b >> 32);
  const std::uint64_t middle = (p0 >> 32) + (p1 & half) + (p2 & half);
  low = (middle << 32) | (p0 & half);
  high = p3 + (p1 >> 32) + (p2 >> 32) + (middle >> 32);
}

// One value of `g`, counted from its min(). (libstdc++'s Lemire paths leave min() out; every
// standard engine with those ranges has min() 0, so the values are the same.)
template <typename Urbg>
std::uint64_t draw_from_zero(Urbg& g) {
  return static_cast<std::uint64_t>(g()) - static_cast<std::uint64_t>(Urbg::min());
}

/// Lemire's nearly divisionless method, for a generator of exactly 64 bits: [0, n), n >= 1.
template <typename Urbg>
std::uint64_t lemire_64(Urbg& g, std::uint64_t n) {
  std::uint64_t high = 0, low = 0;
  multiply_wide(draw_from_zero(g), n, high, low);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) multiply_wide(draw_from_zero(g), n, high, low);
  }
  return high;
}

/// The same for a generator of exactly 32 bits, n in [1, 2^32 - 1].
template <typename Urbg>
std::uint64_t lemire_32(Urbg& g, std::uint32_t n) {
  std::uint64_t product = draw_from_zero(g) * n;
  auto low = static_cast<std::uint32_t>(product);
  if (low < n) {
    const std::uint32_t threshold = static_cast<std::uint32_t>(0u - n) % n;
    while (low < threshold) {
      product = draw_from_zero(g) * n;
      low = static_cast<std::uint32_t>(product);
    }
  }
  return product >> 32;
}

/// [0, range] (an inclusive bound, so the whole 64-bit range is expressible).
template <typename Urbg>
std::uint64_t uniform_through(Urbg& g, std::uint64_t range) {
  constexpr std::uint64_t generated = generator_range<Urbg>();
  if (generated > range) {  // fewer values wanted than the generator gives
    const std::uint64_t n = range + 1;
    if constexpr (generated == std::numeric_limits<std::uint64_t>::max()) {
      return lemire_64(g, n);
    } else if constexpr (generated == std::numeric_limits<std::uint32_t>::max()) {
      return lemire_32(g, static_cast<std::uint32_t>(n));
    } else {
      const std::uint64_t scaling = generated / n, past = n * scaling;
      std::uint64_t r = 0;
      do r = draw_from_zero(g);
      while (r >= past);
      return r / scaling;
    }
  }
  // More values wanted than the generator gives (never for a 64-bit one): a high part from a
  // recursive draw, a low part from one value.
  if constexpr (generated != std::numeric_limits<std::uint64_t>::max()) {
    if (generated < range) {
      const std::uint64_t base = generated + 1;
      std::uint64_t r = 0, high = 0;
      do {
        high = base * uniform_through(g, range / base);
        r = high + draw_from_zero(g);
      } while (r > range || r < high);  // the second test catches a wrap-around
      return r;
    }
  }
  return draw_from_zero(g);
}

}  // namespace detail

/// A uniform double in [0, 1): ceil(53 / log2(range)) draws of `g` as the digits of one number,
/// the largest double below 1 when rounding reaches 1.
template <typename Urbg>
double uniform_canonical(Urbg& g) {
  constexpr std::uint64_t generated = detail::generator_range<Urbg>();
  const long double r = static_cast<long double>(generated) + 1.0L;
  const auto log2r = static_cast<std::size_t>(std::log(r) / std::log(2.0L));
  const std::size_t digits = std::numeric_limits<double>::digits;
  const std::size_t draws = std::max<std::size_t>(1, (digits + log2r - 1) / log2r);
  double sum = 0, scale = 1;
  for (std::size_t k = draws; k != 0; --k) {
    sum += static_cast<double>(detail::draw_from_zero(g)) * scale;
    scale = static_cast<double>(scale * r);
  }
  const double u = sum / scale;
  return u >= 1.0 ? std::nextafter(1.0, 0.0) : u;
}

/// Standard normal values (mean 0, deviation 1) by Marsaglia's polar method: a point drawn
/// uniformly in the unit disc gives two independent values; the second is kept for the next call.
/// One source per stream of values (a fresh one starts a new pair). Never allocates.
class NormalSource {
 public:
  template <typename Urbg>
  double operator()(Urbg& g) {
    if (has_saved_) {
      has_saved_ = false;
      return saved_;
    }
    double x = 0, y = 0, r2 = 0;
    do {
      x = 2.0 * uniform_canonical(g) - 1.0;
      y = 2.0 * uniform_canonical(g) - 1.0;
      r2 = x * x + y * y;
    } while (r2 > 1.0 || r2 == 0.0);
    const double mult = std::sqrt(-2 * std::log(r2) / r2);
    saved_ = x * mult;
    has_saved_ = true;
    return y * mult;
  }

 private:
  double saved_ = 0;
  bool has_saved_ = false;
};

/// A uniform integer in [0, n). Throws netsketch::invalid_argument for n = 0. Never allocates.
template <typename Urbg>
std::uint64_t uniform_below(Urbg& g, std::uint64_t n) {
  if (n == 0)
    detail::raise_invalid_argument("uniform_below: n: expected >= 1, got 0", Status::invalid_parameter);
  return detail::uniform_through(g, n - 1);
}

/// A uniform random permutation of [first, last) (Fisher-Yates). When the generator's range
/// holds (i + 1)(i + 2) values, one draw places two elements. Never allocates.
template <typename RandomIt, typename Urbg>
void shuffle(RandomIt first, RandomIt last, Urbg& g) {
  using Offset = typename std::iterator_traits<RandomIt>::difference_type;
  if (first == last) return;
  constexpr std::uint64_t generated = detail::generator_range<Urbg>();
  const auto size = static_cast<std::uint64_t>(last - first);
  RandomIt i = first + 1;
  if (generated / size >= size) {
    // An even size leaves an odd number of swaps: the first one alone.
    if (size % 2 == 0) std::iter_swap(i++, first + static_cast<Offset>(detail::uniform_through(g, 1)));
    while (i != last) {
      const std::uint64_t range = static_cast<std::uint64_t>(i - first) + 1;
      const std::uint64_t both = detail::uniform_through(g, range * (range + 1) - 1);
      std::iter_swap(i++, first + static_cast<Offset>(both / (range + 1)));
      std::iter_swap(i++, first + static_cast<Offset>(both % (range + 1)));
    }
    return;
  }
  for (; i != last; ++i)
    std::iter_swap(i, first + static_cast<Offset>(
                              detail::uniform_through(g, static_cast<std::uint64_t>(i - first))));
}

namespace detail {

// The ICT identities' draws (io/ict_pairs.hpp), older than the functions above and kept as they are:
// a seed names one database, and these define it. 53 random bits of one 64-bit draw, and
// Box-Muller with one value per call (u1 in (0, 1] keeps the log finite).
inline double uniform01(std::mt19937_64& rng) {
  constexpr double two_to_minus_53 = 1.0 / 9007199254740992.0;
  return static_cast<double>(rng() >> 11) * two_to_minus_53;  // [0, 1), 53 random bits
}

inline double box_muller_normal(std::mt19937_64& rng) {
  constexpr double two_pi = 6.283185307179586476925;
  const double u1 = 1.0 - uniform01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(two_pi * u2);
}

}  // namespace detail

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
