// Tests for deformation/parabola_offset.hpp: the policy interface, exact identity for a zero
// change, a real neighbour's smile widening a DIFFERENT face's mouth by the neighbour's relative
// amount, similarity equivariance (of the query) and invariance (of the example pair), the
// parameter-space entry, the nose-bridge anchor rule, and invalid input.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/deformation/concepts.hpp>
#include <netsketch/deformation/parabola_offset.hpp>
#include <netsketch/io/pts.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "test_data.hpp"

namespace {

using Eigen::Dynamic;
using Eigen::Index;
using netsketch::ParabolaOffset;
using netsketch::Status;

static_assert(netsketch::is_deformation_v<ParabolaOffset<double>>);
static_assert(netsketch::is_deformation_v<ParabolaOffset<float, 68>>);
static_assert(netsketch::assert_deformation<ParabolaOffset<double, 68>>());

template <typename T, int N>
struct Sized {
  using Scalar = T;
  static constexpr int n = N;
};
using Float68 = Sized<float, 68>;
using FloatDyn = Sized<float, Dynamic>;
using Double68 = Sized<double, 68>;
using DoubleDyn = Sized<double, Dynamic>;

using netsketch_test::message_of;

using netsketch_test::london;
using netsketch_test::london_ids;

// A neighbour's pair in the canonical frame (both faces by the neutral's transform).
netsketch::NormalizedPair<double> pair_of(const std::string& id) {
  return netsketch::normalize_pair(london("neutral", id), london("smiling", id),
                                   netsketch::ibug68());
}

// Another face, in the canonical frame by its own eye corners.
Eigen::Matrix2Xd aligned_neutral(const std::string& id) {
  const Eigen::Matrix2Xd face = london("neutral", id);
  const auto g = netsketch::canonical_transform(face, netsketch::ibug68());
  return g.apply(face);
}

double corner_distance(const Eigen::Ref<const Eigen::Matrix2Xd>& s) {
  return (s.col(54) - s.col(48)).norm();
}

}  // namespace

TYPE_TO_STRING(Float68);
TYPE_TO_STRING(FloatDyn);
TYPE_TO_STRING(Double68);
TYPE_TO_STRING(DoubleDyn);

TEST_CASE_TEMPLATE("parabola_offset: a zero change leaves any face exactly unchanged", C, Float68,
                   FloatDyn, Double68, DoubleDyn) {
  using T = typename C::Scalar;
  using Policy = ParabolaOffset<T, C::n>;
  const auto ids = london_ids();
  const netsketch::Shape<T, C::n> source = pair_of(ids[0]).neutral.cast<T>();
  const Policy policy(source);
  auto ws = policy.make_workspace();
  netsketch::Shape<T, C::n> out(2, 68);
  // Before any fit the workspace holds no change; after fitting the source itself, neither.
  for (int round = 0; round < 2; ++round) {
    if (round == 1) REQUIRE(policy.fit(source, ws) == Status::ok);
    for (std::size_t i = 1; i < ids.size(); i += 7) {
      const netsketch::Shape<T, C::n> query = london("smiling", ids[i]).cast<T>();
      REQUIRE(policy.apply(ws, query, out) == Status::ok);
      CHECK(out == query);
    }
  }
  const auto w = policy.curves().fit(source);
  typename Policy::Parameters w_out = w;
  w_out.setZero();
  REQUIRE(policy.apply_parameters(ws, w, w_out) == Status::ok);
  CHECK(w_out == w);
}

TEST_CASE_TEMPLATE("parabola_offset: a neighbour's smile widens another mouth by its relative "
                   "amount", C, Float68, Double68, DoubleDyn) {
  using T = typename C::Scalar;
  const auto ids = london_ids();
  const double tol = std::is_same_v<T, float> ? 1e-5 : 1e-9;
  int widened = 0;
  for (std::size_t i = 0; i < 12; ++i) {
    const auto pair = pair_of(ids[i]);
    const netsketch::Shape<T, C::n> neu = pair.neutral.cast<T>(), exp = pair.expression.cast<T>();
    const ParabolaOffset<T, C::n> policy(neu);
    auto ws = policy.make_workspace();
    REQUIRE(policy.fit(exp, ws) == Status::ok);
    const double ratio = corner_distance(pair.expression) / corner_distance(pair.neutral);
    widened += ratio > 1.0;
    // Applied to a different person's face (in its own frame, and raw in pixels: the change is
    // scale-free either way).
    const std::string other = ids[ids.size() - 1 - i];
    for (const Eigen::Matrix2Xd& target : {aligned_neutral(other), london("neutral", other)}) {
      const netsketch::Shape<T, C::n> q = target.cast<T>();
      netsketch::Shape<T, C::n> out(2, 68);
      REQUIRE(policy.apply(ws, q, out) == Status::ok);
      const double got =
          corner_distance(out.template cast<double>()) / corner_distance(q.template cast<double>());
      CHECK(got == doctest::Approx(ratio).epsilon(tol));
      // The mouth corners also turn by the neighbour's angle, relative to the query's chord.
      const Eigen::Vector2d a = pair.neutral.col(54) - pair.neutral.col(48),
                            b = pair.expression.col(54) - pair.expression.col(48);
      const Eigen::Vector2d qa = (q.col(54) - q.col(48)).template cast<double>(),
                            qb = (out.col(54) - out.col(48)).template cast<double>();
      const double turn = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
      const double qturn = std::atan2(qa.x() * qb.y() - qa.y() * qb.x(), qa.dot(qb));
      CHECK(qturn == doctest::Approx(turn).epsilon(std::is_same_v<T, float> ? 1e-3 : 1e-9));
    }
    // On the neighbour's own neutral the end points land on its expression's end points.
    netsketch::Shape<T, C::n> self(2, 68);
    REQUIRE(policy.apply(ws, neu, self) == Status::ok);
    for (Index k = 0; k < policy.curves().curve_count(); ++k)
      for (int e : policy.curves().curve(k).ends)
        CHECK((self.col(e) - exp.col(e)).template cast<double>().norm() < 1e4 * tol);
  }
  CHECK(widened >= 10);  // London smiles do widen the mouth
}

TEST_CASE_TEMPLATE("parabola_offset: equivariant in the query, invariant to the example's frame",
                   T, float, double) {
  const auto ids = london_ids();
  const double tol = std::is_same_v<T, float> ? 2e-3 : 1e-8;
  const auto pair = pair_of(ids[3]);
  const netsketch::Shape<T> neu = pair.neutral.cast<T>(), exp = pair.expression.cast<T>();
  const ParabolaOffset<T> policy(neu);
  auto ws = policy.make_workspace();
  REQUIRE(policy.fit(exp, ws) == Status::ok);
  const netsketch::Shape<T> q = london("neutral", ids[40]).cast<T>();
  netsketch::Shape<T> out(2, 68);
  REQUIRE(policy.apply(ws, q, out) == Status::ok);
  const double size = corner_distance(q.template cast<double>());
  for (const auto& g :
       {netsketch::Similarity<T>(T(1), T(0), Eigen::Matrix<T, 2, 1>(T(-300), T(125))),
        netsketch::Similarity<T>(T(1), T(0.7), Eigen::Matrix<T, 2, 1>::Zero()),
        netsketch::Similarity<T>(T(0.37), T(-2.5), Eigen::Matrix<T, 2, 1>(T(40), T(-90)))}) {
    // Moving the query moves the result the same way.
    netsketch::Shape<T> gq(2, 68), g_out(2, 68), out_gq(2, 68);
    REQUIRE(g.apply(q, gq) == Status::ok);
    REQUIRE(g.apply(out, g_out) == Status::ok);
    REQUIRE(policy.apply(ws, gq, out_gq) == Status::ok);
    CHECK((out_gq - g_out).template cast<double>().cwiseAbs().maxCoeff() <
          tol * size * double(g.scale()));
    // Moving the example pair (both faces, one transform) changes nothing.
    netsketch::Shape<T> gn(2, 68), ge(2, 68), out2(2, 68);
    REQUIRE(g.apply(neu, gn) == Status::ok);
    REQUIRE(g.apply(exp, ge) == Status::ok);
    const ParabolaOffset<T> moved(gn);
    auto ws2 = moved.make_workspace();
    REQUIRE(moved.fit(ge, ws2) == Status::ok);
    REQUIRE(moved.apply(ws2, q, out2) == Status::ok);
    CHECK((out2 - out).template cast<double>().cwiseAbs().maxCoeff() < tol * size);
  }
}

TEST_CASE("parabola_offset: parameter space agrees with the landmark path") {
  const auto ids = london_ids();
  const auto pair = pair_of(ids[5]);
  const ParabolaOffset<double> policy(pair.neutral);
  auto ws = policy.make_workspace();
  REQUIRE(policy.fit(pair.expression, ws) == Status::ok);
  const auto& sc = policy.curves();
  // W_i^neu (+) delta is W_i^exp.
  Eigen::VectorXd w = sc.make_parameters();
  REQUIRE(policy.apply_parameters(ws, policy.source_parameters(), w) == Status::ok);
  CHECK((w - ws.expression).cwiseAbs().maxCoeff() < 1e-9);
  // On another face: the end points agree exactly with apply(); the re-fitted arcs of the moved
  // landmarks agree with the offset arcs up to how the fit re-projects t (a few hundredths of
  // the end-point distance).
  const Eigen::Matrix2Xd q = aligned_neutral(ids[50]);
  Eigen::Matrix2Xd out(2, 68);
  REQUIRE(policy.apply(ws, q, out) == Status::ok);
  const auto wq = sc.fit(q);
  REQUIRE(policy.apply_parameters(ws, wq, w) == Status::ok);
  const auto w_out = sc.fit(out);
  for (Index k = 0; k < sc.curve_count(); ++k) {
    const Index o = sc.curve_offset(k);
    CHECK((w.segment<4>(o) - w_out.segment<4>(o)).cwiseAbs().maxCoeff() < 1e-9);
    for (int a = 0; a < sc.arc_count(k); ++a)
      CHECK((w.segment<2>(o + 4 + 2 * a) - w_out.segment<2>(o + 4 + 2 * a)).norm() < 0.05);
  }
  // In place.
  Eigen::VectorXd inplace = wq;
  REQUIRE(policy.apply_parameters(ws, inplace, inplace) == Status::ok);
  CHECK(inplace == w);
}

TEST_CASE("parabola_offset: the nose bridge follows the nose base rigidly") {
  const auto ids = london_ids();
  const auto pair = pair_of(ids[7]);
  const ParabolaOffset<double> policy(pair.neutral);
  for (int j = 27; j <= 30; ++j) CHECK(policy.anchor_curve(j) == 2);  // nose_base
  CHECK(policy.anchor_curve(33) == 2);
  CHECK(policy.anchor_curve(0) == 3);
  auto ws = policy.make_workspace();
  REQUIRE(policy.fit(pair.expression, ws) == Status::ok);
  const Eigen::Matrix2Xd q = aligned_neutral(ids[60]);
  Eigen::Matrix2Xd out(2, 68);
  REQUIRE(policy.apply(ws, q, out) == Status::ok);
  // The similarity that moves 31 and 35 moves 27-30 too.
  const auto g = netsketch::similarity_procrustes(
      Eigen::Matrix2d((Eigen::Matrix2d() << q.col(31), q.col(35)).finished()),
      Eigen::Matrix2d((Eigen::Matrix2d() << out.col(31), out.col(35)).finished()));
  for (int j = 27; j <= 30; ++j) {
    const Eigen::Vector2d p = q.col(j);
    CHECK((g.scale() * (g.rotation() * p) + g.translation() - out.col(j)).norm() < 1e-9);
  }
}

TEST_CASE("parabola_offset: aliasing query and out") {
  const auto ids = london_ids();
  const auto pair = pair_of(ids[9]);
  const ParabolaOffset<double> policy(pair.neutral);
  auto ws = policy.make_workspace();
  REQUIRE(policy.fit(pair.expression, ws) == Status::ok);
  const Eigen::Matrix2Xd q = aligned_neutral(ids[30]);
  Eigen::Matrix2Xd out(2, 68), inplace = q;
  REQUIRE(policy.apply(ws, q, out) == Status::ok);
  REQUIRE(policy.apply(ws, inplace, inplace) == Status::ok);
  CHECK(inplace == out);
}

TEST_CASE("parabola_offset: invalid input gives a Status and leaves outputs alone") {
  const auto ids = london_ids();
  const auto pair = pair_of(ids[1]);
  const ParabolaOffset<double> policy(pair.neutral);
  auto ws = policy.make_workspace();
  REQUIRE(policy.fit(pair.expression, ws) == Status::ok);
  const auto ws_before = ws;

  Eigen::Matrix2Xd nan = pair.expression;
  nan(0, 40) = std::numeric_limits<double>::quiet_NaN();
  CHECK(policy.fit(nan, ws) == Status::non_finite_input);
  CHECK(policy.fit(Eigen::Matrix2Xd(pair.expression.leftCols(60)), ws) == Status::size_mismatch);
  Eigen::Matrix2Xd closed = pair.expression;
  closed.col(54) = closed.col(48);
  CHECK(policy.fit(closed, ws) == Status::degenerate_input);
  CHECK(ws.delta == ws_before.delta);
  CHECK(ws.expression == ws_before.expression);

  Eigen::Matrix2Xd out = Eigen::Matrix2Xd::Constant(2, 68, 5.0);
  CHECK(policy.apply(ws, nan, out) == Status::non_finite_input);
  CHECK(policy.apply(ws, closed, out) == Status::degenerate_input);
  Eigen::Matrix2Xd short_out(2, 67);
  CHECK(policy.apply(ws, pair.neutral, short_out) == Status::size_mismatch);
  auto empty = ws;
  empty.delta.resize(3);
  CHECK(policy.apply(empty, pair.neutral, out) == Status::size_mismatch);
  CHECK((out.array() == 5.0).all());

  CHECK(message_of([&] { ParabolaOffset<double> p(pair.neutral.leftCols(67)); },
                   Status::size_mismatch) == "source: expected 2 x 68 (68 landmarks), got 2 x 67");
  CHECK(message_of([&] { ParabolaOffset<double> p(nan); }, Status::non_finite_input) ==
        "source: landmark 40 is not finite");
  CHECK(message_of([&] { ParabolaOffset<double> p(closed); }, Status::degenerate_input) ==
        "source: curve 'outer_mouth': end points 48 and 54 coincide");
  netsketch::Layout small = netsketch::ibug68();
  small.point_count = 70;
  CHECK(message_of([&] { ParabolaOffset<double, 68> p(pair.neutral, small); },
                   Status::size_mismatch) ==
        "layout 'ibug68': has 70 points, the policy was instantiated for N = 68");
}
