// Tests for model/active_shape_model.hpp: the modes against an SVD of the centred examples in
// long double (both eigenproblem paths: Gram for K < d, covariance otherwise), the variance rule
// (kept >= variance_kept, one mode fewer is below), the mean reproduced exactly, the plain PCA
// projection without clamping, the clamping box, the real London smiles (with the morphable
// model for comparison), outputs into Maps and blocks, and every invalid input.
#include <doctest/doctest.h>

#include <netsketch/model/active_shape_model.hpp>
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
using netsketch::ActiveShapeModel;
using netsketch::Status;
using netsketch_test::as_shape;
using netsketch_test::face_like;
using netsketch_test::flat_ld;
using netsketch_test::message_of;
using LDMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LDVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
using Settings = netsketch::ActiveShapeModelSettings;

template <typename S>
using AsmPoints = Eigen::Matrix<S, 2, Eigen::Dynamic>;

constexpr double no_clamp = std::numeric_limits<double>::infinity();

template <typename S>
double asm_pixel_tol() {
  return std::is_same<S, float>::value ? 2e-3 : 1e-9;
}

// The PCA of the examples by another route: a JacobiSVD of the centred examples in long double.
struct PcaOracle {
  LDVector mean, variances;  // all min(d, K) of them, decreasing
  LDMatrix modes;
  explicit PcaOracle(const MatrixXd& E) {
    const LDMatrix El = E.cast<long double>();
    mean = El.rowwise().mean();
    const LDMatrix Ec = El.colwise() - mean;
    Eigen::JacobiSVD<LDMatrix> svd(Ec, Eigen::ComputeThinU);
    const long double denominator = E.cols() > 1 ? E.cols() - 1 : 1;
    variances = svd.singularValues().array().square() / denominator;
    modes = svd.matrixU();
  }
};

// Examples with a clear spectrum: detail along `dims` orthonormal directions whose spread falls
// geometrically from 20 px by `decay` (default: to 0.02 px at the last, so every direction is
// far above rounding).
MatrixXd spectral_examples(std::mt19937& rng, Index d, Index k, Index dims, double decay = 0) {
  if (decay == 0) decay = std::pow(1e-3, 1.0 / double(dims));
  std::normal_distribution<double> n01;
  const MatrixXd E = face_like(rng, d, 1, 0.0).replicate(1, k);
  const Eigen::HouseholderQR<MatrixXd> qr(MatrixXd::NullaryExpr(d, dims, [&] { return n01(rng); }));
  const MatrixXd Q = qr.householderQ() * MatrixXd::Identity(d, dims);
  MatrixXd coefficients(dims, k);
  for (Index i = 0; i < dims; ++i)
    for (Index j = 0; j < k; ++j) coefficients(i, j) = 20.0 * std::pow(decay, double(i)) * n01(rng);
  return E + Q * coefficients;
}

}  // namespace

TEST_CASE_TEMPLATE("model/active_shape_model: modes are orthonormal, sorted, and those of an SVD "
                   "in long double", S, float, double) {
  std::mt19937 rng(1);
  const double tol = std::is_same<S, float>::value ? 2e-5 : 1e-11;
  struct Case {
    Index d, k, dims;
  };
  // K < d (Gram path), K > d and K == d (covariance path), and rank-deficient data in both.
  for (const Case c : {Case{40, 12, 40}, Case{136, 82, 136}, Case{10, 30, 10}, Case{20, 20, 20},
                       Case{40, 12, 5}, Case{10, 30, 4}}) {
    CAPTURE(c.d);
    CAPTURE(c.k);
    CAPTURE(c.dims);
    MatrixXd E = spectral_examples(rng, c.d, c.k, c.dims);
    E.col(c.k - 1) = E.col(0);  // a duplicate
    const ActiveShapeModel<S> model(E, Settings{1.0, 3.0});
    const PcaOracle oracle(E);
    const Index k = model.mode_count();
    const Index rank = std::min(std::min(c.d, c.k - 2), c.dims);  // K - 1 distinct examples
    CHECK(k == rank);
    const LDMatrix phi = model.modes().template cast<long double>();
    CHECK(double((phi.transpose() * phi - LDMatrix::Identity(k, k)).cwiseAbs().maxCoeff()) <= tol);
    const LDVector lambda = model.variances().template cast<long double>();
    for (Index j = 0; j + 1 < k; ++j) CHECK(lambda(j) >= lambda(j + 1));
    const long double top = oracle.variances(0);
    CHECK(double((lambda - oracle.variances.head(k)).cwiseAbs().maxCoeff() / top) <= tol);
    // Same directions (up to sign) wherever the sample spectrum separates them: a mode is
    // determined to about epsilon * lambda_max / gap.
    for (Index j = 0; j < k; ++j) {
      long double gap = top;
      if (j > 0) gap = std::min(gap, oracle.variances(j - 1) - oracle.variances(j));
      if (j + 1 < oracle.variances.size())
        gap = std::min(gap, oracle.variances(j) - oracle.variances(j + 1));
      if (gap < 1e-3L * top) continue;
      CHECK(std::abs(double(std::abs(phi.col(j).dot(oracle.modes.col(j))) - 1)) <= 100 * tol);
    }
    CHECK(double(model.total_variance()) ==
          doctest::Approx(double(oracle.variances.sum())).epsilon(tol));
    CHECK(double((model.mean().template cast<long double>() - oracle.mean).cwiseAbs().maxCoeff()) <=
          asm_pixel_tol<S>());
  }
}

TEST_CASE_TEMPLATE("model/active_shape_model: modes stay orthonormal when the spectrum falls "
                   "below rounding", S, float, double) {
  // Spreads 20 * 0.7^i: the variances fall by 1e-21 across 68 directions, so the trailing modes
  // of the Gram path (K < d) come from eigenvalues at rounding level. Those are dropped, and the
  // smallest kept ones are only approximately orthogonal as Ec v / sigma: the model
  // re-orthonormalises them.
  std::mt19937 rng(9);
  const double tol = std::is_same<S, float>::value ? 2e-5 : 1e-11;
  for (const Index d : {Index(136), Index(40)}) {
    const MatrixXd E = spectral_examples(rng, d, 82, 68, 0.7);
    const ActiveShapeModel<S> model(E, Settings{1.0, 3.0});
    const Index k = model.mode_count();
    CAPTURE(d);
    CAPTURE(k);
    CHECK(k < 68);
    CHECK(k > 20);
    const LDMatrix phi = model.modes().template cast<long double>();
    CHECK(double((phi.transpose() * phi - LDMatrix::Identity(k, k)).cwiseAbs().maxCoeff()) <= tol);
    const VectorXd lambda = model.variances().template cast<double>();
    CHECK(lambda.minCoeff() > 0);
  }
}

TEST_CASE_TEMPLATE("model/active_shape_model: keeps the fewest modes that reach variance_kept", S,
                   float, double) {
  std::mt19937 rng(2);
  for (const double kept : {0.3, 0.5, 0.8, 0.9, 0.95, 0.99, 0.999}) {
    for (const Index d : {Index(16), Index(60)}) {
      const MatrixXd E = spectral_examples(rng, d, 30, 12);
      const ActiveShapeModel<S> model(E, Settings{kept, 3.0});
      const VectorXd lambda = model.variances().template cast<double>();
      const double total = double(PcaOracle(E).variances.sum());
      CAPTURE(kept);
      CAPTURE(d);
      REQUIRE(model.mode_count() >= 1);
      CHECK(lambda.sum() / total >= kept);
      CHECK((lambda.sum() - lambda(lambda.size() - 1)) / total < kept);
    }
  }
}

TEST_CASE_TEMPLATE("model/active_shape_model: the mean face is reproduced exactly", S, float,
                   double) {
  std::mt19937 rng(3);
  const MatrixXd E = spectral_examples(rng, 40, 15, 10);
  ActiveShapeModel<S> model(E);
  const AsmPoints<S> mean = as_shape<S>(model.mean());
  AsmPoints<S> out(2, 20);
  REQUIRE(model.reconstruct(mean, out) == Status::ok);
  CHECK(out == mean);
  CHECK(model.coefficients() == Eigen::Matrix<S, Eigen::Dynamic, 1>::Zero(model.mode_count()));
}

TEST_CASE_TEMPLATE("model/active_shape_model: without clamping a face gets its PCA projection", S,
                   float, double) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n01;
  for (const Index d : {Index(16), Index(60)}) {  // both eigenproblem paths
    const MatrixXd E = spectral_examples(rng, d, 30, 12);
    const PcaOracle oracle(E);
    const ActiveShapeModel<S> probe(E);
    const Index k = probe.mode_count();
    ActiveShapeModel<S> model(E, Settings{0.95, no_clamp});
    REQUIRE(model.mode_count() == k);
    const LDMatrix P = oracle.modes.leftCols(k);
    for (Index j = 0; j < 30; ++j) {
      const double noise = j % 2 ? 3.0 : 0.0;  // training faces, and faces off the model
      const VectorXd s = E.col(j) + VectorXd::NullaryExpr(d, [&] { return noise * n01(rng); });
      const AsmPoints<S> frame = as_shape<S>(s);
      AsmPoints<S> out(2, d / 2);
      REQUIRE(model.reconstruct(frame, out) == Status::ok);
      const LDVector r = flat_ld(frame) - oracle.mean;
      const LDVector projection = oracle.mean + P * (P.transpose() * r);
      CHECK(double((flat_ld(out) - projection).cwiseAbs().maxCoeff()) <= 10 * asm_pixel_tol<S>());
      CHECK(model.clamped_count() == 0);
    }
    // Keeping every mode, a training face is reproduced exactly.
    ActiveShapeModel<S> all(E, Settings{1.0, no_clamp});
    for (Index j = 0; j < 30; ++j) {
      const AsmPoints<S> frame = as_shape<S>(VectorXd(E.col(j)));
      AsmPoints<S> out(2, d / 2);
      REQUIRE(all.reconstruct(frame, out) == Status::ok);
      CHECK(double((flat_ld(out) - flat_ld(frame)).cwiseAbs().maxCoeff()) <= 10 * asm_pixel_tol<S>());
    }
  }
}

TEST_CASE_TEMPLATE("model/active_shape_model: coefficients are clamped to the box, a far outlier "
                   "lands on it", S, float, double) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n01;
  const MatrixXd E = spectral_examples(rng, 40, 25, 8, 0.8);
  ActiveShapeModel<S> model(E);
  const Index k = model.mode_count();
  REQUIRE(k >= 3);
  const VectorXd sd = model.variances().template cast<double>().cwiseSqrt();
  const MatrixXd phi = model.modes().template cast<double>();
  const VectorXd mu = model.mean().template cast<double>();
  const double tol = std::is_same<S, float>::value ? 1e-4 : 1e-12;

  // 100 sd along mode 0 and -40 sd along mode 2: lands on the box's corner (3, 0, -3) sd.
  const VectorXd far = mu + 100 * sd(0) * phi.col(0) - 40 * sd(2) * phi.col(2);
  AsmPoints<S> out(2, 20);
  REQUIRE(model.reconstruct(as_shape<S>(far), out) == Status::ok);
  CHECK(model.clamped_count() == 2);
  const VectorXd b = model.coefficients().template cast<double>();
  CHECK(b(0) == doctest::Approx(3 * sd(0)).epsilon(tol));
  CHECK(b(2) == doctest::Approx(-3 * sd(2)).epsilon(tol));
  CHECK(std::abs(b(1)) <= 1e-3 * sd(0));
  CHECK(double((flat_ld(out) - (mu + phi * b).cast<long double>()).cwiseAbs().maxCoeff()) <=
        10 * asm_pixel_tol<S>());

  // Every coefficient of any input stays in the box, and out is the mean plus the modes.
  int clamped = 0;
  for (int rep = 0; rep < 50; ++rep) {
    const VectorXd s = mu + VectorXd::NullaryExpr(40, [&] { return 40 * n01(rng); });
    REQUIRE(model.reconstruct(as_shape<S>(s), out) == Status::ok);
    const VectorXd c = model.coefficients().template cast<double>();
    for (Index j = 0; j < k; ++j) CHECK(std::abs(c(j)) <= 3 * sd(j) * (1 + tol));
    clamped += int(model.clamped_count());
    CHECK(double((flat_ld(out) - (mu + phi * c).cast<long double>()).cwiseAbs().maxCoeff()) <=
          10 * asm_pixel_tol<S>());
  }
  CHECK(clamped > 0);  // the inputs really left the box
  // A smaller box clamps harder.
  ActiveShapeModel<S> tight(E, Settings{0.95, 0.5});
  REQUIRE(tight.reconstruct(as_shape<S>(far), out) == Status::ok);
  CHECK(double(tight.coefficients()(0)) == doctest::Approx(0.5 * sd(0)).epsilon(tol));
}

TEST_CASE("model/active_shape_model: one example, or identical examples, keep no mode") {
  ActiveShapeModel<double> one(MatrixXd::Constant(6, 1, 4.0));
  CHECK(one.mode_count() == 0);
  CHECK(one.total_variance() == 0);
  AsmPoints<double> out(2, 3);
  REQUIRE(one.reconstruct(AsmPoints<double>::Constant(2, 3, 100.0), out) == Status::ok);
  CHECK(out == AsmPoints<double>::Constant(2, 3, 4.0));
  ActiveShapeModel<float> same(MatrixXd::Constant(6, 5, 7.0), Settings{1.0, 3.0});
  CHECK(same.mode_count() == 0);
  AsmPoints<float> outf(2, 3);
  REQUIRE(same.reconstruct(AsmPoints<float>::Constant(2, 3, -3.0f), outf) == Status::ok);
  CHECK(outf == AsmPoints<float>::Constant(2, 3, 7.0f));
}

TEST_CASE("model/active_shape_model: real London smiles") {
  const auto& smiles = netsketch_test::london_smiles();
  REQUIRE(smiles.size() == 82);

  SUBCASE("the 82 smiles keep 7 modes of 136 dimensions for 95% of the variance") {
    const ActiveShapeModel<double> model(smiles);
    const ActiveShapeModel<float> single(smiles);
    const VectorXd lambda = model.variances();
    CAPTURE(lambda.transpose());
    CHECK(model.mode_count() == 7);  // measured: 95.3% kept; 6 modes keep 93.8%
    CHECK(single.mode_count() == 7);
    CHECK(lambda.sum() / model.total_variance() >= 0.95);
    CHECK((lambda.sum() - lambda(6)) / model.total_variance() < 0.95);
    // The first mode carries two thirds of the variance (measured 7151 of 10678 px^2).
    CHECK(lambda(0) / model.total_variance() == doctest::Approx(0.67).epsilon(0.02));
    // Per component (covariance path, d <= 40): measured 2 modes (eyes, nose), 3 (brows, mouth)
    // and 4 (contour).
    for (const auto& component : netsketch::ibug68().components) {
      const ActiveShapeModel<double> part(smiles.select_points(component.points));
      CAPTURE(component.name);
      CHECK(part.mode_count() >= 2);
      CHECK(part.mode_count() <= 4);
      const VectorXd l = part.variances();
      CHECK(l.sum() / part.total_variance() >= 0.95);
      CHECK((l.sum() - l(l.size() - 1)) / part.total_variance() < 0.95);
    }
  }

  SUBCASE("held-out smiles: the ASM barely moves with noise where the morphable model rises") {
    // Fig. 5's comparison with the paper's baselines, leave one identity out. Measured means over
    // the 82 identities: ASM 10.39 px^2 at variance 0 and 11.98 at 16 (7 modes keep 16 * 7 / 68
    // = 1.65 of the noise); MM 0.095 and 18.79 (its 80-dimensional hull keeps 16 * 80 / 68).
    std::mt19937 rng(6);
    double asm0 = 0, asm16 = 0, mm0 = 0, mm16 = 0;
    int mm_better_clean = 0;
    for (const std::string& id : netsketch_test::london_ids()) {
      const auto training = smiles.without_identity(id);
      ActiveShapeModel<double> model(training);
      netsketch::MorphableModel<double> mm(training);
      const AsmPoints<double> truth = smiles.of_identity(id).expression(0);
      AsmPoints<double> noisy = truth, a(2, 68), m(2, 68);
      REQUIRE(model.reconstruct(truth, a) == Status::ok);
      REQUIRE(mm.reconstruct(truth, m) == Status::ok);
      const double ea = netsketch::mean_squared_error(a, truth);
      const double em = netsketch::mean_squared_error(m, truth);
      asm0 += ea;
      mm0 += em;
      mm_better_clean += em < ea;
      netsketch::add_gaussian_noise(noisy, 16.0, rng);
      REQUIRE(model.reconstruct(noisy, a) == Status::ok);
      REQUIRE(mm.reconstruct(noisy, m) == Status::ok);
      asm16 += netsketch::mean_squared_error(a, truth);
      mm16 += netsketch::mean_squared_error(m, truth);
    }
    asm0 /= 82, asm16 /= 82, mm0 /= 82, mm16 /= 82;
    CAPTURE(asm0);
    CAPTURE(asm16);
    CAPTURE(mm0);
    CAPTURE(mm16);
    CHECK(mm_better_clean == 82);  // without noise the 80-dimensional hull fits far better
    CHECK(asm16 < mm16);           // with noise the 7 modes win
    CHECK(asm16 - asm0 < 3.0);     // and barely feel it (16 * 7 / 68 = 1.65 expected)
    CHECK(asm16 - asm0 > 0.0);
    CHECK(asm0 > 5.0);             // the price: 7 modes cannot follow an unseen smile closely
    CHECK(asm0 < 0.5 * 2 * 16);    // still well below the noisy input's 32
  }
}

TEST_CASE_TEMPLATE("model/active_shape_model: outputs into Maps and blocks, and in place", S, float,
                   double) {
  std::mt19937 rng(7);
  const MatrixXd E = spectral_examples(rng, 20, 12, 6);
  ActiveShapeModel<S> model(E);
  netsketch_test::check_output_forms(model, as_shape<S>(VectorXd(E.col(2) + VectorXd::Constant(20, 1.5))));
}

TEST_CASE("model/active_shape_model: invalid examples and settings are rejected, naming them") {
  const MatrixXd E = MatrixXd::Random(8, 5);
  CHECK(message_of([] { ActiveShapeModel<double> m{netsketch::ExampleSet<double>{}}; },
                   Status::degenerate_input) == "examples: expected at least 1 example pair, got 0");
  CHECK(message_of([] { ActiveShapeModel<double> m(MatrixXd::Zero(5, 3)); }, Status::size_mismatch) ==
        "examples: expected an even number >= 2 of rows (x and y of each landmark), got 5");
  CHECK(message_of([] { ActiveShapeModel<float> m(MatrixXd::Zero(8, 0)); },
                   Status::degenerate_input) == "examples: expected at least 1 example (column), got 0");
  MatrixXd bad = E;
  bad(3, 4) = -std::numeric_limits<double>::infinity();
  CHECK(message_of([&] { ActiveShapeModel<double> m(bad); }, Status::non_finite_input) ==
        "examples: example 4, landmark 1 is not finite");
  CHECK(message_of([&] { ActiveShapeModel<double> m(E, Settings{0.0, 3.0}); },
                   Status::invalid_parameter) ==
        "settings.variance_kept: expected a value in (0, 1], got 0.000000");
  CHECK(message_of([&] { ActiveShapeModel<double> m(E, Settings{1.5, 3.0}); },
                   Status::invalid_parameter) ==
        "settings.variance_kept: expected a value in (0, 1], got 1.500000");
  CHECK(message_of([&] { ActiveShapeModel<double> m(E, Settings{std::nan(""), 3.0}); },
                   Status::invalid_parameter)
            .find("settings.variance_kept: expected a value in (0, 1], got ") == 0);
  CHECK(message_of([&] { ActiveShapeModel<double> m(E, Settings{0.95, 0.0}); },
                   Status::invalid_parameter) == "settings.clamp: expected a value > 0, got 0.000000");
  CHECK(message_of([&] { ActiveShapeModel<float> m(E, Settings{0.95, -2.0}); },
                   Status::invalid_parameter) == "settings.clamp: expected a value > 0, got -2.000000");
  CHECK(message_of([&] { ActiveShapeModel<double> m(E, Settings{0.95, std::nan("")}); },
                   Status::invalid_parameter)
            .find("settings.clamp: expected a value > 0, got ") == 0);
  // Settings are checked first, also for an ExampleSet.
  CHECK(message_of([&] { ActiveShapeModel<double> m(netsketch_test::london_smiles(), Settings{2, 3}); },
                   Status::invalid_parameter)
            .find("settings.variance_kept") == 0);
  // The validator agrees with the constructor.
  CHECK(ActiveShapeModel<double>::validate(E) == Status::ok);
  CHECK(ActiveShapeModel<double>::validate(E, Settings{0.95, no_clamp}) == Status::ok);
  CHECK(ActiveShapeModel<double>::validate(E, Settings{0.0, 3.0}) == Status::invalid_parameter);
  CHECK(ActiveShapeModel<double>::validate(E, Settings{0.95, -1}) == Status::invalid_parameter);
  CHECK(ActiveShapeModel<double>::validate(bad) == Status::non_finite_input);
  CHECK(ActiveShapeModel<double>::validate(MatrixXd::Zero(5, 3)) == Status::size_mismatch);
  CHECK(ActiveShapeModel<double>::validate(MatrixXd::Zero(8, 0)) == Status::degenerate_input);
}

TEST_CASE_TEMPLATE("model/active_shape_model: per-frame errors leave out and the coefficients "
                   "untouched", S, float, double) {
  ActiveShapeModel<S> empty;
  netsketch_test::check_not_initialized(empty, AsmPoints<S>(AsmPoints<S>::Zero(2, 10)));

  std::mt19937 rng(8);
  const MatrixXd E = spectral_examples(rng, 20, 12, 6);
  ActiveShapeModel<S> model(E, Settings{0.95, no_clamp});
  AsmPoints<S> scratch(2, 10);
  const AsmPoints<S> good = as_shape<S>(VectorXd(E.col(1)));
  REQUIRE(model.reconstruct(good, scratch) == Status::ok);
  const auto coefficients = model.coefficients();
  netsketch_test::check_bad_frames_change_nothing(model, good, [&] { return model.coefficients(); });
  CHECK(model.coefficients() == coefficients);
  AsmPoints<S> out = AsmPoints<S>::Constant(2, 10, 9);
  // Unclamped, finite input so large along mode 0 that the projection overflows.
  VectorXd u = model.modes().col(0).template cast<double>();
  u /= u.cwiseAbs().maxCoeff();
  const AsmPoints<S> huge = as_shape<S>(VectorXd(model.mean().template cast<double>() +
                                                 0.99 * double(std::numeric_limits<S>::max()) * u));
  REQUIRE(netsketch::all_finite(huge));
  CHECK(model.reconstruct(huge, out) == Status::overflow);
  CHECK(out == AsmPoints<S>::Constant(2, 10, 9));
  CHECK(model.coefficients() == coefficients);
}

TEST_CASE_TEMPLATE("model/active_shape_model: identical real faces keep no mode", S, float,
                   double) {
  // A real face at ~150 px, five times: the centred examples are rounding (~1e-14), not 0, and
  // the rule relative to lambda_max alone kept that noise as a mode (mode_count() == 1, variance
  // ~1e-28), against the documented "rounding noise is never kept". The morphable model already
  // scaled its threshold by the mean.
  const auto& smiles = netsketch_test::london_smiles();
  for (const Index i : {Index(0), Index(7), Index(40)}) {
    const MatrixXd E = netsketch::as_flat(smiles.expression(i)).replicate(1, 5);
    ActiveShapeModel<S> model(E, Settings{1.0, 3.0});
    CAPTURE(i);
    CHECK(model.mode_count() == 0);
    AsmPoints<S> out(2, 68);
    REQUIRE(model.reconstruct(smiles.expression(i + 1).template cast<S>(), out) == Status::ok);
    CHECK((out.template cast<double>() - smiles.expression(i)).cwiseAbs().maxCoeff() <= asm_pixel_tol<S>());
  }
  // A real, tiny variance (0.01 px on one coordinate of one example) is still a mode.
  MatrixXd E = netsketch::as_flat(smiles.expression(0)).replicate(1, 5);
  E(10, 2) += 0.01;
  CHECK(ActiveShapeModel<double>(E, Settings{1.0, 3.0}).mode_count() == 1);
}
