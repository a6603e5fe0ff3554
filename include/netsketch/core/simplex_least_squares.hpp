/// @file
/// SimplexLeastSquares: the NET model's per-frame problem (Eq. 3) as a recentred simplex QP.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/core/simplex_qp.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <cmath>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Solves, for a new s every frame,
///   min_a ||E a - s||^2 + lambda ||N a - t||^2   s.t.  a_i >= 0, sum_i a_i = 1          (Eq. 3)
/// with E, N d x K (columns: the synthesised expression examples F_i(S_tar^neu) and the
/// neighbours' neutral faces), t the target's neutral face, lambda >= 0.
///
/// On the simplex E a - s = (E - m 1^T) a - (s - m) for any m, so both terms are recentred by
/// their mean column. Faces share a large common part (all of them sit in one 300 x 300 frame),
/// so the raw Gram matrix E^T E is close to c 11^T and loses most of its digits; the recentred
/// one keeps them (and makes float usable). H = 2(Ec^T Ec + lambda Nc^T Nc) and the lambda part
/// of f are fixed per target; per frame only f = -2 Ec^T (s - m_E) + f_N changes: one K x d
/// product, the unavoidable cost, then a warm-started SimplexQP solve.
///
/// Allocation: the constructor sizes everything (Dynamic: heap, once). set_examples() and the
/// per-frame calls never allocate and never throw; they return a Status and leave outputs
/// untouched unless it is ok.
template <typename Scalar, int K = Eigen::Dynamic, int D = Eigen::Dynamic, int MaxK = K,
          int MaxD = D>
class SimplexLeastSquares {
 public:
  using QP = SimplexQP<Scalar, K, MaxK>;
  using Examples = Eigen::Matrix<Scalar, D, K, Eigen::ColMajor, MaxD, MaxK>;
  using Point = Eigen::Matrix<Scalar, D, 1, Eigen::ColMajor, MaxD, 1>;
  using Weights = typename QP::Vector;

  /// Fixed K and D: allocates nothing.
  SimplexLeastSquares() : qp_() {
    static_assert(K != Eigen::Dynamic && D != Eigen::Dynamic,
                  "SimplexLeastSquares<Dynamic>: pass k and d to the constructor");
    resize_(D);
  }

  /// Sizes the workspace for k examples of dimension d (Dynamic: the only heap allocation).
  /// Throws netsketch::invalid_argument for sizes that do not fit K, D, MaxK or MaxD.
  SimplexLeastSquares(Eigen::Index k, Eigen::Index d) : qp_(k) {
    if (d < 1 || (D != Eigen::Dynamic && d != D) || (MaxD != Eigen::Dynamic && d > MaxD))
      detail::raise_invalid_argument("SimplexLeastSquares: d: expected " +
                                         (D != Eigen::Dynamic ? std::to_string(D)
                                                              : std::string(">= 1")) +
                                         ", got " + std::to_string(d),
                                     Status::size_mismatch);
    resize_(d);
  }

  Eigen::Index examples() const noexcept { return qp_.size(); }
  Eigen::Index dimension() const noexcept { return d_; }
  QP& qp() noexcept { return qp_; }
  const QP& qp() const noexcept { return qp_; }

  /// Offline: installs the examples E, the neutral examples N, the neutral target t and lambda.
  /// Validates sizes and finiteness (lambda must be finite and >= 0), forms the recentred H once
  /// and the fixed part of f. With lambda == 0, N and t are not read (pass E and any vector).
  /// On failure the previous examples stay in force. Never allocates, never throws.
  template <typename DE, typename DN, typename DT>
  [[nodiscard]] Status set_examples(const Eigen::MatrixBase<DE>& E, const Eigen::MatrixBase<DN>& N,
                                    const Eigen::MatrixBase<DT>& t, Scalar lambda) noexcept {
    const Eigen::Index k = qp_.size();
    if (!netsketch::is_finite(lambda) || lambda < 0) return Status::invalid_parameter;
    if (E.rows() != d_ || E.cols() != k) return Status::size_mismatch;
    if (!all_finite(E)) return Status::non_finite_input;
    const bool neutral_term = lambda > 0;
    if (neutral_term) {
      if (N.rows() != d_ || N.cols() != k || t.size() != d_) return Status::size_mismatch;
      if (!all_finite(N) || !all_finite(t)) return Status::non_finite_input;
    }
    // Build into scratch members; commit only after the QP accepted H.
    mean_scratch_ = E.rowwise().sum().template cast<Scalar>() / Scalar(k);
    centered_scratch_ = E.template cast<Scalar>();
    centered_scratch_.colwise() -= mean_scratch_;
    for (Eigen::Index j = 0; j < k; ++j)
      for (Eigen::Index i = 0; i <= j; ++i)
        hessian_(i, j) = hessian_(j, i) =
            Scalar(2) * centered_scratch_.col(i).dot(centered_scratch_.col(j));
    f_fixed_scratch_.setZero();
    if (neutral_term) {
      // Reuse point_ for the neutral mean; Nc columns are formed on the fly (N is not kept).
      point_ = N.rowwise().sum().template cast<Scalar>() / Scalar(k);
      for (Eigen::Index j = 0; j < k; ++j) {
        for (Eigen::Index i = 0; i <= j; ++i) {
          const Scalar g = ((N.col(i).template cast<Scalar>() - point_)
                                .dot(N.col(j).template cast<Scalar>() - point_));
          hessian_(i, j) += Scalar(2) * lambda * g;
          if (i != j) hessian_(j, i) = hessian_(i, j);
        }
        f_fixed_scratch_(j) = Scalar(-2) * lambda *
                              (N.col(j).template cast<Scalar>() - point_)
                                  .dot(t.template cast<Scalar>() - point_);
      }
    }
    const Status status = qp_.set_hessian(hessian_);
    if (status != Status::ok) return status;
    mean_ = mean_scratch_;
    centered_ = centered_scratch_;
    f_fixed_ = f_fixed_scratch_;
    ready_ = true;
    return Status::ok;
  }

  /// Offline, no neutral term (lambda = 0): min ||E a - s||^2 on the simplex (the morphable
  /// model's Eq. 2 with the weights also kept non-negative, and special case 1, Eq. 5).
  template <typename DE>
  [[nodiscard]] Status set_examples(const Eigen::MatrixBase<DE>& E) noexcept {
    return set_examples(E, E, mean_, Scalar(0));
  }

  /// Per frame: the weights a for the signal s (Eq. 3). Never allocates, never throws; `a` is
  /// untouched unless the result is ok. Cost: one K x d product plus a warm-started solve.
  template <typename DS, typename DA>
  [[nodiscard]] Status solve(const Eigen::MatrixBase<DS>& s,
                             const Eigen::MatrixBase<DA>& a) noexcept {
    if (!ready_) return Status::not_initialized;
    if (s.size() != d_) return Status::size_mismatch;
    // Subtract the mean first: E^T s and E^T m are both large and nearly equal.
    for (Eigen::Index i = 0; i < d_; ++i) point_(i) = static_cast<Scalar>(s(i)) - mean_(i);
    // One dot product per (contiguous) example column: as fast as Eigen's transposed GEMV here,
    // and GCC 12 misreads that GEMV's loop bounds for fixed float sizes
    // (-Waggressive-loop-optimizations), which a consumer building with -Werror would hit.
    for (Eigen::Index j = 0; j < qp_.size(); ++j)
      f_(j) = f_fixed_(j) - Scalar(2) * centered_.col(j).dot(point_);
    return qp_.solve(f_, a);  // rejects a non-finite f, so a NaN in s never reaches a
  }

  /// E a (Eq. 4 when E holds the synthesised examples) into caller storage: mean + Ec a, exact
  /// on the simplex. Never allocates; size_mismatch leaves `out` untouched.
  template <typename DA, typename DO>
  [[nodiscard]] Status combine(const Eigen::MatrixBase<DA>& a,
                               const Eigen::MatrixBase<DO>& out_) const noexcept {
    if (!ready_) return Status::not_initialized;
    if (a.size() != qp_.size() || out_.size() != d_) return Status::size_mismatch;
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    for (Eigen::Index i = 0; i < d_; ++i) out(i) = mean_(i);
    for (Eigen::Index j = 0; j < qp_.size(); ++j)
      for (Eigen::Index i = 0; i < d_; ++i) out(i) += static_cast<Scalar>(a(j)) * centered_(i, j);
    return Status::ok;
  }

  /// The mean example column m_E (the recentring offset).
  const Point& mean() const noexcept { return mean_; }

 private:
  void resize_(Eigen::Index d) {
    const Eigen::Index k = qp_.size();
    d_ = d;
    centered_.setZero(d, k);
    centered_scratch_.setZero(d, k);
    mean_.setZero(d);
    mean_scratch_.setZero(d);
    point_.setZero(d);
    hessian_.setZero(k, k);
    f_.setZero(k);
    f_fixed_.setZero(k);
    f_fixed_scratch_.setZero(k);
  }

  QP qp_;
  Eigen::Index d_ = 0;
  Examples centered_, centered_scratch_;  // E - m_E 1^T
  Point mean_, mean_scratch_;             // m_E
  Point point_;                           // per-frame s - m_E (offline: the neutral mean)
  typename QP::Matrix hessian_;
  Weights f_, f_fixed_, f_fixed_scratch_;
  bool ready_ = false;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
