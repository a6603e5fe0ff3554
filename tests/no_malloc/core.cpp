#include "no_malloc_guard.hpp"
// The core's per-frame calls allocate nothing: SimplexQP (fixed, bounded and dynamic sizes, warm
// starts, a NaN input), SimplexLeastSquares and the alignment. Construction happens outside the
// scope.
#include <doctest/doctest.h>

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/simplex_least_squares.hpp>
#include <netsketch/core/simplex_qp.hpp>

#include <Eigen/Dense>

#include <limits>
#include <random>
#include <vector>

using netsketch_test::NoAllocationScope;

namespace {

// Problems that exercise every branch: active-set growth and shrinkage, duplicated examples
// (zero-curvature steps), warm starts that stay and warm starts that move.
template <typename Scalar, int K>
struct Sequence {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> G;
  Eigen::Matrix<Scalar, K, K> H;
  std::vector<Eigen::Matrix<Scalar, K, 1>> fs;

  Sequence(Eigen::Index k, Eigen::Index d, unsigned seed) : H(k, k) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n01;
    G = Eigen::MatrixXd::NullaryExpr(d, k, [&] { return 3.0 * n01(rng); }).template cast<Scalar>();
    G.col(1) = G.col(0);  // exact duplicate
    H = G.transpose() * G;
    Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(d, [&] { return n01(rng); });
    for (int frame = 0; frame < 60; ++frame) {
      b += Eigen::VectorXd::NullaryExpr(d, [&] { return (frame % 10 == 0 ? 2.0 : 0.2) * n01(rng); });
      fs.push_back((-G.transpose() * b.cast<Scalar>()).eval());
    }
  }
};

template <typename Scalar, int K, int MaxK = K>
void solve_without_allocating(Eigen::Index k, Eigen::Index d) {
  Sequence<Scalar, K> seq(k, d, 17);
  netsketch::SimplexQP<Scalar, K, MaxK> qp(k);
  Eigen::Matrix<Scalar, K, 1, 0, MaxK, 1> a(k);
  auto bad = seq.fs.front();
  bad(0) = std::numeric_limits<Scalar>::quiet_NaN();
  // No doctest macro inside the scope: the framework allocates for its own bookkeeping.
  int failures = 0, changes = 0, last_free = -1;
  netsketch::Status bad_status = netsketch::Status::ok;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    failures += qp.set_hessian(seq.H) != netsketch::Status::ok;
    for (const auto& f : seq.fs) {
      failures += qp.solve(f, a) != netsketch::Status::ok;
      changes += qp.info().free_count != last_free;
      last_free = qp.info().free_count;
    }
    qp.reset();
    failures += qp.solve(seq.fs.front(), a) != netsketch::Status::ok;
    bad_status = qp.solve(bad, a);  // the early-return path
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(bad_status == netsketch::Status::non_finite_input);
  CHECK(allocations == 0);
  CHECK(changes > 1);  // the sequence really moved the active set
}

}  // namespace

TEST_CASE("no_malloc: the guard itself catches an allocation") {
  bool eigen_refused = false;
  {
    NoAllocationScope scope;
    try {
      Eigen::VectorXd v(100);
      v.setZero();
    } catch (const netsketch_test::eigen_assert_failure&) {
      eigen_refused = true;  // (the exception's own message may allocate: not counted here)
    }
  }
  std::size_t counted = 0;
  {
    NoAllocationScope scope;
    // A volatile sink: GCC may otherwise elide a new/delete pair whose result is unused.
    static int* volatile sink = nullptr;
    sink = new int(3);
    counted = scope.allocations();
    delete sink;
  }
  CHECK(eigen_refused);
  CHECK(counted == 1);
}

TEST_CASE("no_malloc: SimplexQP set_hessian and solve, fixed, bounded and dynamic sizes") {
  solve_without_allocating<double, 10>(10, 136);
  solve_without_allocating<float, 10>(10, 20);
  solve_without_allocating<double, Eigen::Dynamic>(10, 136);
  solve_without_allocating<double, Eigen::Dynamic>(64, 20);
  solve_without_allocating<double, Eigen::Dynamic, 32>(24, 40);
}

template <int K, int D>
void least_squares_without_allocating(Eigen::Index k, Eigen::Index d) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n01;
  const Eigen::MatrixXd E = Eigen::MatrixXd::NullaryExpr(d, k, [&] { return 100 + n01(rng); });
  const Eigen::MatrixXd N = Eigen::MatrixXd::NullaryExpr(d, k, [&] { return 100 + n01(rng); });
  const Eigen::Matrix<double, D, K> Ef = E, Nf = N;
  const Eigen::Matrix<double, D, 1> t = N.col(0);
  std::vector<Eigen::Matrix<double, D, 1>> frames;
  Eigen::VectorXd s = E.rowwise().mean();
  for (int i = 0; i < 50; ++i) {
    s += Eigen::VectorXd::NullaryExpr(d, [&] { return 0.5 * n01(rng); });
    frames.push_back(s);
  }
  netsketch::SimplexLeastSquares<double, K, D> ls(k, d);
  Eigen::Matrix<double, K, 1> a = Eigen::Matrix<double, K, 1>::Zero(k);
  Eigen::Matrix<double, D, 1> out = Eigen::Matrix<double, D, 1>::Zero(d);
  int failures = 0;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    failures += ls.set_examples(Ef, Nf, t, 0.5) != netsketch::Status::ok;
    for (const auto& frame : frames) {
      failures += ls.solve(frame, a) != netsketch::Status::ok;
      failures += ls.combine(a, out) != netsketch::Status::ok;
    }
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(allocations == 0);
}

TEST_CASE("no_malloc: SimplexLeastSquares set_examples, solve and combine") {
  least_squares_without_allocating<10, 136>(10, 136);
  least_squares_without_allocating<Eigen::Dynamic, Eigen::Dynamic>(10, 136);
  least_squares_without_allocating<Eigen::Dynamic, Eigen::Dynamic>(64, 20);
}

template <typename Scalar, int N>
void alignment_without_allocating() {
  std::mt19937 rng(9);
  std::normal_distribution<double> n01;
  using Face = netsketch::Shape<Scalar, N>;
  Face face = Eigen::MatrixXd::NullaryExpr(2, 68, [&] { return 150 + 40 * n01(rng); }).template cast<Scalar>();
  Face moved = face, out = face, recovered = face;
  const netsketch::Layout layout = netsketch::ibug68();  // offline: a layout allocates
  netsketch::Similarity<Scalar, 2> t, back;
  netsketch::NormalizedPair<Scalar, N> pair{face, face, {}};  // outputs sized by the caller
  int failures = 0;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    failures += netsketch::canonical_transform(face, layout, t) != netsketch::Status::ok;
    failures += t.apply(face, moved) != netsketch::Status::ok;
    failures += netsketch::similarity_procrustes(moved, face, back) != netsketch::Status::ok;
    failures += back.apply(moved, recovered) != netsketch::Status::ok;
    out = recovered;
    failures += (t * back).apply(out, out) != netsketch::Status::ok;  // in place
    failures += netsketch::normalize_pair(face, moved, layout, netsketch::CanonicalFrame{}, pair) !=
                netsketch::Status::ok;
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(allocations == 0);
  // The results are right, not just allocation-free: Procrustes undoes t, t * back is the
  // identity, and normalize_pair moves the neutral face by the same t.
  const double tol = std::is_same<Scalar, float>::value ? 1e-3 : 1e-9;
  CHECK((recovered - face).cwiseAbs().maxCoeff() <= tol);
  CHECK((out - face).cwiseAbs().maxCoeff() <= tol);
  CHECK((pair.neutral - moved).cwiseAbs().maxCoeff() <= tol);
}

TEST_CASE("no_malloc: alignment estimates and applies similarities without allocating") {
  alignment_without_allocating<double, 68>();
  alignment_without_allocating<float, 68>();
  alignment_without_allocating<double, Eigen::Dynamic>();
}
