// Tests for core/head_pose.hpp on the mean face the iBUG 68 layout carries: a known pose
// recovered from the mean face projected by it (an oracle), a displacement in the face's plane
// recovered exactly after the turn, robustness to tracker-sized noise, every refused input with
// its Status, and the layout's checks of its mean face and pose points. The table itself:
// tests/core/mean_face.cpp.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <netsketch/core/head_pose.hpp>
#include <netsketch/core/layout.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <string>

namespace {

using netsketch::HeadPose;
using netsketch::Status;
using Model = Eigen::Matrix<double, 3, Eigen::Dynamic>;

constexpr double degree = 3.14159265358979323846 / 180.0;

// iBUG 68's mean face, in image axes, as the layout gives it.
Model mean_model() {
  const netsketch::Layout layout = netsketch::ibug68();
  Model m(3, layout.point_count);
  for (int j = 0; j < layout.point_count; ++j)
    for (int c = 0; c < 3; ++c) m(c, j) = layout.mean_face[std::size_t(j)][std::size_t(c)];
  return m;
}

Eigen::VectorXd pose_weights() {
  const netsketch::Layout layout = netsketch::ibug68();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(layout.point_count);
  for (int p : layout.pose_points) w(p) = 1;
  return w;
}

// yaw about the image's y axis, pitch about x, roll about the view axis.
HeadPose<double> known_pose(double yaw, double pitch, double roll) {
  HeadPose<double> p;
  p.rotation = (Eigen::AngleAxisd(roll * degree, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch * degree, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(yaw * degree, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  p.scale = 13.5;  // centimetres to pixels
  p.translation = {320, 241};
  return p;
}

Eigen::Matrix2Xd project(const HeadPose<double>& p, const Model& m) {
  Eigen::Matrix2Xd out(2, m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j) out.col(j) = p.project(m.col(j));
  return out;
}

}  // namespace

TEST_CASE("core/head_pose: a turned, nodded, tilted mean face gives back its pose and its frontal points") {
  const Model model = mean_model();
  for (const auto& angles : {std::array<double, 3>{0, 0, 0}, std::array<double, 3>{25, 0, 0},
                             std::array<double, 3>{-35, 12, 6}, std::array<double, 3>{10, -20, -15},
                             std::array<double, 3>{55, 5, 0}}) {
    CAPTURE(angles[0]);
    CAPTURE(angles[1]);
    CAPTURE(angles[2]);
    const HeadPose<double> truth = known_pose(angles[0], angles[1], angles[2]);
    const Eigen::Matrix2Xd frame = project(truth, model);
    HeadPose<double> fitted;
    REQUIRE(netsketch::fit_head_pose(model, frame, pose_weights(), fitted) == Status::ok);
    CHECK((fitted.rotation - truth.rotation).norm() < 1e-9);
    CHECK(std::abs(fitted.scale - truth.scale) < 1e-9);
    CHECK((fitted.translation - truth.translation).norm() < 1e-7);
    CHECK(std::abs(fitted.facing() - std::cos(angles[0] * degree) * std::cos(angles[1] * degree)) < 1e-9);
    Eigen::Matrix2Xd frontal(2, model.cols());
    REQUIRE(netsketch::face_camera(model, frame, fitted, frontal) == Status::ok);
    CHECK((frontal - model.topRows<2>()).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("core/head_pose: the fit recovers a pose from the frontal start up to nearly a profile") {
  // Each step turns by at most 0.3 rad and is taken only when it lowers the cost: without that a
  // turn of 70 degrees overshot into a negative scale, and 80 settled on a wrong pose.
  const Model model = mean_model();
  for (double yaw : {60.0, 66.0, 70.0, 74.0, 80.0, 86.0})
    for (double pitch : {0.0, 20.0}) {
      CAPTURE(yaw);
      CAPTURE(pitch);
      const HeadPose<double> truth = known_pose(yaw, pitch, 0);
      HeadPose<double> fitted;
      REQUIRE(netsketch::fit_head_pose(model, project(truth, model), pose_weights(), fitted) == Status::ok);
      CHECK((fitted.rotation - truth.rotation).norm() < 1e-9);
      CHECK(fitted.residual < 1e-9);
    }
}

TEST_CASE("core/head_pose: an expression in the face's plane is recovered from the front, foreshortening undone") {
  const Model model = mean_model();
  // The mouth opens and widens, one brow rises (no pose point moves).
  Model moved = model;
  for (int j = 48; j <= 67; ++j) moved(0, j) += 0.2 * (model(0, j) - model(0, 51));
  for (int j = 56; j <= 58; ++j) moved(1, j) += 1.1;
  for (int j = 65; j <= 67; ++j) moved(1, j) += 0.9;
  for (int j = 17; j <= 21; ++j) moved(1, j) -= 0.6;
  const HeadPose<double> truth = known_pose(30, -10, 4);
  const Eigen::Matrix2Xd frame = project(truth, moved);
  HeadPose<double> fitted;
  REQUIRE(netsketch::fit_head_pose(model, frame, pose_weights(), fitted) == Status::ok);
  Eigen::Matrix2Xd frontal = frame;  // in place: out may be observed
  REQUIRE(netsketch::face_camera(model, frontal, fitted, frontal) == Status::ok);
  CHECK((frontal - moved.topRows<2>()).cwiseAbs().maxCoeff() < 1e-9);

  // The control: the same frame, undone by the best 2D similarity alone, leaves the turn in.
  netsketch::Similarity<double, 2> back;
  REQUIRE(netsketch::similarity_procrustes(frame, model.topRows<2>().eval(), pose_weights(), back) == Status::ok);
  Eigen::Matrix2Xd flat(2, model.cols());
  REQUIRE(back.apply(frame, flat) == Status::ok);
  const double nose_tip_left = (flat.col(33) - moved.topRows<2>().col(33)).norm();
  MESSAGE("a 30 degree turn, 2D similarity only: nose tip " << nose_tip_left << " cm off");
  CHECK(nose_tip_left > 1.0);
}

TEST_CASE("core/head_pose: tracker-sized noise moves the fitted pose by little") {
  const Model model = mean_model();
  const HeadPose<double> truth = known_pose(-20, 8, 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);  // +-1 px on a face 170 px wide
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix2Xd frame = project(truth, model);
    for (Eigen::Index j = 0; j < frame.cols(); ++j) frame(0, j) += noise(rng), frame(1, j) += noise(rng);
    HeadPose<double> fitted;
    REQUIRE(netsketch::fit_head_pose(model, frame, pose_weights(), fitted) == Status::ok);
    const Eigen::AngleAxisd error(fitted.rotation.transpose() * truth.rotation);
    worst = std::max(worst, error.angle() / degree);
  }
  MESSAGE("largest rotation error over 20 noisy frames: " << worst << " degrees");
  CHECK(worst < 3);
}

TEST_CASE("core/head_pose: refused inputs, outputs unchanged") {
  const Model model = mean_model();
  const Eigen::VectorXd w = pose_weights();
  const Eigen::Matrix2Xd frame = project(known_pose(10, 0, 0), model);
  HeadPose<double> pose;
  pose.scale = 42;
  CHECK(netsketch::fit_head_pose(model, frame.leftCols(67), w, pose) == Status::size_mismatch);
  Eigen::Matrix2Xd bad = frame;
  bad(1, 30) = std::nan("");
  CHECK(netsketch::fit_head_pose(model, bad, w, pose) == Status::non_finite_input);
  Eigen::VectorXd negative = w;
  negative(30) = -1;
  CHECK(netsketch::fit_head_pose(model, frame, negative, pose) == Status::invalid_parameter);
  Eigen::VectorXd three = Eigen::VectorXd::Zero(68);
  three(36) = three(45) = three(30) = 1;
  CHECK(netsketch::fit_head_pose(model, frame, three, pose) == Status::degenerate_input);
  Eigen::Matrix2Xd collapsed = Eigen::Matrix2Xd::Constant(2, 68, 5.0);
  CHECK(netsketch::fit_head_pose(model, collapsed, w, pose) == Status::degenerate_input);
  CHECK(pose.scale == 42);

  // Beyond min_head_facing (about 70 degrees) a frame is refused: its residuals would be
  // magnified more than 3 times.
  const HeadPose<double> profile = known_pose(75, 0, 0);
  Eigen::Matrix2Xd out = Eigen::Matrix2Xd::Constant(2, 68, -1.0);
  CHECK(netsketch::face_camera(model, project(profile, model), profile, out) == Status::degenerate_input);
  CHECK((out.array() == -1.0).all());
  const HeadPose<double> turned = known_pose(65, 0, 0);
  CHECK(netsketch::face_camera(model, project(turned, model), turned, out) == Status::ok);
  CHECK(netsketch::face_camera(model, frame, turned, out.leftCols(60)) == Status::size_mismatch);
}

TEST_CASE("core/layout: a bad mean_face or pose_points is named") {
  netsketch::Layout l = netsketch::ibug68();
  CHECK(netsketch::validate_layout(l) == Status::ok);
  netsketch::Layout short_face = l;
  short_face.mean_face.pop_back();
  CHECK(netsketch_test::message_of([&] { netsketch::check_layout(short_face); }, Status::invalid_parameter) ==
        "layout 'ibug68': mean_face: expected 0 or 68 vertices, got 67");
  netsketch::Layout nan_face = l;
  nan_face.mean_face[12][2] = std::nan("");
  CHECK(netsketch_test::message_of([&] { netsketch::check_layout(nan_face); }, Status::invalid_parameter) ==
        "layout 'ibug68': mean_face: vertex 12 is not finite");
  netsketch::Layout few = l;
  few.pose_points = {36, 45, 30};
  CHECK(netsketch_test::message_of([&] { netsketch::check_layout(few); }, Status::invalid_parameter) ==
        "layout 'ibug68': pose_points: expected at least 4 with a mean_face, got 3");
  netsketch::Layout outside = l;
  outside.pose_points.push_back(68);
  CHECK(netsketch_test::message_of([&] { netsketch::check_layout(outside); }, Status::invalid_parameter) ==
        "layout 'ibug68': pose_points index 68 out of range [0, 68)");
  netsketch::Layout none = l;
  none.mean_face.clear();
  none.pose_points.clear();
  CHECK(netsketch::validate_layout(none) == Status::ok);
}
