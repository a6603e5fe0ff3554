/// @file
/// NET<Deformation>: the neighbor-expression transfer model (Eq. 3-4, special case 2 = Eq. 8).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/core/simplex_least_squares.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_set.hpp>
#include <netsketch/model/net_parameters.hpp>
#include <netsketch/model/neighbour_examples.hpp>
#include <netsketch/model/simplex_reconstruction.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The NET model for one target neutral face.
///
/// Offline (constructor): the k nearest neighbours of the target neutral among the example
/// neutrals, each neighbour's expression function F_i (the Deformation policy: Offset,
/// ThinPlateSpline, RadialBasis, ParabolaOffset) fitted to its own pair and applied to the
/// target, and the QP's fixed part H = 2(Ec'Ec + lambda Nc'Nc). Per frame (reconstruct): the
/// weights a of Eq. 3 for the noisy expression face s, and S_hat = sum a_i F_i(S_tar^neu)
/// (Eq. 4). Works on whole faces or on one component: it sees whatever point set the
/// ExampleSet holds (ExampleDatabase::component gives component sets).
///
/// K (neighbours) and N (landmarks) may be fixed at compile time (`NET<Offset<float, 68>, 10,
/// 68>`): then nothing on the per-frame path touches the heap, and the constructor checks the
/// run-time sizes against them.
template <typename Deformation, int K = Eigen::Dynamic, int N = Eigen::Dynamic>
class NET {
 public:
  using Scalar = typename Deformation::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  using Reconstruction = SimplexReconstruction<Scalar, K, N>;
  using Weights = typename Reconstruction::Weights;

  /// Offline. `examples` and `target_neutral` (2 x n) must be in one frame (the canonical face
  /// frame, or a component's). Allocates; throws netsketch::invalid_argument naming the problem:
  /// k outside [1, examples] or not K, n not N, lambda negative or not finite, a non-finite or
  /// wrongly sized target, an F_i that cannot be fitted.
  template <typename DT, typename Factory = ConstructFrom<Deformation>>
  NET(const ExampleSet<Scalar>& examples, const Eigen::MatrixBase<DT>& target_neutral,
      const NETParameters& parameters, const Factory& make = Factory{})
      : parameters_(checked(parameters, examples)),
        // Checked before the copy: target_ has 2 rows at compile time, so copying a 3 x n (or a
        // transposed n x 2) Dynamic matrix into it would trip Eigen's resize assertion instead of
        // throwing.
        target_(checked_target(target_neutral).template cast<Scalar>()),
        neighbours_(synthesize_neighbour_examples<Deformation>(examples, target_neutral,
                                                               parameters.k, make)),
        reconstruction_(parameters.k, examples.points()) {
    const Status status = reconstruction_.set_examples(
        neighbours_.synthesized, neighbours_.neutral, as_flat(target_),
        static_cast<Scalar>(parameters_.lambda));
    if (status != Status::ok)
      detail::raise_invalid_argument("NET: the synthesised examples give no valid QP (lambda " +
                                         std::to_string(parameters_.lambda) + "): " +
                                         std::string(to_string(status)),
                                     status);
  }

  /// Per frame (Eq. 3-4): reconstructs the noisy expression face `noisy` (2 x n, the target's
  /// frame) into `out` (2 x n; may alias `noisy`; a Map of an engine buffer works). Warm-starts
  /// from the previous frame. Returns size_mismatch, non_finite_input or the solver's status;
  /// `out`, weights() and residual() are unchanged unless ok. Never allocates (for `noisy` a
  /// matrix, Map, block or coefficient-wise expression, not a matrix product: see
  /// SimplexReconstruction), never throws.
  template <typename DS, typename DO>
  [[nodiscard]] Status reconstruct(const Eigen::MatrixBase<DS>& noisy,
                                   const Eigen::MatrixBase<DO>& out) noexcept {
    return reconstruction_.reconstruct(noisy, out);
  }

  /// Special case 2 (Eq. 8, "known expression, unknown face"): weights from the neutral
  /// similarity alone, a = argmin ||S_tar^neu - sum a_i S_i^neu||^2 on the simplex, and
  /// S = sum a_i F_i(S_tar^neu): the examples' expression synthesised for the target. With k = 1
  /// this is the nearest neighbour's F applied to the target. Offline: allocates; throws if the
  /// QP fails (it cannot for finite examples). `weights`, when given, receives a.
  Face synthesize(Eigen::Matrix<Scalar, Eigen::Dynamic, 1>* weights = nullptr) const {
    const Eigen::Index k = parameters_.k;
    SimplexLeastSquares<Scalar> neutral_fit(k, neighbours_.neutral.rows());
    Status status = neutral_fit.set_examples(neighbours_.neutral);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> a(k);
    if (status == Status::ok) status = neutral_fit.solve(as_flat(target_), a);
    if (status != Status::ok)
      detail::raise_invalid_argument("NET::synthesize: " + std::string(to_string(status)), status);
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> flat = neighbours_.synthesized * a;
    if (weights) *weights = a;
    return Eigen::Map<const Face>(flat.data(), 2, target_.cols());
  }

  /// The weights a of the last successful frame (uniform before the first).
  const Weights& weights() const noexcept { return reconstruction_.weights(); }
  /// ||E a - s||^2 of the last frame: the squared distance of the signal from the synthesised
  /// examples' hull at the chosen weights.
  Scalar residual() const noexcept { return reconstruction_.residual(); }
  /// The neighbours (indices into the ExampleSet given to the constructor), nearest first.
  const Neighbours& neighbours() const noexcept { return neighbours_.neighbours; }
  /// F_j(S_tar^neu) for neighbour j (in neighbours() order). Allocates; throws
  /// netsketch::invalid_argument for j outside [0, k).
  Face synthesized(Eigen::Index j) const {
    if (j < 0 || j >= neighbours_.synthesized.cols())
      detail::raise_invalid_argument("NET::synthesized: j: expected a value in [0, " +
                                         std::to_string(neighbours_.synthesized.cols()) +
                                         "), got " + std::to_string(j),
                                     Status::invalid_parameter);
    return Eigen::Map<const Face>(neighbours_.synthesized.col(j).data(), 2, target_.cols());
  }
  const NeighbourExamples<Scalar>& examples() const noexcept { return neighbours_; }
  /// The per-frame half (the QP on the synthesised examples, its warm start, the last weights):
  /// a copy of it reconstructs exactly as reconstruct() does, so a NET shared read-only by
  /// several performers gives each its own (ComponentNets::State).
  const Reconstruction& reconstruction() const noexcept { return reconstruction_; }
  const NETParameters& parameters() const noexcept { return parameters_; }
  const Face& target_neutral() const noexcept { return target_; }
  Eigen::Index points() const noexcept { return target_.cols(); }

 private:
  static const NETParameters& checked(const NETParameters& p, const ExampleSet<Scalar>& examples) {
    // Representable in the Scalar too: 1e39 is a finite double but beyond float (the cast
    // would be undefined, in practice +inf, which the QP rejects as an anonymous
    // invalid_parameter).
    if (!netsketch::is_finite(p.lambda) || p.lambda < 0 ||
        p.lambda > static_cast<double>(std::numeric_limits<Scalar>::max()))
      detail::raise_invalid_argument("NET: lambda: expected a finite value >= 0 (in the model's "
                                         "Scalar), got " + std::to_string(p.lambda),
                                     Status::invalid_parameter);
    if (K != Eigen::Dynamic && p.k != K)
      detail::raise_invalid_argument("NET: k: expected " + std::to_string(K) +
                                         " (the compile-time K), got " + std::to_string(p.k),
                                     Status::size_mismatch);
    // An empty set is reported by synthesize_neighbour_examples ("expected at least 1 example
    // pair"), not as a set of 0 landmarks.
    if (N != Eigen::Dynamic && !examples.empty() && examples.points() != N)
      detail::raise_invalid_argument("NET: examples: expected " + std::to_string(N) +
                                         " landmarks (the compile-time N), got " +
                                         std::to_string(examples.points()),
                                     Status::size_mismatch);
    return p;
  }

  template <typename DT>
  static const Eigen::MatrixBase<DT>& checked_target(const Eigen::MatrixBase<DT>& target) {
    if (target.rows() != 2)
      detail::raise_invalid_argument("NET: target neutral: expected 2 rows, got " +
                                         std::to_string(target.rows()),
                                     Status::size_mismatch);
    return target;
  }

  NETParameters parameters_;
  Face target_;
  NeighbourExamples<Scalar> neighbours_;
  Reconstruction reconstruction_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
