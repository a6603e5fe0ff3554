// Tests for deformation/thin_plate_spline.hpp: interpolation, affine reproduction, equivariance,
// smoothing, agreement with an independent long-double solver of the full bordered system,
// evaluator == direct apply, every invalid input, the real faces with coincident inner-lip
// points, and a real sketch warped between two London faces.
#include <doctest/doctest.h>

#include <netsketch/deformation/concepts.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/io/pts.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "test_data.hpp"

namespace {

namespace fs = std::filesystem;
using netsketch::Status;
using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

template <typename Scalar_, int N_>
struct TpsConfig {
  using Scalar = Scalar_;
  static constexpr int N = N_;
};
using D68 = TpsConfig<double, 68>;
using DDyn = TpsConfig<double, Eigen::Dynamic>;
using F68 = TpsConfig<float, 68>;
using FDyn = TpsConfig<float, Eigen::Dynamic>;

Points tps_face(const std::string& id, const char* set = "neutral") {
  return netsketch::read_pts<double>(
      netsketch_test::require_data(std::string("london/") + set + "/" + id + ".pts"));
}

// The points of a Psychomorph .tem file: the count, then that many `x y` lines.
Points read_tem_points(const fs::path& file) {
  std::ifstream in(file);
  REQUIRE(in.good());
  long count = 0;
  in >> count;
  REQUIRE(count > 0);
  Points p(2, count);
  for (long i = 0; i < count; ++i) in >> p(0, i) >> p(1, i);
  REQUIRE(in.good());
  return p;
}

std::vector<std::string> neutral_ids() {
  std::vector<std::string> ids;
  for (const auto& e : fs::directory_iterator(netsketch_test::require_data("london/neutral")))
    if (e.path().extension() == ".pts") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool has_coincident(const Points& p) {
  for (Eigen::Index i = 0; i < p.cols(); ++i)
    for (Eigen::Index j = i + 1; j < p.cols(); ++j)
      if (p.col(i) == p.col(j)) return true;
  return false;
}

// A face without coincident points (001 has none) and a smooth random target near it.
Points noisy(const Points& p, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01;
  return p + Points::NullaryExpr(p.rows(), p.cols(), [&] { return sigma * n01(rng); });
}

Points tps_random_points(Eigen::Index m, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  return Points::NullaryExpr(2, m, [&] { return u(rng); });
}

double tps_extent(const Points& p) {
  return (p.rowwise().maxCoeff() - p.rowwise().minCoeff()).maxCoeff();
}

// Independent reference: the full bordered system in the caller's units, assembled in long
// double and solved by FullPivLU, phi(r) = r^2 log r written with the distance itself.
struct ReferenceTps {
  using Real = long double;
  using Mat = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
  Mat centres;  // 2 x n
  Mat coef;     // (n + 3) x 2

  static Real phi(Real r) { return r > 0 ? r * r * std::log(r) : Real(0); }

  ReferenceTps(const Points& source, const Points& target, double eta) {
    const Eigen::Index n = source.cols();
    centres = source.cast<Real>();
    Mat a = Mat::Zero(n + 3, n + 3), b = Mat::Zero(n + 3, 2);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j)
        a(i, j) = phi((centres.col(i) - centres.col(j)).norm());
      a(i, i) += Real(eta);
      a(i, n) = a(n, i) = 1;
      a(i, n + 1) = a(n + 1, i) = centres(0, i);
      a(i, n + 2) = a(n + 2, i) = centres(1, i);
      b(i, 0) = Real(target(0, i));
      b(i, 1) = Real(target(1, i));
    }
    coef = Eigen::FullPivLU<Mat>(a).solve(b);
  }
  Points operator()(const Points& q) const {
    const Eigen::Index n = centres.cols();
    Points out(2, q.cols());
    for (Eigen::Index m = 0; m < q.cols(); ++m) {
      Eigen::Matrix<Real, 2, 1> x = q.col(m).cast<Real>();
      Eigen::Matrix<Real, 2, 1> y = coef.row(n).transpose() + coef.row(n + 1).transpose() * x(0) +
                                    coef.row(n + 2).transpose() * x(1);
      for (Eigen::Index j = 0; j < n; ++j) y += coef.row(j).transpose() * phi((x - centres.col(j)).norm());
      out.col(m) = y.cast<double>();
    }
    return out;
  }
};

template <typename Scalar>
double tolerance() {
  return std::is_same<Scalar, float>::value ? 2e-4 : 1e-9;  // relative to the face's extent
}

// Fits and applies, requiring ok, in the config's precision; returns double for comparisons.
template <typename C, typename Tps>
Points tps_warp(const Tps& tps, const Points& target, const Points& query) {
  using S = typename C::Scalar;
  auto ws = tps.make_workspace();
  REQUIRE(tps.fit(target.cast<S>(), ws) == Status::ok);
  Eigen::Matrix<S, 2, Eigen::Dynamic> out(2, query.cols());
  REQUIRE(tps.apply(ws, query.cast<S>(), out) == Status::ok);
  return out.template cast<double>();
}

template <typename C>
Points source_for() {  // 68 landmarks for fixed N; a 24-point subset for Dynamic
  const Points f = tps_face("001");
  if (C::N == 68) return f;
  Points s(2, 24);
  for (Eigen::Index i = 0; i < 24; ++i) s.col(i) = f.col((i * 67) / 23);
  return s;
}

}  // namespace

static_assert(netsketch::is_deformation_v<netsketch::ThinPlateSpline<double>>);
static_assert(netsketch::is_deformation_v<netsketch::ThinPlateSpline<float, 68>>);
static_assert(netsketch::is_deformation_v<netsketch::ThinPlateSpline<double, Eigen::Dynamic, 3>>);
static_assert(netsketch::assert_deformation<netsketch::ThinPlateSpline<float>>());

TEST_CASE_TEMPLATE("thin_plate_spline: identity when target == source", C, D68, DDyn, F68, FDyn) {
  using S = typename C::Scalar;
  const Points src = source_for<C>();
  const Points query = tps_random_points(200, 300, 1100, 1);
  for (double eta : {0.0, 10.0}) {
    const netsketch::ThinPlateSpline<S, C::N> tps(src.cast<S>(), eta);
    const Points out = tps_warp<C>(tps, src, query);
    CHECK((out - query).cwiseAbs().maxCoeff() <= tolerance<S>() * tps_extent(src));
    auto ws = tps.make_workspace();
    REQUIRE(tps.fit(src.cast<S>(), ws) == Status::ok);
    CHECK(std::abs(double(tps.bending_energy(ws))) <= 1e-6 * tps_extent(src) * tps_extent(src));
  }
}

TEST_CASE_TEMPLATE("thin_plate_spline: interpolates exactly at eta = 0", C, D68, DDyn, F68, FDyn) {
  using S = typename C::Scalar;
  const Points src = source_for<C>();
  const Points tgt = noisy(src, 15, 2);
  const netsketch::ThinPlateSpline<S, C::N> tps(src.cast<S>());
  CHECK(tps.size() == src.cols());
  CHECK(tps.centre_count() == src.cols());
  const Points out = tps_warp<C>(tps, tgt, src);
  CHECK((out - tgt).cwiseAbs().maxCoeff() <= 5 * tolerance<S>() * tps_extent(src));
}

TEST_CASE_TEMPLATE("thin_plate_spline: reproduces any affine map for every eta", C, D68, DDyn, F68,
                   FDyn) {
  using S = typename C::Scalar;
  const Points src = source_for<C>();
  Eigen::Matrix2d a;
  a << 1.2, -0.3, 0.25, 0.8;
  const Eigen::Vector2d t(-40, 75);
  const Points tgt = (a * src).colwise() + t;
  const Points query = tps_random_points(300, 0, 1400, 3);
  const Points expected = (a * query).colwise() + t;
  for (double eta : {0.0, 1.0, 1e4}) {
    const netsketch::ThinPlateSpline<S, C::N> tps(src.cast<S>(), eta);
    const Points out = tps_warp<C>(tps, tgt, query);
    CHECK((out - expected).cwiseAbs().maxCoeff() <= 5 * tolerance<S>() * tps_extent(src));
  }
}

TEST_CASE_TEMPLATE("thin_plate_spline: equivariant under translation, rotation and scale", C, D68,
                   DDyn, F68, FDyn) {
  using S = typename C::Scalar;
  const Points src = source_for<C>();
  const Points tgt = noisy(src, 12, 4);
  const Points query = tps_random_points(150, 300, 1100, 5);
  const double angle = 0.4, s = 1.7;
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  const Eigen::Vector2d t(123, -45);
  auto move = [&](const Points& p) { return Points((s * r * p).colwise() + t); };
  // Scaling both sides by s scales the data term by s^2 and keeps the bending energy: the same
  // spline needs eta * s^2.
  for (double eta : {0.0, 50.0}) {
    const netsketch::ThinPlateSpline<S, C::N> tps(src.cast<S>(), eta);
    const netsketch::ThinPlateSpline<S, C::N> moved(move(src).template cast<S>(), eta * s * s);
    const Points a = move(tps_warp<C>(tps, tgt, query));
    const Points b = tps_warp<C>(moved, move(tgt), move(query));
    CHECK((a - b).cwiseAbs().maxCoeff() <= 10 * tolerance<S>() * s * tps_extent(src));
  }
}

TEST_CASE("thin_plate_spline: regularisation monotonically smooths") {
  const Points src = tps_face("001");
  const Points tgt = noisy(src, 20, 6);
  double previous_energy = std::numeric_limits<double>::infinity();
  double previous_residual = -1;
  for (double eta : {0.0, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6}) {
    const netsketch::ThinPlateSpline<double, 68> tps(src, eta);
    auto ws = tps.make_workspace();
    REQUIRE(tps.fit(tgt, ws) == Status::ok);
    const double energy = tps.bending_energy(ws);
    Points out(2, 68);
    REQUIRE(tps.apply(ws, src, out) == Status::ok);
    const double residual = (out - tgt).norm();
    CAPTURE(eta);
    CHECK(energy > 0);
    CHECK(energy < previous_energy);
    CHECK(residual > previous_residual);
    previous_energy = energy;
    previous_residual = residual;
  }
  // Far beyond the data's scale the spline is the affine least-squares fit: no bending left.
  const netsketch::ThinPlateSpline<double, 68> stiff(src, 1e12);
  auto ws = stiff.make_workspace();
  REQUIRE(stiff.fit(tgt, ws) == Status::ok);
  CHECK(stiff.bending_energy(ws) < 1e-6 * previous_energy);
}

TEST_CASE("thin_plate_spline: bending energy is w^T K w of the reference solution") {
  const Points src = tps_face("002");
  const Points tgt = tps_face("003");
  for (double eta : {0.0, 25.0}) {
    const ReferenceTps ref(src, tgt, eta);
    long double e = 0;
    for (int d = 0; d < 2; ++d)
      for (Eigen::Index i = 0; i < 68; ++i)
        for (Eigen::Index j = 0; j < 68; ++j)
          e += ref.coef(i, d) * ref.coef(j, d) *
               ReferenceTps::phi((ref.centres.col(i) - ref.centres.col(j)).norm());
    const netsketch::ThinPlateSpline<double, 68> tps(src, eta);
    auto ws = tps.make_workspace();
    REQUIRE(tps.fit(tgt, ws) == Status::ok);
    CHECK(tps.bending_energy(ws) == doctest::Approx(double(e)).epsilon(1e-8));
  }
}

TEST_CASE("thin_plate_spline: agrees with an independent long-double solver to 1e-9") {
  const auto ids = neutral_ids();
  int compared = 0;
  for (std::size_t k = 0; k + 1 < ids.size() && compared < 12; ++k) {
    const Points src = tps_face(ids[k]);
    if (has_coincident(src)) continue;
    const Points tgt = tps_face(ids[k + 1]);
    const Points query = tps_random_points(100, 300, 1100, unsigned(k));
    for (double eta : {0.0, 0.5, 100.0}) {
      const ReferenceTps ref(src, tgt, eta);
      const netsketch::ThinPlateSpline<double> tps(src, eta);
      const Points ours = tps_warp<DDyn>(tps, tgt, query);
      const Points theirs = ref(query);
      CAPTURE(ids[k]);
      CAPTURE(eta);
      CHECK((ours - theirs).cwiseAbs().maxCoeff() <= 1e-9 * tps_extent(theirs));
      const Points at_source = tps_warp<DDyn>(tps, tgt, src);
      CHECK((at_source - ref(src)).cwiseAbs().maxCoeff() <= 1e-9 * tps_extent(src));
    }
    ++compared;
  }
  CHECK(compared == 12);
}

TEST_CASE("thin_plate_spline: precomputed evaluator equals direct apply") {
  const Points src = tps_face("005");
  const Points tgt = tps_face("006");
  const Points query = read_tem_points(netsketch_test::require_data("london/sketch/005.tem"));
  REQUIRE(query.cols() == 189);
  for (double eta : {0.0, 3.0}) {
    const netsketch::ThinPlateSpline<double, 68> tps(src, eta);
    const auto ev = tps.make_evaluator(query);
    CHECK(ev.size() == 189);
    CHECK(ev.source_size() == 68);
    const Points direct = tps_warp<D68>(tps, tgt, query);
    Points fast(2, 189);
    REQUIRE(ev.apply(tgt, fast) == Status::ok);
    CHECK((fast - direct).cwiseAbs().maxCoeff() <= 1e-9 * tps_extent(direct));
    auto ws = tps.make_workspace();
    Points through_ws = Points::Zero(2, 189);
    CHECK(ev.apply(ws, through_ws) == Status::not_initialized);
    REQUIRE(tps.fit(tgt, ws) == Status::ok);
    REQUIRE(ev.apply(ws, through_ws) == Status::ok);
    CHECK((through_ws - fast).cwiseAbs().maxCoeff() == 0);
  }
  // float, into a block of a larger matrix, and every query count around the panel width.
  const netsketch::ThinPlateSpline<float> tpsf(src.cast<float>());
  for (Eigen::Index m : {1, 7, 8, 15, 16, 17, 33}) {
    const Points q = query.leftCols(m);
    const auto ev = tpsf.make_evaluator(q);
    Eigen::MatrixXf big = Eigen::MatrixXf::Constant(4, m + 2, -1);
    REQUIRE(ev.apply(tgt.cast<float>(), big.block(1, 1, 2, m)) == Status::ok);
    const Points direct = tps_warp<FDyn>(tpsf, tgt, q);
    CHECK((big.block(1, 1, 2, m).cast<double>() - direct).cwiseAbs().maxCoeff() <=
          1e-4 * tps_extent(src));
    CHECK(big.row(0).maxCoeff() == -1);
    CHECK(big.col(0).maxCoeff() == -1);
  }
}

TEST_CASE("thin_plate_spline: rejects degenerate and non-finite sources with clear messages") {
  auto expect = [](const Points& src, double eta, Status status, const std::string& fragment) {
    CHECK(netsketch::ThinPlateSpline<double>::validate(src, eta) == status);
    bool thrown = false;
    try {
      const netsketch::ThinPlateSpline<double> tps(src, eta);
    } catch (const netsketch::invalid_argument& e) {
      thrown = true;
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(e.status() == status);
      CHECK(what.find(fragment) != std::string::npos);
    }
    CHECK(thrown);
  };
  Points tri(2, 3);
  tri << 0, 10, 0, 0, 0, 10;
  CHECK(netsketch::ThinPlateSpline<double>::validate(tri) == Status::ok);
  expect(Points(2, 0), 0, Status::degenerate_input, "source: expected at least 3 landmarks, got 0");
  expect(tri.leftCols(2), 0, Status::degenerate_input, "expected at least 3 landmarks, got 2");
  Points nan = tps_face("001");
  nan(1, 12) = std::numeric_limits<double>::quiet_NaN();
  expect(nan, 0, Status::non_finite_input, "source: landmark 12 is not finite");
  Points line(2, 10);
  for (int i = 0; i < 10; ++i) line.col(i) << 3.0 * i + 1, 2.0 * i - 5;
  expect(line, 0, Status::degenerate_input, "source: the landmarks are collinear");
  Points same(2, 5);
  same << 1, 1, 1, 4, 4, 2, 2, 2, 6, 6;
  expect(same, 0, Status::degenerate_input,
         "expected at least 3 distinct landmarks, got 2 (coincident landmarks count once)");
  expect(tps_face("001"), -1, Status::invalid_parameter,
         "regularization: expected a finite value >= 0");
  expect(tps_face("001"), std::numeric_limits<double>::infinity(), Status::invalid_parameter,
         "regularization");
  // Fixed N: the count is part of the type.
  CHECK(netsketch::ThinPlateSpline<double, 68>::validate(tps_face("001").leftCols(67)) ==
        Status::size_mismatch);
  CHECK_THROWS_WITH_AS((netsketch::ThinPlateSpline<double, 68>(tps_face("001").leftCols(67))),
                       "source: expected 68 landmarks, got 67", netsketch::invalid_argument);
  CHECK_THROWS_WITH_AS(netsketch::ThinPlateSpline<double>(tps_face("001")).make_evaluator(nan),
                       "query: landmark 12 is not finite", netsketch::invalid_argument);
}

TEST_CASE("thin_plate_spline: per-frame errors leave the outputs untouched") {
  const Points src = tps_face("001");
  const netsketch::ThinPlateSpline<double, 68> tps(src);
  auto ws = tps.make_workspace();
  Points out = Points::Constant(2, 5, 7);
  CHECK(tps.apply(ws, src.leftCols(5), out) == Status::not_initialized);
  CHECK(tps.bending_energy(ws) == 0);
  REQUIRE(tps.fit(noisy(src, 5, 1), ws) == Status::ok);
  const auto before = ws.coefficients;
  Points bad = src;
  bad(0, 3) = std::numeric_limits<double>::infinity();
  CHECK(tps.fit(bad, ws) == Status::non_finite_input);
  CHECK(tps.fit(src.leftCols(67), ws) == Status::size_mismatch);
  CHECK(ws.coefficients == before);
  CHECK(tps.apply(ws, bad.leftCols(5), out) == Status::non_finite_input);
  Points wrong(2, 4);
  CHECK(tps.apply(ws, src.leftCols(5), wrong) == Status::size_mismatch);
  CHECK(out == Points::Constant(2, 5, 7));
  const auto ev = tps.make_evaluator(src.leftCols(5));
  CHECK(ev.apply(bad, out) == Status::non_finite_input);
  CHECK(ev.apply(src.leftCols(60), out) == Status::size_mismatch);
  CHECK(ev.apply(src, wrong) == Status::size_mismatch);
  CHECK(out == Points::Constant(2, 5, 7));
  // In place: out may alias the query.
  Points q = src.leftCols(5);
  REQUIRE(tps.apply(ws, q, q) == Status::ok);
  Points expected(2, 5);
  REQUIRE(tps.apply(ws, src.leftCols(5), expected) == Status::ok);
  CHECK(q == expected);
}

TEST_CASE("thin_plate_spline: real faces with coincident inner-lip points work at eta = 0") {
  const auto ids = neutral_ids();
  const Points other = tps_face("001");
  int found = 0;
  for (const auto& id : ids) {
    const Points src = tps_face(id);
    if (!has_coincident(src)) continue;
    ++found;
    CAPTURE(id);
    REQUIRE(netsketch::ThinPlateSpline<double, 68>::validate(src) == Status::ok);
    const netsketch::ThinPlateSpline<double, 68> tps(src);
    CHECK(tps.centre_count() < 68);
    const Points out = tps_warp<D68>(tps, other, src);
    // Each landmark lands on the average target of the landmarks that share its position.
    for (Eigen::Index i = 0; i < 68; ++i) {
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      int count = 0;
      for (Eigen::Index j = 0; j < 68; ++j)
        if (src.col(j) == src.col(i)) {
          mean += other.col(j);
          ++count;
        }
      mean /= count;
      CHECK((out.col(i) - mean).cwiseAbs().maxCoeff() <= 1e-8 * tps_extent(src));
    }
    // eta > 0: the merged spline IS the spline of the unmerged points (weighted data term).
    const double eta = 2.0;
    const netsketch::ThinPlateSpline<double, 68> smooth(src, eta);
    const Points query = tps_random_points(60, 300, 1100, 8);
    const Points ours = tps_warp<D68>(smooth, other, query);
    CHECK((ours - ReferenceTps(src, other, eta)(query)).cwiseAbs().maxCoeff() <=
          1e-9 * tps_extent(src));
    // eta = 0 is the limit of the unmerged smoothing spline.
    const Points limit = ReferenceTps(src, other, 1e-7)(query);
    CHECK((tps_warp<D68>(tps, other, query) - limit).cwiseAbs().maxCoeff() <= 1e-5 * tps_extent(src));
    // float works too.
    const netsketch::ThinPlateSpline<float, 68> tpsf(src.cast<float>());
    CHECK(tpsf.centre_count() == tps.centre_count());
  }
  CHECK(found == 11);
}

TEST_CASE("thin_plate_spline: a London sketch warped onto another face stays inside it") {
  const auto ids = neutral_ids();
  int pairs = 0;
  for (std::size_t k = 0; k + 1 < ids.size(); k += 3) {
    const Points src = tps_face(ids[k]);
    const Points tgt = tps_face(ids[k + 1]);
    const Points sketch =
        read_tem_points(netsketch_test::require_data("london/sketch/" + ids[k] + ".tem"));
    REQUIRE(sketch.cols() == 189);
    const netsketch::ThinPlateSpline<double, 68> tps(src);
    const Points warped = tps_warp<D68>(tps, tgt, sketch);
    const auto ev = tps.make_evaluator(sketch);
    Points fast(2, 189);
    REQUIRE(ev.apply(tgt, fast) == Status::ok);
    CHECK((fast - warped).cwiseAbs().maxCoeff() <= 1e-9 * tps_extent(tgt));
    // The template also draws the hairline, ears and neck, outside the landmarks' box in the
    // source itself, where a TPS extrapolates. So: every inner sketch point (inside the SOURCE's
    // landmark box: eyes, brows, nose, mouth, jaw) must land inside the TARGET's landmark box
    // grown by 10% of its size; a point that needs a margin f (a fraction of the source box) must
    // land inside the target box grown by 2 f + 10% (extrapolation drifts, but stays bounded).
    const Eigen::Vector2d slo = src.rowwise().minCoeff(), shi = src.rowwise().maxCoeff();
    const Eigen::Vector2d lo = tgt.rowwise().minCoeff(), hi = tgt.rowwise().maxCoeff();
    CAPTURE(ids[k]);
    int inner = 0;
    for (Eigen::Index i = 0; i < 189; ++i) {
      const Eigen::Array2d below = (slo - sketch.col(i)).array() / (shi - slo).array();
      const Eigen::Array2d above = (sketch.col(i) - shi).array() / (shi - slo).array();
      const double f = std::max({0.0, below.maxCoeff(), above.maxCoeff()});
      inner += f == 0;
      const Eigen::Vector2d margin = (2 * f + 0.1) * (hi - lo);
      CAPTURE(i);
      CHECK((warped.col(i).array() >= (lo - margin).array()).all());
      CHECK((warped.col(i).array() <= (hi + margin).array()).all());
    }
    CHECK(inner >= 140);
    ++pairs;
  }
  CHECK(pairs >= 20);
}

TEST_CASE("thin_plate_spline: Dim = 3 interpolates and reproduces affine maps") {
  using P3 = Eigen::Matrix<double, 3, Eigen::Dynamic>;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const P3 src = P3::NullaryExpr(3, 40, [&] { return u(rng); });
  const P3 tgt = src + 0.1 * P3::NullaryExpr(3, 40, [&] { return u(rng); });
  const netsketch::ThinPlateSpline<double, Eigen::Dynamic, 3> tps(src);
  auto ws = tps.make_workspace();
  REQUIRE(tps.fit(tgt, ws) == Status::ok);
  P3 out(3, 40);
  REQUIRE(tps.apply(ws, src, out) == Status::ok);
  CHECK((out - tgt).cwiseAbs().maxCoeff() <= 1e-10);
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity() + 0.2 * Eigen::Matrix3d::Random();
  REQUIRE(tps.fit(a * src, ws) == Status::ok);
  const P3 q = P3::NullaryExpr(3, 30, [&] { return 2 * u(rng); });
  P3 qo(3, 30);
  REQUIRE(tps.apply(ws, q, qo) == Status::ok);
  CHECK((qo - a * q).cwiseAbs().maxCoeff() <= 1e-10);
  P3 plane = src;
  plane.row(2).setConstant(0.5);
  CHECK_THROWS_WITH_AS((netsketch::ThinPlateSpline<double, Eigen::Dynamic, 3>(plane)),
                       doctest::Contains("source: the landmarks are coplanar"),
                       netsketch::invalid_argument);
}
