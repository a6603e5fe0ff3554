/// @file
/// Choosing NET's K and lambda by leave-one-out cross-validation inside the example database.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/core/simplex_least_squares.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/example_set.hpp>
#include <netsketch/model/neighbour_examples.hpp>
#include <netsketch/model/net.hpp>
#include <netsketch/model/net_parameters.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// What select_parameters() chose, and the whole table it chose from.
struct Selection {
  Eigen::Index k = 0;
  double lambda = 0;
  double mse = 0;                       ///< mean MSE (Eq. 13) of the choice over folds and trials
  std::vector<Eigen::Index> k_grid;     ///< the K values tried (after clipping), rows of `table`
  std::vector<double> lambda_grid;      ///< columns of `table`
  Eigen::MatrixXd table;                ///< mean MSE per (K, lambda)
  Eigen::Index folds = 0;               ///< identities held out
  Eigen::Index pairs = 0;               ///< held-out pairs evaluated (over all folds)
  double variance = 0;                  ///< the reference noise it was measured at
};

namespace detail {

inline void check_selection_settings(const SelectionSettings& s) {
  if (s.k.empty() || s.lambda.empty())
    raise_invalid_argument("select_parameters: expected at least one candidate K and lambda",
                           Status::invalid_parameter);
  for (Eigen::Index k : s.k)
    if (k < 1)
      raise_invalid_argument("select_parameters: k: expected values >= 1, got " + std::to_string(k),
                             Status::invalid_parameter);
  for (double l : s.lambda)
    if (!netsketch::is_finite(l) || l < 0)
      raise_invalid_argument("select_parameters: lambda: expected finite values >= 0, got " +
                                 std::to_string(l),
                             Status::invalid_parameter);
  if (!netsketch::is_finite(s.variance) || s.variance < 0)
    raise_invalid_argument("select_parameters: variance: expected a finite value >= 0, got " +
                               std::to_string(s.variance),
                           Status::invalid_parameter);
  if (s.trials < 1)
    raise_invalid_argument("select_parameters: trials: expected >= 1, got " +
                               std::to_string(s.trials),
                           Status::invalid_parameter);
  if (s.folds < 0)
    raise_invalid_argument("select_parameters: folds: expected >= 0, got " +
                               std::to_string(s.folds),
                           Status::invalid_parameter);
}

/// `count` of `all`, evenly spaced (all of them when count is 0 or too large).
inline std::vector<std::string> spaced(const std::vector<std::string>& all, Eigen::Index count) {
  const auto n = static_cast<Eigen::Index>(all.size());
  if (count <= 0 || count >= n) return all;
  std::vector<std::string> out;
  for (Eigen::Index i = 0; i < count; ++i)
    out.push_back(all[static_cast<std::size_t>((i * n) / count)]);
  return out;
}

}  // namespace detail

/// Chooses NET's K and lambda for `examples` by leave-one-identity-out cross-validation inside
/// that set alone: each fold holds out every pair of one identity, builds NET for each held-out
/// neutral face from the remaining pairs, reconstructs the held-out expression face after
/// Gaussian noise of `settings.variance`, and scores the MSE (Eq. 13) against the clean face.
/// The (K, lambda) of least mean MSE wins (ties: the earlier grid entry). Pass a set that does
/// not contain the faces you will evaluate on: the choice must never see them.
///
/// The neighbours are sorted by distance, so NET with K neighbours uses the first K columns of
/// the largest K's synthesised examples: each held-out pair builds F_i once for the largest K,
/// and every (K, lambda) costs one QP set-up. Offline: allocates; throws
/// netsketch::invalid_argument for a bad grid, fewer than two identities, or an F_i that cannot
/// be fitted.
template <typename Deformation, typename Factory = ConstructFrom<Deformation>>
Selection select_parameters(const ExampleSet<typename Deformation::Scalar>& examples,
                            const SelectionSettings& settings, const Factory& make = Factory{}) {
  using Scalar = typename Deformation::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  detail::check_selection_settings(settings);
  // Each lambda goes to the QP as a Scalar: one beyond it (1e39 for float) would cast to +inf
  // (undefined behaviour) and fail as an anonymous "fold: invalid_parameter".
  for (double l : settings.lambda)
    if (l > static_cast<double>(std::numeric_limits<Scalar>::max()))
      detail::raise_invalid_argument(
          "select_parameters: lambda: expected values representable in the Scalar, got " +
              std::to_string(l),
          Status::invalid_parameter);
  const std::vector<std::string> identities = examples.identities();
  if (identities.size() < 2)
    detail::raise_invalid_argument(
        "select_parameters: expected example pairs of at least 2 identities, got " +
            std::to_string(identities.size()),
        Status::degenerate_input);

  Selection out;
  out.variance = settings.variance;
  out.lambda_grid = settings.lambda;
  // The smallest fold (the set without its largest identity) bounds every K.
  Eigen::Index smallest_rest = examples.size();
  for (const std::string& id : identities)
    smallest_rest = std::min(smallest_rest, examples.without_identity(id).size());
  for (Eigen::Index k : settings.k) {
    const Eigen::Index clipped = std::min(k, smallest_rest);
    if (std::find(out.k_grid.begin(), out.k_grid.end(), clipped) == out.k_grid.end())
      out.k_grid.push_back(clipped);
  }
  const Eigen::Index k_max = *std::max_element(out.k_grid.begin(), out.k_grid.end());
  const auto rows = static_cast<Eigen::Index>(out.k_grid.size());
  const auto cols = static_cast<Eigen::Index>(out.lambda_grid.size());
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(rows, cols);
  std::mt19937_64 rng(settings.seed);
  Eigen::Index samples = 0;

  for (const std::string& id : detail::spaced(identities, settings.folds)) {
    const ExampleSet<Scalar> rest = examples.without_identity(id);
    const ExampleSet<Scalar> held = examples.of_identity(id);
    ++out.folds;
    for (Eigen::Index p = 0; p < held.size(); ++p) {
      ++out.pairs;
      const Face& truth = held.expression(p);
      std::vector<Face> noisy(static_cast<std::size_t>(settings.trials), truth);
      for (Face& face : noisy) add_gaussian_noise(face, settings.variance, rng);
      const NeighbourExamples<Scalar> all =
          synthesize_neighbour_examples<Deformation>(rest, held.neutral(p), k_max, make);
      const auto target = as_flat(held.neutral(p));
      Eigen::Matrix<Scalar, Eigen::Dynamic, 1> a, reconstruction(truth.size());
      for (Eigen::Index r = 0; r < rows; ++r) {
        const Eigen::Index k = out.k_grid[static_cast<std::size_t>(r)];
        for (Eigen::Index c = 0; c < cols; ++c) {
          SimplexLeastSquares<Scalar> fit(k, truth.size());
          Status status = fit.set_examples(all.synthesized.leftCols(k), all.neutral.leftCols(k),
                                           target, static_cast<Scalar>(out.lambda_grid[static_cast<std::size_t>(c)]));
          a.resize(k);
          for (const Face& face : noisy) {
            if (status == Status::ok) status = fit.solve(as_flat(face), a);
            if (status == Status::ok) status = fit.combine(a, reconstruction);
            if (status != Status::ok)
              detail::raise_invalid_argument("select_parameters: fold '" + id + "': " +
                                                 std::string(to_string(status)),
                                             status);
            sum(r, c) += mean_squared_error(
                Eigen::Map<const Face>(reconstruction.data(), 2, truth.cols()), truth);
          }
        }
      }
      samples += settings.trials;
    }
  }
  out.table = sum / static_cast<double>(samples);
  Eigen::Index best_r = 0, best_c = 0;
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c)
      if (out.table(r, c) < out.table(best_r, best_c)) {
        best_r = r;
        best_c = c;
      }
  out.k = out.k_grid[static_cast<std::size_t>(best_r)];
  out.lambda = out.lambda_grid[static_cast<std::size_t>(best_c)];
  out.mse = out.table(best_r, best_c);
  return out;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
