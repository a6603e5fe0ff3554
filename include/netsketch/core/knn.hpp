/// @file
/// The K nearest columns of a matrix to a query vector (NET's neighbour candidates).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The k nearest neighbours, nearest first, with their squared Euclidean distances.
struct Neighbours {
  std::vector<Eigen::Index> index;
  std::vector<double> squared_distance;
};

/// The k columns of `columns` (d x n) nearest to `query` (d) in Euclidean distance, nearest
/// first; equal distances keep the lower index first, so the choice is deterministic. Offline:
/// allocates the result; throws netsketch::invalid_argument when k is outside [1, n], the sizes
/// differ, or an input is not finite.
template <typename DC, typename DQ>
Neighbours nearest_neighbours(const Eigen::MatrixBase<DC>& columns,
                              const Eigen::MatrixBase<DQ>& query, Eigen::Index k) {
  const Eigen::Index n = columns.cols();
  if (k < 1 || k > n)
    detail::raise_invalid_argument("nearest_neighbours: k: expected a value in [1, " +
                                       std::to_string(n) + "], got " + std::to_string(k),
                                   Status::invalid_parameter);
  if (query.size() != columns.rows())
    detail::raise_invalid_argument("nearest_neighbours: query: expected " +
                                       std::to_string(columns.rows()) + " values, got " +
                                       std::to_string(query.size()),
                                   Status::size_mismatch);
  std::vector<double> distance(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) {
    double sum = 0;
    for (Eigen::Index i = 0; i < columns.rows(); ++i) {
      const double e = static_cast<double>(columns(i, j)) - static_cast<double>(query(i));
      sum += e * e;
    }
    if (!netsketch::is_finite(sum))
      detail::raise_invalid_argument("nearest_neighbours: column " + std::to_string(j) +
                                         " or the query is not finite",
                                     Status::non_finite_input);
    distance[static_cast<std::size_t>(j)] = sum;
  }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return distance[static_cast<std::size_t>(a)] < distance[static_cast<std::size_t>(b)];
  });
  Neighbours out;
  out.index.assign(order.begin(), order.begin() + k);
  for (Eigen::Index j : out.index) out.squared_distance.push_back(distance[static_cast<std::size_t>(j)]);
  return out;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
