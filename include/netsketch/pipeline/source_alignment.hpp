/// @file
/// SourceAlignment: a tracked frame into the canonical frame of the source's neutral face, with
/// the head motion (a 3D pose of the layout's mean face, or a similarity on the stable points)
/// taken out.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/head_pose.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Head motion is not expression. With HeadPoseFit::similarity every frame is moved by the
/// similarity that best fits its stable points (nose bridge and eye corners for iBUG 68) onto the
/// source neutral frame's, then by the neutral's canonical transform. With
/// HeadPoseFit::rotation_3d (the default) the neutral, canonical, is given the depth of the
/// layout's mean face (scaled to it), every frame's pose is fitted to that 3D face on the
/// layout's pose_points, and the frame is turned back to the rest pose's view: a head turned out
/// of the image plane then leaves the contour and the nose where they were. The rest pose itself
/// is taken as facing the camera (docs/design.md, "Head pose", says why it is not turned to the
/// front too). Either way what is left is the expression, in the frame the example database uses
/// (ExpressionAlignment::stable_points), so database and performance agree.
template <typename Scalar_>
class SourceAlignment {
 public:
  using Scalar = Scalar_;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  /// Offline, from the source's neutral frame in pixels. Throws netsketch::invalid_argument for
  /// a wrong count, a non-finite point, coincident eye corners, a bad stable point, or
  /// HeadPoseFit::rotation_3d with a layout that has no mean_face.
  template <typename D>
  SourceAlignment(const Eigen::MatrixBase<D>& neutral_pixels, const Layout& layout = ibug68(),
                  HeadPoseFit fit = HeadPoseFit::rotation_3d, const CanonicalFrame& frame = {})
      : neutral_(neutral_pixels.template cast<Scalar>()), frame_(frame), fit_(fit) {
    check_shape("source neutral", neutral_pixels, layout.point_count);
    if (fit != HeadPoseFit::similarity && fit != HeadPoseFit::rotation_3d)
      detail::raise_invalid_argument("head pose: expected similarity or rotation_3d, got the value " +
                                         std::to_string(static_cast<int>(fit)),
                                     Status::invalid_parameter);
    check_layout(layout);  // before any index of it is used; its stable points in range, distinct
    canonical_ = canonical_transform(neutral_, layout, frame);
    if (layout.stable_points.size() < 2)
      detail::raise_invalid_argument("layout '" + layout.name + "': stable_points: expected at least 2 points to align " +
                                         "frames on, got " + std::to_string(layout.stable_points.size()),
                                     Status::invalid_parameter);
    weights_ = point_weights(layout, "stable_points", layout.stable_points);
    neutral_canonical_.resize(2, neutral_.cols());
    (void)canonical_.apply(neutral_, neutral_canonical_);
    if (fit_ == HeadPoseFit::rotation_3d) {
      if (layout.mean_face.empty())
        detail::raise_invalid_argument("head pose 'rotation_3d': layout '" + layout.name +
                                           "' has no mean_face (use HeadPoseFit::similarity)",
                                       Status::invalid_parameter);
      pose_weights_ = point_weights(layout, "pose_points", layout.pose_points);
      mean_face_.resize(3, layout.point_count);
      for (int j = 0; j < layout.point_count; ++j)
        for (int c = 0; c < 3; ++c) mean_face_(c, j) = static_cast<Scalar>(layout.mean_face[std::size_t(j)][std::size_t(c)]);
      model_.resize(3, layout.point_count);
      scratch_.resize(2, layout.point_count);
      Scalar depth_scale = 0;
      scratch_ = neutral_canonical_;
      if (const Status st = depth_scale_of(scratch_, depth_scale); st != Status::ok)
        detail::raise_invalid_argument(
            std::string("source neutral: the layout's mean face does not fit its pose points (") + to_string(st) + ")",
            st);
      commit_model(scratch_, depth_scale);
    }
  }

  /// Live: the source's neutral frame replaced (a new rest pose, e.g. the performer marked one,
  /// or RestPose chose one from the first seconds): every later align() measures from it, as if
  /// constructed with it. `layout` is the one given to the constructor. Returns size_mismatch,
  /// non_finite_input or degenerate_input (coincident eye corners or, with rotation_3d, pose
  /// points); unchanged on error. Never allocates, never throws.
  template <typename D>
  [[nodiscard]] Status recalibrate(const Eigen::MatrixBase<D>& neutral_pixels, const Layout& layout) noexcept {
    if (neutral_pixels.rows() != 2 || neutral_pixels.cols() != points() || layout.point_count != points())
      return Status::size_mismatch;
    if (!all_finite(neutral_pixels)) return Status::non_finite_input;
    Similarity<Scalar, 2> canonical;
    const Status s = canonical_transform(neutral_pixels.template cast<Scalar>(), layout, frame_, canonical);
    if (s != Status::ok) return s;
    Scalar depth_scale = 0;
    if (fit_ == HeadPoseFit::rotation_3d) {
      // Judged in the scratch buffer (sized at construction) before anything changes.
      if (const Status st = canonical.apply(neutral_pixels.template cast<Scalar>(), scratch_); st != Status::ok) return st;
      if (const Status st = depth_scale_of(scratch_, depth_scale); st != Status::ok) return st;
    }
    neutral_ = neutral_pixels.template cast<Scalar>();
    canonical_ = canonical;
    if (fit_ == HeadPoseFit::rotation_3d) {
      commit_model(scratch_, depth_scale);
      return Status::ok;
    }
    return canonical_.apply(neutral_, neutral_canonical_);
  }

  Eigen::Index points() const noexcept { return neutral_.cols(); }
  /// The source's neutral frame, in pixels, as given (or as last recalibrated).
  const Face& neutral() const noexcept { return neutral_; }
  HeadPoseFit head_pose_fit() const noexcept { return fit_; }
  /// rotation_3d: the neutral, canonical (neutral_canonical()), with the mean face's depth
  /// (3 x n); empty otherwise.
  const Eigen::Matrix<Scalar, 3, Eigen::Dynamic>& neutral_model() const noexcept { return model_; }
  const Face& neutral_canonical() const noexcept { return neutral_canonical_; }
  /// Source neutral pixels -> canonical.
  const Similarity<Scalar, 2>& canonical() const noexcept { return canonical_; }

  /// Per frame: `out` = the frame (pixels, 2 x n) in the neutral's canonical frame with its head
  /// motion removed; `head` = the image-plane part of that head motion (the similarity on the
  /// stable points) expressed in the canonical frame (canonical neutral-aligned face -> where the
  /// frame's head put it), so a caller can re-apply it (a 2D sketch cannot turn). Returns
  /// size_mismatch, non_finite_input or degenerate_input (with rotation_3d also a head turned
  /// beyond min_head_facing, or points no pose explains: max_head_pose_residual); outputs
  /// unchanged on error. Never allocates, never throws.
  template <typename DF, typename DO>
  [[nodiscard]] Status align(const Eigen::MatrixBase<DF>& frame_pixels,
                             const Eigen::MatrixBase<DO>& out_, Similarity<Scalar, 2>& head) const
      noexcept {
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    if (frame_pixels.rows() != 2 || frame_pixels.cols() != points() || out.rows() != 2 ||
        out.cols() != points())
      return Status::size_mismatch;
    if (!all_finite(frame_pixels)) return Status::non_finite_input;
    Similarity<Scalar, 2> to_neutral;
    const Status s = similarity_procrustes(frame_pixels, neutral_, weights_, to_neutral);
    if (s != Status::ok) return s;
    if (fit_ == HeadPoseFit::rotation_3d) {
      // The pose maps the canonical 3D neutral straight to this frame's pixels, so turning the
      // frame back to face the camera lands it in canonical units.
      HeadPose<Scalar> pose;
      if (const Status st = fit_head_pose(model_, frame_pixels, pose_weights_, pose); st != Status::ok) return st;
      const Scalar eye_distance = static_cast<Scalar>((frame_.left_eye_target - frame_.right_eye_target).norm());
      if (!(pose.residual <= static_cast<Scalar>(max_head_pose_residual) * eye_distance)) return Status::degenerate_input;
      if (const Status st = face_camera(model_, frame_pixels, pose, out); st != Status::ok) return st;
    } else {
      // canonical o to_neutral: pixels of this frame -> canonical, head motion removed.
      const Similarity<Scalar, 2> total = canonical_ * to_neutral;
      for (Eigen::Index j = 0; j < points(); ++j) {
        const Eigen::Matrix<Scalar, 2, 1> p = frame_pixels.col(j).template cast<Scalar>();
        out.col(j) = total.scale() * (total.rotation() * p) + total.translation();
      }
    }
    // The head motion in canonical coordinates: C o to_neutral^-1 o C^-1.
    head = canonical_ * to_neutral.inverse() * canonical_.inverse();
    return Status::ok;
  }

 private:
  using Weights = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  static Weights point_weights(const Layout& layout, const char* name, const std::vector<int>& points) {
    Weights w = Weights::Zero(layout.point_count);
    for (int p : points) {
      if (p < 0 || p >= layout.point_count)
        detail::raise_invalid_argument(std::string(name) + ": point " + std::to_string(p) + " outside [0, " +
                                           std::to_string(layout.point_count) + ")",
                                       Status::invalid_parameter);
      w(p) = Scalar(1);
    }
    return w;
  }

  /// The mean face's depth in the units of `rest` (the rest frame, canonical): the scale of the
  /// similarity that fits the mean face's x, y onto it on the pose points (only the depth is
  /// borrowed; the performer's own x, y are kept). Never allocates, never throws.
  Status depth_scale_of(const Face& rest, Scalar& depth_scale) const noexcept {
    Similarity<Scalar, 2> mean_to_rest;
    if (const Status s = similarity_procrustes(mean_face_.template topRows<2>(), rest, pose_weights_, mean_to_rest);
        s != Status::ok)
      return s;
    depth_scale = mean_to_rest.scale();
    return Status::ok;
  }

  /// The rest frame (canonical) becomes the neutral every frame is measured from, and the 3D
  /// model every pose is fitted to (its depth the mean face's). Never allocates, never throws.
  void commit_model(const Face& rest, Scalar depth_scale) noexcept {
    neutral_canonical_ = rest;
    model_.template topRows<2>() = rest;
    model_.row(2) = depth_scale * mean_face_.row(2);
  }

  Face neutral_, neutral_canonical_;
  CanonicalFrame frame_;
  HeadPoseFit fit_;
  Similarity<Scalar, 2> canonical_;
  Weights weights_, pose_weights_;
  Eigen::Matrix<Scalar, 3, Eigen::Dynamic> mean_face_, model_;
  Face scratch_;  // recalibrate's work (rotation_3d), sized once
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
