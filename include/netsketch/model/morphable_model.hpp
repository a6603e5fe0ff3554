/// @file
/// MorphableModel: the morphable-model baseline (Eq. 1-2), the projection of a face onto the
/// affine hull of all example expression faces.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/detail/report.hpp>
#include <netsketch/detail/setup_real.hpp>
#include <netsketch/detail/shape_model.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_set.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>
#include <Eigen/SVD>

#include <algorithm>
#include <limits>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The morphable model of the paper's comparison (Eq. 1-2): every frame,
///   a = argmin_a ||E a - s||^2   s.t.  sum_i a_i = 1,     reconstruction E a,
/// over ALL K example expression faces E = [S_1 ... S_K] (d x K, d = 2n), weights free in sign.
/// Unlike NET there is no similarity term, no expression-function transfer and no simplex bound.
///
/// Why the closed form below: on the affine hull E a = m + Ec a for 1'a = 1, with m the mean
/// column and Ec = E - m 1', and Ec 1 = 0. So the problem is the unconstrained least squares
/// min ||Ec z - (s - m)|| with a = 1/K + z. Its minimum-norm solution z = Ec^+ (s - m) is
/// orthogonal to 1, so a keeps sum 1 and is itself the minimum-norm optimal weight vector; E a
/// is the orthogonal projection of s onto the affine hull, unique even when E is rank deficient
/// (K > d, duplicated or affinely dependent examples: the normal case per component, where the
/// 82 London smiles meet d <= 40 coordinates). With the thin SVD Ec = U Sigma V', per frame
///   c = U' (s - m),   out = m + U c,   a = 1/K + V Sigma^-1 c,
/// which never forms E'E (its condition number is the square of Ec's) and never subtracts two
/// large nearly equal numbers: s - m is formed first, in the per-frame Scalar.
///
/// Rank: singular values at or below max(d, K) * epsilon(Scalar) * max(sigma_max, ||m||) count
/// as zero: the usual numerical-rank rule, with two choices. The scale includes ||m|| because
/// the centred entries carry the rounding of the uncentred ones (faces at 150 +- 60 px, detail of
/// a few px): Ec 1, exactly 0, comes out at about epsilon ||m||, and keeping that direction would
/// put a weight of order 1/epsilon along 1. The epsilon is the per-frame Scalar's: a direction
/// float cannot resolve would only amplify rounding into the weights.
///
/// Offline: the constructors validate, centre and decompose (JacobiSVD, in double for float),
/// allocate and may throw netsketch::invalid_argument. Per frame: reconstruct() is noexcept,
/// allocates nothing and leaves `out` and weights() untouched unless it returns ok.
template <typename Scalar_>
class MorphableModel {
 public:
  using Scalar = Scalar_;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// An empty model: reconstruct() returns not_initialized. Never allocates, never throws.
  MorphableModel() = default;

  /// Offline, from the example pairs' expression faces (ExampleSet::expression_matrix()).
  /// Allocates; throws netsketch::invalid_argument for an empty set ("examples: expected at
  /// least 1 example pair, got 0"). The set's faces are already checked finite.
  template <typename S2>
  explicit MorphableModel(const ExampleSet<S2>& examples) {
    if (examples.empty())
      detail::raise_invalid_argument("examples: expected at least 1 example pair, got 0",
                                     Status::degenerate_input);
    setup_(examples.expression_matrix());
  }

  /// Offline, from a d x K matrix whose columns are faces flattened x0 y0 x1 y1 ... (the layout
  /// of as_flat). Allocates; throws netsketch::invalid_argument naming `examples` for an odd or
  /// zero row count, no column, or a non-finite entry (see validate()).
  template <typename D>
  explicit MorphableModel(const Eigen::MatrixBase<D>& examples) {
    (void)detail::check_example_matrix("examples", examples, detail::RaiseIssue{});
    setup_(examples);
  }

  /// The constructor's checks without throwing or allocating: `ok`, `size_mismatch` (rows odd
  /// or < 2), `degenerate_input` (no column), `non_finite_input`.
  template <typename D>
  [[nodiscard]] static Status validate(const Eigen::MatrixBase<D>& examples) noexcept {
    return detail::check_example_matrix("examples", examples, detail::IgnoreIssue{});
  }

  /// Per frame (Eq. 2 and the reconstruction of Eq. 1 without its residual e): writes to `out`
  /// (2 x n) the projection of `noisy` (2 x n) onto the affine hull of the examples, and keeps
  /// the minimum-norm weights (sum 1) in weights(). `out` may be a Map or a block, and may alias
  /// `noisy`. Returns `not_initialized` (default-constructed), `size_mismatch`,
  /// `non_finite_input`, or `overflow` (finite input so large the result is not finite); `out`
  /// and weights() stay untouched unless ok. Never allocates (for `noisy` a matrix, Map, block
  /// or coefficient-wise expression; Eigen evaluates a matrix-product expression into a heap
  /// temporary at every coefficient read), never throws. Cost: three products, 2 d r + K r
  /// multiply-adds for rank r.
  template <typename DS, typename DO>
  [[nodiscard]] Status reconstruct(const Eigen::MatrixBase<DS>& noisy,
                                   const Eigen::MatrixBase<DO>& out_) noexcept {
    if (examples() == 0) return Status::not_initialized;
    if (const Status s = detail::check_frame(noisy, out_, points()); s != Status::ok) return s;
    for (Eigen::Index j = 0; j < points(); ++j) {
      residual_(2 * j) = static_cast<Scalar>(noisy(0, j)) - mean_(2 * j);
      residual_(2 * j + 1) = static_cast<Scalar>(noisy(1, j)) - mean_(2 * j + 1);
    }
    coordinates_.noalias() = basis_.transpose() * residual_;
    projected_.noalias() = basis_ * coordinates_;
    projected_ += mean_;
    weights_scratch_.noalias() = weight_map_ * coordinates_;
    weights_scratch_.array() += Scalar(1) / static_cast<Scalar>(examples());
    if (!all_finite(projected_) || !all_finite(weights_scratch_)) return Status::overflow;
    // const_cast: Eigen's documented way to accept blocks and Maps as outputs.
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    for (Eigen::Index j = 0; j < points(); ++j) {
      out(0, j) = projected_(2 * j);
      out(1, j) = projected_(2 * j + 1);
    }
    weights_.swap(weights_scratch_);  // pointer swap: no allocation, no copy
    return Status::ok;
  }

  /// Number of examples K (0 when default-constructed).
  Eigen::Index examples() const noexcept { return weights_.size(); }
  /// Landmarks n per face (d = 2n).
  Eigen::Index points() const noexcept { return mean_.size() / 2; }
  /// Numerical rank r of the centred examples: the affine hull has dimension r.
  Eigen::Index rank() const noexcept { return basis_.cols(); }
  /// The mean example m (flat, d), a point of the affine hull.
  const Vector& mean() const noexcept { return mean_; }
  /// U: an orthonormal basis (d x r) of the affine hull's directions.
  const Matrix& basis() const noexcept { return basis_; }
  /// The last successful frame's weights a (K, sum 1, minimum norm); 1/K each before any frame.
  const Vector& weights() const noexcept { return weights_; }

 private:
  template <typename D>
  void setup_(const Eigen::MatrixBase<D>& examples) {
    using Real = detail::setup_real_t<Scalar>;
    using RealMatrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
    const Eigen::Index d = examples.rows(), k = examples.cols();
    RealMatrix centred = examples.template cast<Real>();
    const Eigen::Matrix<Real, Eigen::Dynamic, 1> mean = centred.rowwise().mean();
    centred.colwise() -= mean;
    const Eigen::JacobiSVD<RealMatrix> svd(centred, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const auto& sigma = svd.singularValues();  // sorted, largest first
    const Real scale = std::max(sigma.size() > 0 ? sigma(0) : Real(0), mean.norm());
    const Real threshold = static_cast<Real>(std::max(d, k)) *
                           static_cast<Real>(std::numeric_limits<Scalar>::epsilon()) * scale;
    Eigen::Index r = 0;
    while (r < sigma.size() && sigma(r) > threshold) ++r;
    mean_ = mean.template cast<Scalar>();
    basis_ = svd.matrixU().leftCols(r).template cast<Scalar>();
    weight_map_ = (svd.matrixV().leftCols(r) * sigma.head(r).cwiseInverse().asDiagonal())
                      .template cast<Scalar>();
    residual_.setZero(d);
    projected_.setZero(d);
    coordinates_.setZero(r);
    weights_ = Vector::Constant(k, Scalar(1) / static_cast<Scalar>(k));
    weights_scratch_ = weights_;
  }

  Vector mean_;           // m (d)
  Matrix basis_;          // U (d x r)
  Matrix weight_map_;     // V Sigma^-1 (K x r): Ec^+ = weight_map_ * basis_'
  Vector residual_;       // per frame: s - m (d)
  Vector projected_;      // per frame: m + U c (d)
  Vector coordinates_;    // per frame: c = U' (s - m) (r)
  Vector weights_, weights_scratch_;  // a (K), committed by swap on success
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
