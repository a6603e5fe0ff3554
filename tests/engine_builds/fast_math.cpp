// Built with -ffast-math (tests/engine_builds/CMakeLists.txt), as many engines build: the guards
// that keep a lost face's NaN landmarks out of the transfer must hold there. With std::isfinite
// they did not: -ffinite-math-only folds it to true, and every check below that expects a refusal
// failed.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/core/simplex_least_squares.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/pipeline/source_alignment.hpp>
#include <test_data.hpp>

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace {

using netsketch::Status;
using Face = netsketch::Shape<double>;

// Parsed at run time: the compiler cannot see the value, as it cannot see a tracker's.
double parsed(const char* text) { return std::strtod(text, nullptr); }
float parsed_float(const char* text) { return std::strtof(text, nullptr); }

}  // namespace

TEST_CASE("fast_math: this executable is built with -ffast-math") {
  // Without the flag every case below passes with std::isfinite too, and proves nothing.
#if defined(__FAST_MATH__) && defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
  CHECK(true);
#else
  FAIL("tests/engine_builds/fast_math.cpp must be compiled with -ffast-math");
#endif
}

TEST_CASE("fast_math: is_finite tells NaN and infinities from every finite value") {
  for (const char* bad : {"nan", "-nan", "inf", "-inf", "1e400", "-1e400"}) {
    CAPTURE(bad);
    CHECK_FALSE(netsketch::is_finite(parsed(bad)));
    CHECK_FALSE(netsketch::is_finite(parsed_float(bad)));
    CHECK_FALSE(netsketch::is_finite(static_cast<long double>(parsed(bad))));
  }
  // The largest, the smallest subnormal, both zeros: finite.
  for (const char* good : {"0", "-0", "1.7976931348623157e308", "4.9e-324", "-2.5"}) {
    CAPTURE(good);
    CHECK(netsketch::is_finite(parsed(good)));
  }
  CHECK(netsketch::is_finite(parsed_float("3.4028234e38")));
  CHECK_FALSE(netsketch::is_finite(parsed_float("3.5e38")));  // beyond float: infinite
  CHECK(netsketch::is_finite(7));
}

TEST_CASE("fast_math: a NaN or infinite landmark is refused per frame, the output kept") {
  const Face neutral = netsketch::read_pts(netsketch_test::require_data("london/neutral/001.pts"));
  const netsketch::SourceAlignment<double> alignment(neutral);
  Face out = Face::Constant(2, neutral.cols(), 5.0);
  netsketch::Similarity<double, 2> head;
  REQUIRE(alignment.align(neutral, out, head) == Status::ok);
  const Face good = out;
  for (const char* bad : {"nan", "inf", "-inf"}) {
    CAPTURE(bad);
    Face frame = neutral;
    frame(1, 40) = parsed(bad);
    CHECK(netsketch::validate_shape(frame, 68) == Status::non_finite_input);
    CHECK_FALSE(netsketch::all_finite(frame));
    CHECK(alignment.align(frame, out, head) == Status::non_finite_input);
    CHECK(out == good);
  }
}

TEST_CASE("fast_math: the QP refuses a NaN signal") {
  // Three examples of a 2-vector; the signal's NaN must be a Status, not a NaN weight.
  Eigen::MatrixXd examples(2, 3);
  examples << 0, 1, 0, 0, 0, 1;
  netsketch::SimplexLeastSquares<double> ls(3, 2);
  REQUIRE(ls.set_examples(examples) == Status::ok);
  Eigen::VectorXd signal(2), weights(3);
  signal << 0.25, parsed("nan");
  CHECK(ls.solve(signal, weights) == Status::non_finite_input);
}

TEST_CASE("fast_math: the readers refuse a NaN coordinate, naming the line") {
  std::istringstream in("version: 1\nn_points: 2\n{\n1 2\nnan 3\n}\n");
  try {
    (void)netsketch::read_pts(in, "face.pts");
    FAIL("a NaN coordinate was accepted");
  } catch (const std::exception& e) {
    CHECK(std::string(e.what()).find("face.pts:5") != std::string::npos);
  }
}
