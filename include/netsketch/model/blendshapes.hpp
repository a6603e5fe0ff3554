/// @file
/// Blendshapes: NET's special case 1 (Eq. 5-6), a face's own expression examples blended.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/simplex_reconstruction.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Special case 1 ("known face, unknown expression"): the target's own expression examples
/// S_1..S_K are known, and a new expression is a = argmin ||s - sum a_i S_i||^2 on the simplex
/// (Eq. 5), S_hat = sum a_i S_i (Eq. 6): convex blendshapes. Level 1 of the hierarchy uses it
/// for the source's known expressions. Sizes as in NET.
template <typename Scalar_, int K = Eigen::Dynamic, int N = Eigen::Dynamic>
class Blendshapes {
 public:
  using Scalar = Scalar_;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  using Reconstruction = SimplexReconstruction<Scalar, K, N>;
  using Weights = typename Reconstruction::Weights;

  /// Offline, from the example faces (each 2 x n, one point count). Allocates; throws
  /// netsketch::invalid_argument naming the example for no example, mixed counts, a non-finite
  /// point, or a count that differs from K / N.
  explicit Blendshapes(const std::vector<Face>& examples)
      : reconstruction_(static_cast<Eigen::Index>(examples.size()), checked_points(examples)) {
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> E(2 * examples.front().cols(),
                                                           static_cast<Eigen::Index>(examples.size()));
    for (std::size_t j = 0; j < examples.size(); ++j) {
      check_shape(("Blendshapes: example " + std::to_string(j)).c_str(), examples[j],
                  examples.front().cols());
      E.col(static_cast<Eigen::Index>(j)) = as_flat(examples[j]);
    }
    const Status status = reconstruction_.set_examples(E, E, E.col(0), Scalar(0));
    if (status != Status::ok)
      detail::raise_invalid_argument("Blendshapes: " + std::string(to_string(status)), status);
  }

  /// Per frame (Eq. 5-6): the blend nearest `signal` into `out` (2 x n each; may alias). As
  /// NET::reconstruct: never allocates, never throws, `out` unchanged unless ok.
  template <typename DS, typename DO>
  [[nodiscard]] Status reconstruct(const Eigen::MatrixBase<DS>& signal,
                                   const Eigen::MatrixBase<DO>& out) noexcept {
    return reconstruction_.reconstruct(signal, out);
  }

  const Weights& weights() const noexcept { return reconstruction_.weights(); }
  Scalar residual() const noexcept { return reconstruction_.residual(); }
  Eigen::Index examples() const noexcept { return reconstruction_.examples(); }

 private:
  // The landmark count, after the checks that make examples.front() safe.
  static Eigen::Index checked_points(const std::vector<Face>& examples) {
    if (examples.empty())
      detail::raise_invalid_argument("Blendshapes: examples: expected at least 1 face, got 0",
                                     Status::degenerate_input);
    if (examples.front().cols() == 0)
      detail::raise_invalid_argument("Blendshapes: example 0: expected at least 1 landmark, got 0",
                                     Status::degenerate_input);
    // Here rather than in the solver, whose messages name neither Blendshapes nor the examples
    // and count N in flat coordinates ("SimplexLeastSquares: d: expected 120, got 136").
    if (K != Eigen::Dynamic && static_cast<Eigen::Index>(examples.size()) != K)
      detail::raise_invalid_argument("Blendshapes: examples: expected " + std::to_string(K) +
                                         " faces (the compile-time K), got " +
                                         std::to_string(examples.size()),
                                     Status::size_mismatch);
    if (N != Eigen::Dynamic && examples.front().cols() != N)
      detail::raise_invalid_argument("Blendshapes: example 0: expected " + std::to_string(N) +
                                         " landmarks (the compile-time N), got " +
                                         std::to_string(examples.front().cols()),
                                     Status::size_mismatch);
    return examples.front().cols();
  }

  Reconstruction reconstruction_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
