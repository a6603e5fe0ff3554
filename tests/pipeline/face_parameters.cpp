// Tests for pipeline/face_parameters.hpp: zero at the neutral, invariant to where the face sits
// in the image (a roll only turns ParamAngleZ), each parameter moved by the motion it names and
// no other, on synthetic motions of a real face; the London smiles read as smiles; refusals.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <netsketch/pipeline/face_parameters.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "test_data.hpp"

namespace {

double iod_of(const Eigen::Matrix2Xd& f) { return (f.col(45) - f.col(36)).norm(); }

// The face's own axes (its eye line, and the normal to it pointing down the face): the synthetic
// motions below move points along them, as a face moves in its own frame.
Eigen::Vector2d across_of(const Eigen::Matrix2Xd& f) { return (f.col(45) - f.col(36)).normalized(); }
Eigen::Vector2d down_of(const Eigen::Matrix2Xd& f) {
  const Eigen::Vector2d a = across_of(f);
  return {-a.y(), a.x()};
}

// Every parameter but the listed ones at its neutral value.
void check_others_at_rest(const netsketch::FaceParameters& p, std::initializer_list<float netsketch::FaceParameters::*> moved) {
  using P = netsketch::FaceParameters;
  const P rest;
  for (float P::*m : {&P::angle_x, &P::angle_y, &P::angle_z, &P::eye_l_open, &P::eye_r_open, &P::brow_l_y,
                      &P::brow_r_y, &P::mouth_open_y, &P::mouth_form, &P::jaw_open, &P::mouth_smile_left,
                      &P::mouth_smile_right, &P::brow_inner_up, &P::brow_down_left, &P::brow_down_right,
                      &P::eye_blink_left, &P::eye_blink_right}) {
    if (std::find(moved.begin(), moved.end(), m) != moved.end()) continue;
    CHECK(p.*m == doctest::Approx(rest.*m).scale(1).epsilon(1e-6));  // absolute: 1e-6
  }
}

}  // namespace

TEST_CASE("face_parameters: the neutral at rest, wherever and however large it sits") {
  const Eigen::Matrix2Xd neutral = netsketch_test::london("neutral", "001");
  const netsketch::FaceParameterizer params(neutral);
  netsketch::FaceParameters p;
  REQUIRE(params.measure(neutral, p) == netsketch::Status::ok);
  check_others_at_rest(p, {});
  // Scaled and moved: the same parameters (everything is over the IOD, from the eye corners).
  REQUIRE(params.measure(((2.5 * neutral).colwise() + Eigen::Vector2d(-300, 40)).eval(), p) == netsketch::Status::ok);
  check_others_at_rest(p, {});
  // Rolled by 12 degrees clockwise in the image (y down): ParamAngleZ only.
  const double a = 12 * 3.14159265358979323846 / 180;
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  REQUIRE(params.measure((r * neutral).eval(), p) == netsketch::Status::ok);
  CHECK(p.angle_z == doctest::Approx(12).epsilon(1e-5));
  check_others_at_rest(p, {&netsketch::FaceParameters::angle_z});
}

TEST_CASE("face_parameters: each motion moves its own parameters") {
  const Eigen::Matrix2Xd neutral = netsketch_test::london("neutral", "001");
  const double iod = iod_of(neutral);
  const Eigen::Vector2d down = down_of(neutral), across = across_of(neutral);
  const netsketch::FaceParameterizer params(neutral);
  using P = netsketch::FaceParameters;
  P p;
  {  // The lower lip and jaw down by a tenth of the IOD: half of the full mouth opening (0.2).
    Eigen::Matrix2Xd f = neutral;
    for (int i : {5, 6, 7, 8, 9, 10, 11, 55, 56, 57, 58, 59, 65, 66, 67}) f.col(i) += 0.1 * iod * down;
    REQUIRE(params.measure(f, p) == netsketch::Status::ok);
    // The gap |p62 - p66| grows by about 0.1 IOD (exactly so when the lips sit on the down axis).
    const double grown = ((f.col(62) - f.col(66)).norm() - (neutral.col(62) - neutral.col(66)).norm()) / iod;
    CHECK(grown == doctest::Approx(0.1).epsilon(1e-3));
    CHECK(p.mouth_open_y == doctest::Approx(grown / 0.2).epsilon(1e-6));
    CHECK(p.jaw_open == p.mouth_open_y);
    // An open jaw is not a smile: the corners are measured from the nose's base, not the lips.
    check_others_at_rest(p, {&P::mouth_open_y, &P::jaw_open});
  }
  {  // The right eye's upper lid down onto the lower one: closed.
    Eigen::Matrix2Xd f = neutral;
    f.col(37) = f.col(41), f.col(38) = f.col(40);
    REQUIRE(params.measure(f, p) == netsketch::Status::ok);
    CHECK(p.eye_r_open == 0);
    CHECK(p.eye_blink_right == 1);
    // A blink is not a raised brow: the brows are measured from the eye corners, not the lids.
    check_others_at_rest(p, {&P::eye_r_open, &P::eye_blink_right});
  }
  {  // The left brow up by 0.04 IOD: half raised; lowered as much: half down.
    Eigen::Matrix2Xd f = neutral;
    for (int i = 22; i <= 26; ++i) f.col(i) -= 0.04 * iod * down;
    REQUIRE(params.measure(f, p) == netsketch::Status::ok);
    CHECK(p.brow_l_y == doctest::Approx(0.5).epsilon(1e-6));
    CHECK(p.brow_inner_up == doctest::Approx(0.25).epsilon(1e-6));  // one inner end of the two
    check_others_at_rest(p, {&P::brow_l_y, &P::brow_inner_up});
    for (int i = 22; i <= 26; ++i) f.col(i) += 0.08 * iod * down;
    REQUIRE(params.measure(f, p) == netsketch::Status::ok);
    CHECK(p.brow_l_y == doctest::Approx(-0.5).epsilon(1e-6));
    CHECK(p.brow_down_left == doctest::Approx(0.5).epsilon(1e-6));
  }
  {  // Both mouth corners up by 0.04 IOD: a half smile.
    Eigen::Matrix2Xd f = neutral;
    f.col(48) -= 0.04 * iod * down, f.col(54) -= 0.04 * iod * down;
    REQUIRE(params.measure(f, p) == netsketch::Status::ok);
    CHECK(p.mouth_smile_left == doctest::Approx(0.5).epsilon(1e-6));
    CHECK(p.mouth_smile_right == doctest::Approx(0.5).epsilon(1e-6));
    CHECK(p.mouth_form == doctest::Approx(0.5).epsilon(1e-6));
    check_others_at_rest(p, {&P::mouth_smile_left, &P::mouth_smile_right, &P::mouth_form});
  }
  {  // The nose tip a fifth of the IOD across: a turn of asin(0.2 / 0.4) = 30 degrees.
    Eigen::Matrix2Xd f = neutral;
    f.col(30) += 0.2 * iod * across;
    REQUIRE(params.measure(f, p) == netsketch::Status::ok);
    CHECK(p.angle_x == doctest::Approx(30).epsilon(1e-4));
    check_others_at_rest(p, {&P::angle_x});
  }
}

TEST_CASE("face_parameters: the London smiles read as smiles, their brows at rest") {
  // Each identity's smiling photo against its own neutral one: the smile parameters up for
  // nearly all (measured: corner lifts of median 0.043 IOD, docs/design.md), the brows near 0.
  int smiling = 0, count = 0;
  double smile = 0, brows = 0;
  for (const auto& entry : std::filesystem::directory_iterator(netsketch_test::require_data("london/neutral"))) {
    const std::string id = entry.path().stem().string();
    const netsketch::FaceParameterizer params(netsketch_test::london("neutral", id));
    netsketch::FaceParameters p;
    REQUIRE(params.measure(netsketch_test::london("smiling", id), p) == netsketch::Status::ok);
    smiling += p.mouth_form > 0;
    smile += (p.mouth_smile_left + p.mouth_smile_right) / 2;
    brows += (std::abs(p.brow_l_y) + std::abs(p.brow_r_y)) / 2;
    ++count;
  }
  REQUIRE(count == 82);
  CHECK(smiling >= 70);           // 85%
  CHECK(smile / count > 0.3);      // a neutral face would give 0
  CHECK(brows / count < smile / count / 2);
}

TEST_CASE("face_parameters: refusals") {
  const Eigen::Matrix2Xd neutral = netsketch_test::london("neutral", "001");
  const netsketch::FaceParameterizer params(neutral);
  netsketch::FaceParameters p;
  p.angle_x = 7;
  CHECK(params.measure(Eigen::Matrix2Xd(2, 67), p) == netsketch::Status::size_mismatch);
  Eigen::Matrix2Xd nan = neutral;
  nan(1, 50) = std::numeric_limits<double>::quiet_NaN();
  CHECK(params.measure(nan, p) == netsketch::Status::non_finite_input);
  Eigen::Matrix2Xd same = neutral;
  same.col(45) = same.col(36);
  CHECK(params.measure(same, p) == netsketch::Status::degenerate_input);
  CHECK(p.angle_x == 7);  // untouched
  const std::string closed = netsketch_test::message_of(
      [&] {
        Eigen::Matrix2Xd f = neutral;
        f.col(43) = f.col(47), f.col(44) = f.col(46);
        netsketch::FaceParameterizer bad(f);
      },
      netsketch::Status::degenerate_input);
  CHECK(closed.find("FaceParameterizer: neutral: expected open eyes") == 0);
  netsketch::FaceParameterScales zero;
  zero.mouth_open = 0;
  CHECK(netsketch_test::message_of([&] { netsketch::FaceParameterizer bad(neutral, zero); },
                                   netsketch::Status::invalid_parameter)
            .find("scales") != std::string::npos);
}
