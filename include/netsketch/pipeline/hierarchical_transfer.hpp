/// @file
/// HierarchicalTransfer<Levels...>: the levels of the hierarchy composed at compile time, with an
/// offline prepare() and a per-frame step() (METHOD.md, "Hierarchical expression transfer").
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/pipeline/component_level.hpp>
#include <netsketch/pipeline/component_refinement_level.hpp>
#include <netsketch/pipeline/displacement_level.hpp>
#include <netsketch/pipeline/render_level.hpp>
#include <netsketch/pipeline/structure_level.hpp>
#include <netsketch/pipeline/transfer_context.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <optional>
#include <tuple>
#include <type_traits>

namespace netsketch {
inline namespace NETSKETCH_ABI {

namespace detail {
/// Whether a level reads level 1's curve samples (TransferFrame::source_samples, target_samples),
/// which only StructureLevel writes.
template <typename Level, typename = void>
struct reads_curve_samples : std::false_type {};
template <typename Level>
struct reads_curve_samples<Level, std::void_t<decltype(Level::reads_curve_samples)>>
    : std::bool_constant<Level::reads_curve_samples> {};
/// Whether a level 1 measures every frame from the source's neutral as it is now
/// (DisplacementLevel), rather than from a basis prepare() built on it (StructureLevel).
template <typename Level, typename = void>
struct recalibrates_live : std::false_type {};
template <typename Level>
struct recalibrates_live<Level, std::void_t<decltype(Level::recalibrates_live)>>
    : std::bool_constant<Level::recalibrates_live> {};
}  // namespace detail

/// One frame's result, in the TARGET's pixel frame (the frame of its neutral feature points and
/// sketch). make_output() sizes it; step() writes it only when the whole frame succeeded.
template <typename Scalar>
struct TransferOutput {
  Shape<Scalar, Eigen::Dynamic, 2> landmarks;              ///< the target's animated feature points
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> sketch_points;  ///< warped stroke points (level 3)
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> weights;        ///< StructureLevel: b over the known expressions (else empty)
};

/// The hierarchy's levels, in order; the first is a level 1 (every other level reads its face,
/// ComponentLevel also StructureLevel's curve samples). Two transfers compose from them:
///
///   the paper's: level 1 a blend of known expressions, level 2 correspondence maps and NET
///   HierarchicalTransfer<StructureLevel<float>>                                  level 1 only
///   HierarchicalTransfer<StructureLevel<float>, ComponentLevel<ThinPlateSpline<float>>>
///   HierarchicalTransfer<StructureLevel<float>, ComponentLevel<Offset<float>>, RenderLevel<float>>
///
///   the following one: level 1 the performer's displacement, level 2 NET on it
///   HierarchicalTransfer<DisplacementLevel<float>, ComponentRefinementLevel<Offset<float>>,
///                        RenderLevel<float>>
///
/// prepare() builds everything (allocates, throws netsketch::invalid_argument naming the input);
/// step() is noexcept, allocates nothing and commits its output only when the whole frame
/// succeeded: a frame with a lost face (NaN, a wrong count) leaves the last good output in place.
template <typename... Levels>
class HierarchicalTransfer {
  using First = std::tuple_element_t<0, std::tuple<Levels...>>;

 public:
  using Scalar = typename First::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  static_assert(First::level == 1,
                "HierarchicalTransfer: the first level must be a level 1 (StructureLevel or "
                "DisplacementLevel)");
  static_assert(!(... || detail::reads_curve_samples<Levels>::value) ||
                    std::is_same_v<First, StructureLevel<Scalar>>,
                "HierarchicalTransfer: ComponentLevel reads StructureLevel's curve samples; after "
                "DisplacementLevel use ComponentRefinementLevel");
  static_assert((std::is_same_v<typename Levels::Scalar, Scalar> && ...),
                "HierarchicalTransfer: every level must use one Scalar");
  static constexpr bool renders = (... || (Levels::level == 3));

  /// Offline: the context and every level. Allocates; throws netsketch::invalid_argument.
  void prepare(const TransferInputs<Scalar>& inputs, const TransferSettings& settings = {}) {
    context_.emplace(inputs, settings);
    frame_ = TransferFrame<Scalar>{};
    frame_.source.setZero(2, context_->layout.point_count);
    std::apply([&](auto&... level) { (level.prepare(*context_, frame_), ...); }, levels_);
    landmarks_.setZero(2, context_->layout.point_count);
    sketch_.setZero(2, renders ? context_->sketch_canonical.cols() : 0);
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
  /// interleaved float buffer) to the animated target. Returns not_initialized, size_mismatch
  /// (input or output sizes), non_finite_input, implausible_head_motion (with
  /// reapply_head_motion, a head motion beyond TransferSettings::head_motion), or a level's
  /// status; `out` is unchanged unless ok.
  /// Never allocates, never throws.
  template <typename DF>
  [[nodiscard]] Status step(const Eigen::MatrixBase<DF>& frame_pixels,
                            TransferOutput<Scalar>& out) noexcept {
    if (!context_) return Status::not_initialized;
    if (out.landmarks.cols() != landmarks_.cols() || out.landmarks.rows() != 2 ||
        out.sketch_points.cols() != sketch_.cols() || out.weights.size() != frame_.weights.size())
      return Status::size_mismatch;
    Status s = context_->source.align(frame_pixels, frame_.source, frame_.head);
    if (s != Status::ok) return s;
    if (context_->settings.reapply_head_motion && !context_->head_motion_plausible(frame_.head))
      return Status::implausible_head_motion;
    s = run_levels(std::index_sequence_for<Levels...>{});
    if (s != Status::ok) return s;
    // Back to the target's pixels, optionally through the performer's head motion first.
    const Similarity<Scalar, 2> back =
        context_->settings.reapply_head_motion
            ? context_->target_canonical.inverse() * frame_.head
            : context_->target_canonical.inverse();
    s = back.apply(frame_.face, landmarks_);
    if (s != Status::ok) return s;
    if constexpr (renders) {
      s = back.apply(frame_.sketch, sketch_);
      if (s != Status::ok) return s;
    }
    out.landmarks = landmarks_;
    out.sketch_points = sketch_;
    out.weights = frame_.weights;
    return Status::ok;
  }

  /// Live calibration: the performer's rest pose (pixels, 2 x n) replaced while the performance
  /// goes on; the next step() measures from it, exactly as a transfer prepared with it as
  /// TransferInputs::source_neutral would. For a transfer whose level 1 is DisplacementLevel
  /// (StructureLevel's basis is built from the neutral by prepare(): prepare again). Returns
  /// not_initialized, size_mismatch, non_finite_input or degenerate_input; the calibration is
  /// unchanged on error. Costs one canonical transform (about a microsecond). Never allocates,
  /// never throws.
  template <typename DF>
  [[nodiscard]] Status recalibrate(const Eigen::MatrixBase<DF>& rest_pixels) noexcept {
    static_assert(detail::recalibrates_live<First>::value,
                  "HierarchicalTransfer::recalibrate: level 1 must measure from the neutral per "
                  "frame (DisplacementLevel); StructureLevel needs prepare() again");
    if (!context_) return Status::not_initialized;
    return context_->source.recalibrate(rest_pixels, context_->layout);
  }

  const TransferContext<Scalar>& context() const { return *context_; }
  const TransferFrame<Scalar>& frame() const noexcept { return frame_; }
  template <std::size_t I>
  const auto& level() const noexcept { return std::get<I>(levels_); }

 private:
  template <std::size_t... I>
  Status run_levels(std::index_sequence<I...>) noexcept {
    Status s = Status::ok;
    // Left to right, stopping at the first failure.
    ((s = (s == Status::ok ? std::get<I>(levels_).step(*context_, frame_) : s)), ...);
    return s;
  }

  std::optional<TransferContext<Scalar>> context_;
  std::tuple<Levels...> levels_;
  TransferFrame<Scalar> frame_;
  Face landmarks_;
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> sketch_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
