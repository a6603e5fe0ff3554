/// @file
/// OneEuroFilter: the 1 euro filter (Casiez, Roussel and Vogel, CHI 2012) on a set of 2D points,
/// driven by timestamps: heavy smoothing while a point is still (jitter), little while it moves
/// fast (lag).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <cmath>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The filter's knobs. Speeds are in `unit`s per second (a point's 2D speed over `unit`, e.g.
/// the face's eye distance in pixels), so the settings do not depend on the image's size.
struct OneEuroSettings {
  double min_cutoff = 1.0;   ///< Hz: the cutoff of a still point (lower: smoother, more lag)
  double beta = 1.0;         ///< Hz per unit/s: how fast the cutoff rises with the speed
  double d_cutoff = 1.0;     ///< Hz: the cutoff of the speed estimate itself
};

/// Whether the settings are usable: min_cutoff and d_cutoff > 0, beta >= 0, all finite.
constexpr bool valid(const OneEuroSettings& s) noexcept {
  return s.min_cutoff > 0 && s.d_cutoff > 0 && s.beta >= 0 && s.min_cutoff < 1e300 &&
         s.d_cutoff < 1e300 && s.beta < 1e300;
}

/// Per point j of a 2 x n set: the low-passed speed dx_j (cutoff d_cutoff), the cutoff
/// f_j = min_cutoff + beta |dx_j| / unit, and x_hat_j = x_hat_j + alpha(f_j) (x_j - x_hat_j)
/// with alpha(f) = 1 / (1 + 1 / (2 pi f dt)). Each point has its own settings (a face's regions
/// want different ones: a mouth moves faster than a contour). The first sample, and the first
/// after reset(), passes unchanged.
template <typename Scalar>
class OneEuroFilter {
 public:
  using Points = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;

  /// Offline: one settings index per point into `settings` (allocates).
  OneEuroFilter() = default;
  OneEuroFilter(Eigen::Index points, double unit) { resize(points, unit); }

  void resize(Eigen::Index points, double unit) {
    x_.setZero(2, points);
    dx_.setZero(2, points);
    min_cutoff_.setConstant(points, 1.0);
    beta_.setConstant(points, 1.0);
    d_cutoff_.setConstant(points, 1.0);
    unit_ = unit;
    started_ = false;
  }

  /// Offline or between frames: point j's settings. Never allocates.
  void set(Eigen::Index j, const OneEuroSettings& s) noexcept {
    min_cutoff_(j) = s.min_cutoff;
    beta_(j) = s.beta;
    d_cutoff_(j) = s.d_cutoff;
  }

  /// The next sample, taken at `time` seconds (strictly after the previous one; a time that does
  /// not advance returns invalid_parameter and changes nothing), into `out` (may alias `x`).
  /// size_mismatch or non_finite_input otherwise. Never allocates, never throws.
  template <typename DX, typename DO>
  [[nodiscard]] Status filter(const Eigen::MatrixBase<DX>& x, double time,
                              const Eigen::MatrixBase<DO>& out_) noexcept {
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    if (x.rows() != 2 || x.cols() != x_.cols() || out.rows() != 2 || out.cols() != x_.cols())
      return Status::size_mismatch;
    if (!all_finite(x) || !netsketch::is_finite(time)) return Status::non_finite_input;
    if (!started_) {
      x_ = x.template cast<Scalar>();
      dx_.setZero();
      time_ = time;
      started_ = true;
      out = x_;
      return Status::ok;
    }
    const double dt = time - time_;
    if (!(dt > 0)) return Status::invalid_parameter;
    for (Eigen::Index j = 0; j < x_.cols(); ++j) {
      const Eigen::Matrix<Scalar, 2, 1> xj = x.col(j).template cast<Scalar>();
      const Eigen::Matrix<Scalar, 2, 1> speed = (xj - x_.col(j)) / static_cast<Scalar>(dt);
      dx_.col(j) += static_cast<Scalar>(alpha(d_cutoff_(j), dt)) * (speed - dx_.col(j));
      const double cutoff =
          min_cutoff_(j) + beta_(j) * static_cast<double>(dx_.col(j).norm()) / unit_;
      x_.col(j) += static_cast<Scalar>(alpha(cutoff, dt)) * (xj - x_.col(j));
    }
    time_ = time;
    out = x_;
    return Status::ok;
  }

  /// The next sample starts the filter again (after a loss of tracking). Never allocates.
  void reset() noexcept { started_ = false; }
  bool started() const noexcept { return started_; }

  /// The smoothing factor of a first-order low-pass at `cutoff` Hz for a step of dt seconds.
  static double alpha(double cutoff, double dt) noexcept {
    const double tau = 1.0 / (2.0 * 3.14159265358979323846 * cutoff);
    return 1.0 / (1.0 + tau / dt);
  }

 private:
  Points x_, dx_;
  Eigen::VectorXd min_cutoff_, beta_, d_cutoff_;
  double unit_ = 1, time_ = 0;
  bool started_ = false;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
