#include "no_malloc_guard.hpp"
// The structure-curve fit, evaluation, sampling, re-synthesis and the ParabolaOffset policy
// allocate nothing per frame (main and the counting operator new are in tests/no_malloc.cpp).
#include <doctest/doctest.h>

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/deformation/parabola.hpp>
#include <netsketch/deformation/parabola_offset.hpp>
#include <netsketch/io/pts.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>

using netsketch_test::NoAllocationScope;

namespace {

Eigen::Matrix2Xd london(const std::string& relative) {
  const char* env = std::getenv("NETSKETCH_DATA");
  const std::filesystem::path dir = env ? std::filesystem::path(env)
                                        : std::filesystem::path(NETSKETCH_TEST_DATA_DIR);
  return netsketch::read_pts(dir / "london" / relative);
}

template <typename T, int N>
void parabola_without_allocating() {
  const netsketch::Layout layout = netsketch::ibug68();
  const netsketch::StructureCurves<T> sc(layout);
  const auto pair = netsketch::normalize_pair(london("neutral/001.pts"),
                                              london("smiling/001.pts"), layout);
  const netsketch::Shape<T, N> neu = pair.neutral.cast<T>(), exp = pair.expression.cast<T>();
  const netsketch::Shape<T, N> other = london("neutral/002.pts").cast<T>();
  netsketch::Shape<T, N> bad = other;
  bad(0, 3) = std::numeric_limits<T>::quiet_NaN();
  auto w = sc.make_parameters(), w2 = sc.make_parameters();
  auto coords = sc.make_coordinates();
  const auto t = netsketch::StructureCurves<T>::interior_parameters(8);
  Eigen::Matrix<T, 2, Eigen::Dynamic> samples(2, sc.sample_count(8));
  netsketch::Shape<T, N> back = other, out = other;
  typename netsketch::StructureCurves<T>::Point p;
  const netsketch::ParabolaOffset<T, N> policy(neu, layout);
  auto ws = policy.make_workspace();

  int failures = 0;
  netsketch::Status bad_fit = netsketch::Status::ok, bad_apply = netsketch::Status::ok;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    failures += sc.fit(other, w) != netsketch::Status::ok;
    failures += sc.fit(other, w, coords) != netsketch::Status::ok;
    failures += sc.evaluate(w, 6, 1, T(0.3), p) != netsketch::Status::ok;
    failures += sc.sample(w, t, samples) != netsketch::Status::ok;
    failures += sc.synthesize(w, coords, back) != netsketch::Status::ok;
    failures += sc.difference(w, w, w2) != netsketch::Status::ok;
    failures += sc.add_difference(w, w2, w2) != netsketch::Status::ok;
    failures += policy.fit(exp, ws) != netsketch::Status::ok;
    failures += policy.apply(ws, other, out) != netsketch::Status::ok;
    failures += policy.apply(ws, out, out) != netsketch::Status::ok;
    failures += policy.apply_parameters(ws, w, w2) != netsketch::Status::ok;
    bad_fit = sc.fit(bad, w);
    bad_apply = policy.apply(ws, bad, out);
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(bad_fit == netsketch::Status::non_finite_input);
  CHECK(bad_apply == netsketch::Status::non_finite_input);
  CHECK(allocations == 0);
}

}  // namespace

TEST_CASE("no_malloc: parabola structure curves and ParabolaOffset") {
  parabola_without_allocating<double, Eigen::Dynamic>();
  parabola_without_allocating<float, 68>();
}
