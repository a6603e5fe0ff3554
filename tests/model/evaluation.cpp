// Tests for model/evaluation.hpp: the MSE of Eq. 13 and the noise against their closed forms, the
// polygon area against the shoelace closed forms (squares, triangles, orientation, translation),
// the square difference rate of Eq. 14 under known scalings, and every invalid input.
#include <doctest/doctest.h>

#include <netsketch/core/alignment.hpp>
#include <netsketch/model/evaluation.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "model/london_smiles.hpp"
#include "test_errors.hpp"

namespace {
using netsketch::Status;
using netsketch_test::message_of;
using EvalPoints = Eigen::Matrix<double, 2, Eigen::Dynamic>;

EvalPoints unit_square() {
  EvalPoints p(2, 4);
  p << 0, 1, 1, 0,
       0, 0, 1, 1;
  return p;
}
}  // namespace

TEST_CASE("model/evaluation: mean_squared_error sums x and y per point, averages over points") {
  EvalPoints a = EvalPoints::Zero(2, 4), b = a;
  b.col(1) << 3, 4;  // one point 5 px away: 25 / 4
  CHECK(netsketch::mean_squared_error(a, b) == doctest::Approx(6.25));
  // Gaussian noise of variance v per coordinate has expected MSE 2v.
  std::mt19937_64 rng(7);
  EvalPoints big = EvalPoints::Zero(2, 20000), noisy = big;
  netsketch::add_gaussian_noise(noisy, 4.0, rng);
  CHECK(netsketch::mean_squared_error(noisy, big) == doctest::Approx(8.0).epsilon(0.03));
}

TEST_CASE("model/evaluation: polygon_area matches closed forms") {
  CHECK(netsketch::polygon_area(unit_square()) == doctest::Approx(1.0));
  // Clockwise order, a translation and a rotation by 30 degrees change nothing.
  EvalPoints cw = unit_square().rowwise().reverse();
  CHECK(netsketch::polygon_area(cw) == doctest::Approx(1.0));
  const netsketch::Similarity<double, 2> moved(1.0, M_PI / 6, Eigen::Vector2d(40, -7));
  EvalPoints m(2, 4);
  REQUIRE(moved.apply(unit_square(), m) == Status::ok);
  CHECK(netsketch::polygon_area(m) == doctest::Approx(1.0));
  // A triangle with base 6 and height 4; an open arc (a brow) closes along its chord.
  EvalPoints tri(2, 3);
  tri << 0, 6, 2,
         0, 0, 4;
  CHECK(netsketch::polygon_area(tri) == doctest::Approx(12.0));
  EvalPoints arc(2, 5);
  arc << 0, 1, 2, 3, 4,
         0, 1, 1.5, 1, 0;  // trapezoids: 0.5 + 1.25 + 1.25 + 0.5
  CHECK(netsketch::polygon_area(arc) == doctest::Approx(3.5));
  // Collinear points and fewer than three points enclose nothing.
  EvalPoints line(2, 3);
  line << 0, 1, 2, 0, 1, 2;
  CHECK(netsketch::polygon_area(line) == 0.0);
  CHECK(netsketch::polygon_area(EvalPoints(2, 0)) == 0.0);
}

TEST_CASE("model/evaluation: square_difference_rate is s^2 - 1 for a brow scaled by s") {
  const auto& smiles = netsketch_test::london_smiles();
  const std::vector<int> brow = {17, 18, 19, 20, 21};
  for (Eigen::Index i = 0; i < smiles.size(); i += 20) {
    const EvalPoints neutral = smiles.neutral(i);
    for (const double s : {0.8, 1.0, 1.1}) {
      // Scale the brow about its first point, rotate and shift it: only the scale changes area.
      EvalPoints expression = neutral;
      const Eigen::Rotation2Dd r(0.2);
      for (int p : brow)
        expression.col(p) = s * (r * (neutral.col(p) - neutral.col(17))) + neutral.col(17) +
                            Eigen::Vector2d(3, -2);
      CHECK(netsketch::square_difference_rate(neutral, expression, brow) ==
            doctest::Approx(s * s - 1).epsilon(1e-9));
    }
  }
}

TEST_CASE("model/evaluation: square_difference_rate rejects what has no rate") {
  const EvalPoints sq = unit_square();
  const std::string sizes = message_of(
      [&] { (void)netsketch::square_difference_rate(sq, EvalPoints(2, 3), {0, 1, 2}); },
      Status::size_mismatch);
  CHECK(sizes.find("2 x 4 and 2 x 3") != std::string::npos);
  const std::string few = message_of(
      [&] { (void)netsketch::square_difference_rate(sq, sq, {0, 1}); }, Status::degenerate_input);
  CHECK(few.find("at least 3, got 2") != std::string::npos);
  const std::string range = message_of(
      [&] { (void)netsketch::square_difference_rate(sq, sq, {0, 1, 4}); }, Status::invalid_parameter);
  CHECK(range.find("index 4 out of range [0, 4)") != std::string::npos);
  EvalPoints flat = sq;
  flat.row(1).setZero();
  const std::string zero = message_of(
      [&] { (void)netsketch::square_difference_rate(flat, sq, {0, 1, 2}); }, Status::degenerate_input);
  CHECK(zero.find("zero area") != std::string::npos);
  EvalPoints nan = sq;
  nan(0, 2) = std::numeric_limits<double>::quiet_NaN();
  const std::string finite = message_of(
      [&] { (void)netsketch::square_difference_rate(sq, nan, {0, 1, 2}); }, Status::non_finite_input);
  CHECK(finite.find("square_difference_rate: expression: a coordinate is not finite") != std::string::npos);
  CHECK(message_of([&] { (void)netsketch::square_difference_rate(nan, sq, {0, 1, 2}); },
                   Status::non_finite_input)
            .find("square_difference_rate: neutral:") != std::string::npos);
  CHECK(message_of([&] { (void)netsketch::polygon_area(Eigen::Matrix3Xd::Zero(3, 3)); },
                   Status::size_mismatch)
            .find("2 x m") != std::string::npos);
}
