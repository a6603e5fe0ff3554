/// @file
/// RenderLevel: level 3 of the hierarchy, the sketch's strokes warped by the motion of its
/// feature points.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/pipeline/source_calibration.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Offline: a thin-plate spline on the target's neutral feature points (canonical) and its
/// evaluator for the sketch's stroke points, which never change: a frame's warp is one product.
/// Per frame: the stroke points moved by the spline taking the neutral feature points to the
/// current expression (the latest level's face), with TransferSettings::sketch_smoothing as
/// its eta. Widths, colours and layers are the sketch's own and are not touched here.
template <typename Scalar_>
class RenderLevel {
 public:
  using Scalar = Scalar_;
  static constexpr int level = 3;

  /// A performer's part: nothing (the warp is one product with the rig's evaluator).
  struct State {};

  void prepare(const TransferContext<Scalar>& ctx, const ExampleDatabase<Scalar>&);

  State make_state(const TransferContext<Scalar>& ctx, const SourceCalibration<Scalar>&,
                   TransferFrame<Scalar>& frame) const {
    frame.sketch = ctx.sketch_canonical;
    return {};
  }

  /// Per frame. Never allocates, never throws.
  [[nodiscard]] Status step(const TransferContext<Scalar>&, const SourceCalibration<Scalar>&, State&,
                            TransferFrame<Scalar>& frame) const noexcept {
    return evaluator_->apply(frame.face, frame.sketch);
  }

 private:
  std::optional<ThinPlateSpline<Scalar>> spline_;
  std::optional<typename ThinPlateSpline<Scalar>::Evaluator> evaluator_;
};

// Defined out of the class, so not inline: a unit linked with netsketch::compiled then takes it
// from that library instead of compiling it (the `extern template` list at the end).
template <typename Scalar_>
void RenderLevel<Scalar_>::prepare(const TransferContext<Scalar>& ctx,
                                   const ExampleDatabase<Scalar>&) {
  if (ctx.sketch_canonical.cols() == 0)
    detail::raise_invalid_argument("level 3: the sketch has no stroke points",
                                   Status::degenerate_input);
  const double eta = ctx.settings.sketch_smoothing;
  if (!netsketch::is_finite(eta) || eta < 0)
    detail::raise_invalid_argument("sketch_smoothing: expected a finite value >= 0, got " +
                                       std::to_string(eta),
                                   Status::invalid_parameter);
  spline_.emplace(ctx.target_neutral, eta);
  evaluator_.emplace(spline_->make_evaluator(ctx.sketch_canonical));
}

#if defined(NETSKETCH_COMPILED_LEVELS)
// A unit linked with netsketch::compiled (CMake) takes these from that library instead of
// compiling its own (src/compiled_setup.cpp; docs/design.md, "Compiled set-up").
extern template void RenderLevel<float>::prepare(
    const TransferContext<float>&, const ExampleDatabase<float>&);
extern template void RenderLevel<double>::prepare(
    const TransferContext<double>&, const ExampleDatabase<double>&);
#endif

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
