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
#include <netsketch/pipeline/performer.hpp>
#include <netsketch/pipeline/render_level.hpp>
#include <netsketch/pipeline/structure_level.hpp>
#include <netsketch/pipeline/transfer_context.hpp>
#include <netsketch/pipeline/transfer_rig.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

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
/// A HierarchicalTransfer is one TransferRig and one Performer on it, the form a tool that
/// animates one performance needs; an engine with several performers (or instances, or threads)
/// builds the rig once and creates a Performer per performer (rig() and shared_rig() give this
/// one's rig to more).
///
/// prepare() builds everything (allocates, throws netsketch::invalid_argument naming the input)
/// and is transactional: when it throws, the transfer is as it was. step() is noexcept,
/// allocates nothing and commits its output only when the whole frame succeeded: a frame with a
/// lost face (NaN, a wrong count) leaves the last good output in place.
template <typename... Levels>
class HierarchicalTransfer {
 public:
  using Rig = TransferRig<Levels...>;
  using Performer = netsketch::Performer<Levels...>;
  using Scalar = typename Rig::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  static constexpr bool renders = Rig::renders;

  /// Offline: the rig, then the performer on it. Allocates; throws netsketch::invalid_argument.
  void prepare(const TransferInputs<Scalar>& inputs, const TransferSettings& settings = {}) {
    auto rig = std::make_shared<const Rig>(inputs, settings);
    Performer performer(std::move(rig), inputs.source_neutral, inputs.source_expressions);
    performer_.emplace(std::move(performer));
  }

  /// Offline: a performer on a rig built before (another transfer's shared_rig(), or one of the
  /// engine's own): their neutral frame and, for StructureLevel, one frame per known expression
  /// of the rig. Costs copies of the levels' per-frame parts, no neighbour search. Allocates;
  /// throws netsketch::invalid_argument; the transfer is as it was when it throws.
  void prepare(std::shared_ptr<const Rig> rig, const Face& source_neutral,
               const std::vector<Face>& source_expressions = {}) {
    Performer performer(std::move(rig), source_neutral, source_expressions);
    performer_.emplace(std::move(performer));
  }

  /// An output of the right sizes (allocates; call once, offline; empty before prepare()).
  TransferOutput<Scalar> make_output() const {
    return performer_ ? performer_->make_output() : TransferOutput<Scalar>{};
  }

  /// Per frame: Performer::step (into a TransferOutput or a TransferOutputView), or
  /// not_initialized before prepare(). Never allocates, never throws.
  template <typename DF, typename Output>
  [[nodiscard]] Status step(const Eigen::MatrixBase<DF>& frame_pixels, Output& out) noexcept {
    if (!performer_) return Status::not_initialized;
    return performer_->step(frame_pixels, out);
  }

  /// Live calibration: Performer::recalibrate, or not_initialized before prepare(). Never
  /// allocates, never throws.
  template <typename DF>
  [[nodiscard]] Status recalibrate(const Eigen::MatrixBase<DF>& rest_pixels) noexcept {
    if (!performer_) return Status::not_initialized;
    return performer_->recalibrate(rest_pixels);
  }

  bool prepared() const noexcept { return performer_.has_value(); }
  /// After prepare() only (as everything below but frame()).
  const TransferContext<Scalar>& context() const { return performer_->rig().context(); }
  const Rig& rig() const { return performer_->rig(); }
  const std::shared_ptr<const Rig>& shared_rig() const { return performer_->shared_rig(); }
  const Performer& performer() const { return *performer_; }
  const SourceCalibration<Scalar>& calibration() const { return performer_->calibration(); }
  /// The last frame's working state (empty before prepare()).
  const TransferFrame<Scalar>& frame() const noexcept {
    static const TransferFrame<Scalar> none{};
    return performer_ ? performer_->frame() : none;
  }
  /// The level numbered N as in the paper (TransferRig::level).
  template <int N>
  const auto& level() const { return performer_->rig().template level<N>(); }

 private:
  std::optional<Performer> performer_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
