/// @file
/// Random face-like example matrices for the property tests of the linear models and the QP.
#pragma once

#include <Eigen/Core>

#include <random>

namespace netsketch_test {

/// d x k faces in one frame: a large common part (coordinates about 150 +- 60, like aligned
/// faces) plus per-example detail of size `spread`.
inline Eigen::MatrixXd face_like(std::mt19937& rng, Eigen::Index d, Eigen::Index k, double spread) {
  std::normal_distribution<double> n01;
  const Eigen::VectorXd common =
      Eigen::VectorXd::NullaryExpr(d, [&] { return 150.0 + 60.0 * n01(rng); });
  Eigen::MatrixXd E(d, k);
  for (Eigen::Index j = 0; j < k; ++j)
    E.col(j) = common + Eigen::VectorXd::NullaryExpr(d, [&] { return spread * n01(rng); });
  return E;
}

}  // namespace netsketch_test
