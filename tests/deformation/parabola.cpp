// Tests for deformation/parabola.hpp: the W^S layout of iBUG 68, exact recovery of known curves
// and a noise-proportional error with noise, evaluate / sample / synthesize round trips,
// similarity equivariance, the local-frame difference, fits of all 164 real London faces (closed
// mouths, smiles below the corner line, jaws bulging past their end points), and every invalid
// input with its Status and message.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/deformation/parabola.hpp>
#include <netsketch/io/pts.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "test_data.hpp"

namespace {

using Eigen::Index;
using netsketch::Status;
using netsketch::StructureCurves;

constexpr double pi = 3.14159265358979323846;

template <typename T>
double tol() {
  return std::is_same_v<T, float> ? 2e-4 : 1e-9;
}

using netsketch_test::message_of;

netsketch::ParabolaSettings pure_least_squares() {
  netsketch::ParabolaSettings s;
  s.apex_regularization = 0.0;
  return s;
}

// A synthetic face whose curves are exact parabolas: the end points of a real-looking face, a
// random (d, h) per arc, and interior points at known, increasing curve parameters.
struct SyntheticFace {
  Eigen::Matrix2Xd shape;
  Eigen::VectorXd params;   // the true W^S
  Eigen::VectorXd t;        // true curve parameter of each landmark (0 off curves)
};

SyntheticFace synthetic_face(const StructureCurves<double>& sc, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SyntheticFace f;
  f.shape = Eigen::Matrix2Xd::Zero(2, sc.point_count());
  f.params = sc.make_parameters();
  f.t = Eigen::VectorXd::Zero(sc.point_count());
  for (Index j = 0; j < sc.point_count(); ++j)
    f.shape.col(j) = Eigen::Vector2d(300.0 * u(rng), 300.0 * u(rng));  // off-curve points
  for (Index k = 0; k < sc.curve_count(); ++k) {
    const auto& cv = sc.curve(k);
    const Index o = sc.curve_offset(k);
    const Eigen::Vector2d p0(60.0 + 80.0 * u(rng), 80.0 + 140.0 * u(rng));
    const double len = 30.0 + 150.0 * u(rng), ang = 0.4 * (u(rng) - 0.5);
    const Eigen::Vector2d p1 = p0 + len * Eigen::Vector2d(std::cos(ang), std::sin(ang));
    f.params.segment<2>(o) = p0;
    f.params.segment<2>(o + 2) = p1;
    f.shape.col(cv.ends[0]) = p0;
    f.shape.col(cv.ends[1]) = p1;
    for (int a = 0; a < sc.arc_count(k); ++a) {
      const double sign = a == 0 ? 1.0 : -1.0;
      const Eigen::Vector2d c(0.24 * (u(rng) - 0.5), sign * (0.05 + 0.35 * u(rng)));
      f.params.segment<2>(o + 4 + 2 * a) = c;
      const auto& list = a == 0 ? cv.upper : cv.lower;
      const double n = double(list.size());
      for (std::size_t i = 0; i < list.size(); ++i) {
        // Evenly spread, jittered: increasing, inside (0, 1).
        const double t = (double(i) + 0.25 + 0.5 * u(rng)) / n * 0.9 + 0.05;
        f.t(list[i]) = t;
        f.shape.col(list[i]) = sc.evaluate(f.params, k, a, t);
      }
    }
  }
  return f;
}

using netsketch_test::london;
using netsketch_test::london_ids;

}  // namespace

TEST_CASE("parabola: the W^S layout of iBUG 68") {
  const StructureCurves<double> sc(netsketch::ibug68());
  CHECK(sc.curve_count() == 8);
  CHECK(sc.parameter_count() == 4 * 6 + 4 * 8);
  CHECK(sc.arc_total() == 12);
  // Curve order is the layout's: brows, nose base, jaw (single), eyes, lips (double).
  const Index expected_offsets[] = {0, 6, 12, 18, 24, 32, 40, 48};
  for (Index k = 0; k < 8; ++k) {
    CHECK(sc.curve_offset(k) == expected_offsets[k]);
    CHECK(sc.arc_count(k) == (k < 4 ? 1 : 2));
  }
  CHECK(sc.arc_number(7, 1) == 11);
  CHECK(sc.sample_count(10) == 120);
  for (int j = 27; j <= 30; ++j) CHECK(sc.landmark_curve(j) == -1);  // the nose bridge
  CHECK(sc.landmark_curve(48) == 6);
  CHECK(sc.landmark_arc(48) == -1);  // an end point
  CHECK(sc.landmark_arc(50) == 0);
  CHECK(sc.landmark_arc(58) == 1);
  const auto t = StructureCurves<double>::interior_parameters(4);
  CHECK(t(0) == doctest::Approx(0.2));
  CHECK(t(3) == doctest::Approx(0.8));
}

TEST_CASE("parabola: the symmetric arc is y = 4 h t (1 - t) over the chord") {
  const StructureCurves<double> sc(netsketch::ibug68());
  Eigen::VectorXd w = sc.make_parameters();
  // Every curve from (10, 20) to (110, 20): unit 100 px, local y pointing up the image.
  for (Index k = 0; k < sc.curve_count(); ++k) {
    w.segment<4>(sc.curve_offset(k)) << 10, 20, 110, 20;
    w.segment<2>(sc.curve_offset(k) + 4) << 0.0, 0.3;
  }
  for (double t : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    const Eigen::Vector2d p = sc.evaluate(w, 0, 0, t);
    CHECK(p.x() == doctest::Approx(10 + 100 * t));
    CHECK(p.y() == doctest::Approx(20 - 100 * 4 * 0.3 * t * (1 - t)));
  }
  // d moves the apex along the chord: B(1/2) = (1/2 + d, h).
  w.segment<2>(4) << 0.1, 0.3;
  const Eigen::Vector2d apex = sc.evaluate(w, 0, 0, 0.5);
  CHECK(apex.x() == doctest::Approx(10 + 60));
  CHECK(apex.y() == doctest::Approx(20 - 30));
}

TEST_CASE("parabola: fit recovers the parameters of exact parabolas") {
  const StructureCurves<double> sc(netsketch::ibug68(), pure_least_squares());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    const SyntheticFace f = synthetic_face(sc, rng);
    Eigen::VectorXd w = sc.make_parameters();
    Eigen::Matrix3Xd coords = sc.make_coordinates();
    REQUIRE(sc.fit(f.shape, w, coords) == Status::ok);
    for (Index k = 0; k < sc.curve_count(); ++k) {
      const Index o = sc.curve_offset(k);
      CHECK((w.segment<4>(o) - f.params.segment<4>(o)).cwiseAbs().maxCoeff() == 0.0);
      // Four points (two ends, two interior) interpolate exactly but can admit a second
      // parabola: the eyes' c is checked through the interpolation below, the rest directly.
      const bool determined = sc.curve(k).upper.size() >= 3;
      for (int a = 0; a < sc.arc_count(k); ++a)
        if (determined)
          CHECK((w.segment<2>(o + 4 + 2 * a) - f.params.segment<2>(o + 4 + 2 * a))
                    .cwiseAbs()
                    .maxCoeff() < 1e-9);
    }
    for (Index j = 0; j < sc.point_count(); ++j) {
      if (sc.landmark_curve(j) < 0) continue;
      CHECK(coords.block<2, 1>(1, j).norm() < 1e-9);  // on the curve
      if (sc.landmark_arc(j) >= 0 && sc.curve(sc.landmark_curve(j)).upper.size() >= 3)
        CHECK(std::abs(coords(0, j) - f.t(j)) < 1e-9);
    }
  }
}

TEST_CASE_TEMPLATE("parabola: with Gaussian noise the error scales with the noise", T, float,
                   double) {
  const StructureCurves<T> sc(netsketch::ibug68(), pure_least_squares());
  const StructureCurves<double> sd(netsketch::ibug68(), pure_least_squares());
  std::mt19937 rng(5);
  for (double sigma : {0.0, 0.05, 0.5, 2.0}) {
    std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
    // The errors in units of sigma / chord: h is read off the points' distances from the chord;
    // d (where along the chord the apex sits) only through the slope of the arc, so its error
    // grows as the arc flattens and is compared in units of sigma / (chord |h|).
    double worst_h = 0.0, worst_d = 0.0, worst_abs = 0.0;
    for (int trial = 0; trial < 30; ++trial) {
      SyntheticFace f = synthetic_face(sd, rng);
      Eigen::Matrix2Xd noisy = f.shape;
      for (Index j = 0; j < noisy.cols(); ++j)
        if (sd.landmark_arc(j) >= 0 && sigma > 0)
          noisy.col(j) += Eigen::Vector2d(noise(rng), noise(rng));
      typename StructureCurves<T>::Parameters w = sc.make_parameters();
      REQUIRE(sc.fit(noisy.cast<T>(), w) == Status::ok);
      for (Index k = 0; k < sc.curve_count(); ++k) {
        if (sc.curve(k).upper.size() < 3) continue;
        const Index o = sc.curve_offset(k);
        const double chord = (f.params.segment<2>(o + 2) - f.params.segment<2>(o)).norm();
        for (int a = 0; a < sc.arc_count(k); ++a) {
          const Eigen::Vector2d truth = f.params.segment<2>(o + 4 + 2 * a);
          const Eigen::Vector2d err =
              (w.template segment<2>(o + 4 + 2 * a).template cast<double>() - truth).cwiseAbs();
          worst_abs = std::max(worst_abs, err.maxCoeff());
          if (sigma > 0) {
            worst_h = std::max(worst_h, err.y() * chord / sigma);
            worst_d = std::max(worst_d, err.x() * chord * std::abs(truth.y()) / sigma);
          }
        }
      }
    }
    if (sigma == 0.0) {
      CHECK(worst_abs < (std::is_same_v<T, float> ? 1e-4 : 1e-9));
    } else {
      MESSAGE("sigma " << sigma << ": max |dh| chord / sigma = " << worst_h
                       << ", max |dd| chord |h| / sigma = " << worst_d);
      // Bounds on the CONVERGED least-squares estimate. With each landmark's own t free, the
      // estimate at sigma = 2 px on 3-5 point arcs errs in h by up to ~10 sigma / chord; an
      // earlier 60-iteration cap stopped some fits early, nearer their start, which hid that.
      CHECK(worst_h < 12.0);
      CHECK(worst_d < 6.0);
    }
  }
}

TEST_CASE_TEMPLATE("parabola: evaluate, sample and synthesize round trips", T, float, double) {
  const StructureCurves<T> sc(netsketch::ibug68());
  const auto ids = london_ids();
  for (std::size_t i = 0; i < ids.size(); i += 9) {
    const netsketch::Shape<T> face = london("neutral", ids[i]).cast<T>();
    typename StructureCurves<T>::Parameters w = sc.make_parameters();
    typename StructureCurves<T>::Coordinates coords = sc.make_coordinates();
    REQUIRE(sc.fit(face, w, coords) == Status::ok);
    // synthesize(fit(S), coordinates(S)) is S.
    netsketch::Shape<T> back = face;
    back.setConstant(T(-1));
    REQUIRE(sc.synthesize(w, coords, back) == Status::ok);
    for (Index j = 0; j < face.cols(); ++j) {
      if (sc.landmark_curve(j) < 0) {
        CHECK(back.col(j) == netsketch::Shape<T>::Constant(2, 1, T(-1)));  // left alone
      } else {
        CHECK((back.col(j) - face.col(j)).norm() < 1000 * tol<T>());
      }
    }
    // sample() is evaluate() at the same t, block by block; t = 0 and 1 give the end points.
    Eigen::Matrix<T, Eigen::Dynamic, 1> t(5);
    t << T(0), T(0.2), T(0.5), T(0.7), T(1);
    Eigen::Matrix<T, 2, Eigen::Dynamic> samples(2, sc.sample_count(5));
    REQUIRE(sc.sample(w, t, samples) == Status::ok);
    for (Index k = 0; k < sc.curve_count(); ++k)
      for (int a = 0; a < sc.arc_count(k); ++a) {
        const Index base = sc.arc_number(k, a) * 5;
        for (Index m = 0; m < 5; ++m)
          CHECK((samples.col(base + m) - sc.evaluate(w, k, a, t(m))).norm() <= 0);
        CHECK((samples.col(base) - face.col(sc.curve(k).ends[0])).norm() < 1000 * tol<T>());
        CHECK((samples.col(base + 4) - face.col(sc.curve(k).ends[1])).norm() < 1000 * tol<T>());
      }
  }
}

TEST_CASE_TEMPLATE("parabola: fit is similarity equivariant", T, float, double) {
  const StructureCurves<T> sc(netsketch::ibug68());
  const auto ids = london_ids();
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < ids.size(); i += 16) {
    const netsketch::Shape<T> face = london("smiling", ids[i]).cast<T>();
    const netsketch::Similarity<T> g(T(std::exp(0.8 * u(rng))), T(pi * u(rng)),
                                     Eigen::Matrix<T, 2, 1>(T(500 * u(rng)), T(500 * u(rng))));
    netsketch::Shape<T> moved(2, face.cols());
    REQUIRE(g.apply(face, moved) == Status::ok);
    typename StructureCurves<T>::Parameters w = sc.make_parameters(), wm = sc.make_parameters();
    REQUIRE(sc.fit(face, w) == Status::ok);
    REQUIRE(sc.fit(moved, wm) == Status::ok);
    for (Index k = 0; k < sc.curve_count(); ++k) {
      const Index o = sc.curve_offset(k);
      for (int e = 0; e < 2; ++e) {
        Eigen::Matrix<T, 2, 1> p = w.template segment<2>(o + 2 * e), q;
        q = g.scale() * (g.rotation() * p) + g.translation();
        CHECK((q - wm.template segment<2>(o + 2 * e)).norm() < 3000 * tol<T>());
      }
      // The arcs are scale-free: identical up to the fit's convergence.
      const Index na = 2 * sc.arc_count(k);
      CHECK((w.segment(o + 4, na) - wm.segment(o + 4, na)).cwiseAbs().maxCoeff() <
            (std::is_same_v<T, float> ? 2e-3 : 1e-7));
    }
  }
}

TEST_CASE("parabola: difference and add_difference are local-frame inverses") {
  const StructureCurves<double> sc(netsketch::ibug68());
  const auto ids = london_ids();
  const auto a = sc.fit(london("neutral", ids[0]));
  const auto b = sc.fit(london("smiling", ids[0]));
  Eigen::VectorXd delta = sc.make_parameters(), back = sc.make_parameters();
  REQUIRE(sc.difference(a, b, delta) == Status::ok);
  REQUIRE(sc.add_difference(a, delta, back) == Status::ok);
  CHECK((back - b).cwiseAbs().maxCoeff() < 1e-9);
  // No change is exactly zero, and adding zero is exactly the identity.
  REQUIRE(sc.difference(a, a, delta) == Status::ok);
  CHECK(delta.cwiseAbs().maxCoeff() == 0.0);
  REQUIRE(sc.add_difference(b, delta, back) == Status::ok);
  CHECK(back == b);
  // In place.
  REQUIRE(sc.difference(a, b, delta) == Status::ok);
  back = a;
  REQUIRE(sc.add_difference(back, delta, back) == Status::ok);
  CHECK((back - b).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("parabola: all 164 real London faces fit, with sane residuals") {
  const StructureCurves<double> sc(netsketch::ibug68());
  const auto ids = london_ids();
  REQUIRE(ids.size() == 82);
  int faces = 0, closed_mouths = 0, smiles_below_corners = 0, jaw_outside = 0;
  std::vector<double> worst(8, 0.0);
  for (const char* set : {"neutral", "smiling"})
    for (const auto& id : ids) {
      const Eigen::Matrix2Xd face = london(set, id);
      Eigen::VectorXd w = sc.make_parameters();
      Eigen::Matrix3Xd coords = sc.make_coordinates();
      REQUIRE(sc.fit(face, w, coords) == Status::ok);
      CHECK(w.allFinite());
      ++faces;
      for (Index k = 0; k < 8; ++k) {
        const auto& cv = sc.curve(k);
        double rms = 0.0;
        int count = 0;
        for (const auto* list : {&cv.upper, &cv.lower})
          for (int j : *list) {
            rms += coords.block<2, 1>(1, j).squaredNorm();
            ++count;
          }
        worst[std::size_t(k)] = std::max(worst[std::size_t(k)], std::sqrt(rms / count));
      }
      // Closed mouth: dlib puts the inner lips on top of each other; the two arcs then fit the
      // same points and agree.
      if ((face.col(62) - face.col(66)).norm() == 0.0) {
        ++closed_mouths;
        const Index o = sc.curve_offset(7);
        if ((face.col(61) - face.col(67)).norm() == 0.0 &&
            (face.col(63) - face.col(65)).norm() == 0.0)
          CHECK((w.segment<2>(o + 4) - w.segment<2>(o + 6)).norm() < 1e-9);
      }
      // A smile lifting the corners: the upper lip's fitted height may be negative, and then
      // part of the upper lip lies below the corner line.
      {
        const Index o = sc.curve_offset(6);
        const auto f = sc.frame(w, 6);
        if (w(o + 5) < 0.0) {
          ++smiles_below_corners;
          double lowest = 1.0;
          for (int j : sc.curve(6).upper) lowest = std::min(lowest, f.to_local(face.col(j)).y());
          CHECK(lowest < 0.0);
        }
      }
      // The jaw below the ears bulges past its end points.
      {
        const auto f = sc.frame(w, 3);
        const Eigen::Vector2d l1 = f.to_local(face.col(1)), l15 = f.to_local(face.col(15));
        jaw_outside += l1.x() < 0.0 || l15.x() > 1.0;
      }
    }
  CHECK(faces == 164);
  MESSAGE("closed mouths " << closed_mouths << ", negative upper-lip heights "
                           << smiles_below_corners << ", jaw past its ends " << jaw_outside);
  CHECK(closed_mouths > 0);
  CHECK(smiles_below_corners > 0);
  CHECK(jaw_outside > 0);
  // RMS residual per curve in units of its end-point distance: the lids and brows are parabolas
  // to a few percent; the jaw is the poorest (a U, not a parabola).
  for (Index k = 0; k < 8; ++k) {
    MESSAGE(sc.curve(k).name << ": worst RMS residual " << worst[std::size_t(k)]);
    CHECK(worst[std::size_t(k)] < (k == 3 ? 0.12 : 0.05));
  }
}

TEST_CASE("parabola: invalid input gives a Status, the throwing forms name the argument") {
  const StructureCurves<double> sc(netsketch::ibug68());
  const Eigen::Matrix2Xd face = london("neutral", london_ids()[0]);
  Eigen::VectorXd w = sc.make_parameters();
  w.setConstant(7.0);
  const Eigen::VectorXd untouched = w;

  Eigen::Matrix2Xd nan = face;
  nan(1, 5) = std::numeric_limits<double>::quiet_NaN();
  CHECK(sc.fit(nan, w) == Status::non_finite_input);
  CHECK(message_of([&] { (void)sc.fit(nan); }, Status::non_finite_input) ==
        "shape: landmark 5 is not finite");
  const Eigen::Matrix2Xd short_face = face.leftCols(67);
  CHECK(sc.fit(short_face, w) == Status::size_mismatch);
  CHECK(message_of([&] { (void)sc.fit(short_face); }, Status::size_mismatch) ==
        "shape: expected 2 x 68 (68 landmarks), got 2 x 67");
  Eigen::Matrix2Xd closed_jaw = face;
  closed_jaw.col(16) = closed_jaw.col(0);
  CHECK(sc.fit(closed_jaw, w) == Status::degenerate_input);
  CHECK(message_of([&] { (void)sc.fit(closed_jaw); }, Status::degenerate_input) ==
        "shape: curve 'jaw': end points 0 and 16 coincide");
  Eigen::VectorXd short_w(10);
  CHECK(sc.fit(face, short_w) == Status::size_mismatch);
  Eigen::Matrix3Xd short_coords(3, 10);
  CHECK(sc.fit(face, w, short_coords) == Status::size_mismatch);
  CHECK(w == untouched);

  REQUIRE(sc.fit(face, w) == Status::ok);
  Eigen::Vector2d p(1, 2);
  CHECK(sc.evaluate(w, 8, 0, 0.5, p) == Status::invalid_parameter);
  CHECK(sc.evaluate(w, 0, 1, 0.5, p) == Status::invalid_parameter);  // a single parabola
  CHECK(sc.evaluate(w, 0, 0, std::numeric_limits<double>::infinity(), p) ==
        Status::non_finite_input);
  CHECK(p == Eigen::Vector2d(1, 2));
  CHECK(std::isnan(sc.evaluate(w, -1, 0, 0.5).x()));
  Eigen::VectorXd bad_w = w;
  bad_w(sc.curve_offset(6) + 5) = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd t = StructureCurves<double>::interior_parameters(4);
  Eigen::Matrix2Xd samples = Eigen::Matrix2Xd::Zero(2, sc.sample_count(4));
  CHECK(sc.sample(bad_w, t, samples) == Status::non_finite_input);
  CHECK(samples.isZero());
  Eigen::Matrix2Xd short_samples(2, 3);
  CHECK(sc.sample(w, t, short_samples) == Status::size_mismatch);
  bad_w = w;
  bad_w.segment<2>(sc.curve_offset(2) + 2) = bad_w.segment<2>(sc.curve_offset(2));
  CHECK(sc.sample(bad_w, t, samples) == Status::degenerate_input);

  // Set-up errors throw with the offending setting or layout element.
  netsketch::ParabolaSettings s;
  s.max_iterations = 0;
  CHECK(message_of([&] { StructureCurves<double> x(netsketch::ibug68(), s); },
                   Status::invalid_parameter) ==
        "settings.max_iterations: expected at least 1, got 0");
  s = {};
  s.apex_regularization = -1.0;
  CHECK(message_of([&] { StructureCurves<double> x(netsketch::ibug68(), s); },
                   Status::invalid_parameter)
            .rfind("settings.apex_regularization: expected a finite number >= 0", 0) == 0);
  netsketch::Layout shared = netsketch::ibug68();
  shared.curves[0].upper = {18, 19, 20, 36};
  CHECK(message_of([&] { StructureCurves<double> x(shared); }, Status::invalid_parameter) ==
        "layout 'ibug68': landmark 36 is on curves 'right_brow' and 'right_eye' (structure "
        "curves need each landmark on one curve at most)");
  netsketch::Layout none = netsketch::ibug68();
  none.curves.clear();
  CHECK(message_of([&] { StructureCurves<double> x(none); }, Status::invalid_parameter) ==
        "layout 'ibug68': has no structure curves");
}

// Regressions from an adversarial review: each failed before its fix.
TEST_CASE("parabola: review regressions") {
  using V = Eigen::Vector2d;
  SUBCASE("a noisy 15-point arc converges within the default iteration budget") {
    const std::vector<V> q = {
        V(0.040316476967057271, -0.082029855021941697), V(0.21706967572405064, -0.026249524101110294),
        V(0.3183558311734766, -0.080338989590028914),   V(0.46082690343546057, 0.068543015036900967),
        V(0.4154885499783193, 0.0027075368922446497),   V(0.38119680244131515, -0.025306107953827952),
        V(0.53169100366439237, 0.096701281374813194),   V(0.70166450829664484, -0.041236914650561174),
        V(0.66943693420340977, -0.047279323325355616),  V(0.7456124157716576, 0.041563527605995687),
        V(0.79007981786843928, -0.051875185599254803),  V(0.84332001818055524, 0.04702810003683694),
        V(0.89016826358240586, -0.0073112322935449461), V(0.90210658301030044, 0.023203410902012975),
        V(0.99379788934396496, -0.060698428261847431)};
    netsketch::Layout layout;
    layout.name = "arc17";
    layout.point_count = 17;
    layout.eye_corners = {{0, 16}};
    netsketch::Component all;
    all.name = "all";
    for (int i = 0; i < 17; ++i) all.points.push_back(i);
    layout.components = {all};
    netsketch::StructureCurve arc;
    arc.name = "arc";
    arc.ends = {{0, 16}};
    for (int i = 1; i <= 15; ++i) arc.upper.push_back(i);
    layout.curves = {arc};
    Eigen::Matrix2Xd face(2, 17);
    face.col(0) = V(0, 0);
    face.col(16) = V(100, 0);
    for (int i = 0; i < 15; ++i) face.col(i + 1) = V(100 * q[std::size_t(i)].x(), -100 * q[std::size_t(i)].y());
    netsketch::ParabolaSettings many;
    many.max_iterations = 100000;
    StructureCurves<double> by_default(layout), exhaustive(layout, many);
    auto w = by_default.make_parameters(), w_ref = exhaustive.make_parameters();
    REQUIRE(by_default.fit(face, w) == Status::ok);
    REQUIRE(exhaustive.fit(face, w_ref) == Status::ok);
    CHECK((w - w_ref).cwiseAbs().maxCoeff() <= 1e-6);
  }
  SUBCASE("huge and tiny coordinates fit like the unscaled face") {
    const Eigen::Matrix2Xd face = london("neutral", "001");
    StructureCurves<double> curves(netsketch::ibug68());
    auto w = curves.make_parameters(), ws = curves.make_parameters();
    REQUIRE(curves.fit(face, w) == Status::ok);
    for (const double scale : {1e153, 1e-160}) {
      REQUIRE_MESSAGE(curves.fit(Eigen::Matrix2Xd(face * scale), ws) == Status::ok, "scale " << scale);
      for (Eigen::Index k = 0; k < curves.curve_count(); ++k) {
        const Eigen::Index o = curves.curve_offset(k);
        for (int a = 0; a < curves.arc_count(k); ++a)
          CHECK(std::abs(ws(o + 4 + 2 * a) - w(o + 4 + 2 * a)) +
                    std::abs(ws(o + 5 + 2 * a) - w(o + 5 + 2 * a)) <= 1e-6);
      }
    }
    StructureCurves<float> single(netsketch::ibug68());
    auto wf = single.make_parameters();
    REQUIRE(single.fit(Eigen::Matrix2Xf((face * 1e18).cast<float>()), wf) == Status::ok);
    CHECK(std::abs(double(wf(4)) - w(4)) <= 1e-3);
  }
}
