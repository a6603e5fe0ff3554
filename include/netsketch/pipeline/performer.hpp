/// @file
/// Performer<Levels...>: one performer on a shared TransferRig, the mutable half of a transfer
/// (their calibration, the solvers' warm starts, the frame's buffers) and the per-frame step().
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/pipeline/source_calibration.hpp>
#include <netsketch/pipeline/transfer_context.hpp>
#include <netsketch/pipeline/transfer_rig.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <memory>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// One frame's result, in the TARGET's pixel frame (the frame of its neutral feature points and
/// sketch). make_output() sizes it; step() writes it only when the whole frame succeeded.
template <typename Scalar>
struct TransferOutput {
  Shape<Scalar, Eigen::Dynamic, 2> landmarks;              ///< the target's animated feature points
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> sketch_points;  ///< warped stroke points (level 3)
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> weights;        ///< StructureLevel: b over the known expressions (else empty)
};

/// A TransferOutput in the caller's memory, of the caller's scalar type: an engine's vertex
/// buffers, interleaved x, y (column-major 2 x n, what a Map of `float xy[2 n]` is). Performer::
/// step writes straight into it; view_output() makes one.
template <typename T>
struct TransferOutputView {
  Eigen::Map<Eigen::Matrix<T, 2, Eigen::Dynamic>> landmarks;
  Eigen::Map<Eigen::Matrix<T, 2, Eigen::Dynamic>> sketch_points;
  Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>> weights;
};

/// A view of the caller's buffers: `landmarks_xy` holds 2 x `landmarks` values, `sketch_xy`
/// 2 x `sketch_points` (level 3's stroke points; 0 without it), `weights` `weight_count`
/// (StructureLevel's b; 0 otherwise). The buffers must outlive the view. Never allocates.
template <typename T>
TransferOutputView<T> view_output(T* landmarks_xy, Eigen::Index landmarks, T* sketch_xy,
                                  Eigen::Index sketch_points, T* weights = nullptr,
                                  Eigen::Index weight_count = 0) noexcept {
  return {Eigen::Map<Eigen::Matrix<T, 2, Eigen::Dynamic>>(landmarks_xy, 2, landmarks),
          Eigen::Map<Eigen::Matrix<T, 2, Eigen::Dynamic>>(sketch_xy, 2, sketch_points),
          Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>(weights, weight_count)};
}

/// A performer calibrated on a rig: their rest pose and known-expression frames
/// (SourceCalibration), each level's State (the QPs a frame warm-starts, the splines it fits,
/// buffers) and the frame's working state. Creating one copies the levels' per-frame parts from
/// the rig and computes nothing heavy (no neighbour search, no cross-validation). The rig is
/// shared (std::shared_ptr to const) and only read: performers on one rig may step in different
/// threads at once; one performer is one thread's at a time.
template <typename... Levels>
class Performer {
 public:
  using Rig = TransferRig<Levels...>;
  using Scalar = typename Rig::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  /// Offline: `source_neutral` (pixels, 2 x n) and, for StructureLevel, one frame per known
  /// expression of the rig (RigInputs::expression_labels, in order). Allocates; throws
  /// netsketch::invalid_argument for no rig or a frame that cannot be calibrated (naming it).
  Performer(std::shared_ptr<const Rig> rig, const Face& source_neutral,
            const std::vector<Face>& source_expressions = {})
      : rig_(checked(std::move(rig))),
        calibration_(rig_->context(), source_neutral, source_expressions),
        frame_(initial_frame(rig_->context())),
        states_(make_states(std::index_sequence_for<Levels...>{})) {
    landmarks_.setZero(2, rig_->context().layout.point_count);
    sketch_.setZero(2, Rig::renders ? rig_->context().sketch_canonical.cols() : 0);
  }

  /// An output of the right sizes (allocates; call once, offline).
  TransferOutput<Scalar> make_output() const {
    TransferOutput<Scalar> out;
    out.landmarks = landmarks_;
    out.sketch_points = sketch_;
    out.weights.setZero(frame_.weights.size());
    return out;
  }

  /// Per frame: the performer's landmarks (2 x n pixels; any Eigen expression, e.g. a Map of an
  /// interleaved float buffer) to the animated target, into `out`: a TransferOutput
  /// (make_output()) or a TransferOutputView of the caller's buffers, of any scalar type (the
  /// result is cast on the way in). Returns size_mismatch (input or output sizes),
  /// non_finite_input, implausible_head_motion (with reapply_head_motion, a head motion beyond
  /// TransferSettings::head_motion), or a level's status; `out` is unchanged unless ok.
  /// Never allocates, never throws.
  template <typename DF, typename Output>
  [[nodiscard]] Status step(const Eigen::MatrixBase<DF>& frame_pixels, Output& out) noexcept {
    const TransferContext<Scalar>& ctx = rig_->context();
    if (out.landmarks.cols() != landmarks_.cols() || out.landmarks.rows() != 2 ||
        out.sketch_points.cols() != sketch_.cols() || out.weights.size() != frame_.weights.size())
      return Status::size_mismatch;
    Status s = calibration_.alignment.align(frame_pixels, frame_.source, frame_.head);
    if (s != Status::ok) return s;
    if (ctx.settings.reapply_head_motion &&
        !calibration_.head_motion_plausible(frame_.head, ctx.settings.head_motion, ctx.layout))
      return Status::implausible_head_motion;
    s = run_levels(std::index_sequence_for<Levels...>{});
    if (s != Status::ok) return s;
    // Back to the target's pixels, optionally through the performer's head motion first.
    const Similarity<Scalar, 2> back = ctx.settings.reapply_head_motion
                                           ? ctx.target_canonical.inverse() * frame_.head
                                           : ctx.target_canonical.inverse();
    s = back.apply(frame_.face, landmarks_);
    if (s != Status::ok) return s;
    if constexpr (Rig::renders) {
      s = back.apply(frame_.sketch, sketch_);
      if (s != Status::ok) return s;
    }
    using Out = typename std::decay_t<decltype(out.landmarks)>::Scalar;
    out.landmarks = landmarks_.template cast<Out>();
    out.sketch_points = sketch_.template cast<Out>();
    out.weights = frame_.weights.template cast<Out>();
    return Status::ok;
  }

  /// Live calibration: the performer's rest pose (pixels, 2 x n) replaced while the performance
  /// goes on; the next step() measures from it, exactly as a performer created with it would.
  /// For a rig whose level 1 is DisplacementLevel (StructureLevel's basis is built from the
  /// neutral when the performer is created: create another). Returns size_mismatch,
  /// non_finite_input or degenerate_input; the calibration is unchanged on error. Costs one
  /// canonical transform (about a microsecond). Never allocates, never throws.
  template <typename DF>
  [[nodiscard]] Status recalibrate(const Eigen::MatrixBase<DF>& rest_pixels) noexcept {
    static_assert(Rig::recalibrates_live,
                  "Performer::recalibrate: level 1 must measure from the neutral per frame "
                  "(DisplacementLevel); with StructureLevel create a new Performer");
    return calibration_.alignment.recalibrate(rest_pixels, rig_->context().layout);
  }

  const Rig& rig() const noexcept { return *rig_; }
  const std::shared_ptr<const Rig>& shared_rig() const noexcept { return rig_; }
  const SourceCalibration<Scalar>& calibration() const noexcept { return calibration_; }
  const TransferFrame<Scalar>& frame() const noexcept { return frame_; }
  /// The per-performer part (State) of the rig's at<I>(): the I-th level, counting from 0.
  template <std::size_t I>
  const auto& state_at() const noexcept { return std::get<I>(states_); }

 private:
  static std::shared_ptr<const Rig> checked(std::shared_ptr<const Rig> rig) {
    if (!rig) detail::raise_invalid_argument("Performer: rig: expected a rig, got none", Status::not_initialized);
    return rig;
  }
  static TransferFrame<Scalar> initial_frame(const TransferContext<Scalar>& ctx) {
    TransferFrame<Scalar> frame;
    frame.source.setZero(2, ctx.layout.point_count);
    return frame;
  }
  template <std::size_t... I>
  std::tuple<typename Levels::State...> make_states(std::index_sequence<I...>) {
    // A braced list runs left to right: each level sizes the frame after the one before.
    return std::tuple<typename Levels::State...>{
        rig_->template at<I>().make_state(rig_->context(), calibration_, frame_)...};
  }
  template <std::size_t... I>
  Status run_levels(std::index_sequence<I...>) noexcept {
    Status s = Status::ok;
    // Left to right, stopping at the first failure.
    ((s = (s == Status::ok ? rig_->template at<I>().step(rig_->context(), calibration_,
                                                             std::get<I>(states_), frame_)
                           : s)),
     ...);
    return s;
  }

  std::shared_ptr<const Rig> rig_;
  SourceCalibration<Scalar> calibration_;
  TransferFrame<Scalar> frame_;
  std::tuple<typename Levels::State...> states_;
  Face landmarks_;
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> sketch_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
