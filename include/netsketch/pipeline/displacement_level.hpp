/// @file
/// DisplacementLevel: level 1 of the following transfer, the performer's own motion carried onto
/// the target (docs/design.md, "Two transfers").
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/pipeline/source_calibration.hpp>
#include <netsketch/pipeline/transfer_context.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Per frame: the target's face = its neutral + the frame's displacement from the source's
/// neutral, both canonical (head motion removed, eye corners on the canonical frame's, so the
/// displacement is already scaled by the ratio of the eye distances). Every point moves as the
/// performer's does, whatever the expression (speech, one brow, an "O" mouth): nothing is lost
/// to a basis of known expressions, unlike StructureLevel. Alone it is Blanz's displacement
/// transfer; ComponentRefinementLevel after it puts the motion on the target's own face.
/// Needs no known-expression frames (TransferInputs::source_expressions are ignored) and has no
/// weights (TransferOutput::weights is empty).
template <typename Scalar_>
class DisplacementLevel {
 public:
  using Scalar = Scalar_;
  static constexpr int level = 1;
  /// Reads the source's neutral every frame (and make_state derives nothing from it), so
  /// Performer::recalibrate can replace it live.
  static constexpr bool recalibrates_live = true;

  /// A performer's part: nothing (the calibration's neutral is all it reads).
  struct State {};

  /// The rig's part: nothing to derive.
  void prepare(const TransferContext<Scalar>&, const ExampleDatabase<Scalar>&) {}

  State make_state(const TransferContext<Scalar>& ctx, const SourceCalibration<Scalar>&,
                   TransferFrame<Scalar>& frame) const {
    frame.face = ctx.target_neutral;
    frame.weights.resize(0);
    return {};
  }

  /// Per frame. Never allocates, never throws.
  [[nodiscard]] Status step(const TransferContext<Scalar>& ctx, const SourceCalibration<Scalar>& calibration,
                            State&, TransferFrame<Scalar>& frame) const noexcept {
    frame.face = ctx.target_neutral + (frame.source - calibration.alignment.neutral_canonical());
    return Status::ok;
  }
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
