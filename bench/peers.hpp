/// @file
/// The solvers SimplexQP is measured against, on the same problems, in the same binary:
/// a textbook FISTA with an exact simplex projection, and ALGLIB's dense QP solvers.
/// Benchmark code only: not part of the library.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>

#if NETSKETCH_BENCH_HAVE_ALGLIB
#include <optimization.h>
#endif

namespace netsketch_bench {

/// Relative duality gap a^T g - min g (g = H a + f), the accuracy measure every solver here is
/// held to: it bounds the objective error on the simplex.
inline double relative_gap(const Eigen::MatrixXd& H, const Eigen::VectorXd& f,
                           const Eigen::VectorXd& a, Eigen::VectorXd& g) {
  g.noalias() = H * a;
  g += f;
  const double scale = std::max(H.cwiseAbs().maxCoeff(), f.cwiseAbs().maxCoeff());
  return (a.dot(g) - g.minCoeff()) / scale;
}

/// Accelerated projected gradient (Beck & Teboulle's FISTA) with the exact O(K log K) Euclidean
/// projection onto the simplex (sort and threshold). Step 1/L with L the largest eigenvalue of H.
/// Stops when the relative duality gap, checked every `check_every` iterations, reaches `tolerance`.
class FistaSimplex {
 public:
  explicit FistaSimplex(Eigen::Index k)
      : x_(Eigen::VectorXd::Constant(k, 1.0 / double(k))), y_(k), x_next_(k), g_(k), z_(k),
        sorted_(k) {}

  void set_hessian(const Eigen::MatrixXd& H) {
    H_ = H;
    lipschitz_ = std::max(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H, Eigen::EigenvaluesOnly)
                              .eigenvalues()
                              .maxCoeff(),
                          1e-300);
  }

  /// Warm-started from the previous solution. Returns the iterations used.
  int solve(const Eigen::VectorXd& f, Eigen::VectorXd& a, double tolerance, int max_iterations,
            int check_every = 10) {
    y_ = x_;
    double t = 1;
    int it = 0;
    for (; it < max_iterations; ++it) {
      g_.noalias() = H_ * y_;
      g_ += f;
      z_ = y_ - g_ / lipschitz_;
      project_(z_, x_next_);
      const double t_next = 0.5 * (1 + std::sqrt(1 + 4 * t * t));
      y_ = x_next_ + ((t - 1) / t_next) * (x_next_ - x_);
      x_.swap(x_next_);
      t = t_next;
      if ((it + 1) % check_every == 0 && relative_gap(H_, f, x_, g_) <= tolerance) {
        ++it;
        break;
      }
    }
    a = x_;
    return it;
  }

 private:
  // Duchi et al. (2008): theta from the sorted values, then clamp.
  void project_(const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    sorted_ = v;
    std::sort(sorted_.data(), sorted_.data() + sorted_.size(), std::greater<double>());
    double cumulative = 0, theta = 0;
    for (Eigen::Index j = 0; j < sorted_.size(); ++j) {
      cumulative += sorted_(j);
      const double candidate = (cumulative - 1) / double(j + 1);
      if (sorted_(j) - candidate > 0) theta = candidate;
    }
    out = (v.array() - theta).cwiseMax(0.0).matrix();
  }

  Eigen::MatrixXd H_;
  double lipschitz_ = 1;
  Eigen::VectorXd x_, y_, x_next_, g_, z_, sorted_;
};

#if NETSKETCH_BENCH_HAVE_ALGLIB
/// ALGLIB's minqp on the same problem: bounds a >= 0, one equality sum(a) = 1, dense H.
/// The state is built once per problem (as an engine would); per frame only the linear term and
/// the starting point (the previous solution) change.
class AlglibSimplexQP {
 public:
  enum class Algorithm { bleic, dense_aul, dense_ipm };

  AlglibSimplexQP(const Eigen::MatrixXd& H, Algorithm algorithm, double tolerance)
      : k_(H.rows()) {
    alglib::minqpcreate(k_, state_);
    alglib::real_2d_array a;
    a.setcontent(k_, k_, H.data());  // symmetric, so column-major == row-major
    alglib::minqpsetquadraticterm(state_, a, true);
    alglib::minqpsetbcall(state_, 0.0, alglib::fp_posinf);
    alglib::real_2d_array c;
    c.setlength(1, k_ + 1);
    for (Eigen::Index j = 0; j < k_; ++j) c[0][j] = 1.0;
    c[0][k_] = 1.0;
    alglib::integer_1d_array ct;
    ct.setlength(1);
    ct[0] = 0;
    alglib::minqpsetlc(state_, c, ct);
    alglib::minqpsetscaleautodiag(state_);
    switch (algorithm) {
      case Algorithm::bleic: alglib::minqpsetalgobleic(state_, tolerance, 0, 0, 0); break;
      case Algorithm::dense_aul: alglib::minqpsetalgodenseaul(state_, tolerance, 1e4, 0); break;
      case Algorithm::dense_ipm: alglib::minqpsetalgodenseipm(state_, tolerance); break;
    }
    b_.setlength(k_);
    x_.setlength(k_);
    for (Eigen::Index j = 0; j < k_; ++j) x_[j] = 1.0 / double(k_);
  }

  /// Returns false when ALGLIB reports failure (termination type <= 0).
  bool solve(const Eigen::VectorXd& f, Eigen::VectorXd& out) {
    for (Eigen::Index j = 0; j < k_; ++j) b_[j] = f(j);
    alglib::minqpsetlinearterm(state_, b_);
    alglib::minqpsetstartingpoint(state_, x_);
    alglib::minqpoptimize(state_);
    alglib::minqpresults(state_, x_, report_);
    out.resize(k_);
    for (Eigen::Index j = 0; j < k_; ++j) out(j) = x_[j];
    return report_.terminationtype > 0;
  }

 private:
  Eigen::Index k_;
  alglib::minqpstate state_;
  alglib::minqpreport report_;
  alglib::real_1d_array b_, x_;
};
#endif

}  // namespace netsketch_bench
