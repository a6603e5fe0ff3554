// Tests for core/layout.hpp: the iBUG 68 layout as the README and METHOD.md describe it, its
// ordering convention checked on every real London face, and every invalid layout rejected with a
// message naming the part and the index.
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <netsketch/core/layout.hpp>
#include <netsketch/io/pts.hpp>
#include <string>
#include <vector>

#include "test_data.hpp"

namespace {

using netsketch::CurveKind;
using netsketch::Layout;
using netsketch::Status;

std::vector<int> range(int first, int last) {
  std::vector<int> v;
  for (int i = first; i <= last; ++i) v.push_back(i);
  return v;
}

const netsketch::Component& component(const Layout& l, const char* name) {
  const auto* c = netsketch::find_component(l, name);
  REQUIRE_MESSAGE(c != nullptr, "no component " << name);
  return *c;
}

const netsketch::StructureCurve& curve(Layout& l, const char* name) {
  const auto* c = netsketch::find_curve(l, name);
  REQUIRE_MESSAGE(c != nullptr, "no curve " << name);
  return *c;
}

netsketch::StructureCurve& mutable_curve(Layout& l, const char* name) {
  for (auto& c : l.curves)
    if (c.name == name) return c;
  FAIL("no curve " << name);
  return l.curves.front();
}

// The validator and the throwing check must agree: same verdict, and the message is exactly
// `message` (the full text, so a wrong index or a wrong name fails).
void check_rejected(const Layout& l, const std::string& message,
                    Status status = Status::invalid_parameter) {
  CHECK(netsketch::validate_layout(l) == status);
  bool thrown = false;
  try {
    netsketch::check_layout(l);
  } catch (const netsketch::invalid_argument& e) {
    thrown = true;
    CHECK(std::string(e.what()) == message);
    CHECK(e.status() == status);
  }
  CHECK_MESSAGE(thrown, "check_layout did not throw; expected: " << message);
}

std::vector<std::filesystem::path> london_files() {
  std::vector<std::filesystem::path> files;
  for (const char* dir : {"london/neutral", "london/smiling"})
    for (const auto& e : std::filesystem::directory_iterator(netsketch_test::require_data(dir)))
      if (e.path().extension() == ".pts") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Position of point p along the chord a -> b: 0 at a, 1 at b.
double along(const Eigen::Matrix2Xd& s, int a, int b, int p) {
  const Eigen::Vector2d d = s.col(b) - s.col(a);
  return (s.col(p) - s.col(a)).dot(d) / d.squaredNorm();
}

// Signed side of p relative to the chord a -> b; negative is above the chord in image
// coordinates (y down) when a is left of b.
double side(const Eigen::Matrix2Xd& s, int a, int b, int p) {
  const Eigen::Vector2d d = s.col(b) - s.col(a);
  const Eigen::Vector2d q = s.col(p) - s.col(a);
  return d.x() * q.y() - d.y() * q.x();
}

}  // namespace

TEST_CASE("layout: ibug68 validates") {
  const Layout l = netsketch::ibug68();
  CHECK(l.name == "ibug68");
  CHECK(l.point_count == 68);
  CHECK(netsketch::validate_layout(l) == Status::ok);
  CHECK_NOTHROW(netsketch::check_layout(l));
  CHECK(l.eye_corners[0] == 36);
  CHECK(l.eye_corners[1] == 45);
}

TEST_CASE("layout: ibug68's stable points are the nose bridge and eye corners, all pose points") {
  // The 2D similarity and the 3D pose align on points an expression hardly moves; the pose adds
  // the contour at the ears (0, 1, 15, 16) for depth.
  const Layout l = netsketch::ibug68();
  CHECK(l.stable_points == std::vector<int>{27, 28, 29, 30, 36, 39, 42, 45});
  for (int p : l.stable_points)
    CHECK(std::find(l.pose_points.begin(), l.pose_points.end(), p) != l.pose_points.end());
  CHECK(l.pose_points.size() == l.stable_points.size() + 4);
  // None of them is on the mouth or the brows, which expressions move most.
  for (const char* moving : {"mouth", "right_brow", "left_brow"}) {
    const auto* c = netsketch::find_component(l, moving);
    REQUIRE(c != nullptr);
    for (int p : l.stable_points)
      CHECK(std::find(c->points.begin(), c->points.end(), p) == c->points.end());
  }
}

TEST_CASE("layout: the seven ibug68 components, each index in exactly one") {
  const Layout l = netsketch::ibug68();
  REQUIRE(l.components.size() == 7);
  CHECK(component(l, "right_eye").points == range(36, 41));
  CHECK(component(l, "left_eye").points == range(42, 47));
  CHECK(component(l, "right_brow").points == range(17, 21));
  CHECK(component(l, "left_brow").points == range(22, 26));
  CHECK(component(l, "nose").points == range(27, 35));
  CHECK(component(l, "mouth").points == range(48, 67));
  CHECK(component(l, "face_contour").points == range(0, 16));

  std::vector<int> seen(68, 0);
  for (const auto& c : l.components)
    for (int i : c.points) {
      REQUIRE(i >= 0);
      REQUIRE(i < 68);
      ++seen[static_cast<std::size_t>(i)];
    }
  for (int i = 0; i < 68; ++i) CHECK_MESSAGE(seen[static_cast<std::size_t>(i)] == 1, "index " << i);
  CHECK(netsketch::find_component(l, "ears") == nullptr);
}

TEST_CASE("layout: ibug68 closing pairs: the upper point above the lower on a real closed face") {
  // London 001's neutral: lips and eyes closed or open, never crossed by more than a pixel.
  const netsketch::Layout l = netsketch::ibug68();
  REQUIRE(l.closing_pairs.size() == 7);
  const Eigen::Matrix2Xd face = netsketch_test::london("neutral", "001");
  for (const auto& pair : l.closing_pairs) {
    CAPTURE(pair[0]);
    CHECK(face(1, pair[0]) <= face(1, pair[1]) + 1.0);
    // Each pair is an upper point of a closing curve (the inner mouth, an eye) with the lower
    // point below it: the curves' upper and lower interiors, zipped.
    bool found = false;
    for (const char* name : {"inner_mouth", "right_eye", "left_eye"}) {
      const auto& c = *netsketch::find_curve(l, name);
      for (std::size_t i = 0; i < c.upper.size() && i < c.lower.size(); ++i)
        found = found || (c.upper[i] == pair[0] && c.lower[i] == pair[1]);
    }
    CHECK(found);
  }
}

TEST_CASE("layout: ibug68 structure curves, kinds, end points and interior order") {
  Layout l = netsketch::ibug68();
  REQUIRE(l.curves.size() == 8);
  struct Expected {
    const char* name;
    CurveKind kind;
    int a, b;
    std::vector<int> upper, lower;
  };
  const std::vector<Expected> expected = {
      {"right_brow", CurveKind::single_parabola, 17, 21, {18, 19, 20}, {}},
      {"left_brow", CurveKind::single_parabola, 22, 26, {23, 24, 25}, {}},
      {"nose_base", CurveKind::single_parabola, 31, 35, {32, 33, 34}, {}},
      {"jaw", CurveKind::single_parabola, 0, 16, range(1, 15), {}},
      {"right_eye", CurveKind::double_parabola, 36, 39, {37, 38}, {41, 40}},
      {"left_eye", CurveKind::double_parabola, 42, 45, {43, 44}, {47, 46}},
      {"outer_mouth",
       CurveKind::double_parabola,
       48,
       54,
       {49, 50, 51, 52, 53},
       {59, 58, 57, 56, 55}},
      {"inner_mouth", CurveKind::double_parabola, 60, 64, {61, 62, 63}, {67, 66, 65}},
  };
  for (const auto& e : expected) {
    CAPTURE(e.name);
    const auto& c = curve(l, e.name);
    CHECK(c.kind == e.kind);
    CHECK(c.ends[0] == e.a);
    CHECK(c.ends[1] == e.b);
    CHECK(c.upper == e.upper);
    CHECK(c.lower == e.lower);
  }
}

TEST_CASE("layout: interior points lie between the end points on real faces") {
  const Layout l = netsketch::ibug68();

  SUBCASE("jaw on London neutral 001: interior x strictly between the end points' x") {
    const Eigen::Matrix2Xd s =
        netsketch::read_pts(netsketch_test::require_data("london/neutral/001.pts"));
    const auto& jaw = *netsketch::find_curve(l, "jaw");
    const double x0 = s(0, jaw.ends[0]);
    const double x1 = s(0, jaw.ends[1]);
    REQUIRE(x0 < x1);  // the subject's right (ends[0]) is on the image's left
    for (int i : jaw.upper) {
      CAPTURE(i);
      CHECK(s(0, i) > x0);
      CHECK(s(0, i) < x1);
    }
  }

  SUBCASE("every other curve on all 164 London faces: inside the chord, in list order") {
    // The ordering convention (interior lists run from ends[0] to ends[1]) checked on real data:
    // the projection onto the chord increases strictly along every list. The jaw is left out
    // here: on 11 of the 164 faces dlib puts a jaw point beyond the chord's end (the jaw bulges
    // out below the ear), so "between" holds only in the x of a frontal face like 001.
    const auto files = london_files();
    REQUIRE(files.size() == 164);
    for (const auto& f : files) {
      CAPTURE(f.string());
      const Eigen::Matrix2Xd s = netsketch::read_pts(f);
      for (const auto& c : l.curves) {
        if (c.name == "jaw") continue;
        CAPTURE(c.name);
        for (const auto* arc : {&c.upper, &c.lower}) {
          double previous = 0.0;
          for (int i : *arc) {
            CAPTURE(i);
            const double t = along(s, c.ends[0], c.ends[1], i);
            CHECK(t > previous);
            CHECK(t < 1.0);
            previous = t;
          }
        }
      }
      // Eyes are never closed in this set: the upper arc is above the corner chord, the lower
      // below, which pins down which list is which.
      for (const char* eye : {"right_eye", "left_eye"}) {
        const auto& c = *netsketch::find_curve(l, eye);
        for (int i : c.upper) CHECK(side(s, c.ends[0], c.ends[1], i) < 0.0);
        for (int i : c.lower) CHECK(side(s, c.ends[0], c.ends[1], i) > 0.0);
      }
    }
  }
}

TEST_CASE("layout: invalid layouts are rejected, naming the part and the index") {
  Layout l = netsketch::ibug68();
  const std::string p = "layout 'ibug68': ";

  SUBCASE("point count") {
    l.point_count = 0;
    check_rejected(l, p + "point_count: expected a positive number, got 0");
  }
  SUBCASE("component index out of range") {
    l.components[4].points.push_back(68);
    check_rejected(l, p + "component 'nose': point index 68 out of range [0, 68)");
  }
  SUBCASE("negative component index") {
    l.components[6].points[3] = -1;
    check_rejected(l, p + "component 'face_contour': point index -1 out of range [0, 68)");
  }
  SUBCASE("index repeated within a component") {
    l.components[0].points.push_back(38);
    check_rejected(l, p + "component 'right_eye': point index 38 appears twice");
  }
  SUBCASE("empty component") {
    l.components[3].points.clear();
    check_rejected(l, p + "component 'left_brow': no points");
  }
  SUBCASE("component defined twice") {
    l.components.push_back(l.components[1]);
    check_rejected(l, p + "component 'left_eye' is defined twice");
  }
  SUBCASE("curve end point out of range") {
    mutable_curve(l, "jaw").ends[1] = 70;
    check_rejected(l, p + "curve 'jaw': end point index 70 out of range [0, 68)");
  }
  SUBCASE("curve end points coincide") {
    mutable_curve(l, "outer_mouth").ends = {{48, 48}};
    check_rejected(l, p + "curve 'outer_mouth': end points coincide (both are index 48)");
  }
  SUBCASE("interior index out of range") {
    mutable_curve(l, "inner_mouth").lower.push_back(99);
    check_rejected(l, p + "curve 'inner_mouth': lower arc index 99 out of range [0, 68)");
  }
  SUBCASE("interior point repeats an end point") {
    mutable_curve(l, "nose_base").upper.push_back(35);
    check_rejected(l, p + "curve 'nose_base': interior index 35 is also an end point");
  }
  SUBCASE("interior point on both arcs") {
    mutable_curve(l, "right_eye").lower = {41, 37};
    check_rejected(l, p + "curve 'right_eye': interior index 37 appears twice");
  }
  SUBCASE("double parabola without a lower arc") {
    mutable_curve(l, "left_eye").lower.clear();
    check_rejected(l, p + "curve 'left_eye': lower arc has no interior points");
  }
  SUBCASE("single parabola with a lower arc") {
    mutable_curve(l, "right_brow").lower = {19};
    check_rejected(
        l, p + "curve 'right_brow': a single parabola has no lower arc, got 1 lower points");
  }
  SUBCASE("single parabola without interior points") {
    mutable_curve(l, "left_brow").upper.clear();
    check_rejected(l, p + "curve 'left_brow': single parabola has no interior points");
  }
  SUBCASE("eye corners coincide") {
    l.eye_corners = {{36, 36}};
    check_rejected(l, p + "eye_corners: both are index 36");
  }
  SUBCASE("eye corner out of range") {
    l.eye_corners[1] = 68;
    check_rejected(l, p + "eye_corners: index 68 out of range [0, 68)");
  }
  SUBCASE("closing pair out of range") {
    l.closing_pairs.push_back({{62, 68}});
    check_rejected(l, p + "closing_pairs: index 68 out of range [0, 68)");
  }
  SUBCASE("closing pair of a point with itself") {
    l.closing_pairs.push_back({{62, 62}});
    check_rejected(l, p + "closing_pairs: a pair of index 62 with itself");
  }
  SUBCASE("stable point out of range") {
    l.stable_points.push_back(68);
    check_rejected(l, p + "stable_points index 68 out of range [0, 68)");
  }
  SUBCASE("stable point repeated") {
    l.stable_points.push_back(36);
    check_rejected(l, p + "stable_points index 36 appears twice");
  }
  SUBCASE("one stable point fixes no similarity") {
    l.stable_points = {30};
    check_rejected(l, p + "stable_points: expected none or at least 2 points, got 1 (index 30)");
  }
  SUBCASE("a smaller scheme described as data validates") {
    // Not iBUG: a 5-point scheme (eye corners, nose tip, mouth corners), the kind a different
    // tracker gives, needs no code, only data.
    Layout five;
    five.name = "five";
    five.point_count = 5;
    five.components = {{"eyes", {0, 1}}, {"nose", {2}}, {"mouth", {3, 4}}};
    five.curves = {{"mouth", CurveKind::single_parabola, {{3, 4}}, {2}, {}}};
    five.eye_corners = {{0, 1}};
    CHECK(netsketch::validate_layout(five) == Status::ok);
    five.curves[0].upper = {5};
    check_rejected(five, "layout 'five': curve 'mouth': interior index 5 out of range [0, 5)");
  }
}
