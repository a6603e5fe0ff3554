// Tests for io/sketch_io.hpp: all 82 London templates become sketches without losing a stroke
// or moving a point; the SVG reader's every path command (absolute and relative, quadratics as
// exact cubics, checked by evaluating the curves), element, transform and style rule; every
// malformed file refused with its file, line and element; and write-then-read giving back the
// same strokes, on a real sketch, in double and float.
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <netsketch/core/sketch.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/tem.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "failing_stream.hpp"
#include "temp_file.hpp"
#include "test_data.hpp"
#include "test_errors.hpp"

namespace {

namespace fs = std::filesystem;
using netsketch::Sketch;
using netsketch::Stroke;
using netsketch::StrokeKind;
using netsketch_test::TempFile;

template <typename T = double>
Sketch<T> parse(const std::string& text, const std::string& name = "face.svg") {
  std::istringstream in(text);
  return netsketch::read_sketch_svg<T>(in, name);
}

// A document around `body`, the canvas 100 x 100.
std::string doc(const std::string& body) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 100 100\">" + body + "</svg>";
}

void sketch_expect_error(const std::string& content, long line, const std::string& fragment) {
  netsketch_test::expect_parse_error(
      "face.svg", [&] { (void)parse(content); }, line, fragment, content);
}

Eigen::Matrix2Xd pts(std::initializer_list<double> xy) {
  Eigen::Matrix2Xd m(2, static_cast<Eigen::Index>(xy.size() / 2));
  auto it = xy.begin();
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    m(0, j) = *it++;
    m(1, j) = *it++;
  }
  return m;
}

// Points of a cubic stroke's segment k at t.
Eigen::Vector2d cubic_at(const Eigen::Matrix2Xd& p, Eigen::Index k, double t) {
  const double u = 1 - t;
  return u * u * u * p.col(3 * k) + 3 * u * u * t * p.col(3 * k + 1) +
         3 * u * t * t * p.col(3 * k + 2) + t * t * t * p.col(3 * k + 3);
}

Eigen::Vector2d quadratic_at(const Eigen::Vector2d& p0, const Eigen::Vector2d& q,
                             const Eigen::Vector2d& p1, double t) {
  const double u = 1 - t;
  return u * u * p0 + 2 * u * t * q + t * t * p1;
}

std::string sketch_file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Whether p lies inside the closed polygon through the columns of `poly` (crossing number).
bool inside(const Eigen::Matrix2Xd& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (Eigen::Index i = 0, j = poly.cols() - 1; i < poly.cols(); j = i++) {
    const Eigen::Vector2d a = poly.col(i), b = poly.col(j);
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

template <typename T>
void check_same_strokes(const Sketch<T>& back, const Sketch<T>& s) {
  REQUIRE(back.strokes.size() == s.strokes.size());
  for (std::size_t i = 0; i < s.strokes.size(); ++i) {
    CAPTURE(i);
    const Stroke<T>& a = back.strokes[i];
    const Stroke<T>& b = s.strokes[i];
    CHECK(a.kind == b.kind);
    CHECK(a.points == b.points);  // exact: the shortest text that reads back as the same number
    CHECK(a.closed == b.closed);
    CHECK(a.width == b.width);
    CHECK(a.layer == b.layer);
    CHECK(a.color == b.color);
  }
}

}  // namespace

// --- the London templates -----------------------------------------------------------------------

TEST_CASE(
    "io/sketch_io: all 82 London sketches read: 44 strokes each, none lost, points equal "
    "the template's") {
  const auto ids = netsketch_test::london_ids();
  REQUIRE(ids.size() == 82);
  for (const auto& id : ids) {
    CAPTURE(id);
    const fs::path tem = netsketch_test::require_data("london/sketch/" + id + ".tem");
    const fs::path pts_file = netsketch_test::require_data("london/neutral/" + id + ".pts");
    const netsketch::Template<> t = netsketch::read_tem(tem);
    const Sketch<> s = netsketch::read_sketch_tem(tem, pts_file);
    CHECK(netsketch::validate_sketch(s) == netsketch::Status::ok);
    REQUIRE(s.strokes.size() == 44);
    CHECK(s.width == 1350);
    CHECK(s.height == 1350);
    CHECK(s.landmarks == netsketch::read_pts(pts_file));
    Eigen::Index total = 0;
    for (std::size_t l = 0; l < 44; ++l) {
      CAPTURE(l);
      const Stroke<>& st = s.strokes[l];
      const std::vector<int>& idx = t.lines[l].indices;
      CHECK(st.name == "line " + std::to_string(l));
      CHECK(st.kind == StrokeKind::polyline);
      CHECK(st.width == 3.0);
      CHECK(st.layer == 0);
      CHECK(st.color == "#222222");
      // Lines 0, 1 ("0 0", "1 1": the pupils) become dots, lines 2, 3 (the irises, which end on
      // their first index) closed loops without the repeat; the other 40 are open, as written.
      const bool repeat = idx.front() == idx.back();
      CHECK(repeat == (l < 4));
      CHECK(st.closed == (l == 2 || l == 3));
      REQUIRE(st.points.cols() == static_cast<Eigen::Index>(idx.size()) - (repeat ? 1 : 0));
      for (Eigen::Index j = 0; j < st.points.cols(); ++j)
        CHECK(st.points.col(j) == t.points.col(idx[std::size_t(j)]));
      total += st.points.cols();
    }
    // 222 stroke points from 189 template points: lines share their end points.
    CHECK(total == 222);
    CHECK(s.point_count() == 222);
    CHECK(s.stroke_points().cols() == 222);
    CHECK(s.strokes[0].points.cols() == 1);
    CHECK(s.strokes[2].points.cols() == 8);
    // Each pupil dot lies inside its iris loop, and every stroke on the photo.
    CHECK(inside(s.strokes[2].points, s.strokes[0].points.col(0)));
    CHECK(inside(s.strokes[3].points, s.strokes[1].points.col(0)));
    CHECK(!inside(s.strokes[3].points, s.strokes[0].points.col(0)));
    CHECK(s.stroke_points().minCoeff() >= 0.0);
    CHECK(s.stroke_points().maxCoeff() < 1350.0);

    const Sketch<float> f = netsketch::read_sketch_tem<float>(tem, pts_file);
    CHECK(f.stroke_points().cast<double>() == s.stroke_points());
    CHECK(f.landmarks.cast<double>() == s.landmarks);
  }
}

TEST_CASE("io/sketch_io: template options: canvas from the points, stroke width, refusals") {
  const fs::path tem = netsketch_test::require_data("london/sketch/001.tem");
  const fs::path pts_file = netsketch_test::require_data("london/neutral/001.pts");
  netsketch::TemSketchOptions o;
  o.width = 0;
  o.height = 0;
  o.stroke_width = 2.5;
  const Sketch<> s = netsketch::read_sketch_tem(tem, pts_file, o);
  const Eigen::Matrix2Xd all = s.stroke_points();
  const double far_x = std::max(all.row(0).maxCoeff(), s.landmarks.row(0).maxCoeff());
  const double far_y = std::max(all.row(1).maxCoeff(), s.landmarks.row(1).maxCoeff());
  CHECK(s.width == std::ceil(far_x));
  CHECK(s.height == std::ceil(far_y));
  CHECK(s.width < 1350);
  for (const auto& st : s.strokes) CHECK(st.width == 2.5);

  const netsketch::Template<> t = netsketch::read_tem(tem);
  const Eigen::Matrix2Xd lm = netsketch::read_pts(pts_file);
  o = {};
  o.stroke_width = 0;
  CHECK_THROWS_WITH_AS(netsketch::sketch_from_template(t, lm, o),
                       "TemSketchOptions::stroke_width: expected a finite number > 0, got 0",
                       netsketch::invalid_argument);
  o = {};
  o.height = -2;
  CHECK_THROWS_WITH_AS(netsketch::sketch_from_template(t, lm, o),
                       "TemSketchOptions::height: expected a finite number >= 0 (0: from the "
                       "points), got -2",
                       netsketch::invalid_argument);
  const Eigen::MatrixXd three_rows = Eigen::MatrixXd::Zero(3, 68);
  CHECK_THROWS_WITH_AS(netsketch::sketch_from_template(t, three_rows),
                       "landmarks: expected 2 rows (x, y), got 3", netsketch::invalid_argument);
  Eigen::Matrix2Xd bad_lm = lm;
  bad_lm(0, 10) = std::nan("");
  CHECK_THROWS_WITH_AS(netsketch::sketch_from_template(t, bad_lm),
                       "sketch: landmark 10 is not finite", netsketch::invalid_argument);
  netsketch::Template<> no_lines = t;
  no_lines.lines.clear();
  CHECK_THROWS_WITH_AS(netsketch::sketch_from_template(no_lines, lm),
                       "template: expected at least 1 line (the sketch's strokes), got 0",
                       netsketch::invalid_argument);
  // A line flagged closed stays closed; "a b a" becomes the closed two-point stroke a-b.
  netsketch::Template<> small;
  small.points = pts({0, 0, 10, 0, 10, 10});
  small.lines = {{true, {0, 1, 2}}, {false, {0, 1, 0}}, {false, {2}}, {false, {1, 1, 1}}};
  const Sketch<> ss = netsketch::sketch_from_template(small, lm);
  CHECK(ss.strokes[0].closed);
  CHECK(ss.strokes[0].points == small.points);
  CHECK(ss.strokes[1].closed);
  CHECK(ss.strokes[1].points == pts({0, 0, 10, 0}));
  CHECK(!ss.strokes[2].closed);
  CHECK(ss.strokes[2].points == pts({10, 10}));
  CHECK(ss.strokes[3].closed);  // the repeat is dropped once: the two points left close
  CHECK(ss.strokes[3].points == pts({10, 0, 10, 0}));

  const TempFile empty("empty.tem", "1\n0 0\n0\n");
  netsketch_test::expect_parse_error(
      empty.path().string(), [&] { (void)netsketch::read_sketch_tem(empty.path(), pts_file); }, 0,
      "expected at least one line (the sketch's strokes), found none", "1\n0 0\n0\n");
  const TempFile bad("bad.tem", "1\n0 x\n");
  netsketch_test::expect_parse_error(
      bad.path().string(), [&] { (void)netsketch::read_sketch_tem(bad.path(), pts_file); }, 2,
      "point 0: expected a number for y, found 'x'", "1\n0 x\n");
  const TempFile bad_pts("bad.pts", "version: 2\n");
  netsketch_test::expect_parse_error(
      bad_pts.path().string(), [&] { (void)netsketch::read_sketch_tem(tem, bad_pts.path()); }, 1,
      "expected 'version: 1'", "version: 2\n");
}

// --- SVG: what is read
// ------------------------------------------------------------------------------

TEST_CASE("io/sketch_io: path commands, absolute and relative, give the same points") {
  // The same drawing written absolute, relative, and with implicit repeats and packed numbers.
  const std::string absolute =
      "M 10 20 L 30 20 H 40 V 50 L 10 50 Z M 60 60 C 70 50 80 50 90 60 S 95 80 90 90 "
      "Q 80 95 70 90 T 60 80";
  const std::string relative =
      "m 10 20 l 20 0 h 10 v 30 l -30 0 z m 50 40 c 10 -10 20 -10 30 0 s 5 20 0 30 "
      "q -10 5 -20 0 t -10 -10";
  const std::string packed =
      "M10,20 30,20H40V50L10,50z M60,60C70,50,80,50,90,60S95,80,90,90Q80,95,70,90T60,80";
  const std::string mixed =
      "M1e1 2e1 l20-0 H4e1 v30 L10 50 Z m50 40 C70 50 80 50 90 60 s5 20 0 30 q-10 5-20 0 T60 80";
  const Sketch<> a = parse(doc("<path d=\"" + absolute + "\"/>"));
  REQUIRE(a.strokes.size() == 2);
  CHECK(a.strokes[0].kind == StrokeKind::polyline);
  CHECK(a.strokes[0].closed);
  CHECK(a.strokes[0].points == pts({10, 20, 30, 20, 40, 20, 40, 50, 10, 50}));
  CHECK(a.strokes[1].kind == StrokeKind::cubic_bezier);
  CHECK(!a.strokes[1].closed);
  REQUIRE(a.strokes[1].points.cols() == 13);
  // S reflects the previous second control point (80, 50) about (90, 60); T the previous
  // quadratic control (80, 95) about (70, 90).
  CHECK(a.strokes[1].points.leftCols(7) ==
        pts({60, 60, 70, 50, 80, 50, 90, 60, 100, 70, 95, 80, 90, 90}));
  for (const std::string& d : {relative, packed, mixed}) {
    CAPTURE(d);
    const Sketch<> b = parse(doc("<path d=\"" + d + "\"/>"));
    REQUIRE(b.strokes.size() == 2);
    for (std::size_t i = 0; i < 2; ++i) {
      CHECK(b.strokes[i].kind == a.strokes[i].kind);
      CHECK(b.strokes[i].closed == a.strokes[i].closed);
      CHECK(b.strokes[i].points.isApprox(a.strokes[i].points, 1e-15));
    }
  }
  CHECK(a.strokes[0].name == "<path> at line 1");
  CHECK(a.strokes[1].name == "<path> at line 1 (subpath 2)");

  // After Z a drawing command starts a new subpath at the closed one's start; m after z is
  // relative to that start; a first m is absolute; numbers like "1-2", ".5.5", "+3", "4." read.
  const Sketch<> z = parse(doc("<path id=\"p\" d=\"m 5 5 l 10 0 z l 0 10 m 1-2 l.5.5 +3 4.\"/>"));
  REQUIRE(z.strokes.size() == 3);
  CHECK(z.strokes[0].points == pts({5, 5, 15, 5}));
  CHECK(z.strokes[0].closed);
  CHECK(z.strokes[1].points == pts({5, 5, 5, 15}));
  CHECK(!z.strokes[1].closed);
  CHECK(z.strokes[2].points == pts({6, 13, 6.5, 13.5, 9.5, 17.5}));
  CHECK(z.strokes[1].name == "p (subpath 2)");
  // A lone moveto and a zero-length closed subpath are dots (one point, never closed).
  const Sketch<> dots = parse(doc("<path d=\"M 1 2 M 3 4 Z M 5 6 L 7 8\"/>"));
  REQUIRE(dots.strokes.size() == 3);
  CHECK(dots.strokes[0].points == pts({1, 2}));
  CHECK(dots.strokes[1].points == pts({3, 4}));
  CHECK(!dots.strokes[1].closed);
}

TEST_CASE("io/sketch_io: quadratics become the exact cubic; lines in a curved subpath too") {
  const Eigen::Vector2d p0(10, 80), q(40, 5), p1(90, 70), p2(95, 20);
  const Sketch<> s =
      parse(doc("<path d=\"M 10 80 Q 40 5 90 70 T 95 20 L 50 50 C 40 40 30 60 "
                "20 50\"/>"));
  REQUIRE(s.strokes.size() == 1);
  const Eigen::Matrix2Xd& c = s.strokes[0].points;
  REQUIRE(c.cols() == 13);
  CHECK(s.strokes[0].kind == StrokeKind::cubic_bezier);
  // T's control is Q's reflected about p1.
  const Eigen::Vector2d t_control = 2 * p1 - q;
  double worst = 0;
  for (int i = 0; i <= 50; ++i) {
    const double t = i / 50.0;
    worst = std::max(worst, (cubic_at(c, 0, t) - quadratic_at(p0, q, p1, t)).norm());
    worst = std::max(worst, (cubic_at(c, 1, t) - quadratic_at(p1, t_control, p2, t)).norm());
    // The line segment as a cubic is the segment itself, traversed uniformly.
    const Eigen::Vector2d on_line = (1 - t) * p2 + t * Eigen::Vector2d(50, 50);
    worst = std::max(worst, (cubic_at(c, 2, t) - on_line).norm());
  }
  CHECK(worst < 1e-12);
  CHECK(c.col(12) == Eigen::Vector2d(20, 50));
  // The quadratic-to-cubic controls themselves: P0 + 2/3 (Q - P0) and P1 + 2/3 (Q - P1).
  CHECK(c.col(1).isApprox(p0 + 2.0 / 3.0 * (q - p0), 1e-15));
  CHECK(c.col(2).isApprox(p1 + 2.0 / 3.0 * (q - p1), 1e-15));
  // Relative quadratics give the same curve.
  const Sketch<> r =
      parse(doc("<path d=\"m 10 80 q 30 -75 80 -10 t 5 -50 l -45 30 c -10 -10 "
                "-20 10 -30 0\"/>"));
  CHECK(r.strokes[0].points.isApprox(c, 1e-15));
}

TEST_CASE("io/sketch_io: polyline, polygon and line elements") {
  const Sketch<> s = parse(doc(
      "<polyline points=\"1,2 3,4 5,6\"/><polygon points=\"0 0,10 0 10 10\"/>"
      "<line x1=\"1\" y1=\"2px\" x2=\"3\" y2=\"4\"/><line x2=\"5\"/><polyline points=\" 7 8 \"/>"));
  REQUIRE(s.strokes.size() == 5);
  CHECK(s.strokes[0].points == pts({1, 2, 3, 4, 5, 6}));
  CHECK(!s.strokes[0].closed);
  CHECK(s.strokes[1].points == pts({0, 0, 10, 0, 10, 10}));
  CHECK(s.strokes[1].closed);
  CHECK(s.strokes[2].points == pts({1, 2, 3, 4}));
  CHECK(s.strokes[3].points == pts({0, 0, 5, 0}));  // missing coordinates are 0, as in SVG
  CHECK(s.strokes[4].points == pts({7, 8}));
  for (const auto& st : s.strokes) CHECK(st.kind == StrokeKind::polyline);
  CHECK(s.width == 100);
  CHECK(s.height == 100);
}

TEST_CASE("io/sketch_io: transforms compose through groups and scale the stroke width") {
  const Sketch<> s = parse(
      "<svg viewBox=\"-10 -20 300 200\" width=\"600\">"
      "<g transform=\"translate(5, 6) scale(2)\" stroke-width=\"1.5\">"
      "  <g transform=\"matrix(1 0 0 1 10 0)\"><path d=\"M 1 1 L 2 3\"/></g>"
      "  <polyline transform=\"scale(1, 3)\" points=\"1 1\"/>"
      "</g>"
      "<line transform=\"rotate(90)\" x1=\"1\" y1=\"0\" x2=\"2\" y2=\"0\" stroke-width=\"2\"/>"
      "<line transform=\"rotate(90 10 10)\" x1=\"10\" y1=\"0\" x2=\"20\" y2=\"10\"/>"
      "<line transform=\"skewX(45)\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"2\"/>"
      "<line transform=\"skewY(45),translate(1)\" x1=\"1\" y1=\"0\" x2=\"0\" y2=\"0\"/>"
      "</svg>");
  REQUIRE(s.strokes.size() == 6);
  // The viewBox's corner is the origin; the canvas is its size.
  CHECK(s.width == 300);
  CHECK(s.height == 200);
  const Eigen::Vector2d o(10, 20);
  // translate(5,6) scale(2) translate(10,0): x -> 5 + 2 (x + 10).
  CHECK(s.strokes[0].points == (pts({27, 8, 29, 12}).colwise() + o));
  CHECK(s.strokes[0].width == 3.0);  // 1.5 x 2
  CHECK(s.strokes[1].points == (pts({7, 12}).colwise() + o));
  CHECK(s.strokes[1].width == doctest::Approx(1.5 * std::sqrt(2.0 * 6.0)));  // sqrt |det|
  CHECK(s.strokes[2].points.isApprox(pts({0, 1, 0, 2}).colwise() + o, 1e-15));
  CHECK(s.strokes[2].width == doctest::Approx(2.0));
  // rotate(90 10 10): (10,0) -> (20,10), (20,10) -> (10,20).
  CHECK(s.strokes[3].points.isApprox(pts({20, 10, 10, 20}).colwise() + o, 1e-15));
  CHECK(s.strokes[4].points.isApprox(pts({1, 1, 2, 2}).colwise() + o, 1e-15));
  CHECK(s.strokes[5].points.isApprox(pts({2, 2, 1, 1}).colwise() + o, 1e-15));
  // Curves: transforming the control points is exact for affine maps.
  const Sketch<> c =
      parse(doc("<path transform=\"matrix(2 1 -1 3 4 5)\" d=\"M 0 0 C 1 0 1 1 0 1\"/>"));
  CHECK(c.strokes[0].points == pts({4, 5, 6, 6, 5, 9, 3, 8}));
  // Without a viewBox the canvas is width and height, in user units or px.
  const Sketch<> wh = parse("<svg width=\"640px\" height=\"360\"><path d=\"M 1 1\"/></svg>");
  CHECK(wh.width == 640);
  CHECK(wh.height == 360);
  CHECK(wh.strokes[0].points == pts({1, 1}));
}

TEST_CASE("io/sketch_io: stroke colour, width and layer from attributes, style and groups") {
  const Sketch<> s = parse(doc(
      "<g stroke=\"red\" stroke-width=\"4\" data-layer=\"2\">"
      "<path id=\"a\" d=\"M 0 0 L 1 1\"/>"
      "<path id=\"b\" style=\"stroke: #00ff00; stroke-width:0.5px ;fill:none\" stroke=\"blue\" "
      "d=\"M 0 0 L 1 1\"/>"
      "<path id=\"c\" stroke=\"inherit\" stroke-width=\"6\" data-layer=\"-1\" d=\"M 0 0 L 1 1\"/>"
      "</g>"
      "<path id=\"d\" d=\"M 0 0 L 1 1\" fill=\"#eee\"/>"));
  REQUIRE(s.strokes.size() == 4);
  CHECK(s.strokes[0].color == "red");
  CHECK(s.strokes[0].width == 4);
  CHECK(s.strokes[0].layer == 2);
  CHECK(s.strokes[0].name == "a");
  CHECK(s.strokes[1].color == "#00ff00");  // style overrides the attribute
  CHECK(s.strokes[1].width == 0.5);
  CHECK(s.strokes[2].color == "red");
  CHECK(s.strokes[2].width == 6);
  CHECK(s.strokes[2].layer == -1);
  CHECK(s.strokes[3].color == "#222222");  // the defaults: a sketch's lines are drawn
  CHECK(s.strokes[3].width == 1);
  CHECK(s.strokes[3].layer == 0);
}

TEST_CASE(
    "io/sketch_io: skipped markup: declarations, comments, non-drawing and editor elements, "
    "overlays") {
  const std::string text =
      "\xEF\xBB\xBF<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n"
      "<!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\" "
      "\"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\">\n"
      "<!-- drawn by hand -->\n"
      "<svg xmlns='http://www.w3.org/2000/svg' xmlns:inkscape=\"x\" viewBox='0 0 50 50'>\n"
      "  <title>A face &amp; <![CDATA[its <lines>]]></title>\n"
      "  <desc>Notes</desc>\n"
      "  <metadata><rdf:RDF><cc:Work/></rdf:RDF></metadata>\n"
      "  <defs><circle r=\"3\"/><style>path { stroke: red }</style></defs>\n"
      "  <sodipodi:namedview inkscape:zoom=\"1\"><inkscape:grid/></sodipodi:namedview>\n"
      "  <rect data-netsketch=\"overlay\" width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "  <g data-netsketch=\"overlay\"><circle cx=\"1\" cy=\"1\" r=\"1\"/><text>x</text></g>\n"
      "  <g inkscape:label=\"Layer 1\" inkscape:groupmode=\"layer\" class=\"c\">\n"
      "    <path d=\"M 1 1 L 2 2\" title='&quot;brow&apos; "
      "&#x3b1;&#946;'><title>brow</title></path>\n"
      "    <!-- <rect/> in a comment is fine -->\n"
      "  </g>\n"
      "</svg>\n"
      "<!-- trailing comment -->\n";
  const Sketch<> s = parse(text);
  REQUIRE(s.strokes.size() == 1);
  CHECK(s.strokes[0].points == pts({1, 1, 2, 2}));
  CHECK(s.strokes[0].name == "<path> at line 13");
  // CRLF line ends read the same.
  std::string crlf;
  for (const char ch : text) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  CHECK(parse(crlf).strokes[0].points == s.strokes[0].points);
  // Entities decode in attribute values (an id here).
  const Sketch<> e = parse(doc("<path id=\"a&amp;b&lt;&#x3b1;&#946;\" d=\"M 0 0\"/>"));
  CHECK(e.strokes[0].name == "a&b<\xCE\xB1\xCE\xB2");
}

// --- SVG: what is refused -----------------------------------------------------------------------

TEST_CASE("io/sketch_io: malformed path data names the file, the line, the element") {
  // The example of the documentation: line 12.
  sketch_expect_error(
      "<svg viewBox=\"0 0 10 10\">\n\n\n\n\n\n\n\n\n\n\n"
      "<path id=\"brow\" d=\"M 1 2 C 3 4 x\"/></svg>",
      12, "<path id=\"brow\">: expected a number after 'C', found 'x'");
  const auto path_error = [](const std::string& d, const std::string& fragment) {
    CAPTURE(d);
    sketch_expect_error(doc("\n<path d=\"" + d + "\"/>"), 2, "<path>: " + fragment);
  };
  path_error("", "expected path data ('M' or 'm' first), found nothing");
  path_error("  ", "expected path data ('M' or 'm' first), found nothing");
  path_error("L 1 2", "expected 'M' or 'm' first, found 'L'");
  path_error("1 2", "expected 'M' or 'm' first, found '1'");
  path_error("M 1", "expected a number after 'M', found end of the path data");
  path_error("M 1 2 L 3", "expected a number after 'L', found end of the path data");
  path_error("M 1 2 H", "expected a number after 'H', found end of the path data");
  path_error("M 1 2 v x", "expected a number after 'v', found 'x'");
  path_error("M 1 2 C 1 2 3 4 5", "expected a number after 'C', found end of the path data");
  path_error("M 1 2 s 1 2 3 ,,", "expected a number after 's', found ','");
  path_error("M 1 2 s 1 2 3 ,", "expected a number after 's', found end of the path data");
  path_error("M 1 2 Q 1 2 3 Z", "expected a number after 'Q', found 'Z'");
  path_error("M 1 2 t 1", "expected a number after 't', found end of the path data");
  path_error("M 1 2 A 5 5 0 0 1 10 10", "the arc command 'A' is not supported (convert arcs");
  path_error("M 1 2 a 5 5 0 0 1 10 10", "the arc command 'a' is not supported");
  path_error("M 1 2 X 3 4", "unknown path command 'X'");
  path_error("M 1 2 L 3 4e", "unknown path command 'e'");
  path_error("M 1 2 Z 3 4", "expected a command after 'Z', found '3'");
  path_error("M 1 2 L 3 4,", "expected a number after ',', found end of the path data");
  path_error("M 1 2, L 3 4", "expected a number after ',', found 'L'");
  path_error("M 1 2 L 3,,4", "expected a number after 'L', found ','");
  path_error("M 1e999 2", "the number '1e999' after 'M' is out of range");
  path_error("M nan 2", "expected a number after 'M', found 'n'");
  path_error("M 1 2 L 0x10 3", "expected a number after 'L', found 'x'");
  // A path over several lines: the line of the offending character.
  sketch_expect_error(doc("\n<path id=\"long\"\n d=\"M 1 2\n L 3 4\n C 5 6 7 8 9 ?\"/>"), 5,
                      "<path id=\"long\">: expected a number after 'C', found '?'");
  sketch_expect_error(doc("\n<path id=\"p\"/>"), 2, "<path id=\"p\">: expected a 'd' attribute");
}

TEST_CASE("io/sketch_io: malformed points, lengths, transforms and styles") {
  const auto element_error = [](const std::string& element, const std::string& fragment) {
    CAPTURE(element);
    sketch_expect_error(doc("\n\n" + element), 3, fragment);
  };
  element_error("<polyline points=\"1 2 3\"/>",
                "<polyline>: points: expected pairs of numbers 'x,y', found an odd count (3)");
  element_error("<polygon points=\"\"/>",
                "<polygon>: points: expected at least one point 'x,y', found none");
  element_error("<polyline points=\"1,2 3;4\"/>",
                "<polyline>: points: expected a number, found ';'");
  element_error("<polyline points=\"1,2,\"/>",
                "<polyline>: points: expected a number after ',', found the end of the points");
  element_error("<polyline id=\"q\"/>", "<polyline id=\"q\">: expected a 'points' attribute");
  element_error("<line x1=\"1mm\"/>",
                "<line>: x1: expected a number (user units, optionally 'px'), found '1mm'");
  element_error("<path stroke-width=\"2em\" d=\"M 0 0\"/>",
                "<path>: stroke-width: expected a number (user units, optionally 'px'), found "
                "'2em'");
  element_error("<path stroke-width=\"10%\" d=\"M 0 0\"/>", "found '10%'");
  element_error("<path stroke-width=\"0\" d=\"M 0 0\"/>",
                "<path>: stroke-width: expected a number > 0, got 0");
  element_error("<g stroke-width=\"-1\"><path d=\"M 0 0\"/></g>",
                "<path>: stroke-width: expected a number > 0, got -1");
  element_error("<path style=\"stroke-width: 1e999\" d=\"M 0 0\"/>",
                "<path>: stroke-width: the number '1e999' is out of range");
  element_error("<path style=\"stroke:red; oops\" d=\"M 0 0\"/>",
                "<path>: style: expected 'name: value', found 'oops'");
  element_error("<path stroke=\"none\" d=\"M 0 0\"/>",
                "<path>: stroke 'none': a line sketch's elements are stroked (expected a colour)");
  element_error("<g style=\"stroke:None\"><path id=\"x\" d=\"M 0 0\"/></g>",
                "<path id=\"x\">: stroke 'none'");
  element_error("<path data-layer=\"top\" d=\"M 0 0\"/>",
                "<path>: data-layer: expected an integer, found 'top'");
  element_error("<path data-layer=\"1.5\" d=\"M 0 0\"/>",
                "<path>: data-layer: expected an integer, found '1.5'");
  element_error("<g data-netsketch=\"extra\"/>",
                "<g>: data-netsketch: expected 'overlay', found 'extra'");
  // Transforms.
  const auto transform_error = [&](const std::string& t, const std::string& fragment) {
    element_error("<g id=\"t\" transform=\"" + t + "\"><path d=\"M 0 0\"/></g>",
                  "<g id=\"t\">: transform: " + fragment);
  };
  transform_error("perspective(2)",
                  "unsupported 'perspective' (expected matrix, translate, "
                  "scale, rotate, skewX or skewY)");
  transform_error("scale(2) 3", "unsupported '3'");
  transform_error("translate 2", "expected '(' after 'translate', found '2'");
  transform_error("translate(1 2 3)", "translate(...): expected 1 or 2 numbers, found 3");
  transform_error("scale()", "scale(...): expected 1 or 2 numbers, found 0");
  transform_error("matrix(1 0 0 1 0)", "matrix(...): expected 6 numbers, found 5");
  transform_error("rotate(1 2)", "rotate(...): expected 1 or 3 numbers, found 2");
  transform_error("skewX(1, 2)", "skewX(...): expected 1 number, found 2");
  transform_error("scale(2", "scale(...): expected a number or ')', found end of the transform");
  transform_error("scale(2 x)", "scale(...): expected a number or ')', found 'x'");
  transform_error("scale(2),", "expected a transform after ',', found nothing");
  transform_error("scale(1e400)", "scale(...): the number '1e400' is out of range");
  element_error("<path transform=\"scale(0)\" d=\"M 0 0\"/>",
                "<path>: the transform makes the stroke width 0 (a singular matrix)");
  element_error("<path transform=\"scale(1e200)\" d=\"M 1 0\"/>",
                "<path>: the transform makes the stroke width infinite");
  element_error("<path transform=\"matrix(1e200 0 0 1e-200 0 0)\" d=\"M 1e200 0\"/>",
                "<path>: point 0 is (inf, 0) after relative coordinates and transforms, outside "
                "[-1e+06, 1e+06] px (netsketch::max_coordinate)");
  element_error("<path d=\"M 1 0 l 1e308 0 l 1e308 0\"/>",
                "<path>: point 1 is (1e+308, 0) after relative coordinates and transforms, "
                "outside");
  // In float, a number beyond float's range is out of range when read.
  const std::string big = doc("\n\n<path d=\"M 1e39 0\"/>");
  netsketch_test::expect_parse_error(
      "face.svg", [&] { (void)parse<float>(big); }, 3,
      "<path>: the number '1e39' after 'M' is out of range", big);
}

TEST_CASE("io/sketch_io: unsupported elements and misplaced content are named with their line") {
  const auto element_error = [](const std::string& body, long line, const std::string& fragment) {
    CAPTURE(body);
    sketch_expect_error(doc(body), line, fragment);
  };
  const std::string unsupported =
      ": unsupported element (a line sketch is drawn with <path>, <polyline>, <polygon> and "
      "<line>, grouped by <g>)";
  element_error("\n<rect width=\"1\" height=\"1\"/>", 2, "<rect>" + unsupported);
  element_error("<g>\n\n<circle id=\"pupil\" r=\"2\"/></g>", 3,
                "<circle id=\"pupil\">" + unsupported);
  element_error("\n<text>hi</text>", 2, "<text>" + unsupported);
  element_error("\n<style>path{}</style>", 2, "<style>" + unsupported);
  element_error("\n<use href=\"#a\"/>", 2, "<use>" + unsupported);
  element_error("\n<ellipse/>", 2, "<ellipse>" + unsupported);
  element_error("\n<image/>", 2, "<image>" + unsupported);
  element_error("\n<svg:path d=\"M 0 0\"/>", 2, "<svg:path>" + unsupported);
  element_error("\n<svg viewBox=\"0 0 1 1\"/>", 2, "<svg>: a nested <svg> is not supported");
  element_error("\n<path d=\"M 0 0\">\n<rect/></path>", 3,
                "<path>: unexpected child <rect> (a drawing element holds at most <title> or "
                "<desc>)");
  element_error("\n<g id=\"g\">\n hello </g>", 3,
                "<g id=\"g\">: unexpected text 'hello' (a sketch draws no text");
  element_error("<g>\n<![CDATA[\nx]]></g>", 3, "<g>: unexpected text 'x'");
}

TEST_CASE("io/sketch_io: the root element and the canvas") {
  sketch_expect_error("", 1, "expected the root element <svg>, found end of file (empty file)");
  sketch_expect_error("  \n\n", 3, "expected the root element <svg>, found end of file");
  sketch_expect_error("<?xml version=\"1.0\"?>\n<html/>", 2,
                      "expected the root element <svg>, found <html>");
  sketch_expect_error("hello <svg/>", 1, "expected the root element <svg>, found text 'hello'");
  sketch_expect_error("</svg>", 1, "expected the root element <svg>, found </svg>");
  sketch_expect_error("<svg>\n<path d=\"M 0 0\"/></svg>", 1,
                      "<svg>: expected a viewBox, or width and height (the canvas)");
  sketch_expect_error("<svg width=\"10\"><path d=\"M 0 0\"/></svg>", 1,
                      "<svg>: expected a viewBox, or width and height");
  sketch_expect_error("<svg width=\"210mm\" height=\"10\"><path d=\"M 0 0\"/></svg>", 1,
                      "<svg>: width: expected a number (user units, optionally 'px'), found '210mm'");
  sketch_expect_error("<svg width=\"10\" height=\"0\"><path d=\"M 0 0\"/></svg>", 1,
                      "<svg>: height: expected a number > 0");
  sketch_expect_error("<svg viewBox=\"0 0 10\"><path d=\"M 0 0\"/></svg>", 1,
                      "<svg>: viewBox: expected 4 numbers 'min-x min-y width height', found 3 numbers");
  sketch_expect_error("<svg viewBox=\"0 0 10 10 5\"/>", 1, "viewBox: expected 4 numbers");
  sketch_expect_error("<svg viewBox=\"0 0 10 x\"/>", 1,
                      "viewBox: expected 4 numbers 'min-x min-y "
                      "width height', found 'x'");
  sketch_expect_error("<svg viewBox=\"0 0 -10 10\"/>", 1,
                      "<svg>: viewBox: expected a width and height > 0, found '0 0 -10 10'");
  sketch_expect_error("<svg viewBox=\"0 0 10 10\" transform=\"scale(2)\"/>", 1,
                      "<svg>: transform on <svg> is not supported (put it on a <g>)");
  sketch_expect_error("<svg viewBox=\"0 0 10 10\"/>", 1,
                      "expected at least one <path>, <polyline>, <polygon> or <line>, found an empty "
                      "<svg/>");
  sketch_expect_error("<svg viewBox=\"0 0 10 10\">\n<title>t</title>\n<g></g>\n</svg>", 4,
                      "expected at least one <path>, <polyline>, <polygon> or <line> (the sketch's "
                      "strokes), found none");
  sketch_expect_error(doc("<path d=\"M 0 0\"/>") + "\n<path/>", 2,
                      "expected end of file after </svg>, found <path>");
  sketch_expect_error(doc("<path d=\"M 0 0\"/>") + "\nx", 2,
                      "expected end of file after </svg>, found text 'x'");
}

TEST_CASE("io/sketch_io: malformed or truncated XML") {
  sketch_expect_error("<svg viewBox=\"0 0 1 1\">\n<g>\n<path d=\"M 0 0\"/>\n", 4,
                      "expected </g> (closing <g> from line 2), found end of file (truncated file?)");
  sketch_expect_error("<svg viewBox=\"0 0 1 1\">\n<g>\n<path d=\"M 0 0\"/>\n</svg>", 4,
                      "expected </g> (closing <g> from line 2), found </svg>");
  sketch_expect_error(doc("\n<path d=\"M 0 0\""), 2,
                      "<path>: expected an attribute name, '>' or '/>', found '<'");
  sketch_expect_error(doc("\n<path d=\"M 0 0\" /x>"), 2, "<path>: expected '/>', found '/'");
  sketch_expect_error("<svg viewBox=\"0 0 1 1\">\n<path d=\"M 0 0", 2,
                      "<path>: unterminated value of attribute 'd' (expected a closing \")");
  sketch_expect_error("<svg viewBox=\"0 0 1 1\">\n<path d=\"M 0 0\"", 2,
                      "<path>: expected '>' or '/>', found end of file (truncated file?)");
  sketch_expect_error(doc("\n<path d=M/>"), 2,
                      "<path>: expected a quoted value (\" or ') for attribute 'd', found 'M'");
  sketch_expect_error(doc("\n<path d />"), 2, "<path>: expected '=' after attribute 'd', found '/'");
  sketch_expect_error(doc("\n<path d=\"M 0 0\"d=\"M 1 1\"/>"), 2,
                      "<path>: expected a space before attribute 'd'");
  sketch_expect_error(doc("\n<path d=\"M 0 0\" d='M 1 1'/>"), 2, "<path>: duplicate attribute 'd'");
  sketch_expect_error(doc("\n<path id=\"a<b\" d=\"M 0 0\"/>"), 2,
                      "<path>: '<' in the value of attribute 'id' (write &lt;)");
  sketch_expect_error(doc("\n<path id=\"&nbsp;\" d=\"M 0 0\"/>"), 2,
                      "<path>: unknown entity '&nbsp;' in attribute 'id'");
  sketch_expect_error(doc("\n<path id=\"&#0;\" d=\"M 0 0\"/>"), 2, "unknown entity '&#0;'");
  sketch_expect_error(doc("\n<path id=\"&#xD800;\" d=\"M 0 0\"/>"), 2, "unknown entity '&#xD800;'");
  sketch_expect_error(doc("\n<path id=\"a & b\" d=\"M 0 0\"/>"), 2, "unknown entity");
  sketch_expect_error(doc("\n< path/>"), 2, "expected an element name after '<', found ' '");
  sketch_expect_error(doc("\n<1path/>"), 2, "expected an element name after '<', found '1'");
  sketch_expect_error(doc("<g></g >\n</g x>"), 2, "</g>: expected '>', found 'x'");
  sketch_expect_error("<svg viewBox=\"0 0 1 1\">\n<!-- open", 2,
                      "unterminated comment: expected '-->', found end of file");
  sketch_expect_error("<svg viewBox=\"0 0 1 1\">\n<![CDATA[ open", 2,
                      "unterminated CDATA section: expected ']]>', found end of file");
  sketch_expect_error("<?xml version=\"1.0\"", 1,
                      "unterminated processing instruction: expected '?>', found end of file");
  sketch_expect_error("<!DOCTYPE svg [\n<!ENTITY a \"b\">]>", 1,
                      "a DOCTYPE with an internal subset (entity declarations) is not supported");
  sketch_expect_error("<!DOCTYPE svg", 1, "unterminated DOCTYPE: expected '>', found end of file");
  sketch_expect_error("<svg viewBox=\"0 0 1 1\">\n<!DOCTYPE svg>", 2,
                      "a DOCTYPE is only allowed before the first element");
  sketch_expect_error("<svg viewBox=\"0 0 1 1\">\n<!ELEMENT x>", 2, "unsupported markup '<!ELEMENT x>'");
}

TEST_CASE("io/sketch_io: every proper prefix of a written London SVG is refused") {
  const Sketch<> s =
      netsketch::read_sketch_tem(netsketch_test::require_data("london/sketch/001.tem"),
                                 netsketch_test::require_data("london/neutral/001.pts"));
  netsketch::SketchSvgOptions o;
  o.landmarks = true;
  o.background = "white";
  const std::string text = netsketch::sketch_svg(s, o);
  REQUIRE(text.back() == '\n');
  long lines = 0;
  for (std::size_t n = 0; n + 1 < text.size(); ++n) {
    if (n > 0 && text[n - 1] == '\n') ++lines;
    std::istringstream in(text.substr(0, n));
    bool thrown = false;
    try {
      (void)netsketch::read_sketch_svg(in, "cut.svg");
    } catch (const netsketch::parse_error& e) {
      thrown = true;
      // Cut at a line end: the reader asks for more on the next line.
      if (n == 0 || text[n - 1] == '\n') {
        CHECK(e.line() == lines + 1);
        CHECK(std::string(e.what()).find("end of file") != std::string::npos);
      }
    }
    if (!thrown) {
      CAPTURE(n);
      CHECK(thrown);
    }
  }
  CHECK(parse(text.substr(0, text.size() - 1)).strokes.size() == 44);
}

// --- writing ----------------------------------------------------------------------------------

TEST_CASE_TEMPLATE("io/sketch_io: write then read a real London sketch gives the same strokes", T,
                   float, double) {
  const fs::path tem = netsketch_test::require_data("london/sketch/042.tem");
  const fs::path pts_file = netsketch_test::require_data("london/neutral/042.pts");
  Sketch<T> s = netsketch::read_sketch_tem<T>(tem, pts_file);
  // Warp it a little (as level 3 does) so that the coordinates are not whole pixels any more.
  const Eigen::Matrix<T, 2, Eigen::Dynamic> p = s.stroke_points();
  Eigen::Matrix<T, 2, Eigen::Dynamic> warped = p;
  for (Eigen::Index j = 0; j < p.cols(); ++j) {
    warped(0, j) = p(0, j) + T(0.37) * std::sin(p(1, j) / T(17));
    warped(1, j) = p(1, j) * T(1.0001) - T(1) / T(3);
  }
  REQUIRE(s.assign_points(warped) == netsketch::Status::ok);
  SUBCASE("as read: one layer, file order") {
    const TempFile f("roundtrip.svg");
    netsketch::SketchSvgOptions o;
    o.landmarks = true;
    o.background = "white";
    netsketch::write_sketch_svg(f.path(), s, o);
    const Sketch<T> back = netsketch::read_sketch_svg<T>(f.path(), pts_file);
    check_same_strokes(back, s);
    CHECK(back.width == s.width);
    CHECK(back.height == s.height);
    CHECK(back.landmarks == s.landmarks);
    for (std::size_t i = 0; i < s.strokes.size(); ++i)
      CHECK(back.strokes[i].name == s.strokes[i].name);
    // The writer's text reads and writes back identically.
    CHECK(netsketch::sketch_svg(back, o) == sketch_file_text(f.path()));
  }
  SUBCASE("layers, colours, widths, curves: strokes come back in layer order") {
    for (std::size_t i = 0; i < s.strokes.size(); ++i) {
      s.strokes[i].layer = static_cast<int>((i * 7) % 5) - 2;
      s.strokes[i].width = 0.5 + double(i) / 8;
      s.strokes[i].color = i % 2 ? "rgb(10, 20, 30)" : "#a\"b&<c>";
    }
    // A Bezier stroke (closed and open) and a nameless stroke with a duplicate name.
    Stroke<T> curve;
    curve.kind = StrokeKind::cubic_bezier;
    curve.points = pts({1.5, 2, 3, 4, 5, 6.25, 7, 8, 9, 10, 11, 12, 13, 14}).template cast<T>();
    curve.closed = true;
    curve.layer = 1;
    s.strokes.push_back(curve);
    curve.closed = false;
    curve.name = "line 3";
    s.strokes.push_back(curve);
    std::vector<std::size_t> order(s.strokes.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return s.strokes[a].layer < s.strokes[b].layer;
    });
    Sketch<T> sorted = s;
    for (std::size_t i = 0; i < order.size(); ++i) sorted.strokes[i] = s.strokes[order[i]];
    std::stringstream text;
    netsketch::write_sketch_svg(text, s);
    const Sketch<T> back = netsketch::read_sketch_svg<T>(text, "memory.svg");
    check_same_strokes(back, sorted);
    CHECK(back.landmarks.cols() == 0);
    // Unique names are ids; the duplicated one is not written.
    CHECK(text.str().find("id=\"line 3\"") == std::string::npos);
    CHECK(text.str().find("id=\"line 4\"") != std::string::npos);
  }
}

TEST_CASE("io/sketch_io: writing refuses bad sketches before touching the file") {
  Sketch<> s;
  Stroke<> st;
  st.points = pts({0, 0, 1, 1});
  s.strokes.push_back(st);
  const TempFile f("refused.svg");
  CHECK_THROWS_WITH_AS(netsketch::write_sketch_svg(f.path(), s),
                       "sketch: width, height: expected the canvas size (> 0) for the SVG, got 0 "
                       "x 0",
                       netsketch::invalid_argument);
  CHECK(!fs::exists(f.path()));
  s.width = s.height = 10;
  s.strokes[0].kind = StrokeKind::cubic_bezier;
  CHECK_THROWS_AS(netsketch::write_sketch_svg(f.path(), s), netsketch::invalid_argument);
  CHECK(!fs::exists(f.path()));
  s.strokes[0].kind = StrokeKind::polyline;
  netsketch::SketchSvgOptions o;
  o.landmark_radius = -1;
  CHECK_THROWS_WITH_AS(netsketch::write_sketch_svg(f.path(), s, o),
                       "SketchSvgOptions::landmark_radius: expected a finite number >= 0 (0: "
                       "automatic), got -1",
                       netsketch::invalid_argument);
  std::ostringstream out;
  CHECK_THROWS_AS(netsketch::write_sketch_svg(out, Sketch<>{}), netsketch::invalid_argument);
  CHECK(out.str().empty());
  CHECK_THROWS_WITH_AS(netsketch::write_sketch_svg(fs::path("/nonexistent_dir_netsketch/a.svg"), s),
                       "/nonexistent_dir_netsketch/a.svg: cannot open for writing",
                       std::runtime_error);
  const fs::path missing = fs::temp_directory_path() / "netsketch_test_no_such_file.svg";
  CHECK_THROWS_WITH_AS(netsketch::read_sketch_svg(missing, missing),
                       (missing.string() + ":0: cannot open the file for reading").c_str(),
                       netsketch::parse_error);
  // The written one-point stroke is a dot: "M x y Z".
  s.strokes[0].points = pts({2, 3});
  s.strokes[0].name = "pupil";
  const std::string text = netsketch::sketch_svg(s);
  CHECK(text.find("<path id=\"pupil\" stroke=\"#222222\" stroke-width=\"1\" d=\"M 2 3 Z\"/>") !=
        std::string::npos);
}

// --- what the readers must never pass on, and the writer never emit ------------------------------

namespace {

// London 001's landmarks cut to their first `n` points, as a .pts file.
std::string london_pts_text(Eigen::Index n) {
  const Eigen::Matrix2Xd all =
      netsketch::read_pts(netsketch_test::require_data("london/neutral/001.pts"));
  std::ostringstream out;
  netsketch::write_pts(out, Eigen::Matrix2Xd(all.leftCols(n)));
  return out.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("netsketch_test_" + netsketch_test::run_tag() + "_" + name);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("io/sketch_io: a .pts without the layout's 68 points is refused, naming the .pts") {
  const fs::path tem = netsketch_test::require_data("london/sketch/001.tem");
  const TempFile pts60("face60.pts", london_pts_text(60));
  const TempFile svg("face.svg", doc("<path d=\"M 1 2 L 3 4\"/>"));
  const std::string expected = "n_points: expected 68 (the layout's landmark count), found 60";
  netsketch_test::expect_parse_error(
      pts60.path().string(), [&] { (void)netsketch::read_sketch_tem(tem, pts60.path()); }, 2,
      expected, "60 points");
  netsketch_test::expect_parse_error(
      pts60.path().string(),
      [&] { (void)netsketch::read_sketch_svg(svg.path(), pts60.path()); }, 2, expected,
      "60 points");
}

TEST_CASE("io/sketch_io: another layout's point count is asked for with landmark_count") {
  const fs::path tem = netsketch_test::require_data("london/sketch/001.tem");
  const TempFile pts60("face60.pts", london_pts_text(60));
  const TempFile svg("face.svg", doc("<path d=\"M 1 2 L 3 4\"/>"));
  CHECK(netsketch::read_sketch_tem(tem, pts60.path(), {}, 60).landmarks.cols() == 60);
  CHECK(netsketch::read_sketch_svg(svg.path(), pts60.path(), 60).landmarks.cols() == 60);
  netsketch_test::expect_parse_error(
      pts60.path().string(),
      [&] { (void)netsketch::read_sketch_svg(svg.path(), pts60.path(), 61); }, 2, "n_points: expected 61 (the layout's landmark count), found 60", "60 points");
  CHECK_THROWS_WITH_AS(netsketch::read_sketch_tem(tem, pts60.path(), {}, 0),
                       "landmark_count: expected a positive number (the layout's point count), "
                       "got 0",
                       netsketch::invalid_argument);
}

TEST_CASE("io/sketch_io: a 1e308 landmark is refused naming the .pts and its line") {
  const fs::path tem = netsketch_test::require_data("london/sketch/001.tem");
  std::string text = london_pts_text(68);
  // Point 10 is on line 14 (3 header lines).
  std::size_t at = 0;
  for (int line = 1; line < 14; ++line) at = text.find('\n', at) + 1;
  text.replace(at, text.find(' ', at) - at, "1e308");
  const TempFile pts("huge.pts", text);
  const TempFile svg("face.svg", doc("<path d=\"M 1 2 L 3 4\"/>"));
  const std::string expected = "point 10: x is '1e308', outside [-1e+06, 1e+06] px";
  netsketch_test::expect_parse_error(
      pts.path().string(), [&] { (void)netsketch::read_sketch_tem(tem, pts.path()); }, 14,
      expected, text);
  netsketch_test::expect_parse_error(
      pts.path().string(), [&] { (void)netsketch::read_sketch_svg(svg.path(), pts.path()); }, 14,
      expected, text);
}

TEST_CASE("io/sketch_io: an SVG point beyond max_coordinate is refused, also after transforms") {
  const auto element_error = [](const std::string& element, const std::string& fragment) {
    CAPTURE(element);
    sketch_expect_error(doc("\n\n" + element), 3, fragment);
  };
  element_error("<path d=\"M 1e308 0\"/>",
                "<path>: point 0 is (1e+308, 0) after relative coordinates and transforms, "
                "outside [-1e+06, 1e+06] px (netsketch::max_coordinate)");
  element_error("<polyline points=\"0,0 0,-2e6\"/>", "<polyline>: point 1 is (0, -2e+06)");
  element_error("<line x2=\"1e7\"/>", "<line>: point 1 is (1e+07, 0)");
  // Each number is small; the relative moves add up.
  element_error("<path d=\"M 600000 0 l 600000 0\"/>", "<path>: point 1 is (1200000, 0)");
  // A transform scales a small number to 1e300 (its stroke width, sqrt|det|, stays 1).
  element_error("<g transform=\"scale(1e300 1e-300)\"><path id=\"s\" d=\"M 1 1\"/></g>",
                "<path id=\"s\">: point 0 is (1e+300, 1e-300)");
  element_error("<g transform=\"translate(0 999999)\"><path d=\"M 0 2\"/></g>",
                "<path>: point 0 is (0, 1000001)");
  // The canvas too: its size is in the same pixels.
  sketch_expect_error("<svg viewBox=\"0 0 1e308 10\">\n<path d=\"M 0 0\"/></svg>", 1,
                      "<svg>: viewBox: the canvas '0 0 1e308 10' is outside [-1e+06, 1e+06] px");
  sketch_expect_error("<svg width=\"10\" height=\"2e6px\">\n<path d=\"M 0 0\"/></svg>", 1,
                      "<svg>: height: '2e6px' is outside");
  // The limit itself is a coordinate.
  const Sketch<> at_limit =
      parse("<svg viewBox=\"-1e6 0 1e6 1e6\"><path d=\"M 0 -1000000 L -2e6 1e6\"/></svg>");
  CHECK(at_limit.strokes[0].points == pts({1e6, -1e6, -1e6, 1e6}));
}

TEST_CASE("io/sketch_io: bytes that are not UTF-8 or not XML are refused with line, element and "
          "offset") {
  const auto expect_bad = [](const std::string& text, long line, const std::string& fragment,
                             std::size_t offset) {
    sketch_expect_error(text, line, fragment);
    sketch_expect_error(text, line, " at byte offset " + std::to_string(offset) + " of the file");
  };
  std::string text = doc("\n\n<path id=\"ey\xFF" "e\" d=\"M 0 0\"/>");
  expect_bad(text, 3,
             "<path>: the value of attribute 'id': invalid UTF-8: byte 0xFF never occurs in UTF-8",
             text.find('\xFF'));
  text = doc("\n<path d=\"M 0 0\"><title>caf\xC3</title></path>");
  expect_bad(text, 2,
             "text in <title>: invalid UTF-8: the sequence starting with byte 0xC3 is truncated",
             text.find('\xC3'));
  text = doc("\n<path d=\"M 0 0\"/>\n<!-- \xC0\xAF -->");
  expect_bad(text, 3,
             "a comment in <svg>: invalid UTF-8: the sequence starting with byte 0xC0 is an "
             "overlong encoding",
             text.find('\xC0'));
  text = doc("<desc>\xED\xA0\x80</desc><path d=\"M 0 0\"/>");
  expect_bad(text, 1, "text in <desc>: invalid UTF-8: the sequence starting with byte 0xED "
                      "encodes a surrogate", text.find('\xED'));
  text = doc("<path d=\"M 0 0\"/>") + "\n\x80";
  expect_bad(text, 2, "text after the root element: invalid UTF-8: byte 0x80 is a continuation",
             text.size() - 1);
  // Valid UTF-8 of a character XML forbids, raw or as a reference.
  text = doc("\n<path stroke=\"red\x01\" d=\"M 0 0\"/>");
  expect_bad(text, 2,
             "<path>: the value of attribute 'stroke': U+0001 is not allowed in XML (a control "
             "character or a non-character)",
             text.find('\x01'));
  sketch_expect_error(doc("\n<path id=\"&#x1;\" d=\"M 0 0\"/>"), 2,
                      "<path>: the character reference '&#x1;' in attribute 'id' is not an XML "
                      "character");
  sketch_expect_error(doc("\n<path id=\"&#xFFFE;\" d=\"M 0 0\"/>"), 2, "is not an XML character");
  // UTF-8 proper reads, and the name keeps it.
  const Sketch<> ok = parse(doc("<path id=\"sourcil \xC3\xA9 \xF0\x9D\x84\x9E\" d=\"M 0 0\"/>"));
  CHECK(ok.strokes[0].name == "sourcil \xC3\xA9 \xF0\x9D\x84\x9E");
}

TEST_CASE("io/sketch_io: a stroke point the reader would refuse is not written") {
  Sketch<> s;
  s.width = s.height = 100;
  Stroke<> a, b;
  a.points = pts({1, 1, 2, 2});
  b.points = pts({1, 1, 5e6, 2});
  s.strokes = {a, b};
  CHECK_THROWS_WITH_AS(netsketch::sketch_svg(s),
                       "sketch_svg: stroke 1: point 1's x = 5e+06 is outside [-1e+06, 1e+06] px "
                       "(netsketch::max_coordinate): the readers would refuse the file",
                       netsketch::invalid_argument);
  s.strokes = {a};
  s.width = 2e6;
  CHECK_THROWS_AS(netsketch::sketch_svg(s), netsketch::invalid_argument);
}

TEST_CASE("io/sketch_io: the writer's output is XML whatever the stroke names") {
  Sketch<> s;
  s.width = s.height = 100;
  const std::vector<std::string> names = {
      "ey\xFF" "e",     // a byte that never occurs in UTF-8
      "ctl\x01",        // a control character
      "sur\xED\xA0\x80",  // a surrogate
      "x\xFE",  "x\xFF",  // different names, the same once written: neither may be an id
      "brow \xC3\xA9",    // proper UTF-8, written as it is
      "tab\there",
  };
  for (std::size_t i = 0; i < names.size(); ++i) {
    Stroke<> st;
    st.points = pts({double(i), 1, double(i), 2});
    st.name = names[i];
    s.strokes.push_back(st);
  }
  const std::string text = netsketch::sketch_svg(s);
  for (const char* raw : {"\xFF", "\xFE", "\x01", "\xED\xA0\x80"}) {
    CAPTURE(raw);
    CHECK(text.find(raw) == std::string::npos);
  }
  // The strict reader takes it, and the names come back with U+FFFD where the bad bytes were.
  const Sketch<> back = parse(text, "written.svg");
  REQUIRE(back.strokes.size() == names.size());
  const std::string fffd = "\xEF\xBF\xBD";
  CHECK(back.strokes[0].name == "ey" + fffd + "e");
  CHECK(back.strokes[1].name == "ctl" + fffd);
  CHECK(back.strokes[2].name == "sur" + fffd);
  CHECK(back.strokes[3].name == "<polyline> at line 6");
  CHECK(back.strokes[4].name == "<polyline> at line 7");
  CHECK(back.strokes[5].name == "brow \xC3\xA9");
  CHECK(back.strokes[6].name == "tab\there");
  for (std::size_t i = 0; i < names.size(); ++i)
    CHECK(back.strokes[i].points == s.strokes[i].points);
  // A colour is drawing data: replacing its bytes would change the drawing, so it is refused.
  s.strokes[2].color = "#22\xFF";
  CHECK_THROWS_WITH_AS(netsketch::sketch_svg(s),
                       "sketch: stroke 2: color: expected XML text (UTF-8 without control "
                       "characters), found invalid UTF-8: byte 0xFF never occurs in UTF-8 at "
                       "byte 3",
                       netsketch::invalid_argument);
  s.strokes[2].color = "red";
  netsketch::SketchSvgOptions o;
  o.background = "wh\x02te";
  CHECK_THROWS_WITH_AS(netsketch::sketch_svg(s, o),
                       doctest::Contains("SketchSvgOptions::background: expected XML text"),
                       netsketch::invalid_argument);
}

TEST_CASE("io/sketch_io: 10^5 strokes with unique and colliding names write and read back") {
  // The writer's unique-name search was quadratic (a minute at this size); this checks that the
  // linear one gives the same answer: unique names are ids, repeated ones are not written.
  constexpr std::size_t count = 100000;
  Sketch<> s;
  s.width = s.height = 1000;
  s.strokes.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    Stroke<>& st = s.strokes[i];
    st.points = pts({double(i % 1000), double(i / 1000), 0.5, double(i % 7)});
    st.layer = static_cast<int>(i % 3);  // layer order: the writer must not lose track of names
    // i % 4: 0 a unique name (an id), 1 a name of exactly two strokes, 2 none, 3 a name of
    // three or four strokes.
    const std::size_t quartet = i / 4;
    if (i % 4 == 0) st.name = "u" + std::to_string(i);
    if (i % 4 == 1) st.name = "pair " + std::to_string(quartet % (count / 8));
    if (i % 4 == 3) st.name = "many " + std::to_string(quartet % (count / 12));
  }
  const std::string text = netsketch::sketch_svg(s);
  const Sketch<> back = parse(text, "big.svg");
  REQUIRE(back.strokes.size() == count);
  // Written (and so read back) in layer order, stable: layer 0 first.
  std::size_t k = 0;
  for (int layer = 0; layer < 3; ++layer)
    for (std::size_t i = static_cast<std::size_t>(layer); i < count; i += 3, ++k) {
      const Stroke<>& a = back.strokes[k];
      const Stroke<>& b = s.strokes[i];
      if (a.points != b.points || a.layer != b.layer) {
        CAPTURE(i);
        FAIL_CHECK("stroke moved or changed");
      }
      // Without an id a stroke is named by its line: 1 is <svg>, 2 is <g>, stroke k on 3 + k.
      const std::string expected =
          i % 4 == 0 ? b.name : "<polyline> at line " + std::to_string(3 + k);
      if (a.name != expected) {
        CAPTURE(i);
        CHECK(a.name == expected);
      }
    }
}

TEST_CASE("io/sketch_io: a directory given as the .svg, the .tem or the .pts is named as such") {
  const fs::path dir = temp_dir("dir.svg");
  const fs::path pts_file = netsketch_test::require_data("london/neutral/001.pts");
  const fs::path tem = netsketch_test::require_data("london/sketch/001.tem");
  const TempFile svg("face.svg", doc("<path d=\"M 1 2 L 3 4\"/>"));
  const std::string expected = "is a directory, expected a file";
  netsketch_test::expect_parse_error(
      dir.string(), [&] { (void)netsketch::read_sketch_svg(dir, pts_file); }, 0, expected, "dir");
  netsketch_test::expect_parse_error(
      dir.string(), [&] { (void)netsketch::read_sketch_tem(dir, pts_file); }, 0, expected, "dir");
  netsketch_test::expect_parse_error(
      dir.string(), [&] { (void)netsketch::read_sketch_svg(svg.path(), dir); }, 0, expected,
      "dir");
  netsketch_test::expect_parse_error(
      dir.string(), [&] { (void)netsketch::read_sketch_tem(tem, dir); }, 0, expected, "dir");
  fs::remove(dir);
}

TEST_CASE("io/sketch_io: a read error in an SVG is reported, never taken for the end of the file") {
  // The whole document, then the failure: the reader cannot know the file ended there.
  const std::string text = doc("\n<path d=\"M 1 2 L 3 4\"/>\n");
  netsketch_test::FailingBuf buf(text);
  std::istream in(&buf);
  bool thrown = false;
  try {
    (void)netsketch::read_sketch_svg(in, "disk/face.svg");
  } catch (const netsketch::parse_error& e) {
    thrown = true;
    CHECK(e.file() == "disk/face.svg");
    CHECK(std::string(e.what()).find("read failed after byte") != std::string::npos);
    CHECK(std::string(e.what()).find("(an I/O error)") != std::string::npos);
  }
  CHECK(thrown);
}
