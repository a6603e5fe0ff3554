// Tests for deformation/correspondence_spline.hpp: the interpolant agrees with ThinPlateSpline (an
// independent implementation) when eta is tiny, affine maps are reproduced for any eta, and
// coincident samples and bad input are handled.
#include "test_errors.hpp"

#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/deformation/correspondence_spline.hpp>

#include <doctest/doctest.h>

#include <random>

using netsketch::CorrespondenceSpline;
using netsketch::Status;
using SplinePoints = Eigen::Matrix2Xd;

namespace {
SplinePoints random_points(std::mt19937& rng, Eigen::Index n, double scale, double offset) {
  std::uniform_real_distribution<double> u(-1, 1);
  return SplinePoints::NullaryExpr(2, n, [&] { return offset + scale * u(rng); });
}
}  // namespace

TEST_CASE("deformation/correspondence_spline: interpolates like ThinPlateSpline with a tiny eta") {
  std::mt19937 rng(5);
  for (int rep = 0; rep < 10; ++rep) {
    const SplinePoints u = random_points(rng, 30, 60, 150), v = u + random_points(rng, 30, 5, 0);
    const SplinePoints q = random_points(rng, 40, 70, 150);
    CorrespondenceSpline<double> spline(30, 1e-12);
    REQUIRE(spline.fit(u, v) == Status::ok);
    SplinePoints a(2, 40), at_u(2, 30), b(2, 40);
    REQUIRE(spline.apply(q, a) == Status::ok);
    REQUIRE(spline.apply(u, at_u) == Status::ok);
    CHECK((at_u - v).cwiseAbs().maxCoeff() < 1e-6);
    const netsketch::ThinPlateSpline<double> tps(u);
    auto ws = tps.make_workspace();
    REQUIRE(tps.fit(v, ws) == Status::ok);
    REQUIRE(tps.apply(ws, q, b) == Status::ok);
    CHECK((a - b).cwiseAbs().maxCoeff() < 1e-6);
  }
}

TEST_CASE("deformation/correspondence_spline: affine maps are reproduced for any eta") {
  std::mt19937 rng(6);
  Eigen::Matrix2d A;
  A << 1.1, 0.2, -0.1, 0.9;
  const Eigen::Vector2d t(5, -3);
  const SplinePoints u = random_points(rng, 25, 50, 100);
  const SplinePoints v = (A * u).colwise() + t;
  const SplinePoints q = random_points(rng, 10, 80, 100);
  for (double eta : {1e-6, 1e-2, 10.0}) {
    CorrespondenceSpline<double> spline(25, eta);
    REQUIRE(spline.fit(u, v) == Status::ok);
    SplinePoints out(2, 10);
    REQUIRE(spline.apply(q, out) == Status::ok);
    CHECK((out - ((A * q).colwise() + t)).cwiseAbs().maxCoeff() < 1e-8);
  }
  // float: the set-up runs in double, so pixel coordinates keep their accuracy.
  CorrespondenceSpline<float> single(25, 1e-2);
  REQUIRE(single.fit(u.cast<float>(), v.cast<float>()) == Status::ok);
  Eigen::Matrix2Xf out(2, 10);
  REQUIRE(single.apply(q.cast<float>(), out) == Status::ok);
  CHECK((out.cast<double>() - ((A * q).colwise() + t)).cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("deformation/correspondence_spline: coincident samples, degenerate and bad input") {
  std::mt19937 rng(7);
  SplinePoints u = random_points(rng, 12, 50, 100);
  u.col(5) = u.col(4);  // a closed mouth: upper and lower arcs meet
  SplinePoints v = u;
  v.col(5) = u.col(4) + Eigen::Vector2d(0, 3);  // ... and open apart in the target
  CorrespondenceSpline<double> spline(12, 1e-3);
  REQUIRE(spline.fit(u, v) == Status::ok);
  SplinePoints out(2, 12);
  REQUIRE(spline.apply(u, out) == Status::ok);
  CHECK(out.allFinite());
  CHECK((out.col(4) - (u.col(4) + Eigen::Vector2d(0, 1.5))).norm() < 0.5);  // the mean of the two

  SplinePoints before = SplinePoints::Constant(2, 12, 9.0);
  out = before;
  SplinePoints nan = u;
  nan(1, 2) = std::nan("");
  CHECK(spline.fit(nan, v) == Status::non_finite_input);
  CHECK(spline.fit(u.leftCols(11), v.leftCols(11)) == Status::size_mismatch);
  CHECK(spline.fit(SplinePoints::Constant(2, 12, 4.0), v) == Status::degenerate_input);
  CHECK(spline.apply(nan, out) == Status::non_finite_input);
  CHECK(out == before);
  CorrespondenceSpline<double> fresh(12, 1e-3);
  CHECK(fresh.apply(u, out) == Status::not_initialized);
  CHECK_THROWS_AS(CorrespondenceSpline<double>(2, 1e-3), netsketch::invalid_argument);
  CHECK_THROWS_AS(CorrespondenceSpline<double>(5, 0.0), netsketch::invalid_argument);
}
