// Tests for io/ict_pairs.hpp: generation from the real ICT model is deterministic, seeded and
// extends; faces come out in dlib's image orientation; every basic expression moves the
// landmarks the way its recipe says; the jitter stays in its range; missing recipe shapes and
// bad settings are named; faces beyond netsketch::max_coordinate pixels are refused.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <Eigen/Core>
#include <Eigen/QR>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <netsketch/io/ict_pairs.hpp>
#include <string>
#include <vector>

#include "io/ict_model.hpp"
#include "test_data.hpp"

namespace {

using netsketch::ExamplePair;
using netsketch::IctModel;
using netsketch::IctSettings;

double distance_between(const Eigen::Matrix2Xd& f, int a, int b) { return (f.col(a) - f.col(b)).norm(); }
// Mean image y (down is positive) of some landmarks.
double pairs_mean_y(const Eigen::Matrix2Xd& f, std::initializer_list<int> points) {
  double s = 0.0;
  for (int p : points) s += f(1, p);
  return s / double(points.size());
}

}  // namespace

TEST_CASE("io/ict_pairs: pairs: names, labels, sizes, and dlib's image orientation") {
  const IctModel<>& m = netsketch_test::shipped_ict_model();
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
    CHECK(distance_between(p.neutral, 36, 45) > 90.0);
    CHECK(distance_between(p.neutral, 36, 45) < 150.0);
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

TEST_CASE("io/ict_pairs: generation is deterministic for a seed, differs for another, and extends") {
  const IctModel<>& m = netsketch_test::shipped_ict_model();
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

TEST_CASE("io/ict_pairs: each basic expression moves the landmarks the way its recipe says") {
  // Image coordinates, y down. Each check is a property of the recipe's shapes, held by every
  // one of 20 identities with the default jitter.
  const auto pairs = netsketch::generate_ict_pairs(netsketch_test::shipped_ict_model(), 20, 3);
  for (const auto& p : pairs) {
    const Eigen::Matrix2Xd& n = p.neutral;
    const Eigen::Matrix2Xd& e = p.expression;
    CAPTURE(p.identity);
    CAPTURE(p.label);
    const double mouth = distance_between(e, 48, 54) - distance_between(n, 48, 54);
    const double corners = pairs_mean_y(e, {48, 54}) - pairs_mean_y(n, {48, 54});
    const double brows = pairs_mean_y(e, {19, 24}) - pairs_mean_y(n, {19, 24});
    const double inner_brows = pairs_mean_y(e, {21, 22}) - pairs_mean_y(n, {21, 22});
    const double outer_brows = pairs_mean_y(e, {17, 26}) - pairs_mean_y(n, {17, 26});
    const double brow_gap = (e(0, 22) - e(0, 21)) - (n(0, 22) - n(0, 21));
    const double chin = e(1, 8) - n(1, 8);
    const double lips = (e(1, 66) - e(1, 62)) - (n(1, 66) - n(1, 62));
    const double eyes = (e(1, 41) - e(1, 37)) - (n(1, 41) - n(1, 37));
    const double upper_lip = e(1, 51) - n(1, 51);
    const double nose_wings = pairs_mean_y(e, {31, 35}) - pairs_mean_y(n, {31, 35});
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

TEST_CASE("io/ict_pairs: the jitter scales each recipe weight by a factor in [1 - jitter, 1]") {
  // A one-term recipe makes the expression's displacement weight * factor * the projected delta,
  // so the factor can be read back per identity.
  const IctModel<>& m = netsketch_test::shipped_ict_model();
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

TEST_CASE("io/ict_pairs: float output, and a model the settings or recipes cannot use") {
  const IctModel<>& m = netsketch_test::shipped_ict_model();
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

TEST_CASE("io/ict_pairs: generated faces beyond max_coordinate pixels are refused, not returned") {
  // The model is in model units, so the reader takes large values; the pixel limit applies where
  // they become pixels. 1e7 px between the eyes: finite everywhere, absurd as a face.
  const IctModel<>& m = netsketch_test::shipped_ict_model();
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
