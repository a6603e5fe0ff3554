/// @file
/// ActiveShapeModel: the ASM baseline, a PCA shape model of the example expression faces whose
/// per-frame fit keeps each mode within a box of +-clamp standard deviations.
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
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The ASM's two parameters (the paper keeps 95% of the variance; a box of 3 standard
/// deviations is Cootes' usual plausibility limit).
struct ActiveShapeModelSettings {
  /// Keep the fewest modes whose variance reaches this fraction of the total; in (0, 1].
  double variance_kept = 0.95;
  /// Each mode's coefficient is clamped to +-clamp * sqrt(its variance); > 0 (may be infinite:
  /// no clamping, the plain PCA projection).
  double clamp = 3.0;
};

/// The active shape model baseline: the point distribution model of the K example expression
/// faces E (d x K, d = 2n), mean mu and covariance C = Ec Ec' / (K - 1) (Ec = E - mu 1'; the
/// unbiased sample covariance, 0 for K = 1). Its eigenvectors Phi (the modes, sorted by
/// decreasing variance lambda_j) are kept up to the fewest whose variances reach
/// `variance_kept` of the total. Per frame, for a face s:
///   b = Phi' (s - mu),  b_j <- clamp(b_j, -c sqrt(lambda_j), +c sqrt(lambda_j)),  out = mu + Phi b.
///
/// Eigenproblem: SelfAdjointEigenSolver on the smaller of the two matrices with the same
/// non-zero spectrum, the K x K Gram matrix Ec' Ec / (K - 1) when K < d (the whole face: 82
/// London smiles, d = 136), else the d x d covariance (every component: d <= 40 < 82). The
/// smaller one is cheaper (O(min(d, K)^3)) and, for the modes the ASM keeps, as accurate: the
/// dropped small-variance modes are where squaring the data loses digits. From the Gram matrix,
/// a mode is u_j = Ec v_j / sqrt((K - 1) lambda_j); those are re-orthonormalised (modified
/// Gram-Schmidt, twice, in decreasing variance), since near the rank threshold Ec v_j / sigma_j
/// is only approximately orthogonal. Eigenvalues at or below max(d, K) * epsilon * lambda_max,
/// or below (max(d, K) * epsilon * ||mu||)^2 / (K - 1) (the rounding that centring faces of
/// ~150 px leaves; epsilon of the offline precision), are zero: their eigenvectors are rounding
/// noise and never kept.
///
/// Offline: the constructors validate, centre and decompose (in double for float), allocate and
/// may throw netsketch::invalid_argument. Per frame: reconstruct() is noexcept, allocates
/// nothing and leaves `out` and coefficients() untouched unless it returns ok.
template <typename Scalar_>
class ActiveShapeModel {
 public:
  using Scalar = Scalar_;
  using Settings = ActiveShapeModelSettings;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// An empty model: reconstruct() returns not_initialized. Never allocates, never throws.
  ActiveShapeModel() = default;

  /// Offline, from the example pairs' expression faces (ExampleSet::expression_matrix()).
  /// Allocates; throws netsketch::invalid_argument for an empty set or invalid settings.
  template <typename S2>
  explicit ActiveShapeModel(const ExampleSet<S2>& examples, const Settings& settings = Settings())
      : settings_(settings) {
    (void)check_settings_(settings, detail::RaiseIssue{});
    if (examples.empty())
      detail::raise_invalid_argument("examples: expected at least 1 example pair, got 0",
                                     Status::degenerate_input);
    setup_(examples.expression_matrix());
  }

  /// Offline, from a d x K matrix whose columns are faces flattened x0 y0 x1 y1 ... Allocates;
  /// throws netsketch::invalid_argument naming `examples` or the setting (see validate()).
  template <typename D>
  explicit ActiveShapeModel(const Eigen::MatrixBase<D>& examples,
                            const Settings& settings = Settings())
      : settings_(settings) {
    (void)check_settings_(settings, detail::RaiseIssue{});
    (void)detail::check_example_matrix("examples", examples, detail::RaiseIssue{});
    setup_(examples);
  }

  /// The constructor's checks without throwing or allocating: `ok`, `invalid_parameter`
  /// (variance_kept outside (0, 1], clamp not > 0), `size_mismatch` (rows odd or < 2),
  /// `degenerate_input` (no column), `non_finite_input`.
  template <typename D>
  [[nodiscard]] static Status validate(const Eigen::MatrixBase<D>& examples,
                                       const Settings& settings = Settings()) noexcept {
    if (const Status s = check_settings_(settings, detail::IgnoreIssue{}); s != Status::ok)
      return s;
    return detail::check_example_matrix("examples", examples, detail::IgnoreIssue{});
  }

  /// Per frame: writes to `out` (2 x n) the ASM fit of `noisy` (2 x n): the mode coefficients
  /// b = Phi'(noisy - mu) clamped to the box, and mu + Phi b. Keeps b in coefficients(). `out`
  /// may be a Map or a block and may alias `noisy`. Returns `not_initialized`,
  /// `size_mismatch`, `non_finite_input` or `overflow`; `out` and coefficients() stay untouched
  /// unless ok. Never allocates (for `noisy` a matrix, Map, block or coefficient-wise
  /// expression; Eigen evaluates a matrix-product expression into a heap temporary at every
  /// coefficient read), never throws. Cost: two products, 2 d k multiply-adds.
  template <typename DS, typename DO>
  [[nodiscard]] Status reconstruct(const Eigen::MatrixBase<DS>& noisy,
                                   const Eigen::MatrixBase<DO>& out_) noexcept {
    if (mean_.size() == 0) return Status::not_initialized;
    if (const Status s = detail::check_frame(noisy, out_, points()); s != Status::ok) return s;
    for (Eigen::Index j = 0; j < points(); ++j) {
      residual_(2 * j) = static_cast<Scalar>(noisy(0, j)) - mean_(2 * j);
      residual_(2 * j + 1) = static_cast<Scalar>(noisy(1, j)) - mean_(2 * j + 1);
    }
    scratch_.noalias() = modes_.transpose() * residual_;
    Eigen::Index clamped = 0;
    for (Eigen::Index j = 0; j < scratch_.size(); ++j) {
      const Scalar b = scratch_(j), limit = limits_(j);
      if (b > limit || b < -limit) {
        scratch_(j) = b > limit ? limit : -limit;
        ++clamped;
      }
    }
    projected_.noalias() = modes_ * scratch_;
    projected_ += mean_;
    if (!all_finite(projected_) || !all_finite(scratch_)) return Status::overflow;
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);  // Maps, blocks
    for (Eigen::Index j = 0; j < points(); ++j) {
      out(0, j) = projected_(2 * j);
      out(1, j) = projected_(2 * j + 1);
    }
    coefficients_.swap(scratch_);  // pointer swap: no allocation
    clamped_ = clamped;
    return Status::ok;
  }

  /// Number of examples K the model was built from (0 when default-constructed).
  Eigen::Index examples() const noexcept { return examples_; }
  /// Landmarks n per face (d = 2n).
  Eigen::Index points() const noexcept { return mean_.size() / 2; }
  /// Number k of kept modes.
  Eigen::Index mode_count() const noexcept { return modes_.cols(); }
  /// The mean face mu (flat, d).
  const Vector& mean() const noexcept { return mean_; }
  /// Phi: the kept modes (d x k), orthonormal columns, by decreasing variance.
  const Matrix& modes() const noexcept { return modes_; }
  /// lambda_j: the kept modes' variances (k), decreasing.
  const Vector& variances() const noexcept { return variances_; }
  /// The total variance, trace(C) (the sum of all non-negative eigenvalues, kept or not).
  Scalar total_variance() const noexcept { return total_variance_; }
  /// The last successful frame's clamped coefficients b (k); zero before any frame.
  const Vector& coefficients() const noexcept { return coefficients_; }
  /// How many of the last successful frame's coefficients were clamped to the box.
  Eigen::Index clamped_count() const noexcept { return clamped_; }
  const Settings& settings() const noexcept { return settings_; }

 private:
  template <typename Report>
  static Status check_settings_(const Settings& settings, Report report) {
    using std::to_string;
    if (!(settings.variance_kept > 0 && settings.variance_kept <= 1)) {  // NaN fails too
      report(Status::invalid_parameter, [&] {
        return "settings.variance_kept: expected a value in (0, 1], got " +
               to_string(settings.variance_kept);
      });
      return Status::invalid_parameter;
    }
    if (!(settings.clamp > 0)) {
      report(Status::invalid_parameter, [&] {
        return "settings.clamp: expected a value > 0, got " + to_string(settings.clamp);
      });
      return Status::invalid_parameter;
    }
    return Status::ok;
  }

  template <typename D>
  void setup_(const Eigen::MatrixBase<D>& examples) {
    using Real = detail::setup_real_t<Scalar>;
    using RealMatrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
    using RealVector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
    const Eigen::Index d = examples.rows(), k = examples.cols();
    RealMatrix centred = examples.template cast<Real>();
    const RealVector mean = centred.rowwise().mean();
    centred.colwise() -= mean;
    const Real denominator = static_cast<Real>(k > 1 ? k - 1 : 1);

    const bool gram = k < d;
    RealMatrix scatter;
    if (gram)
      scatter.noalias() = centred.transpose() * centred;
    else
      scatter.noalias() = centred * centred.transpose();
    scatter /= denominator;
    const Eigen::SelfAdjointEigenSolver<RealMatrix> eigen(scatter);
    if (eigen.info() != Eigen::Success)  // not reached for finite symmetric input
      detail::raise_invalid_argument("examples: the covariance eigenproblem did not converge",
                                     Status::not_converged);
    const Eigen::Index m = scatter.rows();
    // Eigen sorts increasing; walk from the top. Negative rounding noise counts as zero.
    auto lambda = [&](Eigen::Index j) { return std::max(Real(0), eigen.eigenvalues()(m - 1 - j)); };
    Real total = 0;
    for (Eigen::Index j = 0; j < m; ++j) total += lambda(j);
    // Relative to lambda_max, and also absolute, from the mean's size (as MorphableModel does):
    // the centred entries carry the rounding of the uncentred ones, so identical examples at
    // 150 px centre to ~1e-14, not 0; when all of the spectrum is that noise, lambda_max is
    // noise too and the relative rule alone kept it as a mode. The floor is the singular value
    // max(d, K) eps ||mu|| expressed as a variance.
    const Real rounding = static_cast<Real>(std::max(d, k)) * std::numeric_limits<Real>::epsilon();
    const Real zero = std::max(rounding * (m > 0 ? lambda(0) : Real(0)),
                               rounding * mean.norm() * rounding * mean.norm() / denominator);
    Eigen::Index nonzero = 0;
    while (nonzero < m && lambda(nonzero) > zero) ++nonzero;
    // The fewest modes reaching variance_kept of the total; all non-zero ones when rounding keeps
    // the sum short of it (variance_kept = 1). Zero total variance keeps no mode.
    const Real wanted = static_cast<Real>(settings_.variance_kept) * total;
    Eigen::Index kept = 0;
    Real sum = 0;
    while (kept < nonzero && sum < wanted) sum += lambda(kept++);

    RealMatrix modes(d, kept);
    for (Eigen::Index j = 0; j < kept; ++j) {
      const auto v = eigen.eigenvectors().col(m - 1 - j);
      if (gram)
        modes.col(j) = centred * v / std::sqrt(denominator * lambda(j));
      else
        modes.col(j) = v;
    }
    if (gram)
      for (int pass = 0; pass < 2; ++pass)
        for (Eigen::Index j = 0; j < kept; ++j) {
          for (Eigen::Index i = 0; i < j; ++i)
            modes.col(j) -= modes.col(i).dot(modes.col(j)) * modes.col(i);
          modes.col(j).normalize();
        }

    examples_ = k;
    mean_ = mean.template cast<Scalar>();
    modes_ = modes.template cast<Scalar>();
    variances_.resize(kept);
    limits_.resize(kept);
    for (Eigen::Index j = 0; j < kept; ++j) {
      variances_(j) = static_cast<Scalar>(lambda(j));
      limits_(j) = static_cast<Scalar>(static_cast<Real>(settings_.clamp) * std::sqrt(lambda(j)));
    }
    total_variance_ = static_cast<Scalar>(total);
    residual_.setZero(d);
    projected_.setZero(d);
    coefficients_.setZero(kept);
    scratch_.setZero(kept);
    clamped_ = 0;
  }

  Settings settings_;
  Eigen::Index examples_ = 0;
  Vector mean_;          // mu (d)
  Matrix modes_;         // Phi (d x k)
  Vector variances_;     // lambda (k)
  Vector limits_;        // clamp * sqrt(lambda) (k); +inf for an infinite clamp
  Scalar total_variance_ = 0;
  Vector residual_;      // per frame: s - mu (d)
  Vector projected_;     // per frame: mu + Phi b (d)
  Vector coefficients_, scratch_;  // b (k), committed by swap on success
  Eigen::Index clamped_ = 0;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
