/// @file
/// StructureLevel: level 1 of the hierarchy, the structure curves animated by weights over the
/// source's known expressions (METHOD.md, "Level 1").
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/deformation/parabola_offset.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/blendshapes.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/model/net.hpp>
#include <netsketch/pipeline/source_calibration.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Offline: the target's known expressions synthesised by special case 2 (Eq. 8) with
/// ParabolaOffset F_i (a neighbour's change of structure-curve parameters, in each curve's own
/// frame), and both sides' curve samples for every known expression (the neutral included).
/// Per frame: the source frame's curve samples U_new, b = argmin ||U_new - sum b_i U_i|| on the
/// simplex (special case 1), then V_new = sum b_i V_i and the target face sum b_i F_i. The
/// samples are what level 2's correspondence splines need; blending samples rather than curve
/// parameters keeps the blend linear in points (parameters mix pixels and curve-relative units).
template <typename Scalar_>
class StructureLevel {
 public:
  using Scalar = Scalar_;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  static constexpr int level = 1;

  /// A performer's part: the blend over their known expressions' curve samples and buffers.
  struct State {
    std::optional<Blendshapes<Scalar>> blend;
    typename StructureCurves<Scalar>::Parameters params;
    Face scratch;
  };

  /// The rig's part: the target's known expressions and their curve samples. Allocates; throws
  /// netsketch::invalid_argument when the database has no pair of a known expression's label
  /// (naming it) or a curve fit fails.
  void prepare(const TransferContext<Scalar>& ctx, const ExampleDatabase<Scalar>& database);

  /// Allocates; throws netsketch::invalid_argument without a frame for each known expression, or
  /// when a known frame's curves cannot be fitted.
  State make_state(const TransferContext<Scalar>& ctx, const SourceCalibration<Scalar>& calibration,
                   TransferFrame<Scalar>& frame) const {
    if (calibration.known.size() != ctx.labels.size())
      detail::raise_invalid_argument(
          "level 1: source expressions: expected one frame per known expression (" +
              std::to_string(ctx.labels.size() - 1) + "), got " +
              std::to_string(calibration.known.size() - 1),
          Status::size_mismatch);
    std::vector<Face> source_samples;
    for (const Face& known : calibration.known) source_samples.push_back(ctx.sample_curves(known));
    State state;
    state.blend.emplace(source_samples);
    state.params = ctx.curves.make_parameters();
    state.scratch.setZero(2, ctx.sample_count());
    frame.source_samples.setZero(2, ctx.sample_count());
    frame.target_samples.setZero(2, ctx.sample_count());
    frame.face = ctx.target_neutral;
    frame.weights.setZero(static_cast<Eigen::Index>(ctx.labels.size()));
    return state;
  }

  /// Per frame. Never allocates, never throws; `frame` is left partly written on error (the
  /// transfer commits nothing then).
  [[nodiscard]] Status step(const TransferContext<Scalar>& ctx, const SourceCalibration<Scalar>&,
                            State& state, TransferFrame<Scalar>& frame) const noexcept {
    Status s = ctx.sample_curves(frame.source, state.params, frame.source_samples);
    if (s != Status::ok) return s;
    s = state.blend->reconstruct(frame.source_samples, state.scratch);
    if (s != Status::ok) return s;
    frame.weights = state.blend->weights();
    frame.target_samples.setZero();
    frame.face.setZero();
    for (std::size_t i = 0; i < target_faces_.size(); ++i) {
      const Scalar b = frame.weights(static_cast<Eigen::Index>(i));
      frame.target_samples += b * target_samples_[i];
      frame.face += b * target_faces_[i];
    }
    return Status::ok;
  }

  /// The target's known expression faces (canonical), [0] its neutral face.
  const std::vector<Face>& target_expressions() const noexcept { return target_faces_; }

 private:
  std::vector<Face> target_faces_, target_samples_;
};

// Defined out of the class, so not inline: a unit linked with netsketch::compiled then takes it
// from that library instead of compiling it (the `extern template` list at the end).
template <typename Scalar_>
void StructureLevel<Scalar_>::prepare(const TransferContext<Scalar>& ctx,
                                      const ExampleDatabase<Scalar>& database) {
  const ExampleSet<Scalar>& all = database.examples();
  target_faces_.clear();
  target_samples_.clear();
  for (std::size_t i = 0; i < ctx.labels.size(); ++i) {
    Face target = ctx.target_neutral;
    if (i > 0) {
      const ExampleSet<Scalar> examples = all.with_label(ctx.labels[i]);
      if (examples.empty())
        detail::raise_invalid_argument("level 1: the database has no example of '" +
                                           ctx.labels[i] + "'",
                                       Status::invalid_parameter);
      const Eigen::Index k = std::min(ctx.settings.synthesis_k, examples.size());
      const NET<ParabolaOffset<Scalar>> net(examples, ctx.target_neutral, {k, 0.0});
      target = net.synthesize();
    }
    target_faces_.push_back(target);
    target_samples_.push_back(ctx.sample_curves(target));
  }
}

#if defined(NETSKETCH_COMPILED_LEVELS)
// A unit linked with netsketch::compiled (CMake) takes these from that library instead of
// compiling its own (src/compiled_setup.cpp; docs/design.md, "Compiled set-up").
extern template void StructureLevel<float>::prepare(
    const TransferContext<float>&, const ExampleDatabase<float>&);
extern template void StructureLevel<double>::prepare(
    const TransferContext<double>&, const ExampleDatabase<double>&);
#endif

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
