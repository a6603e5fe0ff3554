// Tests for deformation/radial_basis.hpp, run over every kernel: identity, interpolation, affine
// reproduction by the linear tail, rigid and scale equivariance, agreement with an independent
// long-double solver of the full bordered system, evaluator == direct apply, float, and errors.
#include <doctest/doctest.h>

#include <netsketch/deformation/concepts.hpp>
#include <netsketch/deformation/radial_basis.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/io/pts.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <type_traits>

#include "test_data.hpp"

namespace {

using netsketch::Status;
namespace k = netsketch::kernels;
using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;
using Real = long double;

// Each kernel with a shape suited to faces of about 500 pixels, and its formula written again
// on the distance r (not the squared distance the header uses), in long double.
struct GaussianCase {
  using Kernel = k::Gaussian;
  static constexpr double shape = 1.0 / 50;
  static Real phi(Real r) { return std::exp(-(shape * r) * (shape * r)); }
};
struct MultiquadricCase {
  using Kernel = k::Multiquadric;
  static constexpr double shape = 1.0 / 50;
  // The conditionally positive definite sign (scipy's too): with it eta smooths.
  static Real phi(Real r) { return -std::sqrt(1 + (shape * r) * (shape * r)); }
};
struct InverseMultiquadricCase {
  using Kernel = k::InverseMultiquadric;
  static constexpr double shape = 1.0 / 50;
  static Real phi(Real r) { return 1 / std::sqrt(1 + (shape * r) * (shape * r)); }
};
struct Polyharmonic3Case {
  using Kernel = k::Polyharmonic3;
  static constexpr double shape = 1.0 / 100;
  static Real phi(Real r) { return (shape * r) * (shape * r) * (shape * r); }
};
struct ThinPlateCase {
  using Kernel = k::ThinPlate;
  static constexpr double shape = 1.0 / 100;
  static Real phi(Real r) { return r > 0 ? (shape * r) * (shape * r) * std::log(shape * r) : 0; }
};

#define NETSKETCH_RBF_CASES \
  GaussianCase, MultiquadricCase, InverseMultiquadricCase, Polyharmonic3Case, ThinPlateCase

Points face(const std::string& id) {
  return netsketch::read_pts<double>(netsketch_test::require_data("london/neutral/" + id + ".pts"));
}

Points random_points(Eigen::Index m, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  return Points::NullaryExpr(2, m, [&] { return u(rng); });
}

double extent(const Points& p) {
  return (p.rowwise().maxCoeff() - p.rowwise().minCoeff()).maxCoeff();
}

template <typename Rbf>
Points warp(const Rbf& rbf, const Points& target, const Points& query) {
  using S = typename Rbf::Scalar;
  auto ws = rbf.make_workspace();
  REQUIRE(rbf.fit(target.cast<S>(), ws) == Status::ok);
  Eigen::Matrix<S, 2, Eigen::Dynamic> out(2, query.cols());
  REQUIRE(rbf.apply(ws, query.cast<S>(), out) == Status::ok);
  return out.template cast<double>();
}

// Independent reference: [K + eta I, P; P^T, 0] [w; d] = [v; 0] in the caller's units, long
// double, FullPivLU.
template <typename Case>
Points reference(const Points& source, const Points& target, double eta, const Points& query) {
  using Mat = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
  const Eigen::Index n = source.cols();
  const Mat c = source.cast<Real>();
  Mat a = Mat::Zero(n + 3, n + 3), b = Mat::Zero(n + 3, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) a(i, j) = Case::phi((c.col(i) - c.col(j)).norm());
    a(i, i) += Real(eta);
    a(i, n) = a(n, i) = 1;
    a(i, n + 1) = a(n + 1, i) = c(0, i);
    a(i, n + 2) = a(n + 2, i) = c(1, i);
    b.row(i) = target.col(i).cast<Real>().transpose();
  }
  const Mat coef = Eigen::FullPivLU<Mat>(a).solve(b);
  Points out(2, query.cols());
  for (Eigen::Index m = 0; m < query.cols(); ++m) {
    const Eigen::Matrix<Real, 2, 1> x = query.col(m).cast<Real>();
    Eigen::Matrix<Real, 2, 1> y = coef.row(n).transpose() + coef.row(n + 1).transpose() * x(0) +
                                  coef.row(n + 2).transpose() * x(1);
    for (Eigen::Index j = 0; j < n; ++j) y += coef.row(j).transpose() * Case::phi((x - c.col(j)).norm());
    out.col(m) = y.cast<double>();
  }
  return out;
}

}  // namespace

static_assert(netsketch::is_deformation_v<netsketch::RadialBasis<k::Gaussian, double>>);
static_assert(netsketch::is_deformation_v<netsketch::RadialBasis<k::Multiquadric, float, 68>>);
static_assert(netsketch::is_deformation_v<netsketch::RadialBasis<k::Polyharmonic3, double, 24, 3>>);

TEST_CASE_TEMPLATE("radial_basis: identity, interpolation and affine reproduction", Case,
                   NETSKETCH_RBF_CASES) {
  using Kernel = typename Case::Kernel;
  const Points src = face("001");
  const Points tgt = face("007");
  const Points query = random_points(200, 300, 1100, 1);
  // r^3 grows fastest away from the face: its far-field cancellation costs a digit.
  const double tol = (std::is_same<Kernel, k::Polyharmonic3>::value ? 1e-8 : 1e-9) * extent(src);
  const netsketch::RadialBasis<Kernel, double, 68> rbf(src, Kernel{Case::shape});
  CHECK(rbf.size() == 68);
  CHECK((warp(rbf, src, query) - query).cwiseAbs().maxCoeff() <= tol);
  CHECK((warp(rbf, tgt, src) - tgt).cwiseAbs().maxCoeff() <= tol);
  Eigen::Matrix2d a;
  a << 0.9, 0.4, -0.2, 1.1;
  const Eigen::Vector2d t(30, -12);
  for (double eta : {0.0, 2.0}) {
    const netsketch::RadialBasis<Kernel, double> smooth(src, Kernel{Case::shape}, eta);
    const Points out = warp(smooth, (a * src).colwise() + t, query);
    CHECK((out - ((a * query).colwise() + t)).cwiseAbs().maxCoeff() <= tol);
  }
}

TEST_CASE_TEMPLATE("radial_basis: agrees with an independent long-double solver to 1e-9", Case,
                   NETSKETCH_RBF_CASES) {
  using Kernel = typename Case::Kernel;
  const Points query = random_points(100, 300, 1100, 2);
  for (const char* pair : {"001:002", "009:011", "012:001"}) {
    const std::string p(pair);
    const Points src = face(p.substr(0, 3)), tgt = face(p.substr(4, 3));
    for (double eta : {0.0, 0.01, 3.0}) {
      CAPTURE(pair);
      CAPTURE(eta);
      const netsketch::RadialBasis<Kernel, double> rbf(src, Kernel{Case::shape}, eta);
      const Points theirs = reference<Case>(src, tgt, eta, query);
      CHECK((warp(rbf, tgt, query) - theirs).cwiseAbs().maxCoeff() <= 1e-9 * extent(theirs));
    }
  }
}

TEST_CASE_TEMPLATE("radial_basis: equivariant under rigid motion, and under scale with the shape",
                   Case, NETSKETCH_RBF_CASES) {
  using Kernel = typename Case::Kernel;
  const Points src = face("003");
  const Points tgt = face("005");
  const Points query = random_points(100, 300, 1100, 3);
  const double angle = -0.7, s = 2.5;
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  const Eigen::Vector2d t(-300, 80);
  auto move = [&](const Points& p, double scale) { return Points((scale * r * p).colwise() + t); };
  for (double eta : {0.0, 1.0}) {
    const netsketch::RadialBasis<Kernel, double> rbf(src, Kernel{Case::shape}, eta);
    const Points expected = move(warp(rbf, tgt, query), 1);
    const netsketch::RadialBasis<Kernel, double> rigid(move(src, 1), Kernel{Case::shape}, eta);
    CHECK((warp(rigid, move(tgt, 1), move(query, 1)) - expected).cwiseAbs().maxCoeff() <=
          1e-8 * extent(src));
  }
  // Scaling by s with the shape divided by s is the same warp at eta = 0.
  const netsketch::RadialBasis<Kernel, double> rbf(src, Kernel{Case::shape});
  const netsketch::RadialBasis<Kernel, double> scaled(move(src, s), Kernel{Case::shape / s});
  CHECK((warp(scaled, move(tgt, s), move(query, s)) - move(warp(rbf, tgt, query), s))
            .cwiseAbs()
            .maxCoeff() <= 1e-8 * s * extent(src));
}

TEST_CASE_TEMPLATE("radial_basis: evaluator equals direct apply, double and float", Case,
                   NETSKETCH_RBF_CASES) {
  using Kernel = typename Case::Kernel;
  const Points src = face("008");
  const Points tgt = face("009");
  const Points query = random_points(77, 300, 1100, 4);
  const netsketch::RadialBasis<Kernel, double, 68> rbf(src, Kernel{Case::shape}, 0.5);
  const auto ev = rbf.make_evaluator(query);
  Points fast(2, 77);
  REQUIRE(ev.apply(tgt, fast) == Status::ok);
  CHECK((fast - warp(rbf, tgt, query)).cwiseAbs().maxCoeff() <= 1e-9 * extent(src));

  const netsketch::RadialBasis<Kernel, float> rbff(src.cast<float>(), Kernel{Case::shape}, 0.5);
  const auto evf = rbff.make_evaluator(query.cast<float>());
  Eigen::Matrix<float, 2, Eigen::Dynamic> fastf(2, 77);
  REQUIRE(evf.apply(tgt.cast<float>(), fastf) == Status::ok);
  CHECK((fastf.cast<double>() - fast).cwiseAbs().maxCoeff() <= 1e-4 * extent(src));
  CHECK((warp(rbff, tgt, query) - fast).cwiseAbs().maxCoeff() <= 1e-3 * extent(src));
}

TEST_CASE("radial_basis: Dim = 3 with a fixed count interpolates") {
  using P3 = Eigen::Matrix<double, 3, 24>;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const P3 src = P3::NullaryExpr([&] { return u(rng); });
  const P3 tgt = src + 0.1 * P3::NullaryExpr([&] { return u(rng); });
  const netsketch::RadialBasis<k::Polyharmonic3, double, 24, 3> rbf(src);
  auto ws = rbf.make_workspace();
  REQUIRE(rbf.fit(tgt, ws) == Status::ok);
  P3 out;
  REQUIRE(rbf.apply(ws, src, out) == Status::ok);
  CHECK((out - tgt).cwiseAbs().maxCoeff() <= 1e-10);
}

TEST_CASE("radial_basis: bad shape parameters and singular systems are rejected") {
  const Points src = face("001");
  for (double shape : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    CHECK(netsketch::RadialBasis<k::Gaussian, double>::validate(src, k::Gaussian{shape}) ==
          Status::invalid_parameter);
    CHECK_THROWS_WITH_AS((netsketch::RadialBasis<k::Gaussian, double>(src, k::Gaussian{shape})),
                         doctest::Contains("kernel gaussian: shape: expected a finite value > 0"),
                         netsketch::invalid_argument);
  }
  CHECK(netsketch::RadialBasis<k::Multiquadric, double>::validate(src, {1.0 / 50}, -2) ==
        Status::invalid_parameter);
  // A Gaussian about as wide as the face is numerically flat at eta = 0: the set-up says so.
  CHECK(netsketch::RadialBasis<k::Gaussian, double>::validate(src, k::Gaussian{1.0 / 400}) ==
        Status::ok);
  CHECK_THROWS_WITH_AS((netsketch::RadialBasis<k::Gaussian, double>(src, k::Gaussian{1.0 / 400})),
                       doctest::Contains("gaussian system is numerically singular"),
                       netsketch::invalid_argument);
  // ... and regularisation makes it well posed again.
  CHECK_NOTHROW((netsketch::RadialBasis<k::Gaussian, double>(src, k::Gaussian{1.0 / 400}, 1.0)));
}

// Regressions from an adversarial review: each failed before its fix.
TEST_CASE("radial_basis: review regressions") {
  const Eigen::Matrix2Xd src = netsketch::read_pts(netsketch_test::require_data("london/neutral/002.pts"));
  const Eigen::Matrix2Xd tgt = netsketch::read_pts(netsketch_test::require_data("london/neutral/003.pts"));
  SUBCASE("eta smooths every kernel: residual at the sources up, bending energy down") {
    auto check = [&](auto kernel) {
      using K = decltype(kernel);
      double last_residual = -1, last_energy = std::numeric_limits<double>::infinity();
      for (const double eta : {0.0, 0.001, 0.01, 0.1, 1.0, 10.0}) {
        netsketch::RadialBasis<K, double> rbf(src, kernel, eta);
        auto ws = rbf.make_workspace();
        REQUIRE(rbf.fit(tgt, ws) == netsketch::Status::ok);
        Eigen::Matrix2Xd out(2, src.cols());
        REQUIRE(rbf.apply(ws, src, out) == netsketch::Status::ok);
        const double residual = (out - tgt).norm(), energy = rbf.bending_energy(ws);
        CAPTURE(K::name);
        CAPTURE(eta);
        CHECK(residual >= last_residual - 1e-9);
        CHECK(energy <= last_energy * (1 + 1e-9) + 1e-12);
        CHECK(energy >= -1e-9);
        CHECK(residual <= 0.5 * (src - tgt).norm() + 1e-9);  // smoothing, not blowing up
        last_residual = residual;
        last_energy = energy;
      }
    };
    check(k::Multiquadric{1.0 / 50});
    check(k::InverseMultiquadric{1.0 / 50});
    check(k::Gaussian{1.0 / 50});
    check(k::Polyharmonic3{1.0});
    check(k::ThinPlate{1.0});
  }
  SUBCASE("float direct apply keeps the far field affine") {
    netsketch::ThinPlateSpline<double> exact(src);
    netsketch::ThinPlateSpline<float> single(src.cast<float>());
    auto we = exact.make_workspace();
    auto ws = single.make_workspace();
    REQUIRE(exact.fit(tgt, we) == netsketch::Status::ok);
    REQUIRE(single.fit(tgt.cast<float>(), ws) == netsketch::Status::ok);
    for (const double r : {1e3, 1e4, 1e5}) {
      Eigen::Matrix2Xd q(2, 1);
      q << r, r;
      Eigen::Matrix2Xd oe(2, 1);
      Eigen::Matrix2Xf of(2, 1);
      REQUIRE(exact.apply(we, q, oe) == netsketch::Status::ok);
      REQUIRE(single.apply(ws, q.cast<float>(), of) == netsketch::Status::ok);
      CAPTURE(r);
      CHECK((of.cast<double>() - oe).cwiseAbs().maxCoeff() <= 1e-6 * r + 1e-2);
    }
  }
  SUBCASE("an evaluator over more than 256 sources refuses an output aliasing its target") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 300);
    const Eigen::Matrix2Xd many = Eigen::Matrix2Xd::NullaryExpr(2, 300, [&] { return u(rng); });
    netsketch::ThinPlateSpline<double> tps(many, 1.0);
    const auto ev = tps.make_evaluator(many);
    Eigen::Matrix2Xd t2 = many.array() + 1.0, out(2, 300);
    REQUIRE(ev.apply(t2, out) == netsketch::Status::ok);
    const Eigen::Matrix2Xd before = t2;
    CHECK(ev.apply(t2, t2) == netsketch::Status::invalid_parameter);
    CHECK(t2 == before);
  }
  SUBCASE("overflow in fit is reported and the workspace stays as it was") {
    netsketch::ThinPlateSpline<float> single(src.cast<float>());
    auto ws = single.make_workspace();
    REQUIRE(single.fit(tgt.cast<float>(), ws) == netsketch::Status::ok);
    const auto kept = ws.coefficients;
    Eigen::Matrix2Xd huge = tgt;
    huge(0, 5) = 1e39;  // finite as double, infinite as float
    CHECK(single.fit(huge, ws) == netsketch::Status::overflow);
    CHECK(ws.coefficients == kept);
  }
  SUBCASE("sources 1e-5 px apart are merged, not rejected as singular") {
    Eigen::Matrix2Xd near = src;
    near.col(1) = near.col(0) + Eigen::Vector2d(1e-5, 0);
    netsketch::ThinPlateSpline<double> tps(near);
    CHECK(tps.centre_count() == near.cols() - 1);
  }
}
