/// @file
/// SimplexQP: exact dense QP over the probability simplex, the per-frame hot path of the NET model.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/status.hpp>
#include <netsketch/errors.hpp>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Solves   min_a 1/2 a^T H a + f^T a   subject to   a_i >= 0,  sum_i a_i = 1
/// for a symmetric positive SEMI-definite K x K matrix H (rank deficiency is normal here: more
/// examples than dimensions, duplicated or nearly collinear examples) and a new f every frame.
///
/// Method: a primal active-set method (inertia controlling, Gill & Murray style) on the set F of
/// free variables. The simplex is never left, so every iterate is feasible and the previous frame's
/// solution is always a valid warm start: the constraints do not depend on f. Two transformations
/// that are exact on the simplex make the free block positive definite and well conditioned:
///  - recentring, H_c = C H C with C = I - 11^T/K, f_c = f + H1/K: removes the huge common
///    component that faces in one frame share (their Gram matrix is close to c 11^T);
///  - H_w = H_c + rho 11^T: on the simplex a^T 11^T a = 1, so only a constant changes, and H_w
///    restricted to F is positive definite exactly when no zero-curvature direction of H lies in
///    the constraint plane on F.
/// The Cholesky factor of H_w on F is kept across frames and updated by one row (add) or a
/// rank-one update (remove), so a frame whose active set does not change costs two triangular
/// solves and one K x |F| product. When adding a variable would make the free block singular the
/// method steps along the exact zero-curvature direction to the next bound instead, which is what
/// keeps rank-deficient problems exact.
///
/// Allocation: the constructor sizes everything (Dynamic: heap, once; fixed K: none at all).
/// set_hessian() and solve() never allocate and never throw; they return a Status and leave their
/// outputs untouched unless it is Status::ok.
template <typename Scalar, int K = Eigen::Dynamic, int MaxK = K>
class SimplexQP {
  static_assert(std::is_floating_point<Scalar>::value, "SimplexQP: Scalar must be float or double");
  static_assert(K == Eigen::Dynamic || K > 0, "SimplexQP: K must be positive or Eigen::Dynamic");
  static_assert(K == Eigen::Dynamic || MaxK == K, "SimplexQP: with a fixed K, MaxK must equal K");

 public:
  using Matrix = Eigen::Matrix<Scalar, K, K, Eigen::ColMajor, MaxK, MaxK>;
  using Vector = Eigen::Matrix<Scalar, K, 1, Eigen::ColMajor, MaxK, 1>;
  using IndexVector = Eigen::Matrix<int, K, 1, Eigen::ColMajor, MaxK, 1>;

  /// Tunables. Defaults suit double and float alike (they scale with the machine epsilon).
  struct Settings {
    /// Optimality tolerance on the bound multipliers, relative to max(|H|, |f|).
    Scalar tolerance = Scalar(100) * std::numeric_limits<Scalar>::epsilon();
    /// Pivot threshold below which adding a variable is treated as a zero-curvature step.
    Scalar singular_pivot = Scalar(1e4) * std::numeric_limits<Scalar>::epsilon();
    /// Safeguard only: the method is finite; the limit catches cycling on degenerate input.
    int max_iterations = -1;  ///< < 0: 10 K + 50
    /// Start from the previous solution's active set (false: every solve starts cold).
    bool warm_start = true;
  };

  /// What the last successful solve did.
  struct Info {
    int iterations = 0;        ///< active-set changes plus final checks
    int free_count = 0;        ///< number of non-zero weights (|F|)
    bool warm_started = false; ///< started from the previous frame's active set
    Scalar kkt_residual = 0;   ///< max violation of stationarity / dual feasibility, relative
  };

  /// Fixed K: sizes nothing, allocates nothing.
  SimplexQP() { static_assert(K != Eigen::Dynamic, "SimplexQP<Dynamic>: pass k to the constructor"); resize_(K); }

  /// Sizes the workspace for k variables. Dynamic: the only heap allocation this object makes.
  /// Throws netsketch::invalid_argument for k < 1, k != K (fixed) or k > MaxK (bounded).
  explicit SimplexQP(Eigen::Index k) {
    if (k < 1 || (K != Eigen::Dynamic && k != K) || (MaxK != Eigen::Dynamic && k > MaxK))
      detail::raise_invalid_argument(
          "SimplexQP: k: expected " +
              std::string(K != Eigen::Dynamic ? std::to_string(K)
                                              : (MaxK != Eigen::Dynamic ? "1.." + std::to_string(MaxK)
                                                                        : std::string(">= 1"))) +
              ", got " + std::to_string(k),
          Status::size_mismatch);
    resize_(k);
  }

  Eigen::Index size() const noexcept { return k_; }
  Settings& settings() noexcept { return settings_; }
  const Settings& settings() const noexcept { return settings_; }
  const Info& info() const noexcept { return info_; }
  bool has_hessian() const noexcept { return has_hessian_; }

  /// Offline: validates H (size, finiteness, symmetry, positive semi-definiteness) and precomputes
  /// the recentred, shifted matrix the solver factors. Forgets the warm start. On failure the
  /// previous Hessian (if any) stays in force. Never allocates, never throws.
  template <typename DerivedH>
  [[nodiscard]] Status set_hessian(const Eigen::MatrixBase<DerivedH>& H) noexcept {
    if (H.rows() != k_ || H.cols() != k_) return Status::size_mismatch;
    Scalar hmax = 0;
    for (Eigen::Index j = 0; j < k_; ++j)
      for (Eigen::Index i = 0; i < k_; ++i) {
        const Scalar v = static_cast<Scalar>(H(i, j));
        if (!netsketch::is_finite(v)) return Status::non_finite_input;
        hmax = std::max(hmax, std::abs(v));
      }
    // "Clearly" asymmetric or indefinite means beyond sqrt(eps) relative: a Gram matrix formed
    // in floating point is off by rounding in both respects, and that must be accepted.
    const Scalar tol = std::sqrt(eps_()) * std::max(hmax, tiny_());
    for (Eigen::Index j = 0; j < k_; ++j)
      for (Eigen::Index i = 0; i < j; ++i)
        if (std::abs(static_cast<Scalar>(H(i, j)) - static_cast<Scalar>(H(j, i))) > tol)
          return Status::not_symmetric;

    // Work in scratch_ so a rejected H leaves the previous one in force.
    Matrix& Hw = scratch_;
    Hw = (H.template cast<Scalar>() + H.template cast<Scalar>().transpose()) * Scalar(0.5);
    // u = H1/K, s = 1^T H 1 / K^2, so that C H C = H - u1^T - 1u^T + s 11^T.
    Vector& u = tmp_a_;
    u = Hw.rowwise().sum() / Scalar(k_);
    const Scalar s = u.sum() / Scalar(k_);
    for (Eigen::Index j = 0; j < k_; ++j)
      for (Eigen::Index i = 0; i < k_; ++i) Hw(i, j) += s - u(i) - u(j);
    // rho of the order of the remaining curvature keeps H_w balanced; any rho > 0 is exact.
    const Scalar trace = Hw.trace();
    // (H = c 11^T or 0 has no curvature in the plane: any rho > 0 works; one of H's own scale
    // keeps the problem scale-free.)
    const Scalar rho = trace > Scalar(k_) * tol ? trace / Scalar(k_) : std::max(hmax, tiny_());
    Hw.array() += rho;
    // Finite input can still overflow here (entries near the largest double).
    if (!all_finite_(Hw)) return Status::overflow;
    if (!is_positive_semidefinite_(Hw, tol)) return Status::not_positive_semidefinite;

    hw_ = Hw;
    center_shift_ = u;
    center_offset_ = s;
    rho_ = rho;
    h_max_ = hmax;
    has_hessian_ = true;
    reset();
    return Status::ok;
  }

  /// Forget the warm start: the next solve starts cold.
  void reset() noexcept {
    for (Eigen::Index p = 0; p < nf_; ++p) position_(free_(p)) = -1;
    nf_ = 0;
    warm_valid_ = false;
  }

  /// Per frame: solves the QP for this f and writes the weights to `a` (size k, caller storage).
  /// Warm-started from the previous solution's active set unless reset() or settings say
  /// otherwise. Never allocates, never throws; on any failure `a` is left unchanged.
  template <typename DerivedF, typename DerivedA>
  [[nodiscard]] Status solve(const Eigen::MatrixBase<DerivedF>& f,
                             const Eigen::MatrixBase<DerivedA>& a_out) noexcept {
    if (!has_hessian_) return Status::not_initialized;
    if (f.size() != k_ || a_out.size() != k_) return Status::size_mismatch;
    if (!(settings_.tolerance >= 0) || !(settings_.singular_pivot >= 0) ||
        !(settings_.singular_pivot < 1))
      return Status::invalid_parameter;
    Scalar fmax = 0;
    for (Eigen::Index i = 0; i < k_; ++i) {
      const Scalar v = static_cast<Scalar>(f(i));
      if (!netsketch::is_finite(v)) return Status::non_finite_input;
      fmax = std::max(fmax, std::abs(v));
    }
    fw_ = f.template cast<Scalar>() + center_shift_;
    if (!all_finite_(fw_)) return Status::overflow;
    // The user's scale, max(|H|, |f|), never the internal shift rho: tolerances must not depend
    // on how the problem was transformed.
    scale_ = std::max({h_max_, fmax, tiny_()});

    const bool warm = settings_.warm_start && warm_valid_;
    if (!warm) cold_start_();
    Status status = iterate_();
    if (status == Status::ok && !all_finite_(x_)) status = Status::overflow;
    if (status != Status::ok) {
      reset();  // the state may be mid-way; never warm start from it
      return status;
    }
    info_.warm_started = warm;
    warm_valid_ = true;
    // const_cast: Eigen's documented way to write through a MatrixBase output parameter.
    Eigen::MatrixBase<DerivedA>& a = const_cast<Eigen::MatrixBase<DerivedA>&>(a_out);
    for (Eigen::Index i = 0; i < k_; ++i) a(i) = static_cast<typename DerivedA::Scalar>(x_(i));
    return Status::ok;
  }

  /// 1/2 a^T H a + f^T a for the Hessian in force (the caller's H, recovered exactly from the
  /// shifted one). O(K^2), allocation-free; for tests and diagnostics, not the hot path.
  template <typename DerivedF, typename DerivedA>
  Scalar objective(const Eigen::MatrixBase<DerivedF>& f,
                   const Eigen::MatrixBase<DerivedA>& a) const noexcept {
    // H = H_w - rho 11^T + u1^T + 1u^T - s 11^T.
    Scalar quad = 0;
    for (Eigen::Index j = 0; j < k_; ++j)
      for (Eigen::Index i = 0; i < k_; ++i)
        quad += static_cast<Scalar>(a(i)) * hw_(i, j) * static_cast<Scalar>(a(j));
    Scalar sum = 0, ua = 0, fa = 0;
    for (Eigen::Index i = 0; i < k_; ++i) {
      const Scalar ai = static_cast<Scalar>(a(i));
      sum += ai;
      ua += center_shift_(i) * ai;
      fa += static_cast<Scalar>(f(i)) * ai;
    }
    return Scalar(0.5) * (quad - (rho_ + center_offset_) * sum * sum) + ua * sum + fa;
  }

 private:
  static constexpr Scalar eps_() noexcept { return std::numeric_limits<Scalar>::epsilon(); }
  static constexpr Scalar tiny_() noexcept { return std::numeric_limits<Scalar>::min(); }
  template <typename M>
  static bool all_finite_(const M& m) noexcept {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i)
        if (!netsketch::is_finite(m(i, j))) return false;
    return true;
  }

  void resize_(Eigen::Index k) {
    k_ = k;
    hw_.setZero(k, k);
    scratch_.setZero(k, k);
    l_.setZero(k, k);
    center_shift_.setZero(k);
    fw_.setZero(k);
    x_.setZero(k);
    v_.setZero(k);
    w_.setZero(k);
    tmp_a_.setZero(k);
    tmp_b_.setZero(k);
    column_.setZero(k);
    grad_.setZero(k);
    free_.setZero(k);
    position_.setConstant(k, -1);
    tabu_.setZero(k);
  }

  // Positive semi-definiteness of the shifted matrix by a symmetrically pivoted elimination in
  // l_ (free while a Hessian is being installed). Because H_w = C H C + rho 11^T, this tests H on
  // the constraint plane sum(a) = 0, which is all the simplex sees: curvature along 1 is constant.
  bool is_positive_semidefinite_(const Matrix& A, Scalar tol) noexcept {
    l_ = A;
    const Eigen::Index n = k_;
    for (Eigen::Index j = 0; j < n; ++j) {
      Eigen::Index p = j;
      for (Eigen::Index i = j + 1; i < n; ++i)
        if (l_(i, i) > l_(p, p)) p = i;
      if (p != j) {
        l_.row(j).swap(l_.row(p));
        l_.col(j).swap(l_.col(p));
      }
      const Scalar d = l_(j, j);
      if (!(d >= -tol)) return false;  // also rejects NaN
      if (d <= tol) {
        // The largest remaining pivot is ~0: PSD then needs the whole rest ~0, diagonal included
        // (a clearly negative diagonal entry below it is negative curvature).
        for (Eigen::Index c = j; c < n; ++c) {
          if (!(l_(c, c) >= -tol)) return false;
          for (Eigen::Index r = c + 1; r < n; ++r)
            if (!(std::abs(l_(r, c)) <= tol)) return false;
        }
        return true;
      }
      for (Eigen::Index c = j + 1; c < n; ++c) {
        const Scalar lc = l_(c, j) / d;
        for (Eigen::Index r = c; r < n; ++r) {
          l_(r, c) -= lc * l_(r, j);
          l_(c, r) = l_(r, c);
        }
      }
    }
    return true;
  }

  // Start at the best vertex: the only feasible point with a single free variable.
  void cold_start_() noexcept {
    Eigen::Index best = 0;
    Scalar best_value = std::numeric_limits<Scalar>::infinity();
    for (Eigen::Index i = 0; i < k_; ++i) {
      const Scalar value = Scalar(0.5) * hw_(i, i) + fw_(i);
      if (value < best_value) {
        best_value = value;
        best = i;
      }
    }
    reset();
    x_.setZero();
    x_(best) = 1;
    nf_ = 1;
    free_(0) = static_cast<int>(best);
    position_(best) = 0;
    l_(0, 0) = std::sqrt(hw_(best, best));
    update_v_();
  }

  // --- Triangular solves on the leading nf_ x nf_ block of l_ (column oriented: contiguous).
  // Plain loops over the column-major storage: |F| is small (a handful), where Eigen's
  // dynamic-size segment expressions cost more in set-up than in arithmetic.
  template <typename V>
  void forward_(V& y) const noexcept {  // y <- L^{-1} y
    const Scalar* l = l_.data();
    const Eigen::Index stride = l_.outerStride();
    Scalar* v = y.data();
    for (Eigen::Index j = 0; j < nf_; ++j) {
      const Scalar* col = l + j * stride;
      const Scalar yj = v[j] / col[j];
      v[j] = yj;
      for (Eigen::Index i = j + 1; i < nf_; ++i) v[i] -= yj * col[i];
    }
  }
  template <typename V>
  void backward_(V& y) const noexcept {  // y <- L^{-T} y
    const Scalar* l = l_.data();
    const Eigen::Index stride = l_.outerStride();
    Scalar* v = y.data();
    for (Eigen::Index i = nf_ - 1; i >= 0; --i) {
      const Scalar* col = l + i * stride;
      Scalar sum = v[i];
      for (Eigen::Index r = i + 1; r < nf_; ++r) sum -= col[r] * v[r];
      v[i] = sum / col[i];
    }
  }

  // v = H_w,FF^{-1} 1: depends on F only, so it is recomputed only when F changes.
  void update_v_() noexcept {
    v_.head(nf_).setOnes();
    forward_(v_);
    backward_(v_);
    sum_v_ = v_.head(nf_).sum();
  }

  // Minimiser of the equality-constrained problem on F into w_ (positions of F); returns mu.
  // f_F is first reduced by its mean c (exact: H w = (mu + c) 1 - f_F has the same w), so a large
  // common part of f cannot cancel inside mu v - H^{-1} f and push sum(w) off 1.
  Scalar solve_eqp_() noexcept {
    Scalar c = 0;
    for (Eigen::Index p = 0; p < nf_; ++p) c += fw_(free_(p));
    c /= Scalar(nf_);
    for (Eigen::Index p = 0; p < nf_; ++p) w_(p) = fw_(free_(p)) - c;
    forward_(w_);
    backward_(w_);
    const Scalar mu = (Scalar(1) + w_.head(nf_).sum()) / sum_v_;
    Scalar sum = 0;
    for (Eigen::Index p = 0; p < nf_; ++p) {
      w_(p) = mu * v_(p) - w_(p);
      sum += w_(p);
    }
    if (sum > 0) w_.head(nf_) /= sum;  // removes the last rounding of the constraint
    return mu + c;
  }

  // grad_ = H_w x + f_w from the free columns only (x is zero elsewhere): |F| contiguous axpys.
  void compute_gradient_() noexcept {
    grad_ = fw_;
    for (Eigen::Index p = 0; p < nf_; ++p) grad_ += x_(free_(p)) * hw_.col(free_(p));
  }

  // The pivot that variable j would get in the factor of F + j: fills tmp_a_ with l = L^{-1} h
  // and returns d2 = h_jj - l^T l, the curvature of H_w along j's entering direction.
  Scalar candidate_pivot_(Eigen::Index j) noexcept {
    for (Eigen::Index p = 0; p < nf_; ++p) tmp_a_(p) = hw_(free_(p), j);
    forward_(tmp_a_);
    return hw_(j, j) - tmp_a_.head(nf_).squaredNorm();
  }

  // Appends j with l = tmp_a_ (from candidate_pivot_) and pivot d2 > 0.
  void append_(Eigen::Index j, Scalar d2) noexcept {
    for (Eigen::Index p = 0; p < nf_; ++p) l_(nf_, p) = tmp_a_(p);
    l_(nf_, nf_) = std::sqrt(d2);
    free_(nf_) = static_cast<int>(j);
    position_(j) = static_cast<int>(nf_);
    ++nf_;
    update_v_();
  }

  // Removes the free variable at position q: delete row and column q of L, then restore
  // triangularity of the trailing block with a rank-one Cholesky update.
  void remove_at_(Eigen::Index q) noexcept {
    const Eigen::Index n = nf_;
    position_(free_(q)) = -1;
    x_(free_(q)) = 0;
    // The column of L below the deleted row, which must be folded into the trailing block.
    for (Eigen::Index r = q + 1; r < n; ++r) column_(r - q - 1) = l_(r, q);
    // Shift rows/cols up-left.
    for (Eigen::Index c = q; c < n - 1; ++c) {
      for (Eigen::Index r = 0; r < n; ++r) l_(r, c) = l_(r, c + 1);
    }
    for (Eigen::Index r = q; r < n - 1; ++r) {
      for (Eigen::Index c = 0; c < n - 1; ++c) l_(r, c) = l_(r + 1, c);
    }
    for (Eigen::Index p = q; p < n - 1; ++p) {
      free_(p) = free_(p + 1);
      position_(free_(p)) = static_cast<int>(p);
    }
    nf_ = n - 1;
    // Rank-one update of the trailing (n-1-q) block with tmp_b_.
    const Eigen::Index m = nf_ - q;
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Index kk = q + k;
      const Scalar lkk = l_(kk, kk);
      const Scalar xk = column_(k);
      const Scalar r = std::hypot(lkk, xk);
      const Scalar c = r / lkk;
      const Scalar s = xk / lkk;
      l_(kk, kk) = r;
      for (Eigen::Index i = k + 1; i < m; ++i) {
        const Eigen::Index ii = q + i;
        l_(ii, kk) = (l_(ii, kk) + s * column_(i)) / c;
        column_(i) = c * column_(i) - s * l_(ii, kk);
      }
    }
    update_v_();
  }

  // Ratio test along direction d (positions of F) from x: largest step in [0, limit] that keeps
  // x + t d >= 0; returns t and the blocking position (or -1).
  Scalar ratio_test_(const Vector& d, Scalar limit, Eigen::Index& blocking) const noexcept {
    Scalar t = limit;
    blocking = -1;
    for (Eigen::Index p = 0; p < nf_; ++p) {
      if (d(p) < 0) {
        const Scalar xi = x_(free_(p));
        const Scalar tp = xi <= 0 ? Scalar(0) : xi / -d(p);
        if (tp < t || (blocking < 0 && tp <= t)) {
          t = tp;
          blocking = p;
        }
      }
    }
    return t;
  }

  Status iterate_() noexcept {
    const int max_it = settings_.max_iterations >= 0 ? settings_.max_iterations
                                                     : int(10 * k_ + 50);
    const Scalar tol = settings_.tolerance * scale_;
    tabu_.setZero();
    int it = 0;
    for (; it < max_it; ++it) {
      const Scalar mu = solve_eqp_();
      // Step from x towards the EQP minimiser w (both on F).
      for (Eigen::Index p = 0; p < nf_; ++p) tmp_b_(p) = w_(p) - x_(free_(p));
      bool at_minimum = true;
      for (Eigen::Index p = 0; p < nf_; ++p)
        if (w_(p) < 0) { at_minimum = false; break; }
      if (!at_minimum) {
        Eigen::Index blocking = -1;
        const Scalar t = ratio_test_(tmp_b_, Scalar(1), blocking);
        for (Eigen::Index p = 0; p < nf_; ++p) x_(free_(p)) += t * tmp_b_(p);
        if (t > 0) tabu_.setZero();
        if (blocking >= 0) {
          if (t <= 0) tabu_(free_(blocking)) = 1;
          remove_at_(blocking);
          renormalize_();
          continue;
        }
      }
      for (Eigen::Index p = 0; p < nf_; ++p) x_(free_(p)) = w_(p);

      // Pricing: the most negative bound multiplier g_i - mu among bound variables (the KKT
      // multiplier of a_i >= 0; not NET's lambda, the weight of Eq. 3's neutral term).
      compute_gradient_();
      Eigen::Index enter = -1;
      Scalar most_negative = -tol;
      Scalar worst_free = 0, worst_bound = 0;
      bool tabu_skipped = false;
      for (Eigen::Index i = 0; i < k_; ++i) {
        const Scalar multiplier = grad_(i) - mu;
        if (position_(i) >= 0) {
          worst_free = std::max(worst_free, std::abs(multiplier));
          continue;
        }
        worst_bound = std::max(worst_bound, -multiplier);
        if (multiplier < most_negative) {
          if (tabu_(i)) {
            tabu_skipped = true;
          } else {
            most_negative = multiplier;
            enter = i;
          }
        }
      }
      if (enter < 0) {
        if (tabu_skipped) {  // only degenerate moves were left: allow them again
          tabu_.setZero();
          continue;
        }
        info_.iterations = it + 1;
        info_.free_count = int(nf_);
        info_.kkt_residual = std::max(worst_free, worst_bound) / scale_;
        return Status::ok;
      }
      if (!enter_(enter)) return Status::not_positive_semidefinite;
    }
    return Status::not_converged;
  }

  // Brings variable j (bound, with a negative multiplier) into F.
  //
  // Normally j is appended to the factor and the next EQP solve moves to the new minimiser. When
  // j's pivot d2 is ~0, F + j is (nearly) singular: the entering direction d = [-H_FF^{-1} h; 1]
  // has curvature d2 and the objective changes along it at the rate `slope` (j's multiplier on
  // the first round). With no curvature, follow d to the first bound, drop that variable and
  // try again; F shrinks each round, so this ends. If the curvature would stop the step before
  // the bound (t d2 >= -slope), or the slope is no longer negative, append j with its small
  // pivot instead: the EQP step that follows is then the exact line search along d.
  // Returns false only when the objective falls without bound, which a PSD H cannot produce.
  bool enter_(Eigen::Index j) noexcept {
    bool moved = false;
    for (;;) {
      const Scalar hjj = hw_(j, j);
      const Scalar d2 = candidate_pivot_(j);
      if (d2 > settings_.singular_pivot * std::max(hjj, tiny_())) {
        append_(j, d2);
        break;
      }
      // d on F into tmp_b_ (tmp_a_ keeps l for a later append).
      for (Eigen::Index p = 0; p < nf_; ++p) tmp_b_(p) = tmp_a_(p);
      backward_(tmp_b_);
      for (Eigen::Index p = 0; p < nf_; ++p) tmp_b_(p) = -tmp_b_(p);
      // The slope from the gradient at the current point (x_j may already be > 0).
      compute_gradient_();
      if (x_(j) != 0) grad_ += x_(j) * hw_.col(j);
      Scalar slope = grad_(j);
      for (Eigen::Index p = 0; p < nf_; ++p) slope += grad_(free_(p)) * tmp_b_(p);
      Eigen::Index blocking = -1;
      const Scalar t = ratio_test_(tmp_b_, std::numeric_limits<Scalar>::infinity(), blocking);
      const bool curvature_first = d2 > 0 && (blocking < 0 || t * d2 >= -slope);
      if (!(slope < 0) || curvature_first || blocking < 0) {
        if (blocking < 0 && !(d2 > 0) && slope < 0) return false;
        // A floor keeps the factor defined when d2 rounds to <= 0: a perturbation of H_w of
        // relative size eps, below the solver's accuracy.
        append_(j, std::max(d2, eps_() * std::max(hjj, tiny_())));
        break;
      }
      for (Eigen::Index p = 0; p < nf_; ++p) x_(free_(p)) += t * tmp_b_(p);
      x_(j) += t;
      moved = moved || t > 0;
      remove_at_(blocking);
    }
    if (moved) tabu_.setZero();
    renormalize_();
    return true;
  }

  // Keeps sum(x) == 1 and x >= 0 on F exactly despite rounding in the steps.
  void renormalize_() noexcept {
    Scalar sum = 0;
    for (Eigen::Index p = 0; p < nf_; ++p) {
      Scalar& xi = x_(free_(p));
      if (xi < 0) xi = 0;
      sum += xi;
    }
    if (sum > 0)
      for (Eigen::Index p = 0; p < nf_; ++p) x_(free_(p)) /= sum;
  }

  Eigen::Index k_ = 0;
  Settings settings_{};
  Info info_{};
  Matrix hw_;        // C H C + rho 11^T
  Matrix scratch_;   // set_hessian work space
  Matrix l_;         // Cholesky factor of hw_ on F (leading nf_ block, lower)
  Vector center_shift_;  // u = H1/K, added to f
  Vector fw_;        // f + u for the current frame
  Vector x_;         // current iterate (full length)
  Vector v_, w_;     // H_w,FF^{-1} 1 and EQP minimiser (positions of F)
  Vector tmp_a_, tmp_b_;  // L^{-1} h of a candidate column; a step direction on F
  Vector column_;         // the deleted column of L during a removal
  Vector grad_;           // H_w x + f_w
  IndexVector free_;      // variable at each position of F
  IndexVector position_;  // position in F of each variable, -1 when bound
  IndexVector tabu_;      // entered and left without moving this solve: skip in pricing
  Eigen::Index nf_ = 0;
  Scalar sum_v_ = 0;
  Scalar rho_ = 0;            // the 11^T shift in H_w
  Scalar center_offset_ = 0;  // s = 1^T H 1 / K^2
  Scalar h_max_ = 0;          // max |H| of the caller's H
  Scalar scale_ = 1;
  bool has_hessian_ = false;
  bool warm_valid_ = false;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
