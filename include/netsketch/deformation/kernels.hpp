/// @file
/// The radial kernels phi of the radial-basis warps (RadialBasis, ThinPlateSpline) and of level
/// 2's per-frame CorrespondenceSpline: one definition of each, as functor types.
#pragma once

#include <netsketch/config.hpp>

#include <cmath>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Radial kernels phi, as functor types (no virtuals). Each takes the SQUARED distance r2 (so
/// that no kernel needs a square root it can avoid) and carries a shape parameter `shape` (an
/// inverse length, in the units of the points): phi is evaluated at shape * r. `normalized(s, f)`
/// returns the kernel that, on coordinates divided by s, gives the same interpolant:
/// phi(s r) = f * normalized(r) up to terms the linear tail absorbs exactly. The solver works on
/// normalised coordinates (centred, unit RMS radius) for conditioning and uses it to stay exact.
namespace kernels {

/// phi(r) = exp(-(e r)^2). Positive definite.
struct Gaussian {
  double shape = 1;
  static constexpr const char* name = "gaussian";
  template <typename T>
  T operator()(T r2) const noexcept {
    const T e = static_cast<T>(shape);
    return std::exp(-e * e * r2);
  }
  Gaussian normalized(double s, double& factor) const noexcept {
    factor = 1;
    return Gaussian{shape * s};
  }
};

/// phi(r) = -sqrt(1 + (e r)^2): the multiquadric with the sign that makes it conditionally
/// POSITIVE definite of order 1 (scipy's RBFInterpolator uses the same sign). The interpolant at
/// eta = 0 is the same for either sign; with this one the eta on the diagonal smooths (with
/// +sqrt it drove the system towards singular), and the bending energy is non-negative.
struct Multiquadric {
  double shape = 1;
  static constexpr const char* name = "multiquadric";
  template <typename T>
  T operator()(T r2) const noexcept {
    const T e = static_cast<T>(shape);
    return -std::sqrt(T(1) + e * e * r2);
  }
  Multiquadric normalized(double s, double& factor) const noexcept {
    factor = 1;
    return Multiquadric{shape * s};
  }
};

/// phi(r) = 1 / sqrt(1 + (e r)^2). Positive definite.
struct InverseMultiquadric {
  double shape = 1;
  static constexpr const char* name = "inverse_multiquadric";
  template <typename T>
  T operator()(T r2) const noexcept {
    const T e = static_cast<T>(shape);
    return T(1) / std::sqrt(T(1) + e * e * r2);
  }
  InverseMultiquadric normalized(double s, double& factor) const noexcept {
    factor = 1;
    return InverseMultiquadric{shape * s};
  }
};

/// phi(r) = (e r)^3, the polyharmonic spline of order 3. Conditionally positive definite of
/// order 2 (the linear tail makes it well posed). The shape only rescales the regularisation.
struct Polyharmonic3 {
  double shape = 1;
  static constexpr const char* name = "polyharmonic3";
  template <typename T>
  T operator()(T r2) const noexcept {
    const T e = static_cast<T>(shape);
    return e * e * e * r2 * std::sqrt(r2);
  }
  Polyharmonic3 normalized(double s, double& factor) const noexcept {
    const double es = shape * s;
    factor = es * es * es;
    return Polyharmonic3{1};
  }
};

/// phi(r) = (e r)^2 log(e r), the thin-plate kernel (Eq. 10; used for Dim = 3 too, as the
/// method asks). Conditionally positive definite of order 2. The shape only rescales the
/// regularisation: (e r)^2 log(e r) = e^2 (r^2 log r + r^2 log e), and the second term lies in
/// the span the linear tail annihilates.
struct ThinPlate {
  double shape = 1;
  static constexpr const char* name = "thin_plate";
  template <typename T>
  T operator()(T r2) const noexcept {
    const T e2 = static_cast<T>(shape * shape) * r2;
    return e2 > T(0) ? T(0.5) * e2 * std::log(e2) : T(0);
  }
  ThinPlate normalized(double s, double& factor) const noexcept {
    const double es = shape * s;
    factor = es * es;
    return ThinPlate{1};
  }
};

}  // namespace kernels

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
