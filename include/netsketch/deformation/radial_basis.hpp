/// @file
/// RadialBasis<Kernel>: radial basis function warps with a linear polynomial tail (Eq. 9-10 with
/// any kernel of deformation/kernels.hpp) and the precomputed evaluator for fixed query points.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/deformation/concepts.hpp>
#include <netsketch/deformation/kernels.hpp>
#include <netsketch/detail/report.hpp>
#include <netsketch/detail/setup_real.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Householder>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

namespace netsketch {
inline namespace NETSKETCH_ABI {

namespace detail {

template <typename Scalar>
inline double merge_tolerance() noexcept {
  // Relative to the source's extent. Generous enough that points meant to coincide but rounded
  // differently (float input) still merge; far below any real landmark spacing.
  // At least 1e-6 of the extent: pairs between that and the singularity threshold of the
  // factorisation (~1e-8 relative) would otherwise be neither merged nor solvable.
  return std::max(1e-6, 0.1 * std::sqrt(static_cast<double>(std::numeric_limits<Scalar>::epsilon())));
}

}  // namespace detail

/// A radial basis function warp with a linear polynomial tail,
///   T(x) = d_0 + D x + sum_j w_j phi(|x - c_j|),   with  sum_j w_j = 0,  sum_j w_j c_j = 0,
/// fitted by the bordered system [K + eta C^-1, P; P^T, 0] [w; d] = [v; 0] (Eq. 9-10 with any
/// kernel; C is the identity unless sources coincide, see below). eta = 0 interpolates exactly.
/// Any affine map of the source is reproduced exactly, for every eta.
///
/// Set-up (constructor) does everything that depends on the source only, in double (or the wider
/// Scalar): coordinates are normalised (centred, unit RMS radius) so the polynomial block is well
/// conditioned; the system is solved by the NULL-SPACE method (Householder QR of the polynomial
/// block P = Q [R; 0]; the kernel projected on the null space of P^T, Q2^T (K + eta C^-1) Q2, is
/// symmetric and definite for conditionally definite kernels and is factored by LDLT; the tail
/// follows from R). This is smaller and better conditioned than the indefinite bordered matrix,
/// and the tail constraints hold exactly by construction. Because the source is fixed, the whole
/// solve is a fixed linear map of the target, so the constructor forms that map once: `fit` is a
/// single (n + Dim + 1) x n matrix product, cheaper than two triangular solves per frame and with
/// the same accuracy for these small, normalised systems.
///
/// Coincident sources (dlib puts closed inner-lip points on top of each other) are merged into
/// one centre whose target is the AVERAGE of their targets, with weight c (the count) in the data
/// term, hence eta / c on its diagonal. For eta > 0 this is exactly the spline the unmerged
/// points define (the data term of c coincident points is c times that of their mean, plus a
/// constant); for eta = 0 it is the limit eta -> 0 of it, so exact interpolation still works on
/// every ordinary face. Points closer than merge_tolerance() times the source's extent merge.
///
/// Per frame: fit and apply are noexcept, never allocate, return a Status and leave their outputs
/// unchanged unless ok. The object is immutable after construction; mutable state is in the
/// Workspace. For a fixed query set (a sketch's stroke samples) make_evaluator() precomputes the
/// whole target -> warped-points map: one M x n product per frame, no kernel evaluation.
template <typename Kernel, typename Scalar_, int N = Eigen::Dynamic, int Dim = 2>
class RadialBasis {
  static_assert(std::is_floating_point_v<Scalar_>, "RadialBasis: Scalar must be floating point");
  static_assert(Dim >= 1, "RadialBasis: Dim must be at least 1");
  static_assert(N == Eigen::Dynamic || N >= Dim + 1,
                "RadialBasis: a fixed N needs at least Dim + 1 landmarks");

 public:
  using Scalar = Scalar_;
  using KernelType = Kernel;
  static constexpr int dimension = Dim;
  using Points = Shape<Scalar, N, Dim>;

  /// Per-instance state of the last successful fit. The spline is fitted to the DISPLACEMENT
  /// target - source and added to the query (exact, since the identity is reproduced exactly):
  /// the coordinates' large common part never enters the products, which is what keeps float
  /// accurate on pixel coordinates.
  struct Workspace {
    /// Dim x (centres + Dim + 1): w, d, kept in set-up precision (double for float): cast to
    /// float they break the tail constraints sum w = 0, sum w c = 0 and the far field drifts.
    Eigen::Matrix<detail::setup_real_t<Scalar>, Dim, Eigen::Dynamic> coefficients;
    Eigen::Matrix<Scalar, Dim, Eigen::Dynamic> displacement;  ///< Dim x n: target - source
    bool fitted = false;
    /// Internal: the coefficients accumulated in set-up precision.
    Eigen::Matrix<detail::setup_real_t<Scalar>, Eigen::Dynamic, Dim> scratch;
  };

  class Evaluator;

  /// Offline. Validates the source (see validate()), merges coincident points, factors the
  /// system and forms the solve operator. Allocates; throws netsketch::invalid_argument naming
  /// the problem (a count, a non-finite landmark, too few distinct or collinear landmarks, a bad
  /// regularisation or shape, a numerically singular kernel system).
  template <typename D>
  explicit RadialBasis(const Eigen::MatrixBase<D>& source, const Kernel& kernel = Kernel{},
                       double regularization = 0)
      : kernel_(kernel), regularization_(regularization) {
    check_(source, regularization, kernel, detail::RaiseIssue{});
    setup_(source);
  }

  /// The same checks as the constructor's input checks, without throwing or allocating:
  /// `ok`, `size_mismatch` (rows != Dim, or a fixed N differs), `non_finite_input`,
  /// `invalid_parameter` (eta < 0 or not finite, shape <= 0 or not finite), `degenerate_input`
  /// (fewer than Dim + 1 distinct landmarks, or all on one line / plane). The constructor can
  /// still reject a numerically singular kernel system (e.g. a Gaussian far too wide).
  template <typename D>
  [[nodiscard]] static Status validate(const Eigen::MatrixBase<D>& source,
                                       const Kernel& kernel = Kernel{},
                                       double regularization = 0) noexcept {
    return check_(source, regularization, kernel, detail::IgnoreIssue{});
  }

  /// Number of source landmarks (targets and fitted sizes use this count).
  Eigen::Index size() const noexcept { return n_; }
  /// Number of distinct centres after merging coincident sources.
  Eigen::Index centre_count() const noexcept { return nc_; }
  /// For each source landmark, the index of its centre (0..centre_count()-1).
  const Eigen::VectorXi& centre_of() const noexcept { return centre_of_; }
  double regularization() const noexcept { return regularization_; }
  const Kernel& kernel() const noexcept { return kernel_; }

  /// Sized for this source. The only allocation besides the constructor and make_evaluator.
  Workspace make_workspace() const {
    Workspace ws;
    ws.coefficients.setZero(Dim, nc_ + Dim + 1);
    ws.displacement.setZero(Dim, n_);
    ws.scratch.setZero(nc_ + Dim + 1, Dim);
    ws.fitted = false;
    return ws;
  }

  /// Per frame: learns source -> target (Dim x n). One matrix product, no refactorisation, no
  /// allocation; `ws` is untouched unless ok (size_mismatch, non_finite_input).
  template <typename D>
  [[nodiscard]] Status fit(const Eigen::MatrixBase<D>& target, Workspace& ws) const noexcept {
    if (target.rows() != Dim || target.cols() != n_ || ws.displacement.cols() != n_ ||
        ws.coefficients.cols() != nc_ + Dim + 1 || ws.scratch.rows() != nc_ + Dim + 1)
      return Status::size_mismatch;
    if (!all_finite(target)) return Status::non_finite_input;
    // [w; d]^T = solve_operator * displacement^T, one column axpy per landmark, accumulated in
    // set-up precision (double for float): float rounding here would break the tail
    // constraints sum w = 0, sum w c = 0 that keep the far field affine. Into scratch first:
    // finite input can still overflow (a double target cast to float, coordinates near the
    // largest float), and then the workspace must stay as it was.
    ws.scratch.setZero();
    bool finite = true;
    for (Eigen::Index j = 0; j < n_; ++j)
      for (int i = 0; i < Dim; ++i) {
        const Scalar v = static_cast<Scalar>(target(i, j)) - source_s_(i, j);
        finite = finite && netsketch::is_finite(v);
        ws.scratch.col(i) += solve_operator_.col(j) * static_cast<Real>(v);
      }
    if (!finite || !all_finite(ws.scratch)) return Status::overflow;
    for (Eigen::Index j = 0; j < n_; ++j)
      for (Eigen::Index i = 0; i < Dim; ++i)
        ws.displacement(i, j) = static_cast<Scalar>(target(i, j)) - source_s_(i, j);
    ws.coefficients = ws.scratch.transpose();
    ws.fitted = true;
    return Status::ok;
  }

  /// Per frame: warps any query points (Dim x M) into `out` (Dim x M; a block or a Map is fine;
  /// may alias `query`). O(M x centres) kernel evaluations; for a fixed query set the Evaluator
  /// is much faster. Never allocates; `out` is untouched unless ok (not_initialized before a
  /// successful fit, size_mismatch, non_finite_input).
  template <typename DQ, typename DO>
  [[nodiscard]] Status apply(const Workspace& ws, const Eigen::MatrixBase<DQ>& query,
                             const Eigen::MatrixBase<DO>& out_) const noexcept {
    // const_cast: Eigen's documented way to accept blocks and Maps as outputs.
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    if (ws.coefficients.cols() != nc_ + Dim + 1 || query.rows() != Dim || out.rows() != Dim ||
        out.cols() != query.cols())
      return Status::size_mismatch;
    if (!ws.fitted) return Status::not_initialized;
    if (!all_finite(query)) return Status::non_finite_input;
    // In set-up precision (double for float): the kernel sum cancels to an affine far field
    // only at the precision the coefficients satisfy the tail constraints.
    const auto& c = ws.coefficients;
    using RV = Eigen::Matrix<Real, Dim, 1>;
    for (Eigen::Index m = 0; m < query.cols(); ++m) {
      RV p, x;
      for (int i = 0; i < Dim; ++i) {
        p(i) = static_cast<Real>(static_cast<Scalar>(query(i, m)));
        x(i) = (p(i) - static_cast<Real>(centre_(i))) * static_cast<Real>(inv_scale_);
      }
      RV y = p + c.col(nc_);
      for (int i = 0; i < Dim; ++i) y += c.col(nc_ + 1 + i) * x(i);
      for (Eigen::Index j = 0; j < nc_; ++j)
        y += c.col(j) * normalized_kernel_((x - centres_s_.col(j).template cast<Real>()).squaredNorm());
      for (int i = 0; i < Dim; ++i) out(i, m) = static_cast<typename DO::Scalar>(y(i));
    }
    return Status::ok;
  }

  /// w^T K w summed over the Dim coordinates, in the caller's units: the spline's bending energy
  /// up to the kernel's constant (8 pi w^T K w is the thin-plate energy of Eq. 10 in 2D). Zero
  /// for an affine fit; decreases as eta grows. Non-negative for every kernel here (all are
  /// conditionally positive definite in the signs used). 0 before a fit. O(centres^2), no allocation.
  Scalar bending_energy(const Workspace& ws) const noexcept {
    if (!ws.fitted || ws.coefficients.cols() != nc_ + Dim + 1) return Scalar(0);
    Real e = 0;
    for (int i = 0; i < Dim; ++i)
      for (Eigen::Index b = 0; b < nc_; ++b) {
        Real row = 0;
        for (Eigen::Index a = 0; a < nc_; ++a)
          row += kernel_matrix_(a, b) * static_cast<Real>(ws.coefficients(i, a));
        e += row * static_cast<Real>(ws.coefficients(i, b));
      }
    // In normalised units w_n = f w and K_n = K / f on the tail's null space: w^T K w = w_n^T
    // K_n w_n / f.
    return static_cast<Scalar>(e / factor_);
  }

  /// Offline: precomputes, for the fixed query points (Dim x M), the M x n matrix W that maps a
  /// target straight to the warped points (out = target W^T). Allocates (n x M scalars); throws
  /// netsketch::invalid_argument for a query with rows != Dim or a non-finite point.
  template <typename DQ>
  Evaluator make_evaluator(const Eigen::MatrixBase<DQ>& query) const {
    if (query.rows() != Dim)
      detail::raise_invalid_argument("query: expected " + std::to_string(Dim) +
                                         " coordinates per point, got " +
                                         std::to_string(query.rows()),
                                     Status::size_mismatch);
    check_shape("query", query);
    const Eigen::Index m = query.cols();
    const Eigen::Index k = nc_ + Dim + 1;
    RealMatrix basis(m, k);
    for (Eigen::Index q = 0; q < m; ++q) {
      RealVec x;
      for (int i = 0; i < Dim; ++i)
        x(i) = (static_cast<Real>(query(i, q)) - centre_r_(i)) * inv_scale_r_;
      for (Eigen::Index j = 0; j < nc_; ++j)
        basis(q, j) = normalized_kernel_((x - centres_r_.col(j)).squaredNorm());
      basis(q, nc_) = 1;
      for (int i = 0; i < Dim; ++i) basis(q, nc_ + 1 + i) = x(i);
    }
    const RealMatrix weights = basis * solve_operator_;  // M x n
    return Evaluator(weights, source_s_, query.template cast<Scalar>());
  }

 private:
  using Real = detail::setup_real_t<Scalar>;
  using RealMatrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
  using RealVec = Eigen::Matrix<Real, Dim, 1>;
  using Vec = Eigen::Matrix<Scalar, Dim, 1>;

  // The one checker behind validate() and the constructor (detail/report.hpp). Allocation-free:
  // distinct points are counted in O(n^2) and the spread is a Dim x Dim eigenproblem.
  template <typename D, typename Report>
  static Status check_(const Eigen::MatrixBase<D>& source, double regularization,
                       const Kernel& kernel, Report report) {
    using std::to_string;
    if (source.rows() != Dim) {
      report(Status::size_mismatch, [&] {
        return "source: expected " + to_string(Dim) + " coordinates per landmark, got " +
               to_string(source.rows());
      });
      return Status::size_mismatch;
    }
    if (N != Eigen::Dynamic && source.cols() != N) {
      report(Status::size_mismatch, [&] {
        return "source: expected " + to_string(N) + " landmarks, got " + to_string(source.cols());
      });
      return Status::size_mismatch;
    }
    for (Eigen::Index j = 0; j < source.cols(); ++j)
      for (Eigen::Index i = 0; i < Dim; ++i)
        if (!netsketch::is_finite(source(i, j))) {
          report(Status::non_finite_input,
                 [&] { return "source: landmark " + to_string(j) + " is not finite"; });
          return Status::non_finite_input;
        }
    if (!(regularization >= 0) || !netsketch::is_finite(regularization)) {
      report(Status::invalid_parameter, [&] {
        return "regularization: expected a finite value >= 0, got " + to_string(regularization);
      });
      return Status::invalid_parameter;
    }
    if (!(kernel.shape > 0) || !netsketch::is_finite(kernel.shape)) {
      report(Status::invalid_parameter, [&] {
        return std::string("kernel ") + Kernel::name +
               ": shape: expected a finite value > 0, got " + to_string(kernel.shape);
      });
      return Status::invalid_parameter;
    }
    const Eigen::Index n = source.cols();
    if (n < Dim + 1) {
      report(Status::degenerate_input, [&] {
        return "source: expected at least " + to_string(Dim + 1) + " landmarks, got " +
               to_string(n);
      });
      return Status::degenerate_input;
    }
    const Real tol = merge_distance_(source);
    Eigen::Index distinct = 0;
    RealVec mean = RealVec::Zero();
    for (Eigen::Index j = 0; j < n; ++j)
      if (first_within_(source, j, tol) == j) {
        ++distinct;
        mean += source.col(j).template cast<Real>();
      }
    if (distinct < Dim + 1) {
      report(Status::degenerate_input, [&] {
        return "source: expected at least " + to_string(Dim + 1) +
               " distinct landmarks, got " + to_string(distinct) +
               " (coincident landmarks count once)";
      });
      return Status::degenerate_input;
    }
    mean /= static_cast<Real>(distinct);
    Eigen::Matrix<Real, Dim, Dim> scatter = Eigen::Matrix<Real, Dim, Dim>::Zero();
    for (Eigen::Index j = 0; j < n; ++j)
      if (first_within_(source, j, tol) == j) {
        const RealVec d = source.col(j).template cast<Real>() - mean;
        scatter.noalias() += d * d.transpose();
      }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Real, Dim, Dim>> eig(
        scatter, Eigen::EigenvaluesOnly);
    const Real largest = eig.eigenvalues()(Dim - 1), smallest = eig.eigenvalues()(0);
    // Thickness below 1e-6 of the extent: the affine part is not determined.
    if (!(smallest > Real(1e-12) * largest)) {
      report(Status::degenerate_input, [&] {
        const std::string shape = Dim == 2   ? "collinear"
                                  : Dim == 3 ? "coplanar"
                                             : "affinely dependent";
        return "source: the landmarks are " + shape + "; expected " + to_string(Dim + 1) +
               " that span " + to_string(Dim) + " dimensions";
      });
      return Status::degenerate_input;
    }
    return Status::ok;
  }

  template <typename D>
  static Real merge_distance_(const Eigen::MatrixBase<D>& source) noexcept {
    Real extent = 0;
    for (Eigen::Index i = 0; i < Dim; ++i) {
      Real lo = static_cast<Real>(source(i, 0)), hi = lo;
      for (Eigen::Index j = 1; j < source.cols(); ++j) {
        lo = std::min(lo, static_cast<Real>(source(i, j)));
        hi = std::max(hi, static_cast<Real>(source(i, j)));
      }
      extent = std::max(extent, hi - lo);
    }
    return static_cast<Real>(detail::merge_tolerance<Scalar>()) * extent;
  }

  // The first landmark (index <= j) within tol of landmark j: j itself when it starts a centre.
  template <typename D>
  static Eigen::Index first_within_(const Eigen::MatrixBase<D>& source, Eigen::Index j,
                                    Real tol) noexcept {
    for (Eigen::Index k = 0; k < j; ++k) {
      Real d2 = 0;
      for (Eigen::Index i = 0; i < Dim; ++i) {
        const Real d = static_cast<Real>(source(i, k)) - static_cast<Real>(source(i, j));
        d2 += d * d;
      }
      if (d2 <= tol * tol) return k;
    }
    return j;
  }

  template <typename T>
  T normalized_kernel_(T r2) const noexcept {
    return kernel_n_(r2);
  }

  template <typename D>
  void setup_(const Eigen::MatrixBase<D>& source) {
    n_ = source.cols();
    const Real tol = merge_distance_(source);
    // Centres: the first landmark of each coincident group; centre_of_ maps landmarks to them.
    centre_of_.resize(n_);
    Eigen::VectorXi first_of(n_);
    nc_ = 0;
    for (Eigen::Index j = 0; j < n_; ++j) {
      const Eigen::Index f = first_within_(source, j, tol);
      if (f == j) {
        first_of(nc_) = static_cast<int>(j);
        centre_of_(j) = static_cast<int>(nc_++);
      } else {
        centre_of_(j) = centre_of_(f);
      }
    }
    Eigen::Matrix<Real, Eigen::Dynamic, 1> count = Eigen::Matrix<Real, Eigen::Dynamic, 1>::Zero(nc_);
    for (Eigen::Index j = 0; j < n_; ++j) count(centre_of_(j)) += 1;

    // Normalisation: centred on the mean, unit RMS distance.
    const Eigen::Matrix<Real, Dim, Eigen::Dynamic> src = source.template cast<Real>();
    centre_r_ = src.rowwise().mean();
    const Real rms = std::sqrt((src.colwise() - centre_r_).squaredNorm() / static_cast<Real>(n_));
    inv_scale_r_ = Real(1) / rms;
    centres_r_.resize(Dim, nc_);
    for (Eigen::Index c = 0; c < nc_; ++c)
      centres_r_.col(c) = (src.col(first_of(c)) - centre_r_) * inv_scale_r_;
    double factor = 1;
    kernel_n_ = kernel_.normalized(static_cast<double>(rms), factor);
    factor_ = static_cast<Real>(factor);
    const Real eta_n = static_cast<Real>(regularization_) / factor_;

    // Bordered system pieces in the normalised frame.
    const Eigen::Index k = nc_ + Dim + 1, free = nc_ - Dim - 1;
    kernel_matrix_.resize(nc_, nc_);
    for (Eigen::Index b = 0; b < nc_; ++b)
      for (Eigen::Index a = 0; a < nc_; ++a)
        kernel_matrix_(a, b) = kernel_n_((centres_r_.col(a) - centres_r_.col(b)).squaredNorm());
    RealMatrix k_eta = kernel_matrix_;
    for (Eigen::Index c = 0; c < nc_; ++c) k_eta(c, c) += eta_n / count(c);
    RealMatrix poly(nc_, Dim + 1);
    poly.col(0).setOnes();
    poly.rightCols(Dim) = centres_r_.transpose();

    // Null-space method: P = Q [R; 0], w = Q2 g, (Q2^T K_eta Q2) g = Q2^T v, R d = Q1^T (v - K_eta w).
    const Eigen::HouseholderQR<RealMatrix> qr(poly);
    const RealMatrix q = qr.householderQ() * RealMatrix::Identity(nc_, nc_);
    const RealMatrix q2 = q.rightCols(free);
    RealMatrix s_op = RealMatrix::Zero(nc_, nc_);  // w = s_op v
    if (free > 0) {
      const RealMatrix projected = q2.transpose() * k_eta * q2;
      const Eigen::LDLT<RealMatrix> ldlt(projected);
      if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 100 * eps_()))
        raise_singular_();
      s_op = q2 * ldlt.solve(RealMatrix(q2.transpose()));
    }
    RealMatrix tail = q.leftCols(Dim + 1).transpose() *
                      (RealMatrix::Identity(nc_, nc_) - k_eta * s_op);  // (Dim+1) x nc
    qr.matrixQR().topLeftCorner(Dim + 1, Dim + 1).template triangularView<Eigen::Upper>()
        .solveInPlace(tail);
    RealMatrix op_c(k, nc_);
    op_c.topRows(nc_) = s_op;
    op_c.bottomRows(Dim + 1) = tail;

    // Safeguard: the operator must solve the bordered system it claims to solve.
    RealMatrix bordered = RealMatrix::Zero(k, k);
    bordered.topLeftCorner(nc_, nc_) = k_eta;
    bordered.topRightCorner(nc_, Dim + 1) = poly;
    bordered.bottomLeftCorner(Dim + 1, nc_) = poly.transpose();
    RealMatrix residual = bordered * op_c;
    residual.topRows(nc_) -= RealMatrix::Identity(nc_, nc_);
    const Real scale = std::max(Real(1), bordered.cwiseAbs().maxCoeff() * op_c.cwiseAbs().maxCoeff());
    if (!all_finite(op_c) || !(residual.cwiseAbs().maxCoeff() <= std::sqrt(eps_()) * scale))
      raise_singular_();

    // Fold the averaging of coincident targets in: columns per landmark, 1/count each.
    solve_operator_.resize(k, n_);
    for (Eigen::Index j = 0; j < n_; ++j)
      solve_operator_.col(j) = op_c.col(centre_of_(j)) / count(centre_of_(j));

    source_s_ = source.template cast<Scalar>();
    centre_ = centre_r_.template cast<Scalar>();
    inv_scale_ = static_cast<Scalar>(inv_scale_r_);
    centres_s_ = centres_r_.template cast<Scalar>();
  }

  [[noreturn]] NETSKETCH_COLD void raise_singular_() const {
    detail::raise_invalid_argument(
        std::string("source: the ") + Kernel::name +
            " system is numerically singular (nearly coincident landmarks, or a shape parameter "
            "far from the landmark spacing); use regularization > 0 or another shape",
        Status::degenerate_input);
  }

  static constexpr Real eps_() noexcept { return std::numeric_limits<Real>::epsilon(); }

  Kernel kernel_;
  Kernel kernel_n_{};
  double regularization_ = 0;
  Real factor_ = 1;
  Eigen::Index n_ = 0, nc_ = 0;
  Eigen::VectorXi centre_of_;
  // Set-up precision (also for make_evaluator).
  RealVec centre_r_ = RealVec::Zero();
  Real inv_scale_r_ = 1;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> centres_r_;
  RealMatrix kernel_matrix_;   // nc x nc, normalised frame, without eta
  RealMatrix solve_operator_;  // (nc + Dim + 1) x n: [w; d] = solve_operator_ * v
  // Per-frame precision.
  Eigen::Matrix<Scalar, Dim, Eigen::Dynamic> source_s_;  // Dim x n
  Vec centre_ = Vec::Zero();
  Scalar inv_scale_ = 1;
  Eigen::Matrix<Scalar, Dim, Eigen::Dynamic> centres_s_;
};

/// The precomputed warp of a FIXED set of M query points: out = query + (target - source) W^T
/// with the M x n matrix W = basis(query) * solve operator (the identity is reproduced exactly,
/// so this is target W^T), so a frame costs one Dim x n x M product, no kernel evaluation and
/// no fit. Immutable, shareable across threads. W is stored in
/// panels of B consecutive queries (B = 4 SIMD packets), each B x n column-major, so the product
/// streams W once with all Dim accumulators in registers.
template <typename Kernel, typename Scalar_, int N, int Dim>
class RadialBasis<Kernel, Scalar_, N, Dim>::Evaluator {
 public:
  /// Number of query points (columns of `out`).
  Eigen::Index size() const noexcept { return m_; }
  /// Number of source landmarks (columns of a target).
  Eigen::Index source_size() const noexcept { return n_; }

  /// Per frame: out (Dim x M) = the warp fitted to `target` (Dim x n) at the query points.
  /// Needs no fit. Never allocates; `out` untouched unless ok (size_mismatch, non_finite_input).
  template <typename DT, typename DO>
  [[nodiscard]] Status apply(const Eigen::MatrixBase<DT>& target,
                             const Eigen::MatrixBase<DO>& out) const noexcept {
    if (target.rows() != Dim || target.cols() != n_) return Status::size_mismatch;
    if (!all_finite(target)) return Status::non_finite_input;
    if (n_ <= kStackLandmarks) {
      // The displacement once per call (bounded stack storage, never the heap), not per panel.
      Eigen::Matrix<Scalar, Dim, Eigen::Dynamic, Eigen::ColMajor, Dim, kStackLandmarks> v(Dim, n_);
      for (Eigen::Index j = 0; j < n_; ++j)
        for (int d = 0; d < Dim; ++d) v(d, j) = static_cast<Scalar>(target(d, j)) - source_(d, j);
      return run_([&](Eigen::Index j) { return Vec(v.col(j)); }, out);
    }
    // Without room for the displacement, the target is re-read per panel: an output that
    // overlaps it would be read after being written.
    if (overlaps_(target, out)) return Status::invalid_parameter;
    return run_(
        [&](Eigen::Index j) {
          Vec v;
          for (int d = 0; d < Dim; ++d) v(d) = static_cast<Scalar>(target(d, j)) - source_(d, j);
          return v;
        },
        out);
  }

  /// Per frame: the same for the target of the last successful fit (not_initialized before).
  template <typename DO>
  [[nodiscard]] Status apply(const Workspace& ws, const Eigen::MatrixBase<DO>& out) const noexcept {
    if (ws.displacement.cols() != n_) return Status::size_mismatch;
    if (!ws.fitted) return Status::not_initialized;
    return run_([&](Eigen::Index j) { return Vec(ws.displacement.col(j)); }, out);
  }

 private:
  friend class RadialBasis;
  static constexpr int kBlock = 4 * Eigen::internal::packet_traits<Scalar>::size;
  static constexpr int kStackLandmarks = 256;

  // Whether two dense operands share memory (an output written while the input is still read).
  template <typename A, typename B>
  static bool overlaps_(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) noexcept {
    if constexpr (bool(A::Flags & Eigen::DirectAccessBit) && bool(B::Flags & Eigen::DirectAccessBit)) {
      if (a.size() == 0 || b.size() == 0) return false;
      const auto* a0 = reinterpret_cast<const char*>(a.derived().data());
      const auto* a1 = reinterpret_cast<const char*>(&a.derived().coeff(a.rows() - 1, a.cols() - 1) + 1);
      const auto* b0 = reinterpret_cast<const char*>(b.derived().data());
      const auto* b1 = reinterpret_cast<const char*>(&b.derived().coeff(b.rows() - 1, b.cols() - 1) + 1);
      return a0 < b1 && b0 < a1;
    } else {
      return false;  // an expression has no storage to share
    }
  }

  template <typename RealMatrixT>
  Evaluator(const RealMatrixT& weights, const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>& source,
            Eigen::Matrix<Scalar, Dim, Eigen::Dynamic> query)
      : n_(weights.cols()), m_(weights.rows()), source_(source), query_(std::move(query)) {
    const Eigen::Index blocks = (m_ + kBlock - 1) / kBlock;
    panels_.setZero(blocks * kBlock * n_);  // zero padding: the last panel's extra rows
    for (Eigen::Index q = 0; q < m_; ++q) {
      const Eigen::Index b = q / kBlock, r = q % kBlock;
      for (Eigen::Index j = 0; j < n_; ++j)
        panels_(b * kBlock * n_ + j * kBlock + r) = static_cast<Scalar>(weights(q, j));
    }
  }

  // out = query + displacement * W^T, a panel of kBlock queries at a time.
  template <typename Displacement, typename DO>
  Status run_(const Displacement& displacement, const Eigen::MatrixBase<DO>& out_) const noexcept {
    // const_cast: Eigen's documented way to accept blocks and Maps as outputs.
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    if (out.rows() != Dim || out.cols() != m_) return Status::size_mismatch;
    using Panel = Eigen::Array<Scalar, kBlock, 1>;
    using Accumulator = Eigen::Array<Scalar, kBlock, Dim>;
    const Eigen::Index blocks = (m_ + kBlock - 1) / kBlock;
    for (Eigen::Index b = 0; b < blocks; ++b) {
      const Scalar* p = panels_.data() + b * kBlock * n_;
      Accumulator acc = Accumulator::Zero();
      for (Eigen::Index j = 0; j < n_; ++j) {
        const Eigen::Map<const Panel> wj(p + j * kBlock);
        const Vec v = displacement(j);
        for (int d = 0; d < Dim; ++d) acc.col(d) += wj * v(d);
      }
      const Eigen::Index first = b * kBlock, count = std::min<Eigen::Index>(kBlock, m_ - first);
      for (Eigen::Index q = 0; q < count; ++q)
        for (int d = 0; d < Dim; ++d)
          out(d, first + q) =
              static_cast<typename DO::Scalar>(query_(d, first + q) + acc(q, d));
    }
    return Status::ok;
  }

  Eigen::Index n_ = 0, m_ = 0;
  Eigen::Matrix<Scalar, Dim, Eigen::Dynamic> source_;  // Dim x n
  Eigen::Matrix<Scalar, Dim, Eigen::Dynamic> query_;   // Dim x M
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> panels_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
