/// @file
/// SourceCalibration: what one performer brings to a rig, their rest pose (the canonical frame
/// every tracked frame is measured in) and their frame of each known expression.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/pipeline/source_alignment.hpp>
#include <netsketch/pipeline/transfer_context.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// A performer's calibration against a rig's context: the alignment of their frames (from their
/// neutral frame, which recalibrate() replaces live) and their known-expression frames, aligned,
/// one per label of the rig (StructureLevel's basis; the following transfer needs none).
template <typename Scalar>
struct SourceCalibration {
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  /// Offline: `neutral` and `expressions` in the performer's pixels, `expressions` one per
  /// ctx.labels after "neutral", or none. Allocates; throws netsketch::invalid_argument naming
  /// the frame.
  SourceCalibration(const TransferContext<Scalar>& ctx, const Face& neutral,
                    const std::vector<Face>& expressions)
      : alignment(neutral, ctx.layout, ctx.settings.head_pose) {
    // None at all is a calibration for a transfer that reads no known frame (DisplacementLevel);
    // StructureLevel refuses it when a performer is created.
    if (!expressions.empty() && expressions.size() + 1 != ctx.labels.size())
      detail::raise_invalid_argument(
          "expression_labels: expected one per source expression frame (" +
              std::to_string(expressions.size()) + "), got " + std::to_string(ctx.labels.size() - 1),
          Status::size_mismatch);
    known.push_back(alignment.neutral_canonical());
    for (std::size_t i = 0; i < expressions.size(); ++i) {
      const std::string name = "source expression '" + ctx.labels[i + 1] + "'";
      check_shape(name.c_str(), expressions[i], ctx.layout.point_count);
      Face aligned(2, ctx.layout.point_count);
      Similarity<Scalar, 2> head;
      const Status st = alignment.align(expressions[i], aligned, head);
      if (st != Status::ok)
        detail::raise_invalid_argument(name + ": cannot be aligned (" + to_string(st) + ")", st);
      known.push_back(aligned);
    }
  }

  /// Per frame: whether `head` (SourceAlignment::align's head motion, canonical) stays within
  /// `bounds`: its scale, and how far it moves the point between the neutral's outer eye
  /// corners, in eye distances. Never allocates, never throws.
  bool head_motion_plausible(const Similarity<Scalar, 2>& head, const HeadMotionBounds& bounds,
                             const Layout& layout) const noexcept {
    const double scale = static_cast<double>(head.scale());
    if (!(scale >= bounds.min_scale && scale <= bounds.max_scale)) return false;
    const Face& neutral = alignment.neutral_canonical();
    const Eigen::Matrix<Scalar, 2, 1> right = neutral.col(layout.eye_corners[0]);
    const Eigen::Matrix<Scalar, 2, 1> left = neutral.col(layout.eye_corners[1]);
    const Eigen::Matrix<Scalar, 2, 1> centre = (right + left) / Scalar(2);
    const Eigen::Matrix<Scalar, 2, 1> moved = head.scale() * (head.rotation() * centre) + head.translation();
    const double shift = static_cast<double>((moved - centre).norm() / (left - right).norm());
    return shift <= bounds.max_shift;  // false for NaN too
  }

  SourceAlignment<Scalar> alignment;
  /// Canonical, head motion removed: [0] the neutral as calibrated offline (recalibrate() moves
  /// only `alignment`; only StructureLevel and ComponentLevel read these, when a performer is
  /// created), then one per known expression.
  std::vector<Face> known;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
