/// @file
/// The paper's reconstruction error (Eq. 13) and the Gaussian landmark noise of its experiments.
#pragma once

#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <string>

namespace netsketch {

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
  if (!std::isfinite(variance) || variance < 0)
    detail::raise_invalid_argument("add_gaussian_noise: variance: expected a finite value >= 0, got " +
                                       std::to_string(variance),
                                   Status::invalid_parameter);
  if (variance == 0) return;
  std::normal_distribution<double> noise(0.0, std::sqrt(variance));
  for (Eigen::Index j = 0; j < shape.cols(); ++j)
    for (Eigen::Index i = 0; i < shape.rows(); ++i)
      shape(i, j) = static_cast<typename D::Scalar>(static_cast<double>(shape(i, j)) + noise(rng));
}

}  // namespace netsketch
