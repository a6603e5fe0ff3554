// Tests for core/one_euro_filter.hpp: closed forms of the 1 euro filter (a still input passes
// unchanged, one step of a still point's filter is the low-pass's alpha, beta opens the cutoff
// with speed), the first sample and reset(), and the statuses.
#include <netsketch/core/one_euro_filter.hpp>

#include <doctest/doctest.h>

#include <cmath>

using netsketch::OneEuroFilter;
using netsketch::OneEuroSettings;
using netsketch::Status;

TEST_CASE("core/one_euro_filter: a still input passes unchanged, the first sample too") {
  OneEuroFilter<double> f(3, 1.0);
  Eigen::Matrix<double, 2, 3> x, out;
  x << 1, 2, 3, 4, 5, 6;
  for (int i = 0; i < 10; ++i) {
    REQUIRE(f.filter(x, 0.04 * i, out) == Status::ok);
    CHECK((out - x).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("core/one_euro_filter: one step is the low-pass at the cutoff the speed gives") {
  const double dt = 0.04, half_turn = 3.14159265358979323846;
  for (double beta : {0.0, 5.0}) {
    CAPTURE(beta);
    OneEuroFilter<double> f(1, 2.0);  // unit: 2 (a speed of 25 px/s is 12.5 units/s)
    f.set(0, OneEuroSettings{1.0, beta, 1.0});
    Eigen::Vector2d x(0, 0), out;
    REQUIRE(f.filter(x, 0.0, out) == Status::ok);
    x << 1, 0;
    REQUIRE(f.filter(x, dt, out) == Status::ok);
    const auto alpha = [&](double fc) { return 1 / (1 + 1 / (2 * half_turn * fc * dt)); };
    const double speed = alpha(1.0) * (1 / dt);  // the low-passed derivative
    const double expected = alpha(1.0 + beta * speed / 2.0);
    CHECK(out(0) == doctest::Approx(expected).epsilon(1e-14));
    CHECK(out(1) == 0.0);
  }
}

TEST_CASE("core/one_euro_filter: beta follows fast motion with less lag, reset restarts") {
  OneEuroFilter<double> slow(1, 1.0), fast(1, 1.0);
  slow.set(0, {1.0, 0.0, 1.0});
  fast.set(0, {1.0, 2.0, 1.0});
  Eigen::Vector2d a, b;
  for (int i = 0; i <= 10; ++i) {
    const Eigen::Vector2d x(0.1 * i, 0);  // a ramp of 2.5 units per second
    REQUIRE(slow.filter(x, 0.04 * i, a) == Status::ok);
    REQUIRE(fast.filter(x, 0.04 * i, b) == Status::ok);
  }
  CHECK(b(0) > a(0));
  CHECK(b(0) < 1.0);
  fast.reset();
  REQUIRE(fast.filter(Eigen::Vector2d(7, 8), 1.0, b) == Status::ok);
  CHECK(b == Eigen::Vector2d(7, 8));
}

TEST_CASE("core/one_euro_filter: statuses, nothing changed on error") {
  OneEuroFilter<double> f(2, 1.0);
  Eigen::Matrix2d x = Eigen::Matrix2d::Identity(), out = Eigen::Matrix2d::Zero();
  REQUIRE(f.filter(x, 1.0, out) == Status::ok);
  CHECK(f.filter(x, 1.0, out) == Status::invalid_parameter);  // time does not advance
  CHECK(f.filter(x, 0.5, out) == Status::invalid_parameter);
  Eigen::Matrix2d bad = x;
  bad(0, 1) = std::nan("");
  CHECK(f.filter(bad, 2.0, out) == Status::non_finite_input);
  Eigen::Matrix<double, 2, 3> wrong = Eigen::Matrix<double, 2, 3>::Zero();
  CHECK(f.filter(wrong, 2.0, out) == Status::size_mismatch);
  CHECK(out == x);
  CHECK(netsketch::valid(OneEuroSettings{}));
  CHECK_FALSE(netsketch::valid(OneEuroSettings{0.0, 1.0, 1.0}));
  CHECK_FALSE(netsketch::valid(OneEuroSettings{1.0, -1.0, 1.0}));
  CHECK_FALSE(netsketch::valid(OneEuroSettings{1.0, 1.0, std::nan("")}));
}
