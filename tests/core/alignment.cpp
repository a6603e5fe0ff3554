// Tests for core/alignment.hpp: group properties of Similarity (float/double, 2D/3D), Procrustes
// against known transforms, against Eigen::umeyama and against its own perturbations, the exact
// two-point estimate, the canonical frame and normalize_pair on real London faces, and every
// degenerate or invalid input with its Status and message.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/io/pts.hpp>
#include <random>
#include <string>

#include "test_data.hpp"

namespace {

using Eigen::Dynamic;
using Eigen::Index;
using netsketch::Similarity;
using netsketch::Status;

constexpr double pi = 3.14159265358979323846;

// Tolerances in units of the data: pixel-sized coordinates (hundreds) carry about 1e-4 px of
// float rounding through a transform, 1e-11 px of double rounding.
template <typename T>
double tol() {
  return std::is_same_v<T, float> ? 2e-3 : 1e-8;
}

template <typename T, int Dim = 2>
Similarity<T, Dim> random_similarity(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const T s = static_cast<T>(std::exp(0.7 * u(rng)));  // 0.5 .. 2
  Eigen::Matrix<T, Dim, 1> t;
  for (int i = 0; i < Dim; ++i) t(i) = static_cast<T>(300.0 * u(rng));
  if constexpr (Dim == 2) {
    return Similarity<T, 2>(s, static_cast<T>(pi * u(rng)), t);
  } else {
    Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
    q.normalize();
    return Similarity<T, 3>(s, q.toRotationMatrix().cast<T>(), t);
  }
}

// A face-sized random point cloud: N points in a 400 px box around (600, 700).
template <typename T, int N = Dynamic, int Dim = 2>
netsketch::Shape<T, N, Dim> random_points(std::mt19937& rng, Index n = 68) {
  std::uniform_real_distribution<double> u(-200.0, 200.0);
  netsketch::Shape<T, N, Dim> p(Dim, n);
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < Dim; ++i) p(i, j) = static_cast<T>((i == 0 ? 600.0 : 700.0) + u(rng));
  return p;
}

template <typename A, typename B>
double max_abs_diff(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a.template cast<double>() - b.template cast<double>()).cwiseAbs().maxCoeff();
}

// The residual the least-squares estimate minimises, in double whatever the Scalar.
template <typename T, int Dim, typename S, typename D>
double residual(const Similarity<T, Dim>& x, const Eigen::MatrixBase<S>& source,
                const Eigen::MatrixBase<D>& target) {
  const Eigen::Matrix<double, Dim, Dim> sr = x.scale() * x.rotation().template cast<double>();
  const Eigen::Matrix<double, Dim, Dynamic> mapped =
      (sr * source.template cast<double>()).colwise() + x.translation().template cast<double>();
  return (mapped - target.template cast<double>()).squaredNorm();
}

using netsketch_test::message_of;

template <typename T, int N>
struct Sized {
  using Scalar = T;
  static constexpr int n = N;
};
// Aliases: a comma inside a template argument would split TEST_CASE_TEMPLATE's type list.
using Float68 = Sized<float, 68>;
using FloatDyn = Sized<float, Dynamic>;
using Double68 = Sized<double, 68>;
using DoubleDyn = Sized<double, Dynamic>;

Eigen::Matrix2Xd read_face(const char* relative) {
  return netsketch::read_pts(netsketch_test::require_data(relative));
}

}  // namespace

TYPE_TO_STRING(Float68);
TYPE_TO_STRING(FloatDyn);
TYPE_TO_STRING(Double68);
TYPE_TO_STRING(DoubleDyn);

// ---------------------------------------------------------------------------------------------
// Similarity

TEST_CASE_TEMPLATE("alignment: similarity inverse and composition round trips", T, float, double) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const auto a = random_similarity<T>(rng);
    for (const auto& id : {a.inverse() * a, a * a.inverse()}) {
      CHECK(std::abs(double(id.scale()) - 1.0) < 1e-5);
      CHECK(max_abs_diff(id.rotation(), Eigen::Matrix2d::Identity()) < 1e-5);
      CHECK(id.translation().template cast<double>().norm() < 300 * tol<T>());
    }
    // Apply, then apply the inverse: the points come back.
    const auto p = random_points<T>(rng);
    netsketch::Shape<T> q(2, p.cols()), back(2, p.cols());
    REQUIRE(a.apply(p, q) == Status::ok);
    REQUIRE(a.inverse().apply(q, back) == Status::ok);
    CHECK(max_abs_diff(back, p) < tol<T>());
    // The homogeneous matrices agree with the group operations.
    CHECK(max_abs_diff(a.inverse().matrix(), a.matrix().inverse()) < tol<T>());
  }
}

TEST_CASE_TEMPLATE("alignment: composition a * b applies b first", T, float, double) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const auto a = random_similarity<T>(rng);
    const auto b = random_similarity<T>(rng);
    const auto p = random_points<T>(rng);
    netsketch::Shape<T> bp(2, 68), abp(2, 68), ab(2, 68), ap(2, 68), bap(2, 68);
    REQUIRE(b.apply(p, bp) == Status::ok);
    REQUIRE(a.apply(bp, abp) == Status::ok);
    REQUIRE((a * b).apply(p, ab) == Status::ok);
    const double scale = 1.0 + abp.template cast<double>().cwiseAbs().maxCoeff();
    CHECK(max_abs_diff(ab, abp) < tol<T>() * scale);
    CHECK(max_abs_diff((a * b).matrix(), a.matrix() * b.matrix()) < tol<T>() * scale);
    // ... and not a first: random similarities do not commute (translations differ).
    REQUIRE(a.apply(p, ap) == Status::ok);
    REQUIRE(b.apply(ap, bap) == Status::ok);
    CHECK(max_abs_diff(ab, bap) > 1.0);
  }
}

TEST_CASE_TEMPLATE("alignment: 3D similarity round trips and composition", T, float, double) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const auto a = random_similarity<T, 3>(rng);
    const auto b = random_similarity<T, 3>(rng);
    const auto p = random_points<T, Dynamic, 3>(rng, 30);
    netsketch::Shape<T, Dynamic, 3> q(3, 30), back(3, 30), bp(3, 30), abp(3, 30), ab(3, 30);
    REQUIRE(a.apply(p, q) == Status::ok);
    REQUIRE(a.inverse().apply(q, back) == Status::ok);
    CHECK(max_abs_diff(back, p) < tol<T>());
    REQUIRE(b.apply(p, bp) == Status::ok);
    REQUIRE(a.apply(bp, abp) == Status::ok);
    REQUIRE((a * b).apply(p, ab) == Status::ok);
    CHECK(max_abs_diff(ab, abp) <
          tol<T>() * (1.0 + abp.template cast<double>().cwiseAbs().maxCoeff()));
    CHECK(std::abs(double((a.inverse() * a).scale()) - 1.0) < 1e-5);
  }
}

TEST_CASE_TEMPLATE("alignment: apply writes caller storage, in place, views, fixed and dynamic", C,
                   Float68, FloatDyn, Double68, DoubleDyn) {
  using T = typename C::Scalar;
  std::mt19937 rng(14);
  const auto a = random_similarity<T>(rng);
  const netsketch::Shape<T, C::n> p = random_points<T, C::n>(rng);

  // The matrix form is the reference.
  const Eigen::Matrix<T, 3, 3> h = a.matrix();
  netsketch::Shape<T, C::n> expected(2, 68);
  for (Index j = 0; j < 68; ++j)
    expected.col(j) =
        h.template topLeftCorner<2, 2>() * p.col(j) + h.template topRightCorner<2, 1>();

  netsketch::Shape<T, C::n> out(2, 68);
  REQUIRE(a.apply(p, out) == Status::ok);
  CHECK(max_abs_diff(out, expected) < tol<T>());

  // The expression convenience gives the same numbers.
  const netsketch::Shape<T, C::n> via_expression = a.apply(p);
  CHECK(max_abs_diff(via_expression, expected) < tol<T>());

  // In place: out may be the input.
  netsketch::Shape<T, C::n> inplace = p;
  REQUIRE(a.apply(inplace, inplace) == Status::ok);
  CHECK(max_abs_diff(inplace, expected) < tol<T>());

  // Into a view of a larger buffer, and from an interleaved engine buffer via a Map.
  Eigen::Matrix<T, 2, Dynamic> big = Eigen::Matrix<T, 2, Dynamic>::Zero(2, 100);
  REQUIRE(a.apply(p, big.middleCols(10, 68)) == Status::ok);
  CHECK(max_abs_diff(big.middleCols(10, 68), expected) < tol<T>());
  CHECK(big.leftCols(10).isZero(0));
  CHECK(big.rightCols(22).isZero(0));
  std::vector<T> xy(p.data(), p.data() + 136);
  std::vector<T> xy_out(136);
  REQUIRE(a.apply(netsketch::map_interleaved(xy.data(), 68),
                  netsketch::map_interleaved(xy_out.data(), 68)) == Status::ok);
  CHECK(max_abs_diff(netsketch::map_interleaved(xy_out.data(), 68), expected) < tol<T>());

  // Errors leave the output as it was.
  const netsketch::Shape<T, C::n> before = out;
  Eigen::Matrix<T, 2, Dynamic> wrong(2, 67);
  CHECK(a.apply(p, wrong) == Status::size_mismatch);
  netsketch::Shape<T, C::n> bad = p;
  bad(1, 30) = std::numeric_limits<T>::quiet_NaN();
  CHECK(a.apply(bad, out) == Status::non_finite_input);
  bad(1, 30) = std::numeric_limits<T>::infinity();
  CHECK(a.apply(bad, out) == Status::non_finite_input);
  CHECK(out == before);
}

TEST_CASE_TEMPLATE("alignment: similarity parts are checked", T, float, double) {
  using R = typename Similarity<T>::Rotation;
  using V = typename Similarity<T>::Vector;
  const V t(T(1), T(2));
  CHECK(message_of([&] { Similarity<T>(T(0), R::Identity(), t); }, Status::invalid_parameter)
            .find("scale: expected a positive number, got 0") == 0);
  CHECK(message_of([&] { Similarity<T>(T(-2), T(0.3), t); }, Status::invalid_parameter)
            .find("scale: expected a positive number") == 0);
  R shear;
  shear << T(1), T(0.5), T(0), T(1);
  CHECK(message_of([&] { Similarity<T>(T(1), shear, t); }, Status::invalid_parameter)
            .find("rotation: expected an orthonormal matrix with determinant +1") == 0);
  R mirror;
  mirror << T(-1), T(0), T(0), T(1);
  CHECK(message_of([&] { Similarity<T>(T(1), mirror, t); }, Status::invalid_parameter)
            .find("rotation:") == 0);
  message_of([&] { Similarity<T>(std::numeric_limits<T>::quiet_NaN(), R::Identity(), t); },
             Status::non_finite_input);

  // assign: the Status, and *this untouched on error.
  Similarity<T> x(T(2), T(0.5), t);
  const auto before = x.matrix();
  CHECK(x.assign(T(-1), R::Identity(), t) == Status::invalid_parameter);
  CHECK(x.assign(T(1), shear, t) == Status::invalid_parameter);
  CHECK(x.assign(T(1), R::Identity(), V(std::numeric_limits<T>::infinity(), T(0))) ==
        Status::non_finite_input);
  CHECK(x.matrix() == before);
  CHECK(x.assign(T(3), R::Identity(), t) == Status::ok);
  CHECK(x.scale() == T(3));

  // cast keeps the transform.
  const auto xd = x.template cast<double>();
  CHECK(max_abs_diff(xd.matrix(), x.matrix()) < 1e-6);
  CHECK(Similarity<T>::identity().matrix() == Eigen::Matrix<T, 3, 3>::Identity());
}

// ---------------------------------------------------------------------------------------------
// Estimators

TEST_CASE_TEMPLATE("alignment: two-point estimate maps both points exactly", T, float, double) {
  using V = Eigen::Matrix<T, 2, 1>;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1000.0);
  const auto rnd = [&] { return V(static_cast<T>(u(rng)), static_cast<T>(u(rng))); };
  for (int trial = 0; trial < 200; ++trial) {
    const V p0 = rnd(), p1 = rnd(), q0 = rnd(), q1 = rnd();
    Similarity<T> x;
    REQUIRE(netsketch::similarity_from_two_points(p0, p1, q0, q1, x) == Status::ok);
    // Exact up to rounding relative to the coordinates' size.
    const double slack = tol<T>() * (1.0 + x.scale());
    CHECK(max_abs_diff(x.apply(p0), q0) < slack);
    CHECK(max_abs_diff(x.apply(p1), q1) < slack);
    // The throwing form gives the same transform, and so does Procrustes on the two points
    // (two points determine a 2D similarity, so the least-squares fit is exact).
    CHECK(netsketch::similarity_from_two_points(p0, p1, q0, q1).is_approx(x, T(1e-4)));
    Eigen::Matrix<T, 2, 2> ps, qs;
    ps << p0, p1;
    qs << q0, q1;
    CHECK(netsketch::similarity_procrustes(ps, qs).is_approx(x, T(1e-3)));
  }
}

TEST_CASE_TEMPLATE("alignment: two-point estimate rejects coincident and non-finite points", T,
                   float, double) {
  using V = Eigen::Matrix<T, 2, 1>;
  const V a(T(100), T(200)), b(T(300), T(210)), c(T(90), T(110)), d(T(210), T(110));
  Similarity<T> x(T(2), T(0.1), V(T(5), T(6)));
  const auto before = x.matrix();
  CHECK(netsketch::similarity_from_two_points(a, a, c, d, x) == Status::degenerate_input);
  CHECK(netsketch::similarity_from_two_points(a, b, c, c, x) == Status::degenerate_input);
  const V nan(std::numeric_limits<T>::quiet_NaN(), T(0));
  CHECK(netsketch::similarity_from_two_points(a, nan, c, d, x) == Status::non_finite_input);
  CHECK(x.matrix() == before);
  CHECK(message_of([&] { netsketch::similarity_from_two_points(a, a, c, d); },
                   Status::degenerate_input) == "p0, p1: the points coincide");
  CHECK(message_of([&] { netsketch::similarity_from_two_points(a, b, d, d); },
                   Status::degenerate_input) == "q0, q1: the points coincide");
  CHECK(message_of([&] { netsketch::similarity_from_two_points(a, nan, c, d); },
                   Status::non_finite_input) == "p1: not finite");
  CHECK(message_of([&] { netsketch::similarity_from_two_points(a, b, c, nan); },
                   Status::non_finite_input) == "q1: not finite");
}

TEST_CASE_TEMPLATE("alignment: procrustes recovers a known similarity exactly", C, Float68,
                   FloatDyn, Double68, DoubleDyn) {
  using T = typename C::Scalar;
  std::mt19937 rng(31);
  for (int trial = 0; trial < 50; ++trial) {
    const auto truth = random_similarity<T>(rng);
    const netsketch::Shape<T, C::n> source = random_points<T, C::n>(rng);
    netsketch::Shape<T, C::n> target(2, 68);
    REQUIRE(truth.apply(source, target) == Status::ok);
    Similarity<T> x;
    REQUIRE(netsketch::similarity_procrustes(source, target, x) == Status::ok);
    CHECK(std::abs(double(x.scale() / truth.scale()) - 1.0) < 1e-5);
    CHECK(max_abs_diff(x.rotation(), truth.rotation()) < 1e-5);
    netsketch::Shape<T, C::n> mapped(2, 68);
    REQUIRE(x.apply(source, mapped) == Status::ok);
    CHECK(max_abs_diff(mapped, target) < tol<T>() * (1.0 + truth.scale()));
    CHECK(netsketch::similarity_procrustes(source, target).is_approx(x, T(1e-6)));
  }
}

TEST_CASE_TEMPLATE("alignment: procrustes is the least-squares optimum", T, float, double) {
  std::mt19937 rng(32);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (int trial = 0; trial < 30; ++trial) {
    const auto truth = random_similarity<T>(rng);
    const netsketch::Shape<T> source = random_points<T>(rng);
    netsketch::Shape<T> target(2, 68);
    REQUIRE(truth.apply(source, target) == Status::ok);
    for (Index j = 0; j < 68; ++j)
      for (Index i = 0; i < 2; ++i) target(i, j) += static_cast<T>(noise(rng));

    const Similarity<T> x = netsketch::similarity_procrustes(source, target);
    const double best = residual(x, source, target);

    // Independent reference: Eigen's Umeyama in double (it also excludes reflections).
    const Eigen::Matrix3d ref =
        Eigen::umeyama(source.template cast<double>(), target.template cast<double>(), true);
    CHECK(max_abs_diff(x.matrix(), ref) < tol<T>() * 10.0);

    // Moving any of the four parameters either way makes the fit worse.
    const double ds = 1e-3, da = 1e-3, dt = 1e-2;
    const Eigen::Matrix<T, 2, 1> t = x.translation();
    const double angle = std::atan2(double(x.rotation()(1, 0)), double(x.rotation()(0, 0)));
    for (int sign : {-1, 1}) {
      const auto make = [&](double s, double a, double tx, double ty) {
        return Similarity<T>(static_cast<T>(s), static_cast<T>(a),
                             Eigen::Matrix<T, 2, 1>(static_cast<T>(tx), static_cast<T>(ty)));
      };
      const double s0 = x.scale(), tx = t.x(), ty = t.y();
      CHECK(residual(make(s0 * (1 + sign * ds), angle, tx, ty), source, target) > best);
      CHECK(residual(make(s0, angle + sign * da, tx, ty), source, target) > best);
      CHECK(residual(make(s0, angle, tx + sign * dt, ty), source, target) > best);
      CHECK(residual(make(s0, angle, tx, ty + sign * dt), source, target) > best);
    }
  }
}

TEST_CASE_TEMPLATE("alignment: weighted procrustes", T, float, double) {
  std::mt19937 rng(33);
  std::normal_distribution<double> noise(0.0, 3.0);
  const auto truth = random_similarity<T>(rng);
  const netsketch::Shape<T> source = random_points<T>(rng);
  netsketch::Shape<T> target(2, 68);
  REQUIRE(truth.apply(source, target) == Status::ok);
  for (Index j = 0; j < 68; ++j)
    for (Index i = 0; i < 2; ++i) target(i, j) += static_cast<T>(noise(rng));

  SUBCASE("integer weights equal repeating the points") {
    Eigen::Matrix<T, Dynamic, 1> w(68);
    Index total = 0;
    for (Index j = 0; j < 68; ++j) total += static_cast<Index>(w(j) = static_cast<T>(1 + j % 3));
    netsketch::Shape<T> rs(2, total), rt(2, total);
    Index k = 0;
    for (Index j = 0; j < 68; ++j)
      for (int r = 0; r < static_cast<int>(w(j)); ++r, ++k) {
        rs.col(k) = source.col(j);
        rt.col(k) = target.col(j);
      }
    const auto weighted = netsketch::similarity_procrustes(source, target, w);
    const auto repeated = netsketch::similarity_procrustes(rs, rt);
    CHECK(weighted.is_approx(repeated, T(1e-4)));
    // Unit weights are the unweighted problem; a common factor changes nothing.
    CHECK(netsketch::similarity_procrustes(source, target, Eigen::Matrix<T, Dynamic, 1>::Ones(68))
              .is_approx(netsketch::similarity_procrustes(source, target), T(1e-5)));
    CHECK(netsketch::similarity_procrustes(source, target, (T(7) * w).eval())
              .is_approx(weighted, T(1e-5)));
  }
  SUBCASE("a zero weight ignores an outlier") {
    netsketch::Shape<T> exact(2, 68);
    REQUIRE(truth.apply(source, exact) == Status::ok);
    exact.col(5) += Eigen::Matrix<T, 2, 1>(T(500), T(-300));  // gross outliers
    exact.col(40) += Eigen::Matrix<T, 2, 1>(T(-800), T(100));
    Eigen::Matrix<T, 1, Dynamic> w = Eigen::Matrix<T, 1, Dynamic>::Ones(68);  // a row works too
    w(5) = T(0);
    w(40) = T(0);
    Similarity<T> x;
    REQUIRE(netsketch::similarity_procrustes(source, exact, w, x) == Status::ok);
    CHECK(x.is_approx(truth, T(1e-4)));
    CHECK(!netsketch::similarity_procrustes(source, exact).is_approx(truth, T(1e-2)));
  }
}

TEST_CASE_TEMPLATE("alignment: procrustes never returns a reflection", T, float, double) {
  std::mt19937 rng(34);
  for (int trial = 0; trial < 20; ++trial) {
    const netsketch::Shape<T> source = random_points<T>(rng);
    netsketch::Shape<T> mirrored = source;
    mirrored.row(0) = -mirrored.row(0);  // x -> -x: best fitted by a reflection
    Similarity<T> x;
    REQUIRE(netsketch::similarity_procrustes(source, mirrored, x) == Status::ok);
    CHECK(double(x.rotation().determinant()) == doctest::Approx(1.0).epsilon(1e-5));
    const Eigen::Matrix3d ref =
        Eigen::umeyama(source.template cast<double>(), mirrored.template cast<double>(), true);
    CHECK(max_abs_diff(x.matrix(), ref) < tol<T>() * 10.0);
  }
}

TEST_CASE_TEMPLATE("alignment: 3D procrustes: exact recovery, Umeyama agreement, no reflection", T,
                   float, double) {
  std::mt19937 rng(35);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int trial = 0; trial < 30; ++trial) {
    const auto truth = random_similarity<T, 3>(rng);
    const auto source = random_points<T, Dynamic, 3>(rng, 68);
    netsketch::Shape<T, Dynamic, 3> target(3, 68);
    REQUIRE(truth.apply(source, target) == Status::ok);
    Similarity<T, 3> x;
    REQUIRE(netsketch::similarity_procrustes(source, target, x) == Status::ok);
    CHECK(x.is_approx(truth, T(1e-4)));

    for (Index j = 0; j < 68; ++j)
      for (Index i = 0; i < 3; ++i) target(i, j) += static_cast<T>(noise(rng));
    const Eigen::Matrix4d ref =
        Eigen::umeyama(source.template cast<double>(), target.template cast<double>(), true);
    CHECK(max_abs_diff(netsketch::similarity_procrustes(source, target).matrix(), ref) <
          tol<T>() * 10.0);

    auto mirrored = source;
    mirrored.row(2) = -mirrored.row(2);
    REQUIRE(netsketch::similarity_procrustes(source, mirrored, x) == Status::ok);
    CHECK(double(x.rotation().determinant()) == doctest::Approx(1.0).epsilon(1e-5));
  }
}

TEST_CASE_TEMPLATE("alignment: procrustes rejects degenerate and invalid input", T, float, double) {
  std::mt19937 rng(36);
  const netsketch::Shape<T> source = random_points<T>(rng);
  const netsketch::Shape<T> target = random_points<T>(rng);
  Similarity<T> x(T(2), T(0.1), Eigen::Matrix<T, 2, 1>(T(5), T(6)));
  const auto before = x.matrix();
  const auto both = [&](Status status, const std::string& message, const auto& s, const auto& t) {
    CHECK(netsketch::similarity_procrustes(s, t, x) == status);
    CHECK(message_of([&] { netsketch::similarity_procrustes(s, t); }, status) == message);
  };

  SUBCASE("size mismatch") {
    both(Status::size_mismatch, "target: expected 68 landmarks, got 67", source,
         target.leftCols(67));
  }
  SUBCASE("no points") {
    both(Status::degenerate_input, "source: no landmarks", source.leftCols(0), target.leftCols(0));
  }
  SUBCASE("all source points coincide") {
    const netsketch::Shape<T> flat = source.col(3).replicate(1, 68);
    both(Status::degenerate_input, "source: all 68 landmarks coincide", flat, target);
  }
  SUBCASE("all target points coincide") {
    const netsketch::Shape<T> flat = target.col(0).replicate(1, 68);
    both(Status::degenerate_input, "target: all 68 landmarks coincide", source, flat);
  }
  SUBCASE("NaN in the source, infinity in the target") {
    netsketch::Shape<T> bad = source;
    bad(0, 5) = std::numeric_limits<T>::quiet_NaN();
    both(Status::non_finite_input, "source: landmark 5 is not finite", bad, target);
    bad = target;
    bad(1, 67) = -std::numeric_limits<T>::infinity();
    both(Status::non_finite_input, "target: landmark 67 is not finite", source, bad);
  }
  SUBCASE("weights") {
    Eigen::Matrix<T, Dynamic, 1> w = Eigen::Matrix<T, Dynamic, 1>::Ones(68);
    const auto weighted = [&](Status status, const std::string& message) {
      CHECK(netsketch::similarity_procrustes(source, target, w, x) == status);
      CHECK(message_of([&] { netsketch::similarity_procrustes(source, target, w); }, status) ==
            message);
    };
    w.resize(67);
    w.setOnes();
    weighted(Status::size_mismatch, "weights: expected 68 weights, got 67");
    w = Eigen::Matrix<T, Dynamic, 1>::Ones(68);
    w(3) = T(-1);
    weighted(Status::invalid_parameter, "weights: weight 3 is negative (-1.000000)");
    w(3) = std::numeric_limits<T>::quiet_NaN();
    weighted(Status::non_finite_input, "weights: weight 3 is not finite");
    w.setZero();
    weighted(Status::degenerate_input, "weights: all weights are zero");
    // Only the weighted points count: two points with weight, and they coincide.
    netsketch::Shape<T> s2 = source;
    s2.col(9) = s2.col(4);
    w(4) = T(1);
    w(9) = T(2);
    CHECK(netsketch::similarity_procrustes(s2, target, w, x) == Status::degenerate_input);
    CHECK(message_of([&] { netsketch::similarity_procrustes(s2, target, w); },
                     Status::degenerate_input) ==
          "source: all 68 landmarks with a positive weight coincide");
  }
  SUBCASE("3D collinear points") {
    netsketch::Shape<T, Dynamic, 3> line(3, 10);
    for (Index j = 0; j < 10; ++j)
      line.col(j) = Eigen::Matrix<T, 3, 1>(T(1), T(2), T(3)) * static_cast<T>(j);
    Similarity<T, 3> x3;
    CHECK(netsketch::similarity_procrustes(line, line, x3) == Status::degenerate_input);
    CHECK(
        message_of([&] { netsketch::similarity_procrustes(line, line); }, Status::degenerate_input)
            .find("landmarks are collinear") != std::string::npos);
    CHECK(x3.matrix() == Eigen::Matrix<T, 4, 4>::Identity());
  }
  CHECK(x.matrix() == before);  // every failure left the out-param alone
}

// ---------------------------------------------------------------------------------------------
// The canonical frame on real faces

TEST_CASE_TEMPLATE("alignment: canonical transform puts the outer eye corners on their targets", C,
                   Float68, FloatDyn, Double68, DoubleDyn) {
  using T = typename C::Scalar;
  const netsketch::Layout layout = netsketch::ibug68();
  const netsketch::Shape<T, C::n> face = read_face("london/neutral/001.pts").cast<T>();
  const Similarity<T> x = netsketch::canonical_transform(face, layout);
  netsketch::Shape<T, C::n> aligned(2, 68);
  REQUIRE(x.apply(face, aligned) == Status::ok);
  CHECK(max_abs_diff(aligned.col(36), Eigen::Vector2d(90.0, 110.0)) < tol<T>());
  CHECK(max_abs_diff(aligned.col(45), Eigen::Vector2d(210.0, 110.0)) < tol<T>());
  // The face lands inside the 300 x 300 frame (a sanity check that the frame is the paper's).
  CHECK(aligned.minCoeff() > T(0));
  CHECK(aligned.maxCoeff() < T(300));

  // A frame of one's own.
  netsketch::CanonicalFrame frame;
  frame.right_eye_target = Eigen::Vector2d(40.0, 60.0);
  frame.left_eye_target = Eigen::Vector2d(160.0, 50.0);
  Similarity<T> y;
  REQUIRE(netsketch::canonical_transform(face, layout, frame, y) == Status::ok);
  REQUIRE(y.apply(face, aligned) == Status::ok);
  CHECK(max_abs_diff(aligned.col(36), frame.right_eye_target) < tol<T>());
  CHECK(max_abs_diff(aligned.col(45), frame.left_eye_target) < tol<T>());
}

TEST_CASE("alignment: canonical transform on all 82 London neutral faces") {
  const netsketch::Layout layout = netsketch::ibug68();
  int count = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(netsketch_test::require_data("london/neutral"))) {
    if (e.path().extension() != ".pts") continue;
    CAPTURE(e.path().string());
    const Eigen::Matrix2Xd face = netsketch::read_pts(e.path());
    Similarity<double> x;
    REQUIRE(netsketch::canonical_transform(face, layout, x) == Status::ok);
    const Eigen::Matrix2Xd aligned = x.apply(face);
    CHECK(max_abs_diff(aligned.col(36), Eigen::Vector2d(90.0, 110.0)) < 1e-9);
    CHECK(max_abs_diff(aligned.col(45), Eigen::Vector2d(210.0, 110.0)) < 1e-9);
    ++count;
  }
  CHECK(count == 82);
}

TEST_CASE_TEMPLATE("alignment: canonical transform errors", T, float, double) {
  const netsketch::Layout layout = netsketch::ibug68();
  const netsketch::Shape<T> face = read_face("london/neutral/001.pts").cast<T>();
  Similarity<T> x;
  const auto both = [&](Status status, const std::string& message, const auto& f,
                        const netsketch::Layout& l) {
    CHECK(netsketch::canonical_transform(f, l, x) == status);
    CHECK(message_of([&] { netsketch::canonical_transform(f, l); }, status) == message);
  };
  both(Status::size_mismatch, "neutral: expected 68 landmarks, got 67", face.leftCols(67), layout);
  netsketch::Shape<T> bad = face;
  bad.col(45) = bad.col(36);
  both(Status::degenerate_input, "neutral: points 36 and 45 coincide", bad, layout);
  bad = face;
  bad(0, 10) = std::numeric_limits<T>::quiet_NaN();
  both(Status::non_finite_input, "neutral: landmark 10 is not finite", bad, layout);
  netsketch::Layout broken = layout;
  broken.eye_corners[1] = 70;
  both(Status::invalid_parameter, "layout 'ibug68': eye_corners: index 70 out of range [0, 68)",
       face, broken);
  netsketch::CanonicalFrame frame;
  frame.left_eye_target = frame.right_eye_target;
  CHECK(netsketch::canonical_transform(face, layout, frame, x) == Status::invalid_parameter);
  CHECK(x.matrix() == Eigen::Matrix<T, 3, 3>::Identity());  // untouched by every failure
}

TEST_CASE_TEMPLATE("alignment: normalize_pair uses the neutral's transform for both faces", C,
                   Float68, FloatDyn, Double68, DoubleDyn) {
  using T = typename C::Scalar;
  const netsketch::Layout layout = netsketch::ibug68();
  const netsketch::Shape<T, C::n> neutral = read_face("london/neutral/001.pts").cast<T>();
  const netsketch::Shape<T, C::n> smiling = read_face("london/smiling/001.pts").cast<T>();

  const auto pair = netsketch::normalize_pair(neutral, smiling, layout);
  const Similarity<T> t_neutral = netsketch::canonical_transform(neutral, layout);
  CHECK(pair.transform.matrix() == t_neutral.matrix());
  CHECK(max_abs_diff(pair.neutral.col(36), Eigen::Vector2d(90.0, 110.0)) < tol<T>());
  CHECK(max_abs_diff(pair.neutral.col(45), Eigen::Vector2d(210.0, 110.0)) < tol<T>());

  // The expression face is T_neutral applied to it ...
  netsketch::Shape<T, C::n> expected(2, 68);
  REQUIRE(t_neutral.apply(smiling, expected) == Status::ok);
  CHECK(pair.expression == expected);
  // ... so its eye corners are NOT forced onto the targets (the head moved between the photos,
  // and that motion is kept), and its own canonical transform is a different one.
  const double off = std::max(max_abs_diff(pair.expression.col(36), Eigen::Vector2d(90.0, 110.0)),
                              max_abs_diff(pair.expression.col(45), Eigen::Vector2d(210.0, 110.0)));
  CHECK(off > 1.0);
  CHECK(!netsketch::canonical_transform(smiling, layout).is_approx(t_neutral, T(1e-3)));

  // The noexcept form agrees and leaves its output alone on error.
  netsketch::NormalizedPair<T, C::n> out;
  REQUIRE(netsketch::normalize_pair(neutral, smiling, layout, netsketch::CanonicalFrame{}, out) ==
          Status::ok);
  CHECK(out.expression == pair.expression);
  CHECK(out.neutral == pair.neutral);
  netsketch::Shape<T> short_face = smiling.leftCols(67);
  CHECK(netsketch::normalize_pair(neutral, short_face, layout, netsketch::CanonicalFrame{}, out) ==
        Status::size_mismatch);
  CHECK(out.expression == pair.expression);
  CHECK(message_of([&] { netsketch::normalize_pair(neutral, short_face, layout); },
                   Status::size_mismatch) == "expression: expected 68 landmarks, got 67");
  netsketch::Shape<T, C::n> bad = smiling;
  bad(1, 50) = std::numeric_limits<T>::infinity();
  CHECK(message_of([&] { netsketch::normalize_pair(neutral, bad, layout); },
                   Status::non_finite_input) == "expression: landmark 50 is not finite");
  bad = neutral;
  bad.col(36) = bad.col(45);
  CHECK(message_of([&] { netsketch::normalize_pair(bad, smiling, layout); },
                   Status::degenerate_input) == "neutral: points 36 and 45 coincide");
}

TEST_CASE("alignment: every London expression keeps its motion relative to its neutral") {
  // On all 82 real pairs the smiling face's eye corners, in the neutral's frame, sit measurably
  // off the targets (5 to 43 px in this set): a normaliser that used the expression's own corners
  // would put them at exactly 0.
  const netsketch::Layout layout = netsketch::ibug68();
  int count = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(netsketch_test::require_data("london/neutral"))) {
    if (e.path().extension() != ".pts") continue;
    const auto smiling_path =
        e.path().parent_path().parent_path() / "smiling" / e.path().filename();
    CAPTURE(smiling_path.string());
    const auto pair = netsketch::normalize_pair(netsketch::read_pts(e.path()),
                                                netsketch::read_pts(smiling_path), layout);
    const double off = std::max((pair.expression.col(36) - Eigen::Vector2d(90.0, 110.0)).norm(),
                                (pair.expression.col(45) - Eigen::Vector2d(210.0, 110.0)).norm());
    CHECK(off > 1.0);
    ++count;
  }
  CHECK(count == 82);
}
