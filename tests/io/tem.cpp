// Tests for io/tem.hpp: all 82 London templates read and agree with dlib's landmarks of the same
// photos, write-then-read is exact (a real file comes out byte for byte), every proper prefix of a
// real file is refused, and every kind of malformed file is rejected with its file name, the
// right line number and what was wrong.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/tem.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "failing_stream.hpp"
#include "temp_file.hpp"
#include "test_data.hpp"

namespace {

namespace fs = std::filesystem;
using netsketch::Template;
using netsketch::TemplateLine;
using netsketch_test::TempFile;

void tem_expect_error(const std::string& content, long line, const std::string& fragment) {
  const TempFile f("bad.tem", content);
  netsketch_test::expect_parse_error(
      f.path().string(), [&] { (void)netsketch::read_tem(f.path()); }, line, fragment, content);
}

std::string tem_file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A small valid template, one item per line:
//  1: 3            point count
//  2-4: x y        points
//  5: 2            line count
//  6-8: 0 / 2 / 0 1        line 0: open, 2 points
//  9-11: 1 / 3 / 0 1 2     line 1: closed, 3 points
const std::string points3 = "3\n1 2\n3 4\n5 6\n";
const std::string good_tem = points3 + "2\n0\n2\n0 1\n1\n3\n0 1 2\n";

std::vector<fs::path> templates() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(netsketch_test::require_data("london/sketch")))
    if (e.path().extension() == ".tem") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("io/tem: reads all 82 London templates: 189 points, 44 open lines, valid indices") {
  const auto files = templates();
  REQUIRE(files.size() == 82);
  for (const auto& f : files) {
    CAPTURE(f.string());
    const Template<> t = netsketch::read_tem(f);
    REQUIRE(t.points.cols() == 189);
    REQUIRE(t.lines.size() == 44);
    CHECK(netsketch::validate_template(t) == netsketch::Status::ok);
    // Hand-placed in the 1350 px photo on a quarter-pixel grid (most files hold whole pixels
    // only, 20 have halves, 4 quarters).
    CHECK(t.points.minCoeff() >= 0.0);
    CHECK(t.points.maxCoeff() < 1350.0);
    CHECK(((4.0 * t.points).array() == (4.0 * t.points).array().round()).all());
    std::vector<std::size_t> loops;
    for (std::size_t k = 0; k < t.lines.size(); ++k) {
      const TemplateLine& l = t.lines[k];
      CHECK(!l.closed);  // the lab closes a loop by repeating its first index instead
      REQUIRE(!l.indices.empty());
      for (int i : l.indices) CHECK((i >= 0 && i < 189));
      if (l.indices.size() > 2 && l.indices.front() == l.indices.back()) loops.push_back(k);
    }
    // The two loops are the irises (lines 2 and 3), each around its pupil (points 0 and 1).
    REQUIRE(loops == std::vector<std::size_t>{2, 3});
    for (int eye = 0; eye < 2; ++eye) {
      Eigen::Matrix2Xd iris(2, 8);
      for (Eigen::Index j = 0; j < 8; ++j)
        iris.col(j) = t.points.col(t.lines[2 + std::size_t(eye)].indices[std::size_t(j)]);
      CHECK((iris.rowwise().minCoeff().array() < t.points.col(eye).array()).all());
      CHECK((iris.rowwise().maxCoeff().array() > t.points.col(eye).array()).all());
    }
    const Template<float> tf = netsketch::read_tem<float>(f);
    CHECK(tf.points.cast<double>() == t.points);
    CHECK(tf.lines == t.lines);
  }
}

TEST_CASE("io/tem: each template agrees with dlib's 68 landmarks of the same neutral photo") {
  // Different annotators (a person, dlib) and different point sets, so compare what both mark:
  // template points 0 and 1 are the pupils, dlib's eye centres the mean of each eye's six points;
  // the template also outlines hair, ears and neck, so it encloses dlib's face; and dlib's points
  // lie on the template's lines (brows, eyes, nose, lips, jaw), so each is close to some template
  // point. Tolerances are in units of dlib's outer-eye-corner distance (about 280 px); the worst
  // measured values are 0.046 (pupils) and 0.045 (median nearest distance).
  for (const auto& f : templates()) {
    const std::string id = f.stem().string();
    CAPTURE(id);
    const Template<> t = netsketch::read_tem(f);
    const Eigen::Matrix2Xd d = netsketch_test::london("neutral", id);
    const double eye = (d.col(36) - d.col(45)).norm();
    const Eigen::Vector2d right_eye = d.middleCols(36, 6).rowwise().mean();
    const Eigen::Vector2d left_eye = d.middleCols(42, 6).rowwise().mean();
    CHECK((t.points.col(0) - right_eye).norm() < 0.08 * eye);
    CHECK((t.points.col(1) - left_eye).norm() < 0.08 * eye);
    CHECK(t.points.col(0).x() < t.points.col(1).x());  // the subject's right pupil is image-left
    CHECK((t.points.rowwise().minCoeff().array() <= d.rowwise().minCoeff().array()).all());
    CHECK((t.points.rowwise().maxCoeff().array() >= d.rowwise().maxCoeff().array()).all());
    std::vector<double> nearest;
    for (Eigen::Index j = 0; j < d.cols(); ++j)
      nearest.push_back((t.points.colwise() - d.col(j)).colwise().norm().minCoeff());
    std::nth_element(nearest.begin(), nearest.begin() + 34, nearest.end());
    CHECK(nearest[34] < 0.06 * eye);
  }
}

TEST_CASE("io/tem: known values of London 001: first point, first and last lines") {
  const Template<> t = netsketch::read_tem(netsketch_test::require_data("london/sketch/001.tem"));
  CHECK(t.points(0, 0) == 565.0);
  CHECK(t.points(1, 0) == 632.0);
  CHECK(t.points(0, 188) == 897.0);
  CHECK(t.points(1, 188) == 709.0);
  CHECK(t.lines.front().indices == std::vector<int>{0, 0});
  CHECK(t.lines[2].indices == std::vector<int>{2, 3, 4, 5, 6, 7, 8, 9, 2});
  CHECK(t.lines.back().indices == std::vector<int>{132, 133, 114});
}

TEST_CASE("io/tem: write then read is exact") {
  SUBCASE("every real file comes out byte for byte") {
    for (const auto& f : templates()) {
      CAPTURE(f.string());
      const Template<> t = netsketch::read_tem(f);
      std::ostringstream out;
      netsketch::write_tem(out, t);
      CHECK(out.str() == tem_file_text(f));
    }
    const Template<> t = netsketch::read_tem(netsketch_test::require_data("london/sketch/042.tem"));
    const TempFile f("roundtrip.tem");
    netsketch::write_tem(f.path(), t);
    const Template<> back = netsketch::read_tem(f.path());
    CHECK(back.points == t.points);
    CHECK(back.lines == t.lines);
  }
  SUBCASE("arbitrary doubles and floats, closed lines") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-3000.0, 3000.0);
    Template<> t;
    t.points.resize(2, 20);
    for (Eigen::Index j = 0; j < t.points.cols(); ++j)
      t.points.col(j) = Eigen::Vector2d(u(rng), u(rng) / 7.0);
    t.points(0, 0) = -0.0;
    t.points(1, 0) = -1e6;  // netsketch::max_coordinate, the largest the reader accepts
    t.points(0, 1) = 1e-300;
    t.points(1, 1) = 12.0;
    t.lines = {{true, {0, 1, 2}}, {false, {19}}, {false, {5, 5, 6, 7}}};
    std::stringstream text;
    netsketch::write_tem(text, t);
    const Template<> back = netsketch::read_tem(text, "memory");
    CHECK(back.points == t.points);
    CHECK(std::signbit(back.points(0, 0)));
    CHECK(back.lines == t.lines);

    Template<float> tf;
    tf.points = t.points.rightCols(18).cast<float>();
    tf.lines = {{true, {0, 17}}};
    std::stringstream text_f;
    netsketch::write_tem(text_f, tf);
    const Template<float> back_f = netsketch::read_tem<float>(text_f, "memory");
    CHECK(back_f.points == tf.points);
    CHECK(back_f.lines == tf.lines);
  }
  SUBCASE("a template the reader would refuse is not written") {
    Template<> t;
    t.points = Eigen::Matrix2Xd::Ones(2, 3);
    t.lines = {{false, {0, 3}}};
    const TempFile f("refused.tem");
    CHECK_THROWS_WITH_AS(netsketch::write_tem(f.path(), t),
                         "template: line 0: index 3 is outside [0, 3) (the point count)",
                         netsketch::invalid_argument);
    CHECK(!fs::exists(f.path()));
    CHECK(netsketch::validate_template(t) == netsketch::Status::invalid_parameter);
    t.lines = {{false, {}}};
    CHECK_THROWS_WITH_AS(netsketch::check_template(t),
                         "template: line 0 has no points (expected at least 1)",
                         netsketch::invalid_argument);
    t.lines.clear();
    t.points(1, 2) = std::nan("");
    CHECK(netsketch::validate_template(t) == netsketch::Status::non_finite_input);
    CHECK_THROWS_WITH_AS(netsketch::check_template(t), "template: point 2 is not finite",
                         netsketch::invalid_argument);
    t.points.resize(2, 0);
    CHECK(netsketch::validate_template(t) == netsketch::Status::degenerate_input);
    std::ostringstream out;
    CHECK_THROWS_AS(netsketch::write_tem(out, t), netsketch::invalid_argument);
    CHECK(out.str().empty());
  }
}

TEST_CASE("io/tem: a coordinate the reader would refuse is not written") {
  Template<> t = netsketch::read_tem(netsketch_test::require_data("london/sketch/042.tem"));
  t.points(0, 100) = -4e7;
  std::ostringstream out;
  CHECK_THROWS_WITH_AS(netsketch::write_tem(out, t),
                       "write_tem: point 100's x = -4e+07 is outside [-1e+06, 1e+06] px "
                       "(netsketch::max_coordinate): the readers would refuse the file",
                       netsketch::invalid_argument);
  CHECK(out.str().empty());
}

TEST_CASE("io/tem: tolerated variations: CRLF, spaces or tabs, trailing blanks, zero lines") {
  std::istringstream in("2 \r\n1.5\t2\r\n  3   4e1 \r\n1\r\n0\r\n1\r\n1\r\n\r\n \t\n");
  const Template<> t = netsketch::read_tem(in, "crlf");
  REQUIRE(t.points.cols() == 2);
  CHECK(t.points(0, 0) == 1.5);
  CHECK(t.points(1, 1) == 40.0);
  REQUIRE(t.lines.size() == 1);
  CHECK(t.lines[0].indices == std::vector<int>{1});
  std::istringstream no_lines("1\n0 0\n0\n");
  CHECK(netsketch::read_tem(no_lines, "points only").lines.empty());
  std::istringstream good_in(good_tem);
  const Template<> g = netsketch::read_tem(good_in, "good");
  CHECK(g.lines == std::vector<TemplateLine>{{false, {0, 1}}, {true, {0, 1, 2}}});
}

TEST_CASE("io/tem: every proper prefix of a real file is refused where it ends") {
  const auto path = netsketch_test::require_data("london/sketch/001.tem");
  const std::string text = tem_file_text(path);
  std::vector<std::size_t> line_ends;
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_ends.push_back(i + 1);
  REQUIRE(line_ends.size() == 323);
  // Cut after k whole lines: the reader must ask for line k + 1 (k = 0: the empty file).
  for (std::size_t k = 0; k + 1 < line_ends.size(); ++k) {
    const std::string cut = text.substr(0, k == 0 ? 0 : line_ends[k - 1]);
    CAPTURE(k);
    std::istringstream in(cut);
    bool thrown = false;
    try {
      (void)netsketch::read_tem(in, "cut");
    } catch (const netsketch::parse_error& e) {
      thrown = true;
      CHECK(e.line() == static_cast<long>(k) + 1);
      CHECK(std::string(e.what()).find("found end of file") != std::string::npos);
    }
    CHECK(thrown);
  }
  // Cut inside the last line: an index list shorter than its declared count.
  std::istringstream in(text.substr(0, text.size() - 5));
  CHECK_THROWS_WITH_AS(netsketch::read_tem(in, "cut"),
                       "cut:323: line 43 of 44: expected 3 point indices (its declared count), "
                       "found 2",
                       netsketch::parse_error);
}

TEST_CASE("io/tem: malformed files name the file, the line and the problem") {
  SUBCASE("empty file or bad point count") {
    tem_expect_error("", 1, "expected the point count (a positive integer), found end of file "
                        "(empty file)");
    tem_expect_error("abc\n", 1, "point count: expected a positive integer, found 'abc'");
    tem_expect_error("0\n0\n", 1, "point count: expected a positive integer, found '0'");
    tem_expect_error("-3\n", 1, "point count: expected a positive integer, found '-3'");
    tem_expect_error("2.5\n", 1, "point count: expected a positive integer, found '2.5'");
    tem_expect_error("99999999999\n", 1, "point count: expected a positive integer");
    tem_expect_error("3 4\n", 1,
                     "point count: expected one number (a positive integer), found '3 4'");
    tem_expect_error("\n3\n", 1,
                     "point count: expected one number (a positive integer), found an empty line");
  }
  SUBCASE("truncated or malformed points") {
    tem_expect_error("3\n1 2\n3 4\n", 4,
                     "expected point 2 of 3 as 'x y', found end of file (truncated file?)");
    tem_expect_error("3\n1 2\n3 abc\n5 6\n0\n", 3, "point 1: expected a number for y, found 'abc'");
    tem_expect_error("3\n1,5 2\n", 2, "point 0: expected a number for x, found '1,5'");
    tem_expect_error("3\nnan 2\n", 2, "point 0: x is not finite ('nan')");
    tem_expect_error("3\n1 2\n3 -inf\n", 3, "point 1: y is not finite ('-inf')");
    tem_expect_error("3\n1e999 2\n", 2, "point 0: expected a number for x, found '1e999'");
    tem_expect_error("3\n1 2 3\n", 2, "point 0: expected 'x y', found an extra token '3'");
    tem_expect_error("3\n1 2\n\n", 3, "point 1: expected 'x y', found an empty line");
    // Fewer points than declared: the line count is taken for a point.
    tem_expect_error("3\n1 2\n3 4\n1\n0\n1\n0\n", 4,
                     "point 2: expected 'x y', found only '1' (fewer points than the declared 3?)");
  }
  SUBCASE("bad line count") {
    tem_expect_error(points3, 5,
                     "expected the line count (a non-negative integer), found end of file "
                     "(truncated file?)");
    tem_expect_error(points3 + "-1\n", 5, "line count: expected a non-negative integer, found '-1'");
    tem_expect_error(points3 + "two\n", 5, "line count: expected a non-negative integer, found 'two'");
    // More points than declared: a point is taken for the line count.
    tem_expect_error(points3 + "7 8\n2\n", 5,
                     "line count: expected one number (a non-negative integer), found '7 8' (more "
                     "points than the declared 3?)");
  }
  SUBCASE("bad open/closed flag") {
    tem_expect_error(points3 + "1\n2\n1\n0\n", 6,
                     "line 0 of 1: expected the open/closed flag (0 or 1), found '2'");
    tem_expect_error(points3 + "1\n00\n1\n0\n", 6,
                     "expected the open/closed flag (0 or 1), found '00'");
    tem_expect_error(points3 + "1\n0 1\n1\n0\n", 6,
                     "expected the open/closed flag (0 or 1), found '0 1'");
    tem_expect_error(points3 + "2\n0\n2\n0 1\n", 9,
                     "expected the open/closed flag (0 or 1) of line 1 of 2, found end of file "
                     "(truncated file?)");
  }
  SUBCASE("bad per-line point count") {
    tem_expect_error(points3 + "1\n0\n0\n\n", 7,
                     "line 0 of 1: point count: expected a positive integer, found '0'");
    tem_expect_error(points3 + "1\n0\nx\n0\n", 7,
                     "line 0 of 1: point count: expected a positive integer, found 'x'");
    tem_expect_error(points3 + "1\n1\n", 7,
                     "expected the point count of line 0 of 1, found end of file");
  }
  SUBCASE("index count differs from the declared count") {
    tem_expect_error(points3 + "1\n0\n3\n0 1\n", 8,
                     "line 0 of 1: expected 3 point indices (its declared count), found 2");
    tem_expect_error(points3 + "1\n0\n2\n0 1 2\n", 8,
                     "line 0 of 1: expected 2 point indices (its declared count), found 3");
    tem_expect_error(points3 + "1\n0\n2\n\n", 8,
                     "expected 2 point indices (its declared count), found 0");
    tem_expect_error(points3 + "1\n0\n2\n", 8,
                     "expected the 2 point indices of line 0 of 1, found end of file");
  }
  SUBCASE("index out of range or not an integer") {
    tem_expect_error(points3 + "2\n0\n2\n0 1\n0\n2\n2 3\n", 11,
                     "line 1 of 2: index 3 is outside [0, 3) (the point count)");
    tem_expect_error(points3 + "1\n0\n2\n-1 0\n", 8, "index -1 is outside [0, 3)");
    tem_expect_error(points3 + "1\n0\n2\n0 1.5\n", 8,
                     "line 0 of 1: expected an integer point index, found '1.5'");
    tem_expect_error(points3 + "1\n0\n1\n99999999999\n", 8,
                     "expected an integer point index, found '99999999999'");
  }
  SUBCASE("text after the last line") {
    tem_expect_error(good_tem + "\njunk\n", 13, "expected end of file after 2 lines, found 'junk'");
    tem_expect_error(points3 + "0\n0\n", 6, "expected end of file after 0 lines, found '0'");
  }
}

TEST_CASE("io/tem: a file that cannot be opened, and the stream form's name") {
  const fs::path missing = fs::temp_directory_path() / "netsketch_test_no_such_file.tem";
  CHECK_THROWS_WITH_AS(netsketch::read_tem(missing),
                       (missing.string() + ":0: cannot open the file for reading").c_str(),
                       netsketch::parse_error);
  std::istringstream in("1\n1 two\n");
  CHECK_THROWS_WITH_AS(netsketch::read_tem(in, "sketches/a.tem"),
                       "sketches/a.tem:2: point 0: expected a number for y, found 'two'",
                       netsketch::parse_error);
  Template<> t;
  t.points = Eigen::Matrix2Xd::Ones(2, 2);
  CHECK_THROWS_AS(netsketch::write_tem(fs::path("/nonexistent_dir_netsketch/x.tem"), t),
                  std::runtime_error);
}

// --- what a reader must never do silently -------------------------------------------------------

TEST_CASE("io/tem: a read error is reported as one, never taken for the end of the file") {
  const auto read_failing = [](const std::string& served) {
    netsketch_test::FailingBuf buf(served);
    std::istream in(&buf);
    (void)netsketch::read_tem(in, "disk/a.tem");
  };
  netsketch_test::expect_parse_error(
      "disk/a.tem", [&] { read_failing(points3); }, 5, "read failed after line 4 (an I/O error)",
      points3);
  // The whole template, then the failure: what followed was never seen.
  netsketch_test::expect_parse_error(
      "disk/a.tem", [&] { read_failing(good_tem); }, 12, "read failed after line 11", good_tem);
}

TEST_CASE("io/tem: a line longer than max_line_length is refused, naming its file and line") {
  tem_expect_error("3\n1 2\n" + std::string(1048577, '1') + " 4\n5 6\n0\n", 3,
                   "expected a line of at most 1048576 bytes (netsketch::max_line_length), found a "
                   "longer one");
}

TEST_CASE("io/tem: a finite coordinate beyond max_coordinate (1e6 px) is refused when read") {
  tem_expect_error("3\n1 2\n3 1e308\n5 6\n0\n", 3,
                   "point 1: y is '1e308', outside [-1e+06, 1e+06] px (netsketch::max_coordinate)");
  tem_expect_error("1\n-1000001 0\n0\n", 2, "point 0: x is '-1000001', outside");
  std::istringstream at_limit("1\n1e6 -1e6\n0\n");
  CHECK(netsketch::read_tem(at_limit, "m").points.cwiseAbs().minCoeff() == 1e6);
}

TEST_CASE("io/tem: a directory is not a file") {
  const fs::path dir = fs::temp_directory_path() / ("netsketch_test_" + netsketch_test::run_tag() +
                                                    "_dir.tem");
  fs::create_directories(dir);
  netsketch_test::expect_parse_error(
      dir.string(), [&] { (void)netsketch::read_tem(dir); }, 0, "is a directory, expected a file",
      "a directory");
  fs::remove(dir);
}
