// Tests for core/sketch.hpp: stroke_points concatenates the strokes in order,
// assign_points puts (warped) points back exactly and refuses a wrong size or a non-finite point
// without touching the sketch, and validate_sketch / check_sketch agree on every kind of bad
// sketch, naming the stroke.
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <netsketch/core/sketch.hpp>
#include <string>
#include <vector>

#include "test_errors.hpp"

namespace {

using netsketch::Sketch;
using netsketch::Status;
using netsketch::Stroke;
using netsketch::StrokeKind;

// Three strokes of 3, 4 (a cubic) and 1 point, each point numbered by its place in the
// concatenation so that an order mistake shows.
template <typename T>
Sketch<T> small_sketch() {
  Sketch<T> s;
  const int sizes[3] = {3, 4, 1};
  int next = 0;
  for (int i = 0; i < 3; ++i) {
    Stroke<T> st;
    st.points.resize(2, sizes[i]);
    for (Eigen::Index j = 0; j < st.points.cols(); ++j, ++next)
      st.points.col(j) << T(next), T(100 + next);
    st.kind = i == 1 ? StrokeKind::cubic_bezier : StrokeKind::polyline;
    st.closed = i == 0;
    st.width = 1.5 + i;
    st.layer = 2 - i;
    st.name = "s" + std::to_string(i);
    s.strokes.push_back(st);
  }
  s.landmarks = Eigen::Matrix<T, 2, Eigen::Dynamic>::Random(2, 5);
  s.width = 200;
  s.height = 100;
  return s;
}

template <typename T>
bool same(const Sketch<T>& a, const Sketch<T>& b) {
  if (a.strokes.size() != b.strokes.size() || a.landmarks != b.landmarks || a.width != b.width ||
      a.height != b.height)
    return false;
  for (std::size_t i = 0; i < a.strokes.size(); ++i) {
    const auto &x = a.strokes[i], &y = b.strokes[i];
    if (x.kind != y.kind || x.points != y.points || x.closed != y.closed || x.width != y.width ||
        x.layer != y.layer || x.color != y.color || x.name != y.name)
      return false;
  }
  return true;
}

}  // namespace

TEST_CASE_TEMPLATE("core/sketch: point_count and stroke_points concatenate in stroke order", T,
                   float, double) {
  const Sketch<T> s = small_sketch<T>();
  CHECK(s.point_count() == 8);
  const Eigen::Matrix<T, 2, Eigen::Dynamic> all = s.stroke_points();
  REQUIRE(all.cols() == 8);
  for (Eigen::Index j = 0; j < 8; ++j) {
    CHECK(all(0, j) == T(j));
    CHECK(all(1, j) == T(100 + j));
  }
  CHECK(Sketch<T>{}.point_count() == 0);
  CHECK(Sketch<T>{}.stroke_points().cols() == 0);
  CHECK(netsketch::validate_sketch(s) == Status::ok);
}

TEST_CASE_TEMPLATE("core/sketch: stroke_ranges cover stroke_points in order, with each stroke's drawing", T,
                   float, double) {
  const Sketch<T> s = small_sketch<T>();
  const std::vector<netsketch::StrokeRange> ranges = s.stroke_ranges();
  const Eigen::Matrix<T, 2, Eigen::Dynamic> all = s.stroke_points();
  REQUIRE(ranges.size() == s.strokes.size());
  Eigen::Index next = 0;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    CAPTURE(i);
    const netsketch::StrokeRange& r = ranges[i];
    CHECK(r.first == next);  // contiguous, in stroke order
    CHECK(r.count == s.strokes[i].points.cols());
    CHECK(all.middleCols(r.first, r.count) == s.strokes[i].points);
    CHECK(r.kind == s.strokes[i].kind);
    CHECK(r.closed == s.strokes[i].closed);
    CHECK(r.width == s.strokes[i].width);
    CHECK(r.layer == s.strokes[i].layer);
    next += r.count;
  }
  CHECK(next == s.point_count());  // the whole buffer, nothing more
  CHECK(Sketch<T>{}.stroke_ranges().empty());
}

TEST_CASE_TEMPLATE("core/sketch: assign_points puts the points back and keeps the rest", T,
                   float, double) {
  Sketch<T> s = small_sketch<T>();
  const Sketch<T> before = s;
  // A warp: any map of the points; here an affine one, applied to the concatenation.
  Eigen::Matrix<T, 2, 2> a;
  a << T(0.9), T(-0.2), T(0.3), T(1.1);
  const Eigen::Matrix<T, 2, Eigen::Dynamic> warped =
      (a * s.stroke_points()).colwise() + Eigen::Matrix<T, 2, 1>(T(5), T(-7));
  REQUIRE(s.assign_points(warped) == Status::ok);
  CHECK(s.stroke_points() == warped);
  for (std::size_t i = 0; i < s.strokes.size(); ++i) {
    CHECK(s.strokes[i].points.cols() == before.strokes[i].points.cols());
    CHECK(s.strokes[i].kind == before.strokes[i].kind);
    CHECK(s.strokes[i].closed == before.strokes[i].closed);
    CHECK(s.strokes[i].width == before.strokes[i].width);
    CHECK(s.strokes[i].layer == before.strokes[i].layer);
    CHECK(s.strokes[i].name == before.strokes[i].name);
  }
  CHECK(s.landmarks == before.landmarks);
  // Back again: the identity round trip is exact.
  REQUIRE(s.assign_points(before.stroke_points()) == Status::ok);
  CHECK(same(s, before));
  // Expressions, maps, blocks and the other scalar type are accepted.
  REQUIRE(s.assign_points(T(2) * before.stroke_points()) == Status::ok);
  CHECK(s.stroke_points() == T(2) * before.stroke_points());
  Eigen::Matrix<T, 2, Eigen::Dynamic> wide(2, 10);
  wide.setZero();
  wide.middleCols(1, 8) = before.stroke_points();
  REQUIRE(s.assign_points(wide.middleCols(1, 8)) == Status::ok);
  CHECK(same(s, before));
  const Eigen::Matrix2Xd other = before.stroke_points().template cast<double>();
  REQUIRE(s.assign_points(other) == Status::ok);
  CHECK(same(s, before));
  Eigen::MatrixX<T> dynamic_rows = before.stroke_points();
  REQUIRE(s.assign_points(dynamic_rows) == Status::ok);
  CHECK(same(s, before));
}

TEST_CASE_TEMPLATE(
    "core/sketch: assign_points refuses a wrong size or a non-finite point "
    "and leaves the sketch untouched",
    T, float, double) {
  Sketch<T> s = small_sketch<T>();
  const Sketch<T> before = s;
  const Eigen::Matrix<T, 2, Eigen::Dynamic> ok = T(3) * s.stroke_points();
  CHECK(s.assign_points(ok.leftCols(7)) == Status::size_mismatch);
  Eigen::Matrix<T, 2, Eigen::Dynamic> longer(2, 9);
  longer << ok, ok.col(0);
  CHECK(s.assign_points(longer) == Status::size_mismatch);
  Eigen::MatrixX<T> three_rows(3, 8);
  three_rows.setOnes();
  CHECK(s.assign_points(three_rows) == Status::size_mismatch);
  CHECK(same(s, before));
  // The bad value sits in the last stroke: nothing before it may have been written either.
  for (const T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(),
                      -std::numeric_limits<T>::infinity()}) {
    for (const Eigen::Index row : {0, 1}) {
      Eigen::Matrix<T, 2, Eigen::Dynamic> p = ok;
      p(row, 7) = bad;
      CHECK(s.assign_points(p) == Status::non_finite_input);
      CHECK(same(s, before));
    }
  }
  Sketch<T> empty;
  CHECK(empty.assign_points(Eigen::Matrix<T, 2, Eigen::Dynamic>(2, 0)) == Status::ok);
  CHECK(empty.assign_points(ok) == Status::size_mismatch);
}

TEST_CASE_TEMPLATE("core/sketch: validate_sketch and check_sketch agree and name the stroke", T,
                   float, double) {
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const auto expect = [](const Sketch<T>& s, Status status, const std::string& message) {
    CHECK(netsketch::validate_sketch(s) == status);
    CHECK(netsketch_test::message_of([&] { netsketch::check_sketch(s); }, status) == message);
  };
  const Sketch<T> good = small_sketch<T>();
  netsketch::check_sketch(good);

  expect(Sketch<T>{}, Status::degenerate_input, "sketch: expected at least 1 stroke, got 0");
  Sketch<T> s = good;
  s.strokes[1].points.resize(2, 0);
  expect(s, Status::degenerate_input, "sketch: stroke 1 ('s1'): expected at least 1 point, got 0");
  for (const Eigen::Index n : {1, 2, 3, 5, 6, 8}) {
    s = good;
    s.strokes[1].points.setZero(2, n);
    CAPTURE(n);
    expect(s, Status::size_mismatch,
           "sketch: stroke 1 ('s1'): a cubic Bezier stroke needs 3m + 1 points (m >= 1 "
           "segments), got " +
               std::to_string(n));
  }
  s = good;
  s.strokes[1].points.setZero(2, 7);
  CHECK(netsketch::validate_sketch(s) == Status::ok);
  s.strokes[0].points.setZero(2, 2);  // polylines take any positive count
  CHECK(netsketch::validate_sketch(s) == Status::ok);

  s = good;
  s.strokes[2].points(1, 0) = nan;
  s.strokes[2].name.clear();
  expect(s, Status::non_finite_input, "sketch: stroke 2: point 0 is not finite");
  s = good;
  s.strokes[0].points(0, 2) = std::numeric_limits<T>::infinity();
  expect(s, Status::non_finite_input, "sketch: stroke 0 ('s0'): point 2 is not finite");

  for (const double w : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    s = good;
    s.strokes[1].width = w;
    std::string shown;
    netsketch::detail::append_number(shown, w);
    expect(s, Status::invalid_parameter,
           "sketch: stroke 1 ('s1'): width: expected a finite number > 0, got " + shown);
  }
  s = good;
  s.strokes[0].kind = static_cast<StrokeKind>(7);
  expect(s, Status::invalid_parameter, "sketch: stroke 0 ('s0'): unknown StrokeKind");

  s = good;
  s.landmarks(0, 3) = nan;
  expect(s, Status::non_finite_input, "sketch: landmark 3 is not finite");
  s.landmarks.resize(2, 0);  // a sketch read without its landmarks
  CHECK(netsketch::validate_sketch(s) == Status::ok);

  s = good;
  s.width = -1;
  expect(s, Status::invalid_parameter,
         "sketch: width: expected a finite canvas size >= 0 (0: unknown), got -1");
  s = good;
  s.height = std::numeric_limits<double>::infinity();
  expect(s, Status::invalid_parameter,
         "sketch: height: expected a finite canvas size >= 0 (0: unknown), got inf");
  s.height = 0;
  CHECK(netsketch::validate_sketch(s) == Status::ok);
}
