#include "no_malloc_guard.hpp"
// The deformation policies' per-frame calls (fit, apply, the precomputed evaluator) allocate
// nothing, for float and double, fixed and dynamic sizes. Set-up (constructors, make_workspace,
// make_evaluator) allocates and happens outside the scope.
#include <doctest/doctest.h>

#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/radial_basis.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/deformation/warp_folds.hpp>
#include <netsketch/io/pts.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

#include "test_data.hpp"

using netsketch_test::NoAllocationScope;

namespace {

using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

Points face(const std::string& id) {
  return netsketch::read_pts<double>(netsketch_test::require_data("london/neutral/" + id + ".pts"));
}

template <typename Policy, int N>
void policy_without_allocating(const Policy& policy, const Points& query_d) {
  using S = typename Policy::Scalar;
  // 033 has coincident inner-lip points: the merged path is exercised too.
  std::vector<netsketch::Shape<S, N>> targets;
  for (const char* id : {"002", "003", "005", "033"}) targets.push_back(face(id).cast<S>());
  const Eigen::Matrix<S, 2, Eigen::Dynamic> query = query_d.cast<S>();
  Eigen::Matrix<S, 2, Eigen::Dynamic> out(2, query.cols()), fast(2, query.cols());
  auto ws = policy.make_workspace();
  const auto ev = policy.make_evaluator(query);
  int failures = 0;
  S energy = 0;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    for (const auto& t : targets) {
      failures += policy.fit(t, ws) != netsketch::Status::ok;
      failures += policy.apply(ws, query, out) != netsketch::Status::ok;
      failures += ev.apply(t, fast) != netsketch::Status::ok;
      failures += ev.apply(ws, fast) != netsketch::Status::ok;
      failures += policy.apply(ws, out, out) != netsketch::Status::ok;  // in place
      energy += policy.bending_energy(ws);
    }
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(allocations == 0);
  CHECK(energy != 0);  // negative for the multiquadric (conditionally negative definite)
}

}  // namespace

TEST_CASE("no_malloc: thin-plate spline fit, apply and evaluator") {
  const Points src = face("001");
  const Points query = Points::Random(2, 250).array() * 300 + 700;
  policy_without_allocating<netsketch::ThinPlateSpline<double, 68>, 68>(
      netsketch::ThinPlateSpline<double, 68>(src), query);
  policy_without_allocating<netsketch::ThinPlateSpline<float>, Eigen::Dynamic>(
      netsketch::ThinPlateSpline<float>(src.cast<float>(), 2.0), query);
  policy_without_allocating<netsketch::ThinPlateSpline<double>, Eigen::Dynamic>(
      netsketch::ThinPlateSpline<double>(face("033")), query);
}

TEST_CASE("no_malloc: radial basis kernels fit, apply and evaluator") {
  namespace k = netsketch::kernels;
  const Points src = face("001");
  const Points query = Points::Random(2, 100).array() * 300 + 700;
  policy_without_allocating<netsketch::RadialBasis<k::Gaussian, double, 68>, 68>(
      netsketch::RadialBasis<k::Gaussian, double, 68>(src, k::Gaussian{1.0 / 50}), query);
  policy_without_allocating<netsketch::RadialBasis<k::Multiquadric, float>, Eigen::Dynamic>(
      netsketch::RadialBasis<k::Multiquadric, float>(src.cast<float>(), k::Multiquadric{1.0 / 50}),
      query);
  policy_without_allocating<netsketch::RadialBasis<k::InverseMultiquadric, double>,
                            Eigen::Dynamic>(
      netsketch::RadialBasis<k::InverseMultiquadric, double>(src, {1.0 / 50}, 0.5), query);
  policy_without_allocating<netsketch::RadialBasis<k::Polyharmonic3, float, 68>, 68>(
      netsketch::RadialBasis<k::Polyharmonic3, float, 68>(src.cast<float>()), query);
}

TEST_CASE("no_malloc: offset fit and apply") {
  const Points src = face("001");
  const netsketch::Offset<double, 68> offset(src);
  auto ws = offset.make_workspace();
  const netsketch::Shape<double, 68> target = face("002"), other = face("003");
  netsketch::Shape<double, 68> out;
  int failures = 0;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    failures += offset.fit(target, ws) != netsketch::Status::ok;
    failures += offset.apply(ws, other, out) != netsketch::Status::ok;
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(allocations == 0);
}

TEST_CASE("no_malloc: count_folds over a warped stencil") {
  const Points stencil = netsketch::fold_stencil(face("001"), 0.5);
  const netsketch::ThinPlateSpline<double> tps(face("001"));
  const auto ev = tps.make_evaluator(stencil);
  const Points target = face("033");
  Points warped(2, stencil.cols());
  Eigen::Index folded = -1, failures = 0;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    failures += ev.apply(target, warped) != netsketch::Status::ok;
    failures += netsketch::count_folds(warped, folded) != netsketch::Status::ok;
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(allocations == 0);
  CHECK(folded >= 0);
}
