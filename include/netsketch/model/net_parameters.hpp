/// @file
/// NET's parameters and the settings of their selection: plain data, apart from the model and the
/// cross-validation, so that settings structs (TransferSettings) can hold them without either.
#pragma once

#include <netsketch/config.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// NET's two free parameters. The paper uses k = 10, lambda = 1; they do not transfer to other
/// data by themselves (docs/results.md), which is what select_parameters() is for.
struct NETParameters {
  Eigen::Index k = 10;  ///< neighbours among the example neutral faces
  double lambda = 1.0;  ///< weight of the neutral-similarity term of Eq. 3, >= 0
};

/// The grid and the experiment of select_parameters().
struct SelectionSettings {
  std::vector<Eigen::Index> k{1, 2, 3, 5, 10, 20, 40, 80};       ///< candidate K (clipped to the fold's size)
  std::vector<double> lambda{0.0, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0};  ///< candidate lambda
  double variance = 8.0;     ///< reference noise variance (squared units of the set's frame)
  int trials = 2;            ///< noise draws per held-out pair
  std::uint64_t seed = 1;    ///< of the noise
  Eigen::Index folds = 0;    ///< held-out identities: 0 = every identity, else this many, evenly spaced
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
