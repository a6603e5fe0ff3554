/// @file
/// SourceAlignment: a tracked frame into the canonical frame of the source's neutral face, with
/// the head motion (a similarity on the stable points) taken out.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Head motion is not expression: every frame is first moved by the similarity that best fits
/// its stable points (nose bridge and eye corners for iBUG 68) onto the source neutral frame's,
/// then by the neutral's canonical transform. What is left is the expression, in the frame the
/// example database uses (ExpressionAlignment::stable_points), so database and performance agree.
template <typename Scalar_>
class SourceAlignment {
 public:
  using Scalar = Scalar_;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  /// Offline, from the source's neutral frame in pixels. Throws netsketch::invalid_argument for
  /// a wrong count, a non-finite point, coincident eye corners or a bad stable point.
  template <typename D>
  SourceAlignment(const Eigen::MatrixBase<D>& neutral_pixels, const Layout& layout = ibug68(),
                  const std::vector<int>& stable_points = ibug68_stable_points(),
                  const CanonicalFrame& frame = {})
      : neutral_(neutral_pixels.template cast<Scalar>()), frame_(frame) {
    check_shape("source neutral", neutral_pixels, layout.point_count);
    canonical_ = canonical_transform(neutral_, layout, frame);
    weights_ = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(layout.point_count);
    for (int p : stable_points) {
      if (p < 0 || p >= layout.point_count)
        detail::raise_invalid_argument("stable_points: point " + std::to_string(p) + " outside [0, " +
                                           std::to_string(layout.point_count) + ")",
                                       Status::invalid_parameter);
      weights_(p) = Scalar(1);
    }
    neutral_canonical_.resize(2, neutral_.cols());
    (void)canonical_.apply(neutral_, neutral_canonical_);
  }

  /// Live: the source's neutral frame replaced (a new rest pose, e.g. the performer marked one,
  /// or RestPose chose one from the first seconds): every later align() measures from it, as if
  /// constructed with it. `layout` is the one given to the constructor. Returns size_mismatch,
  /// non_finite_input or degenerate_input (coincident eye corners); unchanged on error.
  /// Never allocates, never throws.
  template <typename D>
  [[nodiscard]] Status recalibrate(const Eigen::MatrixBase<D>& neutral_pixels, const Layout& layout) noexcept {
    if (neutral_pixels.rows() != 2 || neutral_pixels.cols() != points() || layout.point_count != points())
      return Status::size_mismatch;
    if (!all_finite(neutral_pixels)) return Status::non_finite_input;
    Similarity<Scalar, 2> canonical;
    const Status s = canonical_transform(neutral_pixels.template cast<Scalar>(), layout, frame_, canonical);
    if (s != Status::ok) return s;
    neutral_ = neutral_pixels.template cast<Scalar>();
    canonical_ = canonical;
    return canonical_.apply(neutral_, neutral_canonical_);
  }

  Eigen::Index points() const noexcept { return neutral_.cols(); }
  const Face& neutral_canonical() const noexcept { return neutral_canonical_; }
  /// Source neutral pixels -> canonical.
  const Similarity<Scalar, 2>& canonical() const noexcept { return canonical_; }

  /// Per frame: `out` = the frame (pixels, 2 x n) in the neutral's canonical frame with its head
  /// motion removed; `head` = that head motion expressed in the canonical frame (canonical
  /// neutral-aligned face -> where the frame's head put it), so a caller can re-apply it.
  /// Returns size_mismatch, non_finite_input or degenerate_input; outputs unchanged on error.
  /// Never allocates, never throws.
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
    // canonical o to_neutral: pixels of this frame -> canonical, head motion removed.
    const Similarity<Scalar, 2> total = canonical_ * to_neutral;
    for (Eigen::Index j = 0; j < points(); ++j) {
      const Eigen::Matrix<Scalar, 2, 1> p = frame_pixels.col(j).template cast<Scalar>();
      out.col(j) = total.scale() * (total.rotation() * p) + total.translation();
    }
    // The head motion in canonical coordinates: C o to_neutral^-1 o C^-1.
    head = canonical_ * to_neutral.inverse() * canonical_.inverse();
    return Status::ok;
  }

 private:
  Face neutral_, neutral_canonical_;
  CanonicalFrame frame_;
  Similarity<Scalar, 2> canonical_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> weights_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
