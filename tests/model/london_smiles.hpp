/// @file
/// The 82 London neutral -> smiling pairs as an ExampleSet in the canonical frame (each pair
/// normalised with its neutral face's transform), built once per test run.
#pragma once

#include "random_faces.hpp"
#include "test_data.hpp"

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/model/example_set.hpp>

#include <Eigen/Core>

#include <random>

namespace netsketch_test {

inline const netsketch::ExampleSet<double>& london_smiles() {
  static const netsketch::ExampleSet<double> set = [] {
    const netsketch::Layout layout = netsketch::ibug68();
    netsketch::ExampleSet<double> out;
    for (const std::string& id : london_ids()) {
      const auto pair = netsketch::normalize_pair(london("neutral", id), london("smiling", id), layout);
      out.add(id, "smiling", pair.neutral, pair.expression);
    }
    return out;
  }();
  return set;
}

/// A flat d-vector as a 2 x d/2 shape (x0 y0 x1 y1 ...), copied.
template <typename Scalar, typename D>
Eigen::Matrix<Scalar, 2, Eigen::Dynamic> as_shape(const Eigen::MatrixBase<D>& flat) {
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> s(2, flat.size() / 2);
  for (Eigen::Index i = 0; i < flat.size(); ++i) s(i % 2, i / 2) = static_cast<Scalar>(flat(i));
  return s;
}

/// A 2 x n shape as its flat vector, in long double (the tests' referee precision).
template <typename D>
Eigen::Matrix<long double, Eigen::Dynamic, 1> flat_ld(const Eigen::MatrixBase<D>& shape) {
  Eigen::Matrix<long double, Eigen::Dynamic, 1> v(shape.size());
  for (Eigen::Index j = 0; j < shape.cols(); ++j)
    for (Eigen::Index i = 0; i < 2; ++i) v(2 * j + i) = static_cast<long double>(shape(i, j));
  return v;
}

}  // namespace netsketch_test
