/// @file
/// HeadPose: a head's 3D pose fitted to its tracked 2D points through a face model's depth (a
/// scaled orthographic camera), and a frame turned back to face the camera.
///
/// A 2D tracker sees a head turned out of the image plane (a shake, a nod) as motion: the nose
/// slides over the cheeks, one side of the contour narrows. A 2D similarity cannot take that out,
/// so it reaches the transfer as expression. With depth from a mean face (Layout::mean_face) a
/// 3D rotation explains it, and what is left is the expression, seen from the front.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>
#include <Eigen/Cholesky>

#include <cmath>
#include <cstdint>
#include <type_traits>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// How a tracked frame's head motion is taken out before its expression is read
/// (SourceAlignment, TransferSettings::head_pose).
enum class HeadPoseFit : std::uint8_t {
  /// A 2D similarity on the layout's stable points (the paper's alignment). A head turned out of
  /// the image plane stays in the frame as motion of the contour and the nose.
  similarity = 0,
  /// A 3D rotation, scale and image translation of the layout's mean face depth on its pose
  /// points (fit_head_pose), then every point turned to face the camera (face_camera).
  rotation_3d = 1,
};

/// "similarity" or "rotation_3d" (the tools' option values).
inline const char* to_string(HeadPoseFit fit) noexcept {
  switch (fit) {
    case HeadPoseFit::similarity: return "similarity";
    case HeadPoseFit::rotation_3d: return "rotation_3d";
  }
  return "unknown head pose";
}

/// A scaled orthographic camera: a model point x (3D, image axes: x right, y down, z away from
/// the camera) appears at scale * (the first two rows of rotation * x) + translation.
template <typename Scalar>
struct HeadPose {
  static_assert(std::is_floating_point_v<Scalar>, "HeadPose: Scalar must be a floating-point type");
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Rotation = Eigen::Matrix<Scalar, 3, 3>;

  Rotation rotation = Rotation::Identity();
  Scalar scale = Scalar(1);
  Vector2 translation = Vector2::Zero();
  /// fit_head_pose: the weighted RMS distance of the fitted points from the posed model, in the
  /// model's units (pixels / scale). Large when no pose explains the points (a face turned
  /// beyond what the fit recovers, a failed track).
  Scalar residual = Scalar(0);

  /// Where the model point `x` appears. Never allocates, never throws.
  Vector2 project(const Vector3& x) const noexcept {
    return scale * (rotation.template topRows<2>() * x) + translation;
  }
  /// How squarely the face looks at the camera: the cosine of the angle between the model's z
  /// axis and the view axis, 1 frontal, 0 in profile, negative turned away (or a mirrored
  /// frame). It is also the determinant of the rotation's upper-left 2 x 2 block: face_camera
  /// stretches a residual by up to 1 / facing() in the direction the face is turned.
  Scalar facing() const noexcept { return rotation(2, 2); }
};

/// Below this facing() face_camera refuses a frame (about 70 degrees from frontal): the point
/// displacements it would read are magnified up to 1 / 0.34, about 3 times, tracker noise
/// included (and a tracker's points on a face turned that far are mostly guesses).
inline constexpr double min_head_facing = 0.34;

/// Above this fitted residual (HeadPose::residual over the face's eye distance) no pose explains a
/// frame's points (a failed track, another face): SourceAlignment then takes the frame as lost.
/// About 4 times the worst frame of the shipped tracks (docs/design.md, "Head pose").
inline constexpr double max_head_pose_residual = 0.15;

namespace detail {

/// exp([w]x): the rotation by |w| radians about w (Rodrigues).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_exp(const Eigen::Matrix<Scalar, 3, 1>& w) noexcept {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const Scalar angle = w.norm();
  Matrix3 k;
  k << Scalar(0), -w(2), w(1), w(2), Scalar(0), -w(0), -w(1), w(0), Scalar(0);
  if (angle < Scalar(1e-12)) return Matrix3::Identity() + k;
  return Matrix3::Identity() + (std::sin(angle) / angle) * k +
         ((Scalar(1) - std::cos(angle)) / (angle * angle)) * (k * k);
}

}  // namespace detail

/// Fits `pose` to `observed` (2 x N, pixels; 2 rows at compile time) from `model` (3 x N) by
/// least squares over the points with a positive weight: minimises sum_j w_j
/// |pose.project(model_j) - observed_j|^2 by Levenberg-Marquardt (at most 30 steps, each turning
/// by at most 0.3 rad), from the 2D similarity of the model's x, y onto the points. A pose of the
/// model itself is recovered exactly up to at least 86 degrees from frontal (tested). The points
/// must not all lie in one plane of the model for the rotation out of the image plane to be
/// determined (the damping then keeps it at the similarity's). The best pose found is returned,
/// with its residual (HeadPose::residual) saying how well it explains the points. Returns size_mismatch,
/// non_finite_input, invalid_parameter (a negative weight), degenerate_input (fewer than 4
/// weighted points, coincident points, no finite fit); `pose` unchanged on error. Never
/// allocates (fixed-size 6 x 6 work), never throws.
template <typename Scalar, typename DM, typename DO, typename DW>
[[nodiscard]] Status fit_head_pose(const Eigen::MatrixBase<DM>& model, const Eigen::MatrixBase<DO>& observed,
                                   const Eigen::MatrixBase<DW>& weights, HeadPose<Scalar>& pose) noexcept {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  const Eigen::Index n = model.cols();
  if (model.rows() != 3 || observed.rows() != 2 || observed.cols() != n || weights.size() != n)
    return Status::size_mismatch;
  if (!all_finite(model) || !all_finite(observed) || !all_finite(weights)) return Status::non_finite_input;
  int used = 0;
  Scalar total_weight = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (weights(j) < 0) return Status::invalid_parameter;
    used += weights(j) > 0 ? 1 : 0;
    total_weight += static_cast<Scalar>(weights(j));
  }
  if (used < 4) return Status::degenerate_input;

  // Start: the model seen from the front, placed by the 2D similarity.
  Similarity<Scalar, 2> start;
  const Status s = similarity_procrustes(model.template topRows<2>().template cast<Scalar>(),
                                         observed.template cast<Scalar>(), weights.template cast<Scalar>(), start);
  if (s != Status::ok) return s;
  HeadPose<Scalar> p;
  p.rotation.template topLeftCorner<2, 2>() = start.rotation();
  p.scale = start.scale();
  p.translation = start.translation();

  // Parameters: a rotation w applied on the model side (R exp([w]x)), the scale, the translation.
  // Levenberg-Marquardt: a step is taken only when it lowers the cost, else the damping grows;
  // a turn of more than max_turn per step is shortened (from the frontal start a large turn
  // otherwise overshoots into a wrong pose, or a negative scale).
  const auto cost_of = [&](const HeadPose<Scalar>& q) {
    Scalar c = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const Scalar w = static_cast<Scalar>(weights(j));
      if (w > 0) c += w * (observed.col(j).template cast<Scalar>() - q.project(model.col(j).template cast<Scalar>())).squaredNorm();
    }
    return c;
  };
  constexpr int max_iterations = 30;
  const Scalar max_turn = Scalar(0.3);  // radians per step
  Scalar cost = cost_of(p), damping = Scalar(1e-6);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    Matrix6 normal = Matrix6::Zero();
    Vector6 gradient = Vector6::Zero();
    for (Eigen::Index j = 0; j < n; ++j) {
      const Scalar w = static_cast<Scalar>(weights(j));
      if (!(w > 0)) continue;
      const Vector3 x = model.col(j).template cast<Scalar>();
      const Vector3 rx = p.rotation * x;
      const Vector2 residual = observed.col(j).template cast<Scalar>() - (p.scale * rx.template head<2>() + p.translation);
      Matrix3 cross;  // [x]x
      cross << Scalar(0), -x(2), x(1), x(2), Scalar(0), -x(0), -x(1), x(0), Scalar(0);
      Eigen::Matrix<Scalar, 2, 6> jacobian;
      jacobian.template leftCols<3>() = -p.scale * (p.rotation * cross).template topRows<2>();
      jacobian.col(3) = rx.template head<2>();
      jacobian.template rightCols<2>().setIdentity();
      normal.noalias() += w * jacobian.transpose() * jacobian;
      gradient.noalias() += w * jacobian.transpose() * residual;
    }
    // The damping scales with each parameter's own curvature (Marquardt), plus a floor so that a
    // rotation the points do not determine (all in one model plane) stays where it is.
    const Vector6 curvature = normal.diagonal().array() + Scalar(1e-12) * normal.trace() + std::numeric_limits<Scalar>::min();
    bool improved = false;
    Vector6 step = Vector6::Zero();
    while (!improved && damping < Scalar(1e12)) {
      Matrix6 damped = normal;
      damped.diagonal() += damping * curvature;
      const Eigen::LDLT<Matrix6> solver(damped);
      if (solver.info() != Eigen::Success) return Status::degenerate_input;
      step = solver.solve(gradient);
      if (!all_finite(step)) return Status::degenerate_input;
      const Scalar turn = step.template head<3>().norm();
      if (turn > max_turn) step *= max_turn / turn;
      HeadPose<Scalar> trial = p;
      trial.rotation = p.rotation * detail::rotation_exp<Scalar>(step.template head<3>());
      trial.scale = p.scale + step(3);
      trial.translation = p.translation + step.template tail<2>();
      const Scalar trial_cost = cost_of(trial);
      if (trial.scale > 0 && is_finite(trial_cost) && trial_cost <= cost) {
        p = trial, cost = trial_cost, improved = true;
        damping = std::max(damping / Scalar(10), Scalar(1e-9));
      } else {
        damping *= Scalar(10);
      }
    }
    // Converged when no step lowers the cost any more, or the last one turned by less than 1e-7
    // rad and scaled by less than 1e-7: a point 100 px from the centre then moves by 1e-5 px
    // (real frames take 4-5 steps).
    const Scalar tiny = Scalar(1e-7);
    if (!improved || (step.template head<3>().norm() < tiny && std::abs(step(3)) < tiny * p.scale)) break;
  }
  // The best pose found is returned; its residual says how well it explains the points (a fit
  // that stopped short of a face turned too far shows there).
  if (!(p.scale > 0) || !is_finite(p.scale) || !all_finite(p.rotation) || !all_finite(p.translation))
    return Status::degenerate_input;
  p.residual = std::sqrt(cost / total_weight) / p.scale;  // `cost` is the pose p's
  if (!is_finite(p.residual)) return Status::degenerate_input;
  pose = p;
  return Status::ok;
}

/// Turns a frame to face the camera: out_j = model_j's x, y + the frame's displacement from the
/// posed model, seen from the front (the displacement taken to lie in the model's x, y plane, so
/// a foreshortened one is stretched back). `observed` (2 x N, pixels), out (2 x N) in the
/// model's units; `out` may be `observed`. With pose from fit_head_pose on the same model, a
/// frame of the model itself turned and moved gives the model's x, y exactly. Returns
/// size_mismatch, non_finite_input, degenerate_input (facing() below `min_facing`); `out`
/// unchanged on error. Never allocates, never throws.
template <typename Scalar, typename DM, typename DO, typename DOut>
[[nodiscard]] Status face_camera(const Eigen::MatrixBase<DM>& model, const Eigen::MatrixBase<DO>& observed,
                                 const HeadPose<Scalar>& pose, const Eigen::MatrixBase<DOut>& out_,
                                 double min_facing = min_head_facing) noexcept {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Eigen::MatrixBase<DOut>& out = const_cast<Eigen::MatrixBase<DOut>&>(out_);
  const Eigen::Index n = model.cols();
  if (model.rows() != 3 || observed.rows() != 2 || observed.cols() != n || out.rows() != 2 || out.cols() != n)
    return Status::size_mismatch;
  if (!all_finite(observed)) return Status::non_finite_input;
  if (!all_finite(pose.rotation) || !all_finite(pose.translation) || !is_finite(pose.scale) || !(pose.scale > 0) ||
      !(static_cast<double>(pose.facing()) >= min_facing))
    return Status::degenerate_input;
  // The image of a displacement d in the model's x, y plane is A d.
  const Eigen::Matrix<Scalar, 2, 2> a = pose.scale * pose.rotation.template topLeftCorner<2, 2>();
  const Eigen::Matrix<Scalar, 2, 2> a_inverse = a.inverse();
  for (Eigen::Index j = 0; j < n; ++j) {
    const Vector3 x = model.col(j).template cast<Scalar>();
    const Vector2 residual = observed.col(j).template cast<Scalar>() - pose.project(x);
    out.col(j) = (x.template head<2>() + a_inverse * residual).template cast<typename DOut::Scalar>();
  }
  return Status::ok;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
