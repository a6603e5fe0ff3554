// Tests for core/simplex_least_squares.hpp: agreement with the explicitly formed (uncentred) QP,
// closed forms, the benefit of recentring in float, the lambda term, and invalid input.
#include <netsketch/core/simplex_least_squares.hpp>

#include "random_faces.hpp"

#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <random>

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

using netsketch_test::face_like;

// The objective of Eq. 3, evaluated in long double as the referee.
long double net_objective(const MatrixXd& E, const MatrixXd& N, const VectorXd& s,
                          const VectorXd& t, double lambda, const VectorXd& a) {
  using LD = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const LD r = E.cast<long double>() * a.cast<long double>() - s.cast<long double>();
  const LD q = N.cast<long double>() * a.cast<long double>() - t.cast<long double>();
  return r.squaredNorm() + static_cast<long double>(lambda) * q.squaredNorm();
}

}  // namespace

TEST_CASE("simplex_least_squares: same optimum as the explicitly formed QP of METHOD.md") {
  std::mt19937 rng(1);
  std::normal_distribution<double> n01;
  for (int rep = 0; rep < 200; ++rep) {
    const Index k = 1 + rep % 24, d = (rep % 2) ? 136 : 20;
    const MatrixXd E = face_like(rng, d, k, 4.0), N = face_like(rng, d, k, 4.0);
    const VectorXd s = E.col(0) + VectorXd::NullaryExpr(d, [&] { return 2.0 * n01(rng); });
    const VectorXd t = N.col(k - 1) + VectorXd::NullaryExpr(d, [&] { return n01(rng); });
    const double lambda = (rep % 3 == 0) ? 0.0 : 0.1 * (rep % 7);
    netsketch::SimplexLeastSquares<double> ls(k, d);
    REQUIRE(ls.set_examples(E, N, t, lambda) == netsketch::Status::ok);
    VectorXd a(k);
    REQUIRE(ls.solve(s, a) == netsketch::Status::ok);

    // METHOD.md's form: H = 2(E^T E + lambda N^T N), f = -2(E^T s + lambda N^T t).
    const MatrixXd H = 2 * (E.transpose() * E + lambda * N.transpose() * N);
    const VectorXd f = -2 * (E.transpose() * s + lambda * N.transpose() * t);
    netsketch::SimplexQP<double> qp(k);
    REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
    VectorXd b(k);
    REQUIRE(qp.solve(f, b) == netsketch::Status::ok);
    const long double va = net_objective(E, N, s, t, lambda, a);
    const long double vb = net_objective(E, N, s, t, lambda, b);
    // Recentring can only help: never worse than the raw form beyond rounding of the raw form.
    CHECK(double(va - vb) <= 1e-9 * double(vb + 1));
  }
}

TEST_CASE("simplex_least_squares: closed forms") {
  std::mt19937 rng(2);
  SUBCASE("a signal inside the hull is reproduced exactly (lambda = 0)") {
    const MatrixXd E = face_like(rng, 136, 10, 5.0);
    VectorXd w = VectorXd::LinSpaced(10, 1, 10);
    w /= w.sum();
    const VectorXd s = E * w;
    netsketch::SimplexLeastSquares<double, 10, 136> ls;
    REQUIRE(ls.set_examples(E) == netsketch::Status::ok);
    Eigen::Matrix<double, 10, 1> a;
    REQUIRE(ls.solve(s, a) == netsketch::Status::ok);
    Eigen::Matrix<double, 136, 1> rebuilt;
    REQUIRE(ls.combine(a, rebuilt) == netsketch::Status::ok);
    CHECK((rebuilt - s).norm() <= 1e-9 * s.norm());
    // Affinely independent examples: the weights themselves are recovered.
    CHECK((a - w).cwiseAbs().maxCoeff() <= 1e-8);
  }
  SUBCASE("a huge lambda returns the neutral-similarity weights of special case 2 (Eq. 8)") {
    const MatrixXd E = face_like(rng, 40, 6, 5.0), N = face_like(rng, 40, 6, 5.0);
    const VectorXd t = 0.25 * N.col(1) + 0.75 * N.col(4);
    netsketch::SimplexLeastSquares<double> ls(6, 40);
    REQUIRE(ls.set_examples(E, N, t, 1e9) == netsketch::Status::ok);
    VectorXd a(6);
    REQUIRE(ls.solve(E.col(0), a) == netsketch::Status::ok);
    CHECK(a(1) == doctest::Approx(0.25).epsilon(1e-5));
    CHECK(a(4) == doctest::Approx(0.75).epsilon(1e-5));
  }
}

TEST_CASE("simplex_least_squares: recentring makes float reach the double optimum") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  int compared = 0;
  for (int rep = 0; rep < 50; ++rep) {
    const Index k = 10, d = 136;
    const MatrixXd E = face_like(rng, d, k, 3.0);
    const VectorXd s = E.rowwise().mean() + VectorXd::NullaryExpr(d, [&] { return 2.0 * n01(rng); });
    netsketch::SimplexLeastSquares<double> exact(k, d);
    netsketch::SimplexLeastSquares<float> single(k, d);
    REQUIRE(exact.set_examples(E) == netsketch::Status::ok);
    REQUIRE(single.set_examples(E.cast<float>()) == netsketch::Status::ok);
    VectorXd a(k);
    Eigen::VectorXf af(k);
    REQUIRE(exact.solve(s, a) == netsketch::Status::ok);
    REQUIRE(single.solve(s.cast<float>(), af) == netsketch::Status::ok);
    const long double best = net_objective(E, E, s, s, 0, a);
    const long double got = net_objective(E, E, s, s, 0, af.cast<double>());
    // The residual itself is O(d * noise^2) ~ 500; float gets within 1e-4 of it.
    CHECK(double((got - best) / best) <= 1e-4);
    ++compared;
  }
  CHECK(compared == 50);
}

TEST_CASE("simplex_least_squares: invalid input is rejected and outputs stay untouched") {
  const MatrixXd E = MatrixXd::Random(4, 3), N = MatrixXd::Random(4, 3);
  const VectorXd t = VectorXd::Random(4);
  netsketch::SimplexLeastSquares<double> ls(3, 4);
  VectorXd a = VectorXd::Constant(3, 9.0), out = VectorXd::Constant(4, 9.0);
  CHECK(ls.solve(t, a) == netsketch::Status::not_initialized);
  CHECK(ls.combine(a, out) == netsketch::Status::not_initialized);
  CHECK(ls.set_examples(MatrixXd::Random(5, 3), N, t, 1.0) == netsketch::Status::size_mismatch);
  CHECK(ls.set_examples(E, MatrixXd::Random(4, 2), t, 1.0) == netsketch::Status::size_mismatch);
  CHECK(ls.set_examples(E, N, VectorXd::Random(3), 1.0) == netsketch::Status::size_mismatch);
  CHECK(ls.set_examples(E, N, t, -1.0) == netsketch::Status::invalid_parameter);
  CHECK(ls.set_examples(E, N, t, std::nan("")) == netsketch::Status::invalid_parameter);
  MatrixXd bad = E;
  bad(2, 1) = std::numeric_limits<double>::infinity();
  CHECK(ls.set_examples(bad, N, t, 1.0) == netsketch::Status::non_finite_input);
  CHECK(ls.set_examples(E, bad, t, 1.0) == netsketch::Status::non_finite_input);
  // With lambda = 0 the neutral term is not read, so a bad N does not matter.
  CHECK(ls.set_examples(E, bad, t, 0.0) == netsketch::Status::ok);

  REQUIRE(ls.set_examples(E, N, t, 1.0) == netsketch::Status::ok);
  VectorXd s = t;
  s(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(ls.solve(s, a) == netsketch::Status::non_finite_input);
  CHECK(ls.solve(VectorXd::Zero(5), a) == netsketch::Status::size_mismatch);
  CHECK(a == VectorXd::Constant(3, 9.0));
  CHECK(ls.combine(VectorXd::Ones(2), out) == netsketch::Status::size_mismatch);
  CHECK(out == VectorXd::Constant(4, 9.0));
  CHECK_THROWS_WITH_AS(netsketch::SimplexLeastSquares<double>(3, 0),
                       "SimplexLeastSquares: d: expected >= 1, got 0", netsketch::invalid_argument);
}
