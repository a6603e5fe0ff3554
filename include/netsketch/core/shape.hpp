/// @file
/// Shape<Scalar, N, Dim>: a column per landmark, and the flat-vector view the models work on.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <cmath>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// N landmarks in Dim dimensions, one column per landmark. Column-major storage makes the memory
/// an engine's interleaved `x0 y0 x1 y1 ...` buffer, so `map_interleaved` views it without a copy.
/// N may be Eigen::Dynamic.
template <typename Scalar, int N = Eigen::Dynamic, int Dim = 2>
using Shape = Eigen::Matrix<Scalar, Dim, N>;

/// Compile-time size of the flat vector of a Shape (Dim * N, or Dynamic).
template <int N, int Dim>
inline constexpr int flat_size_v = (N == Eigen::Dynamic) ? Eigen::Dynamic : N * Dim;

/// The flat vector the models stack as columns: (x0, y0, x1, y1, ...).
template <typename Scalar, int N = Eigen::Dynamic, int Dim = 2>
using FlatShape = Eigen::Matrix<Scalar, flat_size_v<N, Dim>, 1>;

/// View a shape as its flat vector, without a copy. Never allocates, never throws.
template <typename Scalar, int N, int Dim, int Options, int MaxN>
Eigen::Map<FlatShape<Scalar, N, Dim>> as_flat(
    Eigen::Matrix<Scalar, Dim, N, Options, Dim, MaxN>& shape) noexcept {
  return Eigen::Map<FlatShape<Scalar, N, Dim>>(shape.data(), shape.size());
}
template <typename Scalar, int N, int Dim, int Options, int MaxN>
Eigen::Map<const FlatShape<Scalar, N, Dim>> as_flat(
    const Eigen::Matrix<Scalar, Dim, N, Options, Dim, MaxN>& shape) noexcept {
  return Eigen::Map<const FlatShape<Scalar, N, Dim>>(shape.data(), shape.size());
}

/// View a flat vector (or any contiguous buffer) of `count` landmarks as a shape, without a copy.
/// This is how an engine's interleaved `float xy[2 * N]` enters the library.
template <int N = Eigen::Dynamic, int Dim = 2, typename Scalar>
Eigen::Map<Shape<Scalar, N, Dim>> map_interleaved(Scalar* xy, Eigen::Index count = N) noexcept {
  return Eigen::Map<Shape<Scalar, N, Dim>>(xy, Dim, count);
}
template <int N = Eigen::Dynamic, int Dim = 2, typename Scalar>
Eigen::Map<const Shape<Scalar, N, Dim>> map_interleaved(const Scalar* xy,
                                                        Eigen::Index count = N) noexcept {
  return Eigen::Map<const Shape<Scalar, N, Dim>>(xy, Dim, count);
}

/// True when every coordinate is finite. Never allocates, never throws.
template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  // Not Eigen's m.allFinite(), which -ffast-math folds to true: is_finite() reads the bits, and
  // engines do build with -ffast-math (core/finite.hpp).
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!netsketch::is_finite(m(i, j))) return false;
  return true;
}

/// Validator: `ok`, `non_finite_input` or `size_mismatch` (when `expected_count` >= 0 and the
/// shape has another number of landmarks). Never allocates, never throws.
template <typename Derived>
Status validate_shape(const Eigen::MatrixBase<Derived>& shape,
                      Eigen::Index expected_count = -1) noexcept {
  if (expected_count >= 0 && shape.cols() != expected_count) return Status::size_mismatch;
  return all_finite(shape) ? Status::ok : Status::non_finite_input;
}

/// Throwing check for offline code: names the argument, the expected landmark count and the first
/// non-finite landmark ("source: expected 68 landmarks, got 67"; "target: landmark 12 is not finite").
template <typename Derived>
void check_shape(const char* name, const Eigen::MatrixBase<Derived>& shape,
                 Eigen::Index expected_count = -1) {
  if (expected_count >= 0 && shape.cols() != expected_count)
    detail::raise_invalid_argument(std::string(name) + ": expected " +
                                       std::to_string(expected_count) + " landmarks, got " +
                                       std::to_string(shape.cols()),
                                   Status::size_mismatch);
  for (Eigen::Index j = 0; j < shape.cols(); ++j)
    for (Eigen::Index i = 0; i < shape.rows(); ++i)
      if (!netsketch::is_finite(shape(i, j)))
        detail::raise_invalid_argument(std::string(name) + ": landmark " + std::to_string(j) +
                                           " is not finite",
                                       Status::non_finite_input);
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
