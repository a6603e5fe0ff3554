/// @file
/// ComponentLevel<Deformation>: level 2 of the hierarchy, the components moved by
/// thin-plate-spline correspondence maps (Eq. 11) and refined by NET (Eq. 12).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/pipeline/component_nets.hpp>
#include <netsketch/deformation/correspondence_spline.hpp>
#include <netsketch/pipeline/source_calibration.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Offline: T_neu (source neutral curve samples -> target neutral curve samples) applied to the
/// source neutral landmarks, and one NET<Deformation> per component of the layout
/// (ComponentNets).
/// Per frame: T_exp (the frame's curve samples -> level 1's target samples), Eq. 11
///   W_tar_exp = W_tar_neu + T_exp(W_sou_exp) - T_neu(W_sou_neu),
/// then each component through its NET (Eq. 12), in the component's neutral-centred frame.
/// Needs StructureLevel before it (its curve samples): reads_curve_samples says so.
///
/// The default F_i is the Offset, not the paper's TPS: dlib gives closed lips as coincident
/// inner-lip points, and a TPS (a function of position) moves coincident points together, so
/// TPS examples can never open a closed mouth: on a real performance they left the target's mouth
/// at about a third of the performer's opening, Offset examples near all of it (docs/results.md,
/// section 4).
template <typename Deformation = Offset<double>>
class ComponentLevel {
 public:
  using Scalar = typename Deformation::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  static constexpr int level = 2;
  static constexpr bool reads_curve_samples = true;

  using ComponentNet = typename ComponentNets<Deformation>::ComponentNet;

  /// A performer's part: T_neu applied to their neutral, T_exp (fitted every frame), the NETs'
  /// QPs and buffers.
  struct State {
    Face mapped_neutral, mapped, moved;
    std::optional<CorrespondenceSpline<Scalar>> spline;
    typename ComponentNets<Deformation>::State nets;
  };

  /// The rig's part: the NETs. Allocates; throws netsketch::invalid_argument for an F_i that
  /// cannot be built.
  void prepare(const TransferContext<Scalar>& ctx, const ExampleDatabase<Scalar>& database);

  /// Allocates; throws netsketch::invalid_argument for a spline that cannot be fitted on the
  /// neutral curves.
  State make_state(const TransferContext<Scalar>& ctx, const SourceCalibration<Scalar>& calibration,
                   TransferFrame<Scalar>&) const {
    const Eigen::Index samples = ctx.sample_count();
    const Face& source_neutral = calibration.known[0];
    const Face source_samples = ctx.sample_curves(source_neutral);
    const Face target_samples = ctx.sample_curves(ctx.target_neutral);
    CorrespondenceSpline<Scalar> neutral_map(samples, ctx.settings.curve_regularization);
    State state;
    Status s = neutral_map.fit(source_samples, target_samples);
    state.mapped_neutral.setZero(2, ctx.layout.point_count);
    if (s == Status::ok) s = neutral_map.apply(source_neutral, state.mapped_neutral);
    if (s != Status::ok)
      detail::raise_invalid_argument("level 2: T_neu: " + std::string(to_string(s)), s);
    state.spline.emplace(samples, ctx.settings.curve_regularization);
    state.mapped.setZero(2, ctx.layout.point_count);
    state.moved.setZero(2, ctx.layout.point_count);
    state.nets = nets_.make_state();
    return state;
  }

  /// Per frame. Never allocates, never throws.
  [[nodiscard]] Status step(const TransferContext<Scalar>& ctx, const SourceCalibration<Scalar>&,
                            State& state, TransferFrame<Scalar>& frame) const noexcept {
    Status s = state.spline->fit(frame.source_samples, frame.target_samples);
    if (s != Status::ok) return s;
    s = state.spline->apply(frame.source, state.mapped);
    if (s != Status::ok) return s;
    state.moved = ctx.target_neutral + state.mapped - state.mapped_neutral;  // Eq. 11
    frame.face = state.moved;
    if (!ctx.settings.refine_components) return Status::ok;
    return nets_.refine(state.moved, frame.face, state.nets);  // Eq. 12
  }

  const std::vector<ComponentNet>& components() const noexcept { return nets_.components(); }

 private:
  ComponentNets<Deformation> nets_;
};

// Defined out of the class, so not inline: a unit linked with netsketch::compiled then takes it
// from that library instead of compiling it (the `extern template` list at the end).
template <typename Deformation>
void ComponentLevel<Deformation>::prepare(const TransferContext<Scalar>& ctx,
                                          const ExampleDatabase<Scalar>& database) {
  nets_.prepare(ctx, database);
}

#if defined(NETSKETCH_COMPILED_LEVELS)
// A unit linked with netsketch::compiled (CMake) takes these from that library instead of
// compiling its own (src/compiled_setup.cpp; docs/design.md, "Compiled set-up").
extern template void ComponentLevel<Offset<float>>::prepare(
    const TransferContext<float>&, const ExampleDatabase<float>&);
extern template void ComponentLevel<ThinPlateSpline<float>>::prepare(
    const TransferContext<float>&, const ExampleDatabase<float>&);
extern template void ComponentLevel<Offset<double>>::prepare(
    const TransferContext<double>&, const ExampleDatabase<double>&);
extern template void ComponentLevel<ThinPlateSpline<double>>::prepare(
    const TransferContext<double>&, const ExampleDatabase<double>&);
#endif

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
