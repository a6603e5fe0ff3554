/// @file
/// CorrespondenceSpline: a thin-plate spline refitted every frame between two point sets that
/// BOTH change (level 2's T_exp, Eq. 9-10), without allocating. Its kernel and set-up precision
/// are ThinPlateSpline's (kernels::ThinPlate, detail::setup_real_t); only the solve differs.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/deformation/kernels.hpp>
#include <netsketch/detail/setup_real.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>
#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The regularised thin-plate spline T with T(u_m) ~ v_m (Eq. 9-10, phi(r) = r^2 log r) for n
/// correspondences whose SOURCE points change every frame: ThinPlateSpline factors its system
/// once for fixed sources, this one re-forms and re-factors the (n + 3) x (n + 3) bordered system
/// per frame into storage sized once, in the constructor.
///
/// The source points are centred and scaled to unit RMS radius first (the kernel is not scale
/// invariant, and this keeps the system's conditioning independent of the frame), and the spline
/// is fitted to the displacement v - u, so the large common part of pixel coordinates never
/// enters the solve. `regularization` (eta, in those normalised units) must be > 0: it keeps the
/// system regular when sample points coincide (a closed mouth's upper and lower arcs) and smooths
/// the map against tracker noise.
template <typename Scalar_>
class CorrespondenceSpline {
 public:
  using Scalar = Scalar_;
  using Points = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;

  /// Offline: storage for n correspondences. Throws netsketch::invalid_argument for n < 3 or a
  /// regularisation that is not finite and > 0.
  CorrespondenceSpline(Eigen::Index n, double regularization)
      : n_(n), eta_(static_cast<Real>(regularization)) {
    if (n < 3)
      detail::raise_invalid_argument("CorrespondenceSpline: n: expected at least 3 points, got " +
                                         std::to_string(n),
                                     Status::degenerate_input);
    if (!netsketch::is_finite(regularization) || regularization <= 0)
      detail::raise_invalid_argument(
          "CorrespondenceSpline: regularization: expected a finite value > 0, got " +
              std::to_string(regularization),
          Status::invalid_parameter);
    system_.setZero(n + 3, n + 3);
    rhs_.setZero(n + 3, 2);
    coefficients_.setZero(n + 3, 2);
    solution_.setZero(n + 3, 2);
    centres_.setZero(2, n);
    lu_ = Eigen::PartialPivLU<Matrix>(n + 3);
  }

  Eigen::Index size() const noexcept { return n_; }

  /// Per frame: fits T from `source` to `target` (2 x n each). Returns size_mismatch,
  /// non_finite_input, degenerate_input (all source points coincide) or not_converged (the
  /// factorisation produced non-finite coefficients); the previous fit stays in force on error.
  /// Never allocates, never throws.
  template <typename DU, typename DV>
  [[nodiscard]] Status fit(const Eigen::MatrixBase<DU>& source,
                           const Eigen::MatrixBase<DV>& target) noexcept {
    if (source.rows() != 2 || target.rows() != 2 || source.cols() != n_ || target.cols() != n_)
      return Status::size_mismatch;
    if (!all_finite(source) || !all_finite(target)) return Status::non_finite_input;
    Vec2 centre = Vec2::Zero();
    for (Eigen::Index j = 0; j < n_; ++j) centre += source.col(j).template cast<Real>();
    centre /= static_cast<Real>(n_);
    Real spread = 0;
    for (Eigen::Index j = 0; j < n_; ++j)
      spread += (source.col(j).template cast<Real>() - centre).squaredNorm();
    spread = std::sqrt(spread / static_cast<Real>(n_));
    if (!(spread > std::numeric_limits<Real>::min() * 1e6)) return Status::degenerate_input;

    for (Eigen::Index j = 0; j < n_; ++j)
      centres_.col(j) = (source.col(j).template cast<Real>() - centre) / spread;
    for (Eigen::Index i = 0; i < n_; ++i) {
      system_(i, i) = eta_;
      for (Eigen::Index j = i + 1; j < n_; ++j)
        system_(i, j) = system_(j, i) = kernel((centres_.col(i) - centres_.col(j)).squaredNorm());
      system_(i, n_) = system_(n_, i) = 1;
      system_(i, n_ + 1) = system_(n_ + 1, i) = centres_(0, i);
      system_(i, n_ + 2) = system_(n_ + 2, i) = centres_(1, i);
      rhs_(i, 0) = static_cast<Real>(target(0, i)) - static_cast<Real>(source(0, i));
      rhs_(i, 1) = static_cast<Real>(target(1, i)) - static_cast<Real>(source(1, i));
    }
    system_.template bottomRightCorner<3, 3>().setZero();
    rhs_.template bottomRows<3>().setZero();
    lu_.compute(system_);
    solution_.noalias() = lu_.solve(rhs_);
    for (Eigen::Index i = 0; i < solution_.size(); ++i)
      if (!netsketch::is_finite(solution_.data()[i])) return Status::not_converged;
    coefficients_ = solution_;
    centre_ = centre;
    spread_ = spread;
    fitted_ = true;
    return Status::ok;
  }

  /// Per frame: out = T(query) (2 x m each; out may alias query). Returns not_initialized before
  /// the first successful fit, size_mismatch, non_finite_input; `out` unchanged on error. Never
  /// allocates, never throws.
  template <typename DQ, typename DO>
  [[nodiscard]] Status apply(const Eigen::MatrixBase<DQ>& query,
                             const Eigen::MatrixBase<DO>& out_) const noexcept {
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    if (!fitted_) return Status::not_initialized;
    if (query.rows() != 2 || out.rows() != 2 || out.cols() != query.cols())
      return Status::size_mismatch;
    if (!all_finite(query)) return Status::non_finite_input;
    for (Eigen::Index q = 0; q < query.cols(); ++q) {
      const Vec2 p = query.col(q).template cast<Real>();
      const Vec2 x = (p - centre_) / spread_;
      Vec2 d = coefficients_.row(n_).transpose() + x(0) * coefficients_.row(n_ + 1).transpose() +
               x(1) * coefficients_.row(n_ + 2).transpose();
      for (Eigen::Index i = 0; i < n_; ++i)
        d += kernel((x - centres_.col(i)).squaredNorm()) * coefficients_.row(i).transpose();
      out(0, q) = static_cast<typename DO::Scalar>(p(0) + d(0));
      out(1, q) = static_cast<typename DO::Scalar>(p(1) + d(1));
    }
    return Status::ok;
  }

 private:
  using Real = detail::setup_real_t<Scalar>;
  using Matrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec2 = Eigen::Matrix<Real, 2, 1>;

  // r^2 log r from r^2, in the normalised coordinates (shape 1: the frame's scale is divided out).
  static Real kernel(Real r2) noexcept { return kernels::ThinPlate{}(r2); }

  Eigen::Index n_;
  Real eta_;
  Matrix system_, rhs_, solution_, coefficients_;
  Eigen::Matrix<Real, 2, Eigen::Dynamic> centres_;
  Eigen::PartialPivLU<Matrix> lu_;
  Vec2 centre_ = Vec2::Zero();
  Real spread_ = 1;
  bool fitted_ = false;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
