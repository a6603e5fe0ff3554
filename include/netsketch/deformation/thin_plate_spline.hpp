/// @file
/// ThinPlateSpline: the thin-plate spline warp of Eq. 9-10 (kernel r^2 log r, affine tail,
/// regularisation eta), with a precomputed evaluator for fixed query points.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/deformation/radial_basis.hpp>

#include <Eigen/Core>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The thin-plate spline T(x) = affine(x) + sum_j w_j phi(|x - u_j|), phi(r) = r^2 log r,
/// minimising sum_m |v_m - T(u_m)|^2 + eta * bending energy (Eq. 9-10): the bordered system
/// [K + eta I, P; P^T, 0] [w; d] = [v; 0]. eta = 0 interpolates exactly; any affine map is
/// reproduced exactly for every eta. The same kernel is used for Dim = 3, as the method asks.
///
/// It is RadialBasis<kernels::ThinPlate> under its own name (one solver for every kernel): see
/// RadialBasis for the method (normalised coordinates, null-space factorisation once, a solve
/// operator so that fit() is one matrix product), the merging of COINCIDENT sources (one centre,
/// the average of their targets; exact for eta > 0, the eta -> 0 limit for eta = 0, so eta = 0
/// works on real faces whose inner-lip points coincide), the Evaluator and the errors.
///
///   netsketch::ThinPlateSpline<double, 68> tps(source_neutral);   // offline, may throw
///   auto ws = tps.make_workspace();
///   auto ev = tps.make_evaluator(stroke_samples);                 // offline, Dim x M
///   Status s = tps.fit(target, ws);                                // per frame
///   s = tps.apply(ws, query, out);                                 // per frame, any points
///   s = ev.apply(target, warped_strokes);                          // per frame, fixed points
template <typename Scalar_, int N = Eigen::Dynamic, int Dim = 2>
class ThinPlateSpline : public RadialBasis<kernels::ThinPlate, Scalar_, N, Dim> {
  using Base = RadialBasis<kernels::ThinPlate, Scalar_, N, Dim>;

 public:
  using typename Base::Evaluator;
  using typename Base::Points;
  using typename Base::Scalar;
  using typename Base::Workspace;
  static constexpr int dimension = Dim;

  /// Offline: validates the source (Dim x n), merges coincident landmarks and factors the
  /// system. `regularization` is eta of Eq. 10 in the units of the points (the thin-plate
  /// kernel has no shape parameter of its own). Allocates; throws netsketch::invalid_argument
  /// naming the problem (see validate()).
  template <typename D>
  explicit ThinPlateSpline(const Eigen::MatrixBase<D>& source, double regularization = 0)
      : Base(source, kernels::ThinPlate{}, regularization) {}

  /// The constructor's input checks, without throwing or allocating: ok, size_mismatch,
  /// non_finite_input, invalid_parameter (eta < 0 or not finite) or degenerate_input (fewer
  /// than Dim + 1 distinct landmarks, or all collinear / coplanar).
  template <typename D>
  [[nodiscard]] static Status validate(const Eigen::MatrixBase<D>& source,
                                       double regularization = 0) noexcept {
    return Base::validate(source, kernels::ThinPlate{}, regularization);
  }
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
