/// @file
/// ComponentRefinementLevel<Deformation>: level 2 of the following transfer, every component of
/// level 1's face reconstructed by its NET on the target (Eq. 12 without Eq. 11's maps).
#pragma once

#include <netsketch/deformation/offset.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/pipeline/component_nets.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <string>
#include <vector>

namespace netsketch {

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
  using Component = typename ComponentNets<Deformation>::Component;
  static constexpr int level = 2;

  /// Allocates; throws netsketch::invalid_argument for an F_i that cannot be built, an
  /// unexplained_motion outside [0, 1] or an identity component the layout does not have.
  void prepare(const TransferContext<Scalar>& ctx, TransferFrame<Scalar>&) {
    const double keep = ctx.settings.unexplained_motion;
    if (!(keep >= 0 && keep <= 1))
      detail::raise_invalid_argument("unexplained_motion: expected a value in [0, 1], got " +
                                         std::to_string(keep),
                                     Status::invalid_parameter);
    nets_.prepare(ctx, /*with_rest=*/true);
    moved_.setZero(2, ctx.layout.point_count);
    keep_.assign(ctx.layout.point_count, static_cast<Scalar>(keep));
    for (const std::string& name : ctx.settings.identity_components) {
      const auto c = std::find_if(ctx.layout.components.begin(), ctx.layout.components.end(),
                                  [&](const Component_& comp) { return comp.name == name; });
      if (c == ctx.layout.components.end())
        detail::raise_invalid_argument("identity_components: the layout '" + ctx.layout.name +
                                           "' has no component '" + name + "'",
                                       Status::invalid_parameter);
      for (int p : c->points) keep_[static_cast<std::size_t>(p)] = Scalar(0);
    }
  }

  /// Per frame. Never allocates, never throws.
  [[nodiscard]] Status step(const TransferContext<Scalar>& ctx, TransferFrame<Scalar>& frame) noexcept {
    if (!ctx.settings.refine_components) return Status::ok;
    moved_ = frame.face;
    const Status s = nets_.refine(moved_, frame.face);
    if (s != Status::ok) return s;
    // What the examples do not explain, partly kept (TransferSettings::unexplained_motion, not
    // on the identity_components).
    for (Eigen::Index j = 0; j < frame.face.cols(); ++j)
      frame.face.col(j) += keep_[static_cast<std::size_t>(j)] * (moved_.col(j) - frame.face.col(j));
    return Status::ok;
  }

  const std::vector<Component>& components() const noexcept { return nets_.components(); }

 private:
  using Component_ = netsketch::Component;  // the layout's
  ComponentNets<Deformation> nets_;
  Face moved_;
  std::vector<Scalar> keep_;  // per point: unexplained_motion, or 0 on an identity component
};

}  // namespace netsketch
