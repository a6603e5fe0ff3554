// Tests for model/morphable_model.hpp (Eq. 1-2): affine combinations reproduced exactly,
// weights summing to one, the KKT conditions, an independent long-double oracle (the bordered
// KKT system, and the pseudo-inverse by another decomposition when E is rank deficient), the
// real London smiles, outputs into Maps and blocks, and every invalid input.
#include <doctest/doctest.h>

#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/morphable_model.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "model/london_smiles.hpp"
#include "model/reconstruct_contract.hpp"
#include "test_errors.hpp"

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using netsketch::MorphableModel;
using netsketch::Status;
using netsketch_test::as_shape;
using netsketch_test::face_like;
using netsketch_test::flat_ld;
using netsketch_test::message_of;
using LDMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LDVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

template <typename S>
using MmPoints = Eigen::Matrix<S, 2, Eigen::Dynamic>;

// Absolute tolerance on pixel-sized coordinates (faces span 0..300).
template <typename S>
double mm_pixel_tol() {
  return std::is_same<S, float>::value ? 2e-3 : 1e-9;
}

// Referee of the KKT conditions in long double: sum(a) = 1, Ec'(out - s) = 0 (relative to
// ||Ec|| ||s - m||) for the model's reconstruction, and out == E a (weights and reconstruction
// agree). E is what the model was built from (double: the model decomposes in double).
template <typename S>
void check_kkt(const MatrixXd& E_d, const MmPoints<S>& s_shape, const MorphableModel<S>& mm,
               const MmPoints<S>& out, double tol) {
  const LDMatrix E = E_d.cast<long double>();
  const LDVector s = flat_ld(s_shape), fitted = flat_ld(out);
  const LDVector a = mm.weights().template cast<long double>();
  const LDVector m = E.rowwise().mean();
  const LDMatrix Ec = E.colwise() - m;
  // Relative to |a|_1: the sum of weights of both signs rounds like any sum.
  CHECK(std::abs(double(a.sum() - 1)) <= tol * double(a.cwiseAbs().sum()));
  const double scale = double(std::max(Ec.norm(), 1.0L) * ((s - m).norm() + 1));
  const double kkt = double((Ec.transpose() * (fitted - s)).norm()) / scale;
  CHECK(kkt <= tol);
  CHECK(double((E * a - fitted).cwiseAbs().maxCoeff()) <= 10 * mm_pixel_tol<S>());
}

}  // namespace

TEST_CASE_TEMPLATE("model/morphable_model: any affine combination of the examples is reproduced, "
                   "negative weights too", S, float, double) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n01;
  double worst_out = 0, worst_a = 0;
  for (int rep = 0; rep < 60; ++rep) {
    const Index k = 2 + rep % 9, d = 2 * (10 + rep % 15);  // K - 1 <= d: affinely independent
    const MatrixXd E = face_like(rng, d, k, 5.0).cast<S>().template cast<double>();
    VectorXd w = VectorXd::NullaryExpr(k, [&] { return 1.5 * n01(rng); });
    w(k - 1) = 1 - w.head(k - 1).sum();
    REQUIRE(w.minCoeff() < 0);
    const MmPoints<S> s = as_shape<S>(E * w);
    MorphableModel<S> mm(E);
    CHECK(mm.rank() == k - 1);
    MmPoints<S> out(2, d / 2);
    REQUIRE(mm.reconstruct(s, out) == Status::ok);
    worst_out = std::max(worst_out, double((flat_ld(out) - flat_ld(s)).cwiseAbs().maxCoeff()));
    // Affinely independent examples: the weights themselves are recovered.
    worst_a = std::max(worst_a, (mm.weights().template cast<double>() - w).cwiseAbs().maxCoeff());
  }
  CAPTURE(worst_out);
  CAPTURE(worst_a);
  CHECK(worst_out <= mm_pixel_tol<S>());
  CHECK(worst_a <= (std::is_same<S, float>::value ? 1e-3 : 1e-10));
}

TEST_CASE_TEMPLATE("model/morphable_model: weights sum to one and the residual is orthogonal to "
                   "the affine hull (KKT)", S, float, double) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n01;
  // Measured worst relative KKT residual: 3.0e-7 (float), 7.7e-16 (double).
  const double tol = std::is_same<S, float>::value ? 1e-5 : 1e-13;
  for (int rep = 0; rep < 40; ++rep) {
    const Index d = 2 * (4 + rep % 20), k = 1 + rep % 30;  // both K < d and K > d
    MatrixXd E = face_like(rng, d, k, 4.0);
    if (k > 3) E.col(k - 1) = E.col(1);  // a duplicate
    const VectorXd s = E.rowwise().mean() + VectorXd::NullaryExpr(d, [&] { return 6 * n01(rng); });
    MorphableModel<S> mm(E);
    const MmPoints<S> frame = as_shape<S>(s);
    MmPoints<S> out(2, d / 2);
    REQUIRE(mm.reconstruct(frame, out) == Status::ok);
    check_kkt<S>(E, frame, mm, out, tol);
  }
}

TEST_CASE("model/morphable_model: agrees with the bordered KKT system solved in long double") {
  // The oracle solves [2 E'E  1; 1'  0] [a; mu] = [2 E's; 1] directly, uncentred, with a full
  // pivoting LU in long double: another route to the same unique optimum (full affine rank).
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  for (int rep = 0; rep < 30; ++rep) {
    const Index k = 2 + rep % 12, d = 2 * (8 + rep % 30);
    if (k - 1 > d) continue;
    const MatrixXd E = face_like(rng, d, k, 3.0 + rep % 5);
    const VectorXd s = E.rowwise().mean() + VectorXd::NullaryExpr(d, [&] { return 4 * n01(rng); });
    const LDMatrix El = E.cast<long double>();
    LDMatrix kkt = LDMatrix::Zero(k + 1, k + 1);
    kkt.topLeftCorner(k, k) = 2 * El.transpose() * El;
    kkt.topRightCorner(k, 1).setOnes();
    kkt.bottomLeftCorner(1, k).setOnes();
    LDVector rhs(k + 1);
    rhs.head(k) = 2 * El.transpose() * s.cast<long double>();
    rhs(k) = 1;
    const LDVector sol = Eigen::FullPivLU<LDMatrix>(kkt).solve(rhs);
    const LDVector oracle_fit = El * sol.head(k);

    MorphableModel<double> mm(E);
    MmPoints<double> out(2, d / 2);
    REQUIRE(mm.reconstruct(as_shape<double>(s), out) == Status::ok);
    CHECK(double((mm.weights().cast<long double>() - sol.head(k)).cwiseAbs().maxCoeff()) <= 1e-9);
    CHECK(double((flat_ld(out) - oracle_fit).cwiseAbs().maxCoeff()) <= 1e-9);
  }
}

TEST_CASE_TEMPLATE("model/morphable_model: rank-deficient examples (duplicates, K > d) are still "
                   "exact, with the minimum-norm weights", S, float, double) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n01;
  const Index d = 12, k = 30, dim = 3;
  // Examples on a 3-dimensional affine subspace of R^12, 30 of them, the first five repeated.
  const VectorXd base = VectorXd::NullaryExpr(d, [&] { return 150 + 60 * n01(rng); });
  const MatrixXd B = MatrixXd::NullaryExpr(d, dim, [&] { return n01(rng); });
  MatrixXd E(d, k);
  for (Index j = 0; j < k; ++j)
    E.col(j) = base + B * VectorXd::NullaryExpr(dim, [&] { return 8 * n01(rng); });
  E.rightCols(5) = E.leftCols(5);
  // E stays in double (the model decomposes in double even for float frames): rounded to float it
  // would no longer lie on a 3-dimensional subspace.
  MorphableModel<S> mm(E);
  CHECK(mm.rank() == dim);

  // The referee: the minimum-norm solution 1/K + Ec^+ (s - m), with the pseudo-inverse from a
  // complete orthogonal decomposition in long double (not the model's SVD).
  const LDMatrix El = E.cast<long double>();
  const LDVector m = El.rowwise().mean();
  const LDMatrix Ec = El.colwise() - m;
  Eigen::CompleteOrthogonalDecomposition<LDMatrix> cod;
  cod.setThreshold(1e-12L);
  cod.compute(Ec);
  REQUIRE(cod.rank() == dim);
  const LDMatrix pinv = cod.pseudoInverse();

  const double tol = std::is_same<S, float>::value ? 1e-4 : 1e-11;
  for (int rep = 0; rep < 20; ++rep) {
    VectorXd w = VectorXd::NullaryExpr(k, [&] { return n01(rng); });
    w(0) = 1 - w.tail(k - 1).sum();
    const bool inside = rep % 2 == 0;
    const VectorXd s = inside ? VectorXd(E * w)
                              : VectorXd(E * w + VectorXd::NullaryExpr(d, [&] { return 5 * n01(rng); }));
    const MmPoints<S> frame = as_shape<S>(s);
    MmPoints<S> out(2, d / 2);
    REQUIRE(mm.reconstruct(frame, out) == Status::ok);
    const LDVector a = mm.weights().template cast<long double>();
    const LDVector oracle = LDVector::Constant(k, 1.0L / k) + pinv * (flat_ld(frame) - m);
    CHECK(double((a - oracle).cwiseAbs().maxCoeff()) <= tol);
    if (inside) CHECK(double((flat_ld(out) - flat_ld(frame)).cwiseAbs().maxCoeff()) <= mm_pixel_tol<S>());
    check_kkt<S>(E, frame, mm, out, tol);
    // Minimum norm splits a duplicated example's weight evenly.
    for (Index j = 0; j < 5; ++j) CHECK(std::abs(double(a(j) - a(k - 5 + j))) <= tol);
  }
}

TEST_CASE_TEMPLATE("model/morphable_model: when the examples span the space, every face is its own "
                   "reconstruction", S, float, double) {
  // K = 40 > d + 1 = 21 affinely spanning examples: the hull is all of R^20, no denoising at all.
  std::mt19937 rng(5);
  std::normal_distribution<double> n01;
  const MatrixXd E = face_like(rng, 20, 40, 10.0);
  MorphableModel<S> mm(E);
  CHECK(mm.rank() == 20);
  const MmPoints<S> s = as_shape<S>(VectorXd(E.col(3) + VectorXd::NullaryExpr(20, [&] { return 30 * n01(rng); })));
  MmPoints<S> out(2, 10);
  REQUIRE(mm.reconstruct(s, out) == Status::ok);
  CHECK(double((flat_ld(out) - flat_ld(s)).cwiseAbs().maxCoeff()) <= mm_pixel_tol<S>());
}

TEST_CASE("model/morphable_model: one example, or identical examples, give that example") {
  const MatrixXd one = MatrixXd::Constant(6, 1, 4.0);
  MorphableModel<double> single(one);
  CHECK(single.rank() == 0);
  MmPoints<double> out(2, 3);
  REQUIRE(single.reconstruct(MmPoints<double>::Constant(2, 3, 100.0), out) == Status::ok);
  CHECK(out == MmPoints<double>::Constant(2, 3, 4.0));
  CHECK(single.weights() == VectorXd::Ones(1));

  MorphableModel<float> same(MatrixXd::Constant(6, 4, 7.0));
  MmPoints<float> outf(2, 3);
  REQUIRE(same.reconstruct(MmPoints<float>::Constant(2, 3, -3.0f), outf) == Status::ok);
  CHECK(outf == MmPoints<float>::Constant(2, 3, 7.0f));
  CHECK(same.weights().cast<double>().isApprox(VectorXd::Constant(4, 0.25)));
}

TEST_CASE("model/morphable_model: real London smiles") {
  const auto& smiles = netsketch_test::london_smiles();
  REQUIRE(smiles.size() == 82);
  std::mt19937 rng(6);
  std::normal_distribution<double> n01;

  SUBCASE("an affine combination of 20 real smiles, weights of both signs, is reproduced") {
    std::vector<Index> first;
    for (Index i = 0; i < 20; ++i) first.push_back(i);
    const auto set = smiles.subset(first);
    const MatrixXd E = set.expression_matrix();
    MorphableModel<double> mm(set);
    MorphableModel<float> mmf(set);
    CHECK(mm.rank() == 19);
    for (int rep = 0; rep < 10; ++rep) {
      VectorXd w = VectorXd::NullaryExpr(20, [&] { return n01(rng); });
      w(0) = 1 - w.tail(19).sum();
      const MmPoints<double> s = as_shape<double>(E * w);
      MmPoints<double> out(2, 68);
      MmPoints<float> outf(2, 68);
      REQUIRE(mm.reconstruct(s, out) == Status::ok);
      REQUIRE(mmf.reconstruct(s.cast<float>(), outf) == Status::ok);
      CHECK((out - s).cwiseAbs().maxCoeff() <= 1e-9);
      CHECK((mm.weights() - w).cwiseAbs().maxCoeff() <= 1e-9);
      CHECK((outf.cast<double>() - s).cwiseAbs().maxCoeff() <= 2e-3);
    }
  }

  SUBCASE("held-out smiles (leave one identity out): measured errors at variance 0 and 16") {
    // The 81 other smiles span an 80-dimensional affine hull of R^136. A held-out smile lies
    // close to it (measured mean MSE 0.095, max 0.19 px^2); noise is kept in those 80
    // dimensions and removed in the other 56, so at variance 16 the expected MSE is
    // 16 * 80 / 68 = 18.8 plus the small bias (measured 18.79), against 2 * 16 = 32 for the
    // noisy input itself.
    double clean = 0, clean_max = 0, noisy_mm = 0, noisy_in = 0;
    int improved = 0;
    for (const std::string& id : netsketch_test::london_ids()) {
      MorphableModel<double> mm(smiles.without_identity(id));
      REQUIRE(mm.rank() == 80);
      const MmPoints<double> truth = smiles.of_identity(id).expression(0);
      MmPoints<double> out(2, 68), noisy = truth;
      REQUIRE(mm.reconstruct(truth, out) == Status::ok);
      const double e0 = netsketch::mean_squared_error(out, truth);
      clean += e0;
      clean_max = std::max(clean_max, e0);
      netsketch::add_gaussian_noise(noisy, 16.0, rng);
      REQUIRE(mm.reconstruct(noisy, out) == Status::ok);
      const double e16 = netsketch::mean_squared_error(out, truth);
      const double input = netsketch::mean_squared_error(noisy, truth);
      noisy_mm += e16;
      noisy_in += input;
      improved += e16 < input;
    }
    clean /= 82, noisy_mm /= 82, noisy_in /= 82;
    CAPTURE(clean);
    CAPTURE(clean_max);
    CAPTURE(noisy_mm);
    CAPTURE(noisy_in);
    CHECK(clean_max < 1.0);
    CHECK(clean_max < 0.1 * noisy_in);  // even the worst clean error is far below the noise
    CHECK(improved == 82);
    // The kept noise is the hull's share of it (82 faces x 80 dimensions: a 1.7% sd estimate).
    CHECK(noisy_mm == doctest::Approx(16.0 * 80 / 68 + clean).epsilon(0.1));
  }

  SUBCASE("per component the 81 smiles span the whole space: MM passes noise straight through") {
    // Why the paper's MM error rises with the noise: a component has d <= 40 < 81 examples.
    for (const auto& component : netsketch::ibug68().components) {
      const auto set = smiles.without_identity("001").select_points(component.points);
      MorphableModel<double> mm(set);
      CAPTURE(component.name);
      CHECK(mm.rank() == 2 * Index(component.points.size()));
      MmPoints<double> noisy = smiles.of_identity("001").select_points(component.points).expression(0);
      netsketch::add_gaussian_noise(noisy, 16.0, rng);
      MmPoints<double> out(2, noisy.cols());
      REQUIRE(mm.reconstruct(noisy, out) == Status::ok);
      CHECK((out - noisy).cwiseAbs().maxCoeff() <= 1e-9);
    }
  }
}

TEST_CASE_TEMPLATE("model/morphable_model: outputs into Maps and blocks, and in place", S, float,
                   double) {
  std::mt19937 rng(7);
  const MatrixXd E = face_like(rng, 20, 6, 5.0);
  MorphableModel<S> mm(E);
  netsketch_test::check_output_forms(mm, as_shape<S>(VectorXd(E.col(2) + VectorXd::Constant(20, 1.5))));
}

TEST_CASE("model/morphable_model: invalid examples are rejected, naming them") {
  CHECK(message_of([] { MorphableModel<double> m{netsketch::ExampleSet<double>{}}; },
                   Status::degenerate_input) == "examples: expected at least 1 example pair, got 0");
  CHECK(message_of([] { MorphableModel<double> m(MatrixXd::Zero(7, 3)); }, Status::size_mismatch) ==
        "examples: expected an even number >= 2 of rows (x and y of each landmark), got 7");
  CHECK(message_of([] { MorphableModel<float> m(MatrixXd::Zero(0, 3)); }, Status::size_mismatch) ==
        "examples: expected an even number >= 2 of rows (x and y of each landmark), got 0");
  CHECK(message_of([] { MorphableModel<double> m(MatrixXd::Zero(8, 0)); },
                   Status::degenerate_input) == "examples: expected at least 1 example (column), got 0");
  MatrixXd bad = MatrixXd::Zero(8, 3);
  bad(5, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(message_of([&] { MorphableModel<double> m(bad); }, Status::non_finite_input) ==
        "examples: example 2, landmark 2 is not finite");
  // The validator agrees with the constructor and builds nothing.
  CHECK(MorphableModel<double>::validate(bad) == Status::non_finite_input);
  CHECK(MorphableModel<double>::validate(MatrixXd::Zero(7, 3)) == Status::size_mismatch);
  CHECK(MorphableModel<double>::validate(MatrixXd::Zero(8, 0)) == Status::degenerate_input);
  CHECK(MorphableModel<double>::validate(MatrixXd::Zero(8, 3)) == Status::ok);
}

TEST_CASE_TEMPLATE("model/morphable_model: per-frame errors leave out and the weights untouched", S,
                   float, double) {
  MorphableModel<S> empty;
  netsketch_test::check_not_initialized(empty, MmPoints<S>(MmPoints<S>::Zero(2, 10)));

  std::mt19937 rng(8);
  const MatrixXd E = face_like(rng, 20, 6, 5.0);
  MorphableModel<S> mm(E);
  const MmPoints<S> good = as_shape<S>(VectorXd(E.col(0)));
  MmPoints<S> scratch(2, 10);
  REQUIRE(mm.reconstruct(good, scratch) == Status::ok);
  const auto weights = mm.weights();
  netsketch_test::check_bad_frames_change_nothing(mm, good, [&] { return mm.weights(); });
  CHECK(mm.weights() == weights);
  MmPoints<S> out = MmPoints<S>::Constant(2, 10, 9);
  // Finite but so large along the hull that the projection overflows.
  VectorXd u = mm.basis().col(0).template cast<double>();
  u /= u.cwiseAbs().maxCoeff();
  const MmPoints<S> huge =
      as_shape<S>(VectorXd(mm.mean().template cast<double>() +
                           0.99 * double(std::numeric_limits<S>::max()) * u));
  REQUIRE(netsketch::all_finite(huge));
  CHECK(mm.reconstruct(huge, out) == Status::overflow);
  CHECK(out == MmPoints<S>::Constant(2, 10, 9));
  CHECK(mm.weights() == weights);
}
