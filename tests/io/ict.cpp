// Tests for io/ict.hpp: the real ICT landmark model reads with its 158 rows and its axis
// convention; generation is deterministic, seeded and extends; faces come out in dlib's image
// orientation; every basic expression moves the landmarks the way its recipe says; the jitter
// stays in its range; missing recipe shapes and bad settings are named; malformed model files are
// rejected with the file, the line and what was wrong.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <Eigen/Core>
#include <Eigen/QR>
#include <cmath>
#include <filesystem>
#include <limits>
#include <netsketch/io/ict.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "failing_stream.hpp"
#include "temp_file.hpp"
#include "test_data.hpp"

namespace {

namespace fs = std::filesystem;
using netsketch::ExamplePair;
using netsketch::IctModel;
using netsketch::IctSettings;
using netsketch_test::TempFile;

const IctModel<>& real_model() {
  static const IctModel<> model =
      netsketch::read_ict_model(netsketch_test::require_data("ict/ict_lm68.txt"));
  return model;
}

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

double width(const Eigen::Matrix2Xd& f, int a, int b) { return (f.col(a) - f.col(b)).norm(); }
// Mean image y (down is positive) of some landmarks.
double mean_y(const Eigen::Matrix2Xd& f, std::initializer_list<int> points) {
  double s = 0.0;
  for (int p : points) s += f(1, p);
  return s / double(points.size());
}

}  // namespace

TEST_CASE("io/ict: the real model: neutral, 100 identity modes, 57 expressions") {
  const IctModel<>& m = real_model();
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
  const IctModel<>& m = real_model();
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

TEST_CASE("io/ict: pairs: names, labels, sizes, and dlib's image orientation") {
  const IctModel<>& m = real_model();
  const auto pairs = netsketch::generate_ict_pairs(m, 4, 1);
  REQUIRE(pairs.size() == 4 * 6);
  const char* labels[] = {"happiness", "sadness", "surprise", "fear", "anger", "disgust"};
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const ExamplePair<>& p = pairs[i];
    CAPTURE(p.origin);
    CHECK(p.identity == "ict/00" + std::to_string(i / 6));
    CHECK(p.label == labels[i % 6]);
    CHECK(p.neutral == pairs[i - i % 6].neutral);  // one neutral per identity
    CHECK(p.origin.find("ict:") == 0);
    CHECK(p.origin.find(m.source) != std::string::npos);
    REQUIRE(p.neutral.cols() == 68);
    REQUIRE(p.expression.cols() == 68);
    CHECK(p.neutral.allFinite());
    CHECK(p.expression.allFinite());
    for (const Eigen::Matrix2Xd& f : {p.neutral, p.expression}) {
      CHECK(f(0, 36) < f(0, 45));  // the subject's right eye is image-left, as in dlib
      CHECK(f(0, 0) < f(0, 16));
      CHECK(f(1, 27) < f(1, 30));  // y down: the nose runs down from the bridge
      CHECK(f(1, 30) < f(1, 8));
      CHECK(f.minCoeff() > 0.0);   // inside the 480 x 480 frame
      CHECK(f.maxCoeff() < 480.0);
    }
    // The identities vary in size around the generic face's 120 px.
    CHECK(width(p.neutral, 36, 45) > 90.0);
    CHECK(width(p.neutral, 36, 45) < 150.0);
  }
  // Zero identity weights give the generic neutral face: its eye corners land exactly where the
  // settings put them.
  IctSettings generic;
  generic.identity_scale = 0.0;
  const auto g = netsketch::generate_ict_pairs(m, 1, 5, generic);
  CHECK(g[0].neutral(0, 36) == doctest::Approx(180.0));
  CHECK(g[0].neutral(0, 45) == doctest::Approx(300.0));
  CHECK(g[0].neutral(1, 36) == doctest::Approx(200.0));
  CHECK(g[0].neutral(1, 45) == doctest::Approx(200.0));
  CHECK(netsketch::generate_ict_pairs(m, 0, 1).empty());
  // Names are zero-padded to three digits and grow past 999.
  IctSettings one;
  one.recipes = {{"open", {{"jawOpen", 1.0}}}};
  const auto thousand = netsketch::generate_ict_pairs(m, 1001, 1, one);
  CHECK(thousand[999].identity == "ict/999");
  CHECK(thousand[1000].identity == "ict/1000");
}

TEST_CASE("io/ict: generation is deterministic for a seed, differs for another, and extends") {
  const IctModel<>& m = real_model();
  const auto a = netsketch::generate_ict_pairs(m, 5, 1);
  const auto b = netsketch::generate_ict_pairs(m, 5, 1);
  const auto c = netsketch::generate_ict_pairs(m, 5, 2);
  REQUIRE(a.size() == 30);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].neutral == b[i].neutral);
    CHECK(a[i].expression == b[i].expression);
    CHECK((a[i].neutral - c[i].neutral).cwiseAbs().maxCoeff() > 0.5);
  }
  // Distinct identities within one seed.
  CHECK((a[0].neutral - a[6].neutral).cwiseAbs().maxCoeff() > 0.5);
  // A shorter database is a prefix of a longer one.
  const auto shorter = netsketch::generate_ict_pairs(m, 2, 1);
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    CHECK(shorter[i].neutral == a[i].neutral);
    CHECK(shorter[i].expression == a[i].expression);
  }
  // The identities do not depend on the jitter or the recipes; the expressions do.
  IctSettings exact;
  exact.recipe_jitter = 0.0;
  IctSettings one_recipe;
  one_recipe.recipes = {{"open", {{"jawOpen", 1.0}}}};
  const auto e = netsketch::generate_ict_pairs(m, 5, 1, exact);
  const auto o = netsketch::generate_ict_pairs(m, 5, 1, one_recipe);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(e[i].neutral == a[i].neutral);
    CHECK(o[i / 6].neutral == a[i].neutral);
    CHECK((e[i].expression - a[i].expression).cwiseAbs().maxCoeff() > 1e-3);
  }
  // Our own normal mapping: the 100 weights of 200 identities have mean ~0 and spread ~1.75
  // (read back from the faces through the modes' least squares).
  IctSettings wide;
  wide.recipes = {{"open", {{"jawOpen", 1.0}}}};
  const auto many = netsketch::generate_ict_pairs(m, 200, 9, wide);
  Eigen::MatrixXd modes(2 * 68, 100);
  for (int j = 0; j < 100; ++j) {
    const Eigen::Matrix3Xd& d = m.identity_modes[std::size_t(j)];
    for (int k = 0; k < 68; ++k) {
      modes(2 * k, j) = d(0, k);
      modes(2 * k + 1, j) = -d(1, k);
    }
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(modes);
  const auto generic = netsketch::generate_ict_pairs(m, 1, 9, [&] {
    IctSettings s = wide;
    s.identity_scale = 0.0;
    return s;
  }());
  double sum = 0.0, sum2 = 0.0;
  const double scale = 120.0 / std::hypot(m.neutral(0, 45) - m.neutral(0, 36),
                                          m.neutral(1, 45) - m.neutral(1, 36));
  for (const auto& p : many) {
    const Eigen::Matrix2Xd d = (p.neutral - generic[0].neutral) / scale;
    const Eigen::VectorXd w = qr.solve(Eigen::Map<const Eigen::VectorXd>(d.data(), d.size()));
    sum += w.sum();
    sum2 += w.squaredNorm();
  }
  const double count = 200.0 * 100.0;
  CHECK(std::abs(sum / count) < 0.05);
  CHECK(std::sqrt(sum2 / count) == doctest::Approx(1.75).epsilon(0.05));
}

TEST_CASE("io/ict: each basic expression moves the landmarks the way its recipe says") {
  // Image coordinates, y down. Each check is a property of the recipe's shapes, held by every
  // one of 20 identities with the default jitter.
  const auto pairs = netsketch::generate_ict_pairs(real_model(), 20, 3);
  for (const auto& p : pairs) {
    const Eigen::Matrix2Xd& n = p.neutral;
    const Eigen::Matrix2Xd& e = p.expression;
    CAPTURE(p.identity);
    CAPTURE(p.label);
    const double mouth = width(e, 48, 54) - width(n, 48, 54);
    const double corners = mean_y(e, {48, 54}) - mean_y(n, {48, 54});
    const double brows = mean_y(e, {19, 24}) - mean_y(n, {19, 24});
    const double inner_brows = mean_y(e, {21, 22}) - mean_y(n, {21, 22});
    const double outer_brows = mean_y(e, {17, 26}) - mean_y(n, {17, 26});
    const double brow_gap = (e(0, 22) - e(0, 21)) - (n(0, 22) - n(0, 21));
    const double chin = e(1, 8) - n(1, 8);
    const double lips = (e(1, 66) - e(1, 62)) - (n(1, 66) - n(1, 62));
    const double eyes = (e(1, 41) - e(1, 37)) - (n(1, 41) - n(1, 37));
    const double upper_lip = e(1, 51) - n(1, 51);
    const double nose_wings = mean_y(e, {31, 35}) - mean_y(n, {31, 35});
    if (p.label == "happiness") {  // mouthSmile + cheekSquint
      CHECK(mouth > 10.0);         // the smile widens the mouth
      CHECK(corners < -5.0);       // and lifts its corners
      CHECK(eyes < -1.0);          // the cheeks narrow the eyes
    } else if (p.label == "sadness") {  // browInnerUp + 0.5 browDown + mouthFrown
      CHECK(corners > 2.0);             // the corners drop
      CHECK(inner_brows < -2.0);        // the inner brows rise
      CHECK(inner_brows < outer_brows - 1.0);
    } else if (p.label == "surprise") {  // brows up, eyes wide, 0.6 jawOpen
      CHECK(chin > 10.0);
      CHECK(lips > 10.0);
      CHECK(brows < -5.0);
      CHECK(eyes > 1.0);
    } else if (p.label == "fear") {  // like surprise, with mouthStretch and 0.3 jawOpen
      CHECK(mouth > 5.0);
      CHECK(brows < -5.0);
      CHECK(eyes > 1.0);
      CHECK(chin > 2.0);
    } else if (p.label == "anger") {  // browDown + eyeSquint + mouthPress
      CHECK(brows > 2.0);             // the brows lower
      CHECK(brow_gap < -2.0);         // and draw together
      CHECK(eyes < -1.0);             // the eyes narrow
      CHECK(lips < -1.0);             // the lips press
    } else if (p.label == "disgust") {  // noseSneer + mouthShrugUpper + ...
      CHECK(upper_lip < -8.0);          // the upper lip rises
      CHECK(nose_wings < -4.0);         // with the nose wings
    } else {
      FAIL("unexpected label " << p.label);
    }
  }
  // Surprise opens the jaw further than fear (0.6 against 0.3 jawOpen), identity by identity.
  for (std::size_t i = 0; i < pairs.size(); i += 6)
    CHECK(pairs[i + 2].expression(1, 8) > pairs[i + 3].expression(1, 8));
}

TEST_CASE("io/ict: the jitter scales each recipe weight by a factor in [1 - jitter, 1]") {
  // A one-term recipe makes the expression's displacement weight * factor * the projected delta,
  // so the factor can be read back per identity.
  const IctModel<>& m = real_model();
  IctSettings s;
  s.recipe_jitter = 0.4;
  s.recipes = {{"open", {{"jawOpen", 0.8}}}};
  const auto pairs = netsketch::generate_ict_pairs(m, 300, 4, s);
  const auto& delta = m.expression("jawOpen");
  const double scale = 120.0 / std::hypot(m.neutral(0, 45) - m.neutral(0, 36),
                                          m.neutral(1, 45) - m.neutral(1, 36));
  Eigen::Matrix2Xd projected(2, 68);
  projected.row(0) = scale * delta.row(0);
  projected.row(1) = -scale * delta.row(1);
  double lo = 1.0, hi = 0.0;
  for (const auto& p : pairs) {
    const Eigen::Matrix2Xd shown = p.expression - p.neutral;
    const double weight = (shown.array() * projected.array()).sum() / projected.squaredNorm();
    const double factor = weight / 0.8;
    CHECK((shown - weight * projected).cwiseAbs().maxCoeff() < 1e-9);  // exactly that direction
    lo = std::min(lo, factor);
    hi = std::max(hi, factor);
  }
  CHECK(lo >= 0.6 - 1e-9);
  CHECK(hi <= 1.0 + 1e-9);
  CHECK(lo < 0.62);  // and the whole range is used
  CHECK(hi > 0.98);
  // Without jitter the weight is exact; a weight of 1 stays 1 (the clamp to [0, 1]).
  s.recipe_jitter = 0.0;
  s.recipes = {{"open", {{"jawOpen", 1.0}}}};
  const auto exact = netsketch::generate_ict_pairs(m, 3, 4, s);
  for (const auto& p : exact)
    CHECK((p.expression - p.neutral - projected).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("io/ict: float output, and a model the settings or recipes cannot use") {
  const IctModel<>& m = real_model();
  const auto d = netsketch::generate_ict_pairs(m, 2, 7);
  const auto f = netsketch::generate_ict_pairs<float>(m, 2, 7);
  REQUIRE(f.size() == d.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    CHECK((f[i].expression.cast<double>() - d[i].expression).cwiseAbs().maxCoeff() < 1e-3);

  SUBCASE("a recipe shape the model lacks is named") {
    IctModel<> lacking = m;
    lacking.expressions.erase("browDown_R");
    const std::string half = "ict recipe 'sadness': the ict model " + m.source +
                             " has no shape 'browDown_R' (the other half of 'browDown')";
    CHECK_THROWS_WITH_AS(netsketch::generate_ict_pairs(lacking, 1, 1), half.c_str(),
                         netsketch::invalid_argument);
    lacking = m;
    lacking.expressions.erase("jawOpen");
    const std::string whole = "ict recipe 'surprise': the ict model " + m.source +
                              " has no shape 'jawOpen' (nor its halves 'jawOpen_L', 'jawOpen_R')";
    CHECK_THROWS_WITH_AS(netsketch::generate_ict_pairs(lacking, 1, 1), whole.c_str(),
                         netsketch::invalid_argument);
  }
  SUBCASE("settings out of their domain") {
    const auto message = [&](int identities, const IctSettings& s) {
      return netsketch_test::message_of(
          [&] { (void)netsketch::generate_ict_pairs(m, identities, 1, s); },
          netsketch::Status::invalid_parameter);
    };
    IctSettings s;
    CHECK(message(-1, s) == "identities: expected a non-negative number, got -1");
    CHECK(message(netsketch::ict_max_identities + 1, s) ==
          "identities: expected at most 100000 (ict_max_identities), got 100001");
    s.identity_scale = -1.0;
    CHECK(message(1, s).find("identity_scale: expected a finite number >= 0") == 0);
    s = {};
    s.recipe_jitter = 1.5;
    CHECK(message(1, s).find("recipe_jitter: expected a number in [0, 1]") == 0);
    s.recipe_jitter = std::nan("");
    CHECK(message(1, s).find("recipe_jitter: expected a number in [0, 1]") == 0);
    s = {};
    s.eye_distance = 0.0;
    CHECK(message(1, s).find("eye_distance: expected a finite number > 0") == 0);
    s = {};
    s.eye_center_y = std::numeric_limits<double>::infinity();
    CHECK(message(1, s) == "eye_center: expected finite coordinates");
    s = {};
    s.recipes = {{"open", {{"jawOpen", 2.0}}}};
    CHECK(message(1, s).find("ict recipe 'open', term 'jawOpen': expected a weight in [0, 1]") ==
          0);
    s.recipes = {{"open", {}}};
    CHECK(message(1, s) == "ict recipe 'open': expected at least one term, got none");
    s.recipes = {{"open", {{"jawOpen", 1.0}}}, {"open", {{"jawOpen", 0.5}}}};
    CHECK(message(1, s) == "ict recipe 'open': the label appears twice in the recipes");
    s.recipes = {{"", {{"jawOpen", 1.0}}}};
    CHECK(message(1, s) == "ict recipe: expected a label, got an empty one");
  }
  SUBCASE("a model that cannot be projected") {
    IctModel<> flat = m;
    flat.neutral.col(45) = flat.neutral.col(36);
    CHECK_THROWS_WITH_AS(netsketch::generate_ict_pairs(flat, 1, 1),
                         doctest::Contains("outer eye corners 36 and 45 coincide"),
                         netsketch::invalid_argument);
    IctModel<> short_mode = m;
    short_mode.identity_modes[3].resize(3, 67);
    CHECK_THROWS_WITH_AS(netsketch::generate_ict_pairs(short_mode, 1, 1),
                         doctest::Contains(": identity mode 3: expected 68 landmarks, got 67"),
                         netsketch::invalid_argument);
    // Finite in double, beyond float's range in pixels.
    IctSettings huge;
    huge.eye_distance = 1e300;
    CHECK_THROWS_WITH_AS(netsketch::generate_ict_pairs<float>(m, 1, 1, huge),
                         doctest::Contains("in pixels, outside [-1e+06, 1e+06] px"),
                         netsketch::invalid_argument);
  }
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

TEST_CASE("io/ict: generated faces beyond max_coordinate pixels are refused, not returned") {
  // The model is in model units, so the reader takes large values; the pixel limit applies where
  // they become pixels. 1e7 px between the eyes: finite everywhere, absurd as a face.
  const IctModel<>& m = real_model();
  IctSettings far;
  far.eye_distance = 1e7;
  const std::string message = netsketch_test::message_of(
      [&] { (void)netsketch::generate_ict_pairs(m, 1, 1, far); }, netsketch::Status::overflow);
  CHECK(message.find("ict/000 neutral: landmark ") != std::string::npos);
  CHECK(message.find("in pixels, outside [-1e+06, 1e+06] px (netsketch::max_coordinate)") !=
        std::string::npos);
  // The default settings stay far inside the limit.
  for (const auto& p : netsketch::generate_ict_pairs(m, 3, 7))
    CHECK(p.expression.cwiseAbs().maxCoeff() < 1000.0);
}
