/// @file
/// ComponentRefinementLevel<Deformation>: level 2 of the following transfer, every component of
/// level 1's face reconstructed by its NET on the target (Eq. 12 without Eq. 11's maps).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/pipeline/component_nets.hpp>
#include <netsketch/pipeline/source_calibration.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Offline: one NET<Deformation> per component (ComponentNets). Per frame: the face the level
/// before wrote (DisplacementLevel's: the performer's motion on the target's neutral) taken as
/// the noisy observation of the target's expression, and each component replaced by the convex
/// combination of its neighbours' expressions synthesised on the target that explains it best,
/// with the neutral-similarity term lambda. The performer's motion survives where the examples
/// span it; what is only the performer's (their proportions, the tracker's noise) is pulled back
/// to how faces like the target's move. The candidates include rest pairs (ComponentNets): a
/// face at rest or half way to an expression is a blend of the target's neutral and its
/// expressions, not of expressions only. Works after any level that writes TransferFrame::face.
template <typename Deformation = Offset<double>>
class ComponentRefinementLevel {
 public:
  using Scalar = typename Deformation::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  using ComponentNet = typename ComponentNets<Deformation>::ComponentNet;
  static constexpr int level = 2;

  /// A performer's part: the NETs' QPs and a buffer.
  struct State {
    typename ComponentNets<Deformation>::State nets;
    Face moved;
  };

  /// The rig's part. Allocates; throws netsketch::invalid_argument for an F_i that cannot be built, an
  /// unexplained_motion outside [0, 1], a gain negative or not finite, or a component_motion
  /// entry naming a component the layout does not have (or naming one twice).
  void prepare(const TransferContext<Scalar>& ctx, const ExampleDatabase<Scalar>& database);

  State make_state(const TransferContext<Scalar>& ctx, const SourceCalibration<Scalar>&,
                   TransferFrame<Scalar>&) const {
    return {nets_.make_state(), Face::Zero(2, ctx.layout.point_count)};
  }

  /// Per frame. Never allocates, never throws.
  [[nodiscard]] Status step(const TransferContext<Scalar>& ctx, const SourceCalibration<Scalar>&,
                            State& state, TransferFrame<Scalar>& frame) const noexcept {
    if (!ctx.settings.refine_components) return Status::ok;
    state.moved = frame.face;
    const Status s = nets_.refine(state.moved, frame.face, state.nets);
    if (s != Status::ok) return s;
    // What the examples do not explain, partly kept (the share of its component).
    for (Eigen::Index j = 0; j < frame.face.cols(); ++j)
      frame.face.col(j) += keep_[static_cast<std::size_t>(j)] * (state.moved.col(j) - frame.face.col(j));
    apply_gains(ctx.target_neutral, frame.face);
    return Status::ok;
  }

  const std::vector<ComponentNet>& components() const noexcept { return nets_.components(); }
  /// Per component (the layout's order): how far, at most, its synthesised examples move it from
  /// the target's neutral (Frobenius norm over its points, canonical units); the clamp of a gain
  /// above 1.
  const std::vector<Scalar>& example_reach() const noexcept { return reach_; }

 private:
  static void check_share(const std::string& what, double v) {
    if (!(v >= 0 && v <= 1))
      detail::raise_invalid_argument(what + ": expected a value in [0, 1], got " + std::to_string(v),
                                     Status::invalid_parameter);
  }
  static std::size_t component_index(const Layout& layout, const std::string& name) {
    for (std::size_t c = 0; c < layout.components.size(); ++c)
      if (layout.components[c].name == name) return c;
    detail::raise_invalid_argument("component_motion: the layout '" + layout.name +
                                       "' has no component '" + name + "'",
                                   Status::invalid_parameter);
  }

  std::vector<Scalar> example_reach(const TransferContext<Scalar>& ctx) const {
    std::vector<Scalar> reach;
    for (const ComponentNet& comp : nets_.components()) {
      Scalar farthest = 0;
      for (std::size_t j = 0; j < comp.net->neighbours().index.size(); ++j) {
        Face example = comp.net->synthesized(static_cast<Eigen::Index>(j));
        (void)comp.from_frame.apply(example, example);
        Scalar d2 = 0;
        for (std::size_t i = 0; i < comp.points.size(); ++i)
          d2 += (example.col(static_cast<Eigen::Index>(i)) - ctx.target_neutral.col(comp.points[i])).squaredNorm();
        farthest = std::max(farthest, std::sqrt(d2));
      }
      reach.push_back(farthest);
    }
    return reach;
  }

  // Each component's motion from the target's neutral times its gain; above 1, clamped to the
  // farther of its example reach and its ungained motion.
  void apply_gains(const Face& neutral, Face& face) const noexcept {
    for (std::size_t c = 0; c < gain_.size(); ++c) {
      const Scalar g = gain_[c];
      if (g == Scalar(1)) continue;
      const std::vector<int>& points = nets_.components()[c].points;
      Scalar d2 = 0;
      for (int p : points) d2 += (face.col(p) - neutral.col(p)).squaredNorm();
      const Scalar moved = std::sqrt(d2);
      Scalar factor = g;
      if (g > Scalar(1) && g * moved > std::max(moved, reach_[c]) && moved > Scalar(0))
        factor = std::max(moved, reach_[c]) / moved;
      for (int p : points) face.col(p) = neutral.col(p) + factor * (face.col(p) - neutral.col(p));
    }
  }

  ComponentNets<Deformation> nets_;
  std::vector<Scalar> keep_;   // per point: its component's unexplained-motion share
  std::vector<Scalar> gain_;   // per component
  std::vector<Scalar> reach_;  // per component: example_reach()
};

// Defined out of the class, so not inline: a unit linked with netsketch::compiled then takes it
// from that library instead of compiling it (the `extern template` list at the end).
template <typename Deformation>
void ComponentRefinementLevel<Deformation>::prepare(const TransferContext<Scalar>& ctx,
                                                    const ExampleDatabase<Scalar>& database) {
  const std::size_t count = ctx.layout.components.size();
  check_share("unexplained_motion", ctx.settings.unexplained_motion);
  std::vector<Scalar> share(count, static_cast<Scalar>(ctx.settings.unexplained_motion));
  gain_.assign(count, Scalar(1));
  std::vector<bool> named(count, false);
  for (const ComponentMotion& m : ctx.settings.component_motion) {
    const std::size_t c = component_index(ctx.layout, m.component);
    if (named[c])
      detail::raise_invalid_argument("component_motion: component '" + m.component +
                                         "' is given twice",
                                     Status::invalid_parameter);
    named[c] = true;
    if (m.unexplained_motion) {
      check_share("component_motion '" + m.component + "': unexplained_motion", *m.unexplained_motion);
      share[c] = static_cast<Scalar>(*m.unexplained_motion);
    }
    if (!(m.gain >= 0 && netsketch::is_finite(m.gain)))
      detail::raise_invalid_argument("component_motion '" + m.component +
                                         "': gain: expected a finite value >= 0, got " +
                                         std::to_string(m.gain),
                                     Status::invalid_parameter);
    gain_[c] = static_cast<Scalar>(m.gain);
  }
  nets_.prepare(ctx, database, /*with_rest=*/true);
  keep_.assign(static_cast<std::size_t>(ctx.layout.point_count), static_cast<Scalar>(ctx.settings.unexplained_motion));
  for (std::size_t c = 0; c < count; ++c)
    for (int p : ctx.layout.components[c].points) keep_[static_cast<std::size_t>(p)] = share[c];
  reach_ = example_reach(ctx);
}

#if defined(NETSKETCH_COMPILED_LEVELS)
// A unit linked with netsketch::compiled (CMake) takes these from that library instead of
// compiling its own (src/compiled_setup.cpp; docs/design.md, "Compiled set-up").
extern template void ComponentRefinementLevel<Offset<float>>::prepare(
    const TransferContext<float>&, const ExampleDatabase<float>&);
extern template void ComponentRefinementLevel<ThinPlateSpline<float>>::prepare(
    const TransferContext<float>&, const ExampleDatabase<float>&);
extern template void ComponentRefinementLevel<Offset<double>>::prepare(
    const TransferContext<double>&, const ExampleDatabase<double>&);
extern template void ComponentRefinementLevel<ThinPlateSpline<double>>::prepare(
    const TransferContext<double>&, const ExampleDatabase<double>&);
#endif

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
