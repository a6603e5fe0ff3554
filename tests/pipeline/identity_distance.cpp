// Tests for pipeline/identity_distance.hpp: the identity points are the layout's contour, nose
// and eye corners (iBUG 68: 0-16, 27-35, 36, 39, 42, 45) and a layout without them is named; the
// distance is 0 for the reference moved by any similarity and for any expression of the points
// it leaves out, scale free, grows with a change of the face's own shape, and is NaN for input
// it cannot measure.
#include "test_data.hpp"
#include "test_errors.hpp"

#include <netsketch/pipeline/identity_distance.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {
using IdFace = Eigen::Matrix2Xd;

// `f` moved by a similarity (rotation, scale, then shift).
IdFace similar_copy(const IdFace& f, double angle, double scale, double dx, double dy) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return ((scale * r) * f).colwise() + Eigen::Vector2d(dx, dy);
}
}  // namespace

TEST_CASE("pipeline/identity_distance: the layout's contour, nose and eye corners") {
  std::vector<int> want;
  for (int p = 0; p <= 16; ++p) want.push_back(p);
  for (int p = 27; p <= 35; ++p) want.push_back(p);
  for (int p : {36, 39, 42, 45}) want.push_back(p);
  CHECK(netsketch::identity_points() == want);
  netsketch::Layout no_nose = netsketch::ibug68();
  no_nose.components.erase(no_nose.components.begin() + 4);  // "nose"
  CHECK(netsketch_test::message_of([&] { (void)netsketch::identity_points(no_nose); }, netsketch::Status::invalid_parameter)
            .find("the layout 'ibug68' has no component 'nose'") != std::string::npos);
  netsketch::Layout no_eye = netsketch::ibug68();
  for (auto& curve : no_eye.curves)
    if (curve.name == "left_eye") curve.name = "other_eye";
  CHECK(netsketch_test::message_of([&] { (void)netsketch::identity_points(no_eye); }, netsketch::Status::invalid_parameter)
            .find("the layout 'ibug68' has no curve 'left_eye'") != std::string::npos);
}

TEST_CASE("pipeline/identity_distance: 0 under a similarity and an expression, scale free, grows with the shape") {
  const std::vector<int> points = netsketch::identity_points();
  const IdFace reference = netsketch_test::london("neutral", "001");
  const IdFace smile = netsketch_test::london("smiling", "001");
  CHECK(netsketch::identity_distance(reference, reference, points) < 1e-12);  // up to rounding
  CHECK(netsketch::identity_distance(similar_copy(reference, 0.4, 1.7, -30, 55), reference, points) < 1e-12);
  // The mouth and brows are not identity points: an expression there moves nothing.
  IdFace expression = reference;
  expression.middleCols(48, 20) = smile.middleCols(48, 20);
  expression.middleCols(17, 10).row(1).array() -= 9.0;  // brows raised
  CHECK(netsketch::identity_distance(similar_copy(expression, -0.2, 0.6, 4, 8), reference, points) < 1e-12);
  // Another person's face is far; the same face scaled by any factor gives the same distance.
  const IdFace other = netsketch_test::london("neutral", "002");
  const double d = netsketch::identity_distance(other, reference, points);
  CHECK(d > 0.01);
  CHECK(netsketch::identity_distance(similar_copy(other, 0.1, 3.0, 0, 0), reference, points) == doctest::Approx(d).epsilon(1e-12));
  // A wider jaw is further than half as wide a change.
  IdFace jaw = reference, half = reference;
  for (int p = 0; p <= 16; ++p) {
    const double out = (p < 8 ? -1 : p > 8 ? 1 : 0);
    jaw(0, p) += 12 * out, half(0, p) += 6 * out;
  }
  CHECK(netsketch::identity_distance(jaw, reference, points) > netsketch::identity_distance(half, reference, points));
  CHECK(netsketch::identity_distance(half, reference, points) > 0);
}

TEST_CASE("pipeline/identity_distance: NaN for what it cannot measure") {
  const std::vector<int> points = netsketch::identity_points();
  const IdFace reference = netsketch_test::london("neutral", "001");
  CHECK(std::isnan(netsketch::identity_distance(reference.leftCols(60), reference, points)));
  CHECK(std::isnan(netsketch::identity_distance(reference, reference, std::vector<int>{})));
  CHECK(std::isnan(netsketch::identity_distance(reference, reference, std::vector<int>{0, 68})));
  IdFace nan = reference;
  nan(0, 3) = std::nan("");
  CHECK(std::isnan(netsketch::identity_distance(nan, reference, points)));
  const IdFace collapsed = IdFace::Zero(2, 68);  // no similarity maps it onto the reference
  CHECK(std::isnan(netsketch::identity_distance(collapsed, reference, points)));
}
