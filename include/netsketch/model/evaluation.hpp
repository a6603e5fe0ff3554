/// @file
/// The paper's measures: the reconstruction error (Eq. 13), the square difference rate of a
/// component's area (Eq. 14), and the Gaussian landmark noise of its experiments.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/random.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <vector>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// MSE = (1/N) sum_i ||f_i - r_i||^2 over the N landmarks (columns) of two Dim x N shapes
/// (Eq. 13): the squared distance per point, summed over x and y, so Gaussian noise of variance
/// v on each coordinate of 2D points has an expected MSE of 2v. Throws
/// netsketch::invalid_argument for shapes of different sizes or with no landmark. Never allocates.
template <typename DA, typename DB>
double mean_squared_error(const Eigen::MatrixBase<DA>& reconstruction,
                          const Eigen::MatrixBase<DB>& truth) {
  if (reconstruction.rows() != truth.rows() || reconstruction.cols() != truth.cols() ||
      truth.cols() == 0)
    detail::raise_invalid_argument(
        "mean_squared_error: expected two shapes of one non-empty size, got " +
            std::to_string(reconstruction.rows()) + " x " + std::to_string(reconstruction.cols()) +
            " and " + std::to_string(truth.rows()) + " x " + std::to_string(truth.cols()),
        Status::size_mismatch);
  double sum = 0;
  for (Eigen::Index j = 0; j < truth.cols(); ++j)
    for (Eigen::Index i = 0; i < truth.rows(); ++i) {
      const double e = static_cast<double>(reconstruction(i, j)) - static_cast<double>(truth(i, j));
      sum += e * e;
    }
  return sum / static_cast<double>(truth.cols());
}

/// Adds zero-mean Gaussian noise of `variance` (squared units of the shape, pixels^2 of the
/// canonical 300 x 300 frame in the paper's Fig. 5) to every coordinate, in place. variance 0
/// leaves the shape unchanged (and draws nothing). Throws netsketch::invalid_argument for a
/// negative or non-finite variance. Never allocates.
template <typename D, typename Rng>
void add_gaussian_noise(Eigen::MatrixBase<D>& shape, double variance, Rng& rng) {
  if (!netsketch::is_finite(variance) || variance < 0)
    detail::raise_invalid_argument("add_gaussian_noise: variance: expected a finite value >= 0, got " +
                                       std::to_string(variance),
                                   Status::invalid_parameter);
  if (variance == 0) return;
  // Our normal source, not std::normal_distribution: the same seed gives the same noise (and so
  // the same cross-validated K and lambda) with every standard library (core/random.hpp). The
  // "+ 0.0" is the distribution's mean: with it these are libstdc++'s values to the bit.
  const double deviation = std::sqrt(variance);
  NormalSource noise;
  for (Eigen::Index j = 0; j < shape.cols(); ++j)
    for (Eigen::Index i = 0; i < shape.rows(); ++i)
      shape(i, j) = static_cast<typename D::Scalar>(static_cast<double>(shape(i, j)) +
                                                    (noise(rng) * deviation + 0.0));
}

/// The area enclosed by the polygon through `points` (columns of a 2 x m shape) in order and back
/// to the first, by the shoelace formula; always >= 0. An open curve, such as dlib's five points
/// along an eyebrow, encloses the area between its arc and its chord. Throws
/// netsketch::invalid_argument for a shape that is not 2 x m or has a non-finite coordinate.
/// Never allocates.
template <typename D>
double polygon_area(const Eigen::MatrixBase<D>& points) {
  if (points.rows() != 2)
    detail::raise_invalid_argument(
        "polygon_area: expected 2 x m points, got " + std::to_string(points.rows()) + " rows",
        Status::size_mismatch);
  if (!all_finite(points))
    detail::raise_invalid_argument("polygon_area: a coordinate is not finite",
                                   Status::non_finite_input);
  const Eigen::Index m = points.cols();
  double twice = 0;
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Index k = (j + 1) % m;
    twice += static_cast<double>(points(0, j)) * static_cast<double>(points(1, k)) -
             static_cast<double>(points(0, k)) * static_cast<double>(points(1, j));
  }
  return std::abs(twice) / 2;
}

/// Eq. 14, the square difference rate of one component (the paper's eyebrows):
///   SDR = (Area(X_exp) - Area(X_neu)) / Area(X_neu),
/// X the polygon through `points` (indices into both 2 x n faces, in order; see polygon_area).
/// Signed: a brow that flattens has a negative rate. For an open curve the denominator is the
/// area between arc and chord, small for a flat brow, so the rate of a nearly straight brow is
/// large. Throws netsketch::invalid_argument for faces of different sizes, a non-finite
/// coordinate, fewer than 3 points, an index out of range, or a neutral polygon of zero area (the
/// rate is undefined), naming which.
template <typename DN, typename DE>
double square_difference_rate(const Eigen::MatrixBase<DN>& neutral,
                              const Eigen::MatrixBase<DE>& expression,
                              const std::vector<int>& points) {
  if (neutral.rows() != expression.rows() || neutral.cols() != expression.cols())
    detail::raise_invalid_argument(
        "square_difference_rate: expected two faces of one size, got " +
            std::to_string(neutral.rows()) + " x " + std::to_string(neutral.cols()) + " and " +
            std::to_string(expression.rows()) + " x " + std::to_string(expression.cols()),
        Status::size_mismatch);
  if (!all_finite(neutral) || !all_finite(expression))
    detail::raise_invalid_argument(std::string("square_difference_rate: ") +
                                       (all_finite(neutral) ? "expression" : "neutral") +
                                       ": a coordinate is not finite",
                                   Status::non_finite_input);
  if (points.size() < 3)
    detail::raise_invalid_argument("square_difference_rate: points: expected at least 3, got " +
                                       std::to_string(points.size()),
                                   Status::degenerate_input);
  Eigen::Matrix<double, 2, Eigen::Dynamic> a(2, static_cast<Eigen::Index>(points.size())), b = a;
  for (std::size_t j = 0; j < points.size(); ++j) {
    const int p = points[j];
    if (p < 0 || p >= neutral.cols())
      detail::raise_invalid_argument("square_difference_rate: point index " + std::to_string(p) +
                                         " out of range [0, " + std::to_string(neutral.cols()) + ")",
                                     Status::invalid_parameter);
    a.col(static_cast<Eigen::Index>(j)) = neutral.col(p).template cast<double>();
    b.col(static_cast<Eigen::Index>(j)) = expression.col(p).template cast<double>();
  }
  const double area_neutral = polygon_area(a);
  if (!(area_neutral > 0))
    detail::raise_invalid_argument(
        "square_difference_rate: the neutral polygon has zero area (collinear points)",
        Status::degenerate_input);
  return (polygon_area(b) - area_neutral) / area_neutral;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
