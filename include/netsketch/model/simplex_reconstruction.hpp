/// @file
/// SimplexReconstruction: the per-frame half shared by NET and blendshapes (Eq. 3-6 on faces).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/core/simplex_least_squares.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Reconstructs a 2 x n face as a convex combination of k example faces: solves Eq. 3 with
/// SimplexLeastSquares and writes Eq. 4, keeping the weights and the residual ||E a - s||^2.
/// K and N (landmarks) may be fixed at compile time, which removes every heap allocation; with
/// Eigen::Dynamic the constructor allocates once. The per-frame call reads the signal one
/// coefficient at a time, so it takes any 2 x n matrix, Map (an engine's interleaved float
/// xy[2n]), block or coefficient-wise expression (a cast, a sum) and never allocates; not a
/// matrix product (`R * points`, Similarity::apply(points)), which Eigen evaluates whole into a
/// heap temporary at every coefficient read: evaluate it into storage first.
template <typename Scalar_, int K = Eigen::Dynamic, int N = Eigen::Dynamic>
class SimplexReconstruction {
 public:
  using Scalar = Scalar_;
  static constexpr int flat_size = flat_size_v<N, 2>;
  using Solver = SimplexLeastSquares<Scalar, K, flat_size>;
  using Weights = typename Solver::Weights;
  using Flat = typename Solver::Point;

  /// Sizes everything for k examples of n landmarks. Throws netsketch::invalid_argument for
  /// sizes that do not fit K or N.
  SimplexReconstruction(Eigen::Index k, Eigen::Index n) : solver_(k, 2 * n) {
    signal_.setZero(2 * n);
    reconstruction_.setZero(2 * n);
    weights_.setConstant(k, Scalar(1) / Scalar(k));
    candidate_ = weights_;
  }

  Eigen::Index examples() const noexcept { return solver_.examples(); }
  Eigen::Index points() const noexcept { return solver_.dimension() / 2; }

  /// Offline: installs E (d x k, columns the example faces flattened x0 y0 x1 y1 ...), the
  /// neutral examples N, the neutral target t and lambda (see SimplexLeastSquares). Never
  /// allocates, never throws.
  template <typename DE, typename DN, typename DT>
  [[nodiscard]] Status set_examples(const Eigen::MatrixBase<DE>& E, const Eigen::MatrixBase<DN>& Nm,
                                    const Eigen::MatrixBase<DT>& t, Scalar lambda) noexcept {
    return solver_.set_examples(E, Nm, t, lambda);
  }

  /// Per frame: the weights for the 2 x n face `signal` and their reconstruction into `out`
  /// (2 x n; may alias `signal`). Returns size_mismatch, non_finite_input (a NaN or infinity in
  /// the signal), not_initialized, or the solver's status; `out`, weights() and residual() are
  /// unchanged unless ok. Never allocates, never throws.
  template <typename DS, typename DO>
  [[nodiscard]] Status reconstruct(const Eigen::MatrixBase<DS>& signal,
                                   const Eigen::MatrixBase<DO>& out_) noexcept {
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    const Eigen::Index n = points();
    if (signal.rows() != 2 || signal.cols() != n || out.rows() != 2 || out.cols() != n)
      return Status::size_mismatch;
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < 2; ++i) {
        const Scalar v = static_cast<Scalar>(signal(i, j));
        if (!netsketch::is_finite(v)) return Status::non_finite_input;
        signal_(2 * j + i) = v;
      }
    // Solve into a member scratch so a failed frame leaves weights_ as they were.
    Status status = solver_.solve(signal_, candidate_);
    if (status != Status::ok) return status;
    status = solver_.combine(candidate_, reconstruction_);
    if (status != Status::ok) return status;
    weights_ = candidate_;
    residual_ = (reconstruction_ - signal_).squaredNorm();
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < 2; ++i)
        out(i, j) = static_cast<typename DO::Scalar>(reconstruction_(2 * j + i));
    return Status::ok;
  }

  /// The weights a of the last successful frame (uniform before the first).
  const Weights& weights() const noexcept { return weights_; }
  /// ||E a - s||^2 of the last successful frame: how far the signal is from the examples' hull.
  Scalar residual() const noexcept { return residual_; }
  Solver& solver() noexcept { return solver_; }
  const Solver& solver() const noexcept { return solver_; }

 private:
  Solver solver_;
  Flat signal_, reconstruction_;
  Weights weights_, candidate_;
  Scalar residual_ = 0;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
