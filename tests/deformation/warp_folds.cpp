// Tests for deformation/warp_folds.hpp: the stencil's layout, affine warps (no fold for a
// positive determinant, every point for a reflection), a cubic warp whose fold region is known in
// closed form, a lost (NaN) image, and every refusal.
#include <doctest/doctest.h>

#include <netsketch/deformation/warp_folds.hpp>

#include <Eigen/Core>

#include <cmath>
#include <limits>

#include "test_errors.hpp"

namespace {

using netsketch::Status;
using WarpPoints = Eigen::Matrix<double, 2, Eigen::Dynamic>;

// A grid of points, x and y in [-2, 2].
WarpPoints fold_test_grid(int side) {
  WarpPoints p(2, side * side);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      p.col(i * side + j) << -2.0 + 4.0 * i / (side - 1), -2.0 + 4.0 * j / (side - 1);
  return p;
}

Eigen::Index folds_of(const WarpPoints& warped) {
  Eigen::Index folded = -1;
  REQUIRE(netsketch::count_folds(warped, folded) == Status::ok);
  return folded;
}

}  // namespace

TEST_CASE("deformation/warp_folds: the stencil is each point moved by +-h along x, then along y") {
  WarpPoints p(2, 2);
  p << 1, -3, 2, 5;
  const WarpPoints s = netsketch::fold_stencil(p, 0.25);
  REQUIRE(s.cols() == 8);
  for (Eigen::Index j = 0; j < 2; ++j) {
    CHECK(s.col(4 * j) == p.col(j) + Eigen::Vector2d(0.25, 0));
    CHECK(s.col(4 * j + 1) == p.col(j) - Eigen::Vector2d(0.25, 0));
    CHECK(s.col(4 * j + 2) == p.col(j) + Eigen::Vector2d(0, 0.25));
    CHECK(s.col(4 * j + 3) == p.col(j) - Eigen::Vector2d(0, 0.25));
  }
  const Eigen::Matrix<float, 2, Eigen::Dynamic> f = netsketch::fold_stencil(p.cast<float>(), 0.5f);
  CHECK(f.cols() == 8);
}

TEST_CASE("deformation/warp_folds: an affine warp folds nowhere or everywhere, by its determinant's sign") {
  const WarpPoints grid = fold_test_grid(7);
  const WarpPoints s = netsketch::fold_stencil(grid, 0.1);
  Eigen::Matrix2d a;
  a << 2.0, 0.7, -0.3, 0.5;  // det 1.21
  const Eigen::Vector2d b(10, -4);
  CHECK(folds_of(s) == 0);  // the identity
  CHECK(folds_of((a * s).colwise() + b) == 0);
  Eigen::Matrix2d mirror = a;
  mirror.row(0) *= -1;  // det -1.21: every neighbourhood turned inside out
  CHECK(folds_of((mirror * s).colwise() + b) == grid.cols());
  const Eigen::Matrix2d flat = (Eigen::Matrix2d() << 1, 2, 2, 4).finished();  // det 0: flattened
  CHECK(folds_of(flat * s) == grid.cols());
}

TEST_CASE("deformation/warp_folds: a cubic warp folds exactly where its Jacobian is negative") {
  // f(x, y) = (x^3 - 3 c x, y): det J = 3 x^2 - 3 c, negative for |x| < sqrt(c). The central
  // difference of x^3 over +-h adds h^2: the stencil sees 3 x^2 + h^2 - 3 c, so the grid avoids
  // |x^2 - c| < h^2, and the count is then the closed form's.
  const double c = 1.1, h = 0.05;
  const WarpPoints grid = fold_test_grid(21);
  WarpPoints warped = netsketch::fold_stencil(grid, h);
  for (Eigen::Index j = 0; j < warped.cols(); ++j) {
    const double x = warped(0, j);
    warped(0, j) = x * x * x - 3 * c * x;
  }
  Eigen::Index expected = 0;
  for (Eigen::Index j = 0; j < grid.cols(); ++j) {
    const double x = grid(0, j);
    REQUIRE(std::abs(x * x - c) > h * h);
    expected += x * x < c;
  }
  REQUIRE(expected > 0);
  REQUIRE(expected < grid.cols());
  CHECK(folds_of(warped) == expected);
}

TEST_CASE("deformation/warp_folds: a lost image counts as folded; a wrong size changes nothing") {
  WarpPoints s = netsketch::fold_stencil(fold_test_grid(3), 0.1);
  s(1, 4 * 2 + 2) = std::numeric_limits<double>::quiet_NaN();  // point 2's +y neighbour lost
  CHECK(folds_of(s) == 1);
  s(0, 4 * 5) = std::numeric_limits<double>::infinity();
  CHECK(folds_of(s) == 2);
  Eigen::Index folded = 42;
  CHECK(netsketch::count_folds(WarpPoints(2, 6), folded) == Status::size_mismatch);
  CHECK(netsketch::count_folds(Eigen::Matrix<double, 3, Eigen::Dynamic>(3, 8), folded) ==
        Status::size_mismatch);
  CHECK(folded == 42);
}

TEST_CASE("deformation/warp_folds: fold_stencil refuses a bad h or bad points, naming them") {
  const WarpPoints p = fold_test_grid(2);
  for (const double h : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()}) {
    CAPTURE(h);
    const std::string what = netsketch_test::message_of([&] { (void)netsketch::fold_stencil(p, h); },
                                                        Status::invalid_parameter);
    CHECK(what.find("fold_stencil: h") != std::string::npos);
  }
  CHECK(netsketch_test::message_of(
            [&] { (void)netsketch::fold_stencil(Eigen::MatrixXd::Zero(3, 2), 0.5); },
            Status::size_mismatch)
            .find("expected 2 rows, got 3") != std::string::npos);
  WarpPoints bad = p;
  bad(1, 3) = std::numeric_limits<double>::quiet_NaN();
  CHECK(netsketch_test::message_of([&] { (void)netsketch::fold_stencil(bad, 0.5); },
                                   Status::non_finite_input)
            .find("landmark 3 is not finite") != std::string::npos);
}
