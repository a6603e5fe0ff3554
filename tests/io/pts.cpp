// Tests for io/pts.hpp: every real London file reads, write-then-read is exact, and every kind of
// malformed file is rejected with its file name, the right line number and what was wrong.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <netsketch/io/pts.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "failing_stream.hpp"
#include "temp_file.hpp"
#include "test_data.hpp"

namespace {

namespace fs = std::filesystem;

using netsketch_test::TempFile;

// Reads `content` from a temp file and requires a parse_error at `line` whose message names the
// file and contains `fragment`.
template <int N = Eigen::Dynamic>
void pts_expect_error(const std::string& content, long line, const std::string& fragment) {
  const TempFile f("bad.pts", content);
  netsketch_test::expect_parse_error(
      f.path().string(), [&] { (void)netsketch::read_pts<double, N>(f.path()); }, line, fragment, content);
}

std::string header(int n) { return "version: 1\nn_points: " + std::to_string(n) + "\n{\n"; }

std::vector<fs::path> london(const char* dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(netsketch_test::require_data(dir)))
    if (e.path().extension() == ".pts") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("pts: reads all 164 London files, 68 points inside the 1350 px photo") {
  for (const char* dir : {"london/neutral", "london/smiling"}) {
    const auto files = london(dir);
    CHECK(files.size() == 82);
    for (const auto& f : files) {
      CAPTURE(f.string());
      const Eigen::Matrix2Xd s = netsketch::read_pts(f);
      REQUIRE(s.cols() == 68);
      CHECK(s.minCoeff() >= 0.0);
      CHECK(s.maxCoeff() < 1350.0);
      // dlib's points are integer pixels.
      CHECK((s.array() == s.array().round()).all());
      // The fixed-size and float readers give the same numbers.
      const netsketch::Shape<double, 68> fixed = netsketch::read_pts<double, 68>(f);
      CHECK(fixed == s);
      const netsketch::Shape<float> single = netsketch::read_pts<float>(f);
      CHECK(single.cast<double>() == s);
    }
  }
}

TEST_CASE("pts: the first point of London neutral 001 is (462, 634), the last (650, 854)") {
  // Known values from the file itself, so that a reader that shifts or transposes fails.
  const Eigen::Matrix2Xd s =
      netsketch::read_pts(netsketch_test::require_data("london/neutral/001.pts"));
  CHECK(s(0, 0) == 462.0);
  CHECK(s(1, 0) == 634.0);
  CHECK(s(0, 36) == 522.0);
  CHECK(s(1, 36) == 640.0);
  CHECK(s(0, 67) == 650.0);
  CHECK(s(1, 67) == 854.0);
}

TEST_CASE("pts: write then read is exact") {
  SUBCASE("a real file") {
    const auto src = netsketch_test::require_data("london/smiling/042.pts");
    const Eigen::Matrix2Xd s = netsketch::read_pts(src);
    const TempFile f("roundtrip_real.pts");
    netsketch::write_pts(f.path(), s);
    CHECK(netsketch::read_pts(f.path()) == s);
    // Integer coordinates come out as integers, so the file matches the original byte for byte.
    std::ifstream a(src), b(f.path());
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    CHECK(sa.str() == sb.str());
  }
  SUBCASE("arbitrary doubles and floats") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-2000.0, 2000.0);
    Eigen::Matrix2Xd s(2, 50);
    for (Eigen::Index j = 0; j < s.cols(); ++j) s.col(j) = Eigen::Vector2d(u(rng), u(rng) / 3.0);
    s(0, 0) = 1e-300;  // extremes survive too
    s(1, 0) = -0.0;
    s(0, 1) = 1e6;  // netsketch::max_coordinate, the largest the reader accepts
    s(1, 1) = std::numeric_limits<double>::denorm_min();
    s(0, 2) = -1e6;
    std::stringstream text;
    netsketch::write_pts(text, s);
    const Eigen::Matrix2Xd back = netsketch::read_pts(text, "memory");
    CHECK(back == s);
    CHECK(std::signbit(back(1, 0)));

    const Eigen::Matrix2Xf sf = s.rightCols(48).cast<float>();
    std::stringstream text_f;
    netsketch::write_pts(text_f, sf);
    CHECK(netsketch::read_pts<float>(text_f, "memory") == sf);
  }
  SUBCASE("a non-finite coordinate is refused before anything is written") {
    Eigen::Matrix2Xd s = Eigen::Matrix2Xd::Ones(2, 3);
    s(1, 2) = std::nan("");
    const TempFile f("nonfinite.pts");
    CHECK_THROWS_WITH_AS(netsketch::write_pts(f.path(), s), "shape: landmark 2 is not finite",
                         netsketch::invalid_argument);
    CHECK(!fs::exists(f.path()));
  }
}

TEST_CASE("pts: a coordinate the reader would refuse is not written") {
  Eigen::Matrix2Xd s = netsketch::read_pts(netsketch_test::require_data("london/neutral/001.pts"));
  s(1, 12) = 2e6;
  const TempFile f("beyond_limit.pts");
  CHECK_THROWS_WITH_AS(netsketch::write_pts(f.path(), s),
                       ("write_pts " + f.path().string() +
                        ": point 12's y = 2e+06 is outside [-1e+06, 1e+06] px (netsketch::max_coordinate): "
                        "the readers would refuse the file").c_str(),
                       netsketch::invalid_argument);
  CHECK_FALSE(fs::exists(f.path()));
  std::stringstream text;
  s(1, 12) = -1e6;  // the limit itself is written, and reads back
  netsketch::write_pts(text, s);
  CHECK(netsketch::read_pts(text, "memory") == s);
  s(0, 3) = -1.5e6;
  std::stringstream refused;
  CHECK_THROWS_AS(netsketch::write_pts(refused, s), netsketch::invalid_argument);
  CHECK(refused.str().empty());
}

TEST_CASE("pts: tolerated variations: CRLF, trailing spaces, blank lines after the brace") {
  std::istringstream in("version: 1\r\nn_points: 2\r\n{\r\n1.5 2 \r\n\t3 4e1\r\n}\r\n\r\n  \n");
  const Eigen::Matrix2Xd s = netsketch::read_pts(in, "crlf");
  REQUIRE(s.cols() == 2);
  CHECK(s(0, 0) == 1.5);
  CHECK(s(1, 0) == 2.0);
  CHECK(s(0, 1) == 3.0);
  CHECK(s(1, 1) == 40.0);
}

TEST_CASE("pts: malformed files name the file, the line and the problem") {
  SUBCASE("empty file") { pts_expect_error("", 1, "expected 'version: 1', found end of file"); }
  SUBCASE("missing header") {
    pts_expect_error("n_points: 1\n{\n1 2\n}\n", 1, "expected 'version: 1', found 'n_points: 1'");
  }
  SUBCASE("wrong version") {
    pts_expect_error("version: 2\nn_points: 1\n{\n1 2\n}\n", 1, "found 'version: 2'");
  }
  SUBCASE("missing n_points line") {
    pts_expect_error("version: 1\n{\n1 2\n}\n", 2, "expected 'n_points: <count>', found '{'");
  }
  SUBCASE("n_points not a number") {
    pts_expect_error("version: 1\nn_points: abc\n{\n}\n", 2,
                     "n_points: expected a positive integer, found 'abc'");
  }
  SUBCASE("n_points zero, negative, fractional, missing") {
    pts_expect_error("version: 1\nn_points: 0\n{\n}\n", 2, "expected a positive integer, found '0'");
    pts_expect_error("version: 1\nn_points: -3\n{\n}\n", 2, "expected a positive integer, found '-3'");
    pts_expect_error("version: 1\nn_points: 6.5\n{\n}\n", 2,
                     "expected a positive integer, found '6.5'");
    pts_expect_error("version: 1\nn_points:\n{\n}\n", 2, "expected a positive integer, found nothing");
    pts_expect_error("version: 1\nn_points: 99999999999999999999999\n{\n}\n", 2,
                     "expected a positive integer");
  }
  SUBCASE("n_points other than the fixed size asked for") {
    pts_expect_error<68>(header(2) + "1 2\n3 4\n}\n", 2, "n_points: expected 68");
  }
  SUBCASE("missing opening brace") {
    pts_expect_error("version: 1\nn_points: 1\n1 2\n}\n", 3, "expected '{', found '1 2'");
  }
  SUBCASE("truncated file: fewer point lines than n_points") {
    pts_expect_error(header(3) + "1 2\n3 4\n", 6,
                     "expected point 2 of 3 as 'x y', found end of file (truncated file?)");
    pts_expect_error(header(3) + "1 2\n3 4\n}\n", 6, "expected 3 points (n_points), found '}' after 2");
  }
  SUBCASE("non-numeric coordinate") {
    pts_expect_error(header(2) + "1 2\n3 abc\n}\n", 5, "point 1: expected a number for y, found 'abc'");
    pts_expect_error(header(2) + "1,5 2\n3 4\n}\n", 4, "point 0: expected a number for x, found '1,5'");
    pts_expect_error(header(2) + "1 2\n3 4x\n}\n", 5, "found '4x'");
  }
  SUBCASE("NaN or infinite coordinate") {
    pts_expect_error(header(2) + "nan 2\n3 4\n}\n", 4, "point 0: x is not finite ('nan')");
    pts_expect_error(header(2) + "1 2\n3 -inf\n}\n", 5, "point 1: y is not finite ('-inf')");
    pts_expect_error(header(1) + "1e999 2\n}\n", 4, "point 0: expected a number for x, found '1e999'");
  }
  SUBCASE("extra or missing tokens on a point line") {
    pts_expect_error(header(2) + "1 2 3\n3 4\n}\n", 4,
                     "point 0: expected 'x y', found an extra token '3'");
    pts_expect_error(header(2) + "1 2\n7\n}\n", 5, "point 1: expected 'x y', found only '7'");
    pts_expect_error(header(2) + "1 2\n\n3 4\n}\n", 5, "point 1: expected 'x y', found an empty line");
  }
  SUBCASE("missing closing brace") {
    pts_expect_error(header(2) + "1 2\n3 4\n", 6, "expected '}' after 2 points, found end of file");
    pts_expect_error(header(2) + "1 2\n3 4\n5 6\n}\n", 6,
                     "expected '}' after 2 points (n_points), found '5 6'");
  }
  SUBCASE("text after the closing brace") {
    pts_expect_error(header(1) + "1 2\n}\n\njunk\n", 7, "expected end of file after '}', found 'junk'");
  }
}

TEST_CASE("pts: a file that cannot be opened, and the stream form's name") {
  const fs::path missing = fs::temp_directory_path() / "netsketch_test_no_such_file.pts";
  CHECK_THROWS_WITH_AS(netsketch::read_pts(missing),
                       (missing.string() + ":0: cannot open the file for reading").c_str(),
                       netsketch::parse_error);
  std::istringstream in(header(1) + "1 two\n}\n");
  CHECK_THROWS_WITH_AS(netsketch::read_pts(in, "camera/frame7.pts"),
                       "camera/frame7.pts:4: point 0: expected a number for y, found 'two'",
                       netsketch::parse_error);
  CHECK_THROWS_AS(netsketch::write_pts(fs::path("/nonexistent_dir_netsketch/x.pts"),
                                       Eigen::Matrix2Xd::Ones(2, 2)),
                  std::runtime_error);
}

// --- what a reader must never do silently -------------------------------------------------------

TEST_CASE("pts: a read error is reported as one, never taken for the end of the file") {
  const std::string file = header(3) + "1 2\n3 4\n5 6\n}\n";
  const auto read_failing = [](const std::string& served) {
    netsketch_test::FailingBuf buf(served);
    std::istream in(&buf);
    (void)netsketch::read_pts(in, "disk/face.pts");
  };
  // Mid-file: not "found end of file (truncated file?)".
  netsketch_test::expect_parse_error(
      "disk/face.pts", [&] { read_failing(header(3) + "1 2\n3 4\n"); }, 6,
      "read failed after line 5 (an I/O error)", "fails after line 5");
  // After the closing brace: the rest of the file was never seen, so it is not a whole file.
  netsketch_test::expect_parse_error(
      "disk/face.pts", [&] { read_failing(file); }, 8, "read failed after line 7", file);
}

TEST_CASE("pts: a line longer than max_line_length is refused, naming its file and line") {
  // 1 MiB + 1 bytes of digits: a finite number as far as the old reader knew.
  const std::string huge(1048577, '7');
  const std::string content = header(2) + "1 2\n" + huge + " 3\n}\n";
  const TempFile f("long_line.pts", content);
  netsketch_test::expect_parse_error(
      f.path().string(), [&] { (void)netsketch::read_pts(f.path()); }, 5,
      "expected a line of at most 1048576 bytes (netsketch::max_line_length), found a longer one",
      "a 1 MiB line");
  // Read in bounded chunks: an endless line (/dev/zero) stops at the limit, not at memory's end.
  netsketch_test::EndlessBuf endless(header(1), '0', std::size_t(1) << 26);
  std::istream in(&endless);
  CHECK_THROWS_WITH_AS((void)netsketch::read_pts(in, "zero.pts"),
                       doctest::Contains("zero.pts:4: expected a line of at most 1048576 bytes"),
                       netsketch::parse_error);
  CHECK(endless.served() < (std::size_t(1) << 21));
}

TEST_CASE("pts: a finite coordinate beyond max_coordinate (1e6 px) is refused where it is read") {
  pts_expect_error(header(2) + "1 2\n1e308 4\n}\n", 5,
                   "point 1: x is '1e308', outside [-1e+06, 1e+06] px (netsketch::max_coordinate)");
  pts_expect_error(header(1) + "1 -1000000.5\n}\n", 4, "point 0: y is '-1000000.5', outside");
  // The limit itself is a coordinate; the float reader refuses the same.
  std::istringstream at_limit(header(1) + "1e6 -1000000\n}\n");
  CHECK(netsketch::read_pts(at_limit, "m").cwiseAbs().maxCoeff() == 1e6);
  std::istringstream beyond(header(1) + "3e30 0\n}\n");
  CHECK_THROWS_WITH_AS((void)netsketch::read_pts<float>(beyond, "f.pts"),
                       doctest::Contains("f.pts:4: point 0: x is '3e30', outside"),
                       netsketch::parse_error);
}

TEST_CASE("pts: a directory is not a file") {
  const fs::path dir = fs::temp_directory_path() / ("netsketch_test_" + netsketch_test::run_tag() +
                                                    "_dir.pts");
  fs::create_directories(dir);
  netsketch_test::expect_parse_error(
      dir.string(), [&] { (void)netsketch::read_pts(dir); }, 0, "is a directory, expected a file",
      "a directory");
  fs::remove(dir);
}
