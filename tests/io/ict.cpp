// Tests for io/ict.hpp: the real ICT landmark model reads with its 158 rows and its axis
// convention; malformed model files are rejected with the file, the line and what was wrong.
// The pairs generated from it: tests/io/ict_pairs.cpp.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <limits>
#include <netsketch/io/ict.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "failing_stream.hpp"
#include "temp_file.hpp"
#include "io/ict_model.hpp"
#include "test_data.hpp"

namespace {

namespace fs = std::filesystem;
using netsketch::IctModel;
using netsketch_test::TempFile;

// A row of a synthetic model: `values` numbers k * 0.5 + offset.
std::string row(const std::string& name, double offset = 0.0, int values = 204) {
  std::string s = name;
  for (int k = 0; k < values; ++k) s += " " + std::to_string(k * 0.5 + offset);
  return s + "\n";
}

void ict_expect_error(const std::string& content, long line, const std::string& fragment) {
  const TempFile f("bad_ict.txt", content);
  netsketch_test::expect_parse_error(
      f.path().string(), [&] { (void)netsketch::read_ict_model(f.path()); }, line, fragment,
      content.substr(0, 300));
}

}  // namespace

TEST_CASE("io/ict: the real model: neutral, 100 identity modes, 57 expressions") {
  const IctModel<>& m = netsketch_test::shipped_ict_model();
  CHECK(m.neutral.rows() == 3);
  CHECK(m.neutral.cols() == 68);
  REQUIRE(m.identity_modes.size() == 100);  // 1 + 100 + 57 = the file's 158 rows
  CHECK(m.expressions.size() == 57);
  for (const auto& mode : m.identity_modes) {
    CHECK(mode.cols() == 68);
    CHECK(mode.norm() > 0.0);
  }
  // Known values from the file: generic_neutral_mesh (line 29) starts -7.36302 3.67627 3.65671
  // and has point 36 at (-4.45898, 3.4321, 8.60292); identity000 starts -7.11667; jawOpen -7.38389.
  CHECK(m.neutral(0, 0) == -7.36302);
  CHECK(m.neutral(2, 0) == 3.65671);
  CHECK(m.neutral(0, 36) == -4.45898);
  CHECK(m.neutral(1, 36) == 3.4321);
  CHECK(m.neutral(2, 67) == 11.0401);
  CHECK(m.identity_modes[0](0, 0) == doctest::Approx(-7.11667 - -7.36302).epsilon(1e-12));
  CHECK(m.expression("jawOpen")(0, 0) == doctest::Approx(-7.38389 - -7.36302).epsilon(1e-12));
  // Every shape the six recipes name, by itself or as its two halves.
  for (const char* s : {"mouthSmile_L", "mouthSmile_R", "cheekSquint_L", "cheekSquint_R",
                        "browInnerUp_L", "browInnerUp_R", "browDown_L", "browDown_R",
                        "mouthFrown_L", "mouthFrown_R", "browOuterUp_L", "browOuterUp_R",
                        "eyeWide_L", "eyeWide_R", "jawOpen", "mouthStretch_L", "mouthStretch_R",
                        "eyeSquint_L", "eyeSquint_R", "mouthPress_L", "mouthPress_R",
                        "noseSneer_L", "noseSneer_R", "mouthShrugUpper", "mouthLowerDown_L",
                        "mouthLowerDown_R"})
    CHECK_MESSAGE(m.has_expression(s), s);
  CHECK(!m.has_expression("browDown"));  // halves only
  CHECK_THROWS_WITH_AS(m.expression("browDown"),
                       doctest::Contains("no expression shape 'browDown'"),
                       netsketch::invalid_argument);
  // Float reads the same numbers, rounded once.
  const auto mf =
      netsketch::read_ict_model<float>(netsketch_test::require_data("ict/ict_lm68.txt"));
  CHECK(mf.neutral == m.neutral.cast<float>());
}

TEST_CASE("io/ict: the model's axes: y up, the subject's right at -x, _L is the subject's left") {
  // What the projection relies on, checked on the file rather than assumed.
  const IctModel<>& m = netsketch_test::shipped_ict_model();
  const auto& n = m.neutral;
  CHECK(n(0, 36) < 0.0);  // the subject's right outer eye corner
  CHECK(n(0, 45) > 0.0);
  CHECK(n(0, 0) < n(0, 16));  // jaw from the subject's right to left
  CHECK(n(1, 8) < n(1, 30));  // chin below the nose tip: y up
  CHECK(n(1, 30) < n(1, 27));
  CHECK(n(2, 30) > n(2, 36));  // the nose tip is nearest the viewer: the face looks along +z
  // ARKit's _L is the subject's left: mouthSmile_L moves the left corner (54) out and up.
  const auto& smile_l = m.expression("mouthSmile_L");
  CHECK(smile_l.col(54).norm() > 5.0 * smile_l.col(48).norm());
  CHECK(smile_l(0, 54) > 0.0);
  CHECK(smile_l(1, 54) > 0.0);
  // The model is symmetric: the halves mirror each other in x.
  const auto& smile_r = m.expression("mouthSmile_R");
  CHECK(smile_r(0, 48) == doctest::Approx(-smile_l(0, 54)));
  CHECK(smile_r(1, 48) == doctest::Approx(smile_l(1, 54)));
}

TEST_CASE("io/ict: a small model in any row order, blank lines skipped") {
  const std::string text = "\n" + row("jawOpen", 3.0) + row("identity001", 2.0) + "  \n" +
                           row("generic_neutral_mesh") + row("identity000", 1.0);
  std::istringstream in(text);
  const IctModel<> m = netsketch::read_ict_model(in, "small");
  CHECK(m.source == "small");
  REQUIRE(m.identity_modes.size() == 2);
  CHECK((m.identity_modes[0].array() == 1.0).all());  // sorted by index, not by file order
  CHECK((m.identity_modes[1].array() == 2.0).all());
  REQUIRE(m.expressions.size() == 1);
  CHECK((m.expression("jawOpen").array() == 3.0).all());
  CHECK(m.neutral(0, 1) == 1.5);  // x1 is value 3: 3 * 0.5
  CHECK(m.neutral(2, 67) == 101.5);
}

TEST_CASE("io/ict: malformed model files name the file, the line and the problem") {
  const std::string neutral = row("generic_neutral_mesh");
  const std::string id0 = row("identity000", 1.0);
  SUBCASE("a row with the wrong number of values") {
    ict_expect_error(neutral + id0 + row("jawOpen", 0.0, 203), 3,
                     "row 'jawOpen': expected 204 values (68 landmarks x, y, z) after the name, "
                     "found 203");
    ict_expect_error(neutral + row("identity000", 0.0, 205), 2,
                     "row 'identity000': expected 204 values (68 landmarks x, y, z) after the name, "
                     "found 205");
    ict_expect_error("jawOpen\n", 1, "row 'jawOpen': expected 204 values");
  }
  SUBCASE("a bad name") {
    ict_expect_error(neutral + row("1.5"), 2, "expected a shape name (letters, digits, '_') at the "
                                          "start of the row, found '1.5'");
    ict_expect_error(row("jaw-open"), 1, "found 'jaw-open'");
    ict_expect_error(neutral + row("identityX"), 2,
                     "row 'identityX': expected an identity mode name 'identity<number>'");
    ict_expect_error(neutral + row("identity99999999999"), 2,
                     "row 'identity99999999999': identity index out of range");
  }
  SUBCASE("a bad value") {
    std::string r = row("jawOpen");
    r.replace(r.find(" 2.000000 "), 10, " abc ");  // value 4: y1
    ict_expect_error(neutral + id0 + r, 3, "row 'jawOpen': y1: expected a number, found 'abc'");
    r = row("jawOpen");
    r.replace(r.find(" 4.000000 "), 10, " nan ");  // value 8: z2
    ict_expect_error(neutral + id0 + r, 3, "row 'jawOpen': z2 is not finite ('nan')");
  }
  SUBCASE("duplicates") {
    ict_expect_error(neutral + id0 + row("jawOpen") + "\n" + row("jawOpen"), 5,
                     "row 'jawOpen': duplicate name (first on line 3)");
    ict_expect_error(neutral + id0 + neutral, 3, "row 'generic_neutral_mesh': duplicate name (first "
                                             "on line 1)");
    ict_expect_error(neutral + id0 + row("identity0"), 3,
                     "row 'identity0': identity mode 0 again (first 'identity000' on line 2)");
  }
  SUBCASE("missing rows (a whole-file problem: line 0)") {
    ict_expect_error(id0 + row("jawOpen"), 0,
                     "no 'generic_neutral_mesh' row (the neutral face) in the model");
    ict_expect_error(neutral + row("jawOpen"), 0, "no identity rows ('identity000', ...) in the model");
    ict_expect_error("", 0, "no 'generic_neutral_mesh' row");
    ict_expect_error(neutral + id0 + row("identity002") + row("identity003"), 0,
                     "identity modes: index 1 is missing (3 identity rows must be numbered 0 to 2 "
                     "without gaps)");
    ict_expect_error(neutral + row("identity001"), 0, "identity modes: index 0 is missing");
  }
  SUBCASE("a difference from the neutral that overflows") {
    std::string n = "generic_neutral_mesh", r = "identity000";
    for (int k = 0; k < 204; ++k) {
      n += " 1.7e308";
      r += " -1.7e308";
    }
    ict_expect_error(n + "\n" + r + "\n", 2,
                     "row 'identity000': its difference from generic_neutral_mesh (line 1) is not "
                     "finite: the values are too large");
  }
}

TEST_CASE("io/ict: a file that cannot be opened, and the stream form's name") {
  const fs::path missing = fs::temp_directory_path() / "netsketch_test_no_such_model.txt";
  CHECK_THROWS_WITH_AS(netsketch::read_ict_model(missing),
                       (missing.string() + ":0: cannot open the file for reading").c_str(),
                       netsketch::parse_error);
  std::istringstream in("generic_neutral_mesh 1 2 3\n");
  CHECK_THROWS_WITH_AS(netsketch::read_ict_model(in, "models/ict.txt"),
                       "models/ict.txt:1: row 'generic_neutral_mesh': expected 204 values (68 "
                       "landmarks x, y, z) after the name, found 3",
                       netsketch::parse_error);
}

// --- what a reader must never do silently -------------------------------------------------------

TEST_CASE("io/ict: a read error is reported as one, never taken for the end of the file") {
  // A whole model, then the failure: the rows after it were never seen.
  const std::string text = row("generic_neutral_mesh") + row("identity000", 1.0);
  netsketch_test::FailingBuf buf(text);
  std::istream in(&buf);
  netsketch_test::expect_parse_error(
      "disk/ict.txt", [&] { (void)netsketch::read_ict_model(in, "disk/ict.txt"); }, 3,
      "read failed after line 2 (an I/O error)", "two rows, then a read error");
}

TEST_CASE("io/ict: a line longer than max_line_length, and a directory, are refused") {
  ict_expect_error(row("generic_neutral_mesh") + "identity000" + std::string(1048577, ' ') + "1\n", 2,
                   "expected a line of at most 1048576 bytes (netsketch::max_line_length)");
  const fs::path dir = fs::temp_directory_path() / ("netsketch_test_" + netsketch_test::run_tag() +
                                                    "_dir_ict");
  fs::create_directories(dir);
  netsketch_test::expect_parse_error(
      dir.string(), [&] { (void)netsketch::read_ict_model(dir); }, 0,
      "is a directory, expected a file", "a directory");
  fs::remove(dir);
}

