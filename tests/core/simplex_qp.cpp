// Tests for core/simplex_qp.hpp: KKT/duality-gap checks on thousands of random problems, a
// brute-force oracle over all supports, closed forms on rank-deficient problems, warm == cold,
// fixed == dynamic, float, and every invalid input.
#include <netsketch/core/simplex_qp.hpp>

#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace {

using Eigen::Index;
using MatrixXd = Eigen::MatrixXd;
using VectorXd = Eigen::VectorXd;

// The duality gap of the simplex QP, a^T g - min_i g_i with g = H a + f: zero exactly at the
// optimum, and an upper bound on f(a) - f* everywhere on the simplex (convexity), so it is an
// oracle that does not trust the solver's own multipliers. Relative to max(|H|, |f|).
template <typename M, typename V>
double relative_gap(const M& H, const V& f, const V& a) {
  const MatrixXd Hm = H.template cast<double>();
  const VectorXd fm = f.template cast<double>();
  const VectorXd am = a.template cast<double>();
  const VectorXd g = Hm * am + fm;
  const double scale = std::max({Hm.cwiseAbs().maxCoeff(), fm.cwiseAbs().maxCoeff(), 1e-300});
  return (am.dot(g) - g.minCoeff()) / scale;
}

template <typename V>
bool on_simplex(const V& a, double tol) {
  return (a.array() >= 0).all() && std::abs(double(a.sum()) - 1.0) <= tol;
}

struct Problem {
  MatrixXd G;  // d x K examples; H = G^T G
  VectorXd b;  // target; f = -G^T b (+ optional noise outside the range of H)
  MatrixXd H;
  VectorXd f;
};

// Random least-squares-shaped problems with the structure real NET problems have: examples that
// share a large common part (faces in one frame), d below and above K, duplicated columns,
// targets inside or outside the hull, and optionally a general f not in the range of H.
Problem random_problem(std::mt19937& rng, Index k, Index d, int flavour) {
  std::normal_distribution<double> n01;
  Problem p;
  p.G.resize(d, k);
  const VectorXd common = VectorXd::NullaryExpr(d, [&] { return 150.0 + 50.0 * n01(rng); });
  for (Index j = 0; j < k; ++j)
    p.G.col(j) = common + VectorXd::NullaryExpr(d, [&] { return 3.0 * n01(rng); });
  if (flavour % 3 == 1 && k >= 2) {  // duplicated columns
    std::uniform_int_distribution<Index> pick(0, k - 1);
    for (Index j = 0; j < k / 3 + 1; ++j) p.G.col(pick(rng)) = p.G.col(pick(rng));
  }
  if (flavour % 3 == 2 && k >= 3) {  // exactly collinear triples
    std::uniform_real_distribution<double> u01(0, 1);
    const double t = u01(rng);
    p.G.col(2) = t * p.G.col(0) + (1 - t) * p.G.col(1);
  }
  if (flavour % 2 == 0) {  // target inside the hull
    VectorXd w = VectorXd::NullaryExpr(k, [&] { return std::abs(n01(rng)); });
    w /= w.sum();
    p.b = p.G * w;
  } else {
    p.b = common + VectorXd::NullaryExpr(d, [&] { return 4.0 * n01(rng); });
  }
  p.H = p.G.transpose() * p.G;
  p.f = -p.G.transpose() * p.b;
  if (flavour % 5 == 4) p.f += VectorXd::NullaryExpr(k, [&] { return 100.0 * n01(rng); });
  return p;
}

// Brute force over all 2^K - 1 supports: the optimum's smallest support S has a unique
// equality-constrained minimiser on S, which is strictly positive; so the best feasible
// stationary point over all supports is the optimum. Independent of the solver's method.
double brute_force_optimum(const MatrixXd& H, const VectorXd& f) {
  const Index k = H.rows();
  double best = std::numeric_limits<double>::infinity();
  for (unsigned mask = 1; mask < (1u << k); ++mask) {
    std::vector<Index> s;
    for (Index i = 0; i < k; ++i)
      if (mask & (1u << i)) s.push_back(i);
    const Index m = Index(s.size());
    MatrixXd kkt = MatrixXd::Zero(m + 1, m + 1);
    VectorXd rhs(m + 1);
    for (Index r = 0; r < m; ++r) {
      for (Index c = 0; c < m; ++c) kkt(r, c) = H(s[r], s[c]);
      kkt(r, m) = kkt(m, r) = 1;
      rhs(r) = -f(s[r]);
    }
    rhs(m) = 1;
    const VectorXd sol = kkt.completeOrthogonalDecomposition().solve(rhs);
    if ((kkt * sol - rhs).norm() > 1e-7 * (1 + rhs.norm())) continue;  // inconsistent
    VectorXd a = VectorXd::Zero(k);
    bool feasible = true;
    for (Index r = 0; r < m; ++r) {
      if (sol(r) < -1e-12) feasible = false;
      a(s[r]) = std::max(0.0, sol(r));
    }
    if (!feasible) continue;
    best = std::min(best, 0.5 * a.dot(H * a) + f.dot(a));
  }
  return best;
}

}  // namespace

TEST_CASE("simplex_qp: thousands of random problems satisfy the KKT conditions to 1e-12") {
  std::mt19937 rng(12345);
  const Index ks[] = {1, 2, 3, 4, 5, 7, 8, 10, 12, 16, 20, 32, 48, 64};
  int problems = 0;
  double worst = 0;
  for (int rep = 0; rep < 250; ++rep) {
    for (const Index k : ks) {
      if (k >= 32 && rep % 5 != 0) continue;  // fewer of the large ones, still hundreds
      const Index d = (rep % 2 == 0) ? std::max<Index>(1, k / 2) : 2 * k + 3;  // below and above K
      const Problem p = random_problem(rng, k, d, rep);
      netsketch::SimplexQP<double> qp(k);
      REQUIRE(qp.set_hessian(p.H) == netsketch::Status::ok);
      VectorXd a = VectorXd::Constant(k, -1);
      REQUIRE(qp.solve(p.f, a) == netsketch::Status::ok);
      REQUIRE(on_simplex(a, 1e-12));
      const double gap = relative_gap(p.H, p.f, a);
      worst = std::max(worst, gap);
      CHECK_MESSAGE(gap <= 1e-12, "k=" << k << " d=" << d << " flavour=" << rep);
      CHECK(qp.info().kkt_residual <= 1e-12);
      ++problems;
    }
  }
  MESSAGE("random problems: " << problems << ", worst relative duality gap " << worst);
  CHECK(problems >= 2000);
}

TEST_CASE("simplex_qp: lambda = 0 style problems (only the data term) and a general f") {
  // f outside the range of H (a linear term along zero-curvature directions) is still a convex
  // problem on the simplex: the minimum can sit on any face.
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  for (int rep = 0; rep < 300; ++rep) {
    const Index k = 2 + rep % 20, d = 1 + rep % 5;  // rank <= 5, often far below K
    const MatrixXd G = MatrixXd::NullaryExpr(d, k, [&] { return n01(rng); });
    const MatrixXd H = G.transpose() * G;
    const VectorXd f = VectorXd::NullaryExpr(k, [&] { return n01(rng); });
    netsketch::SimplexQP<double> qp(k);
    REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
    VectorXd a(k);
    REQUIRE(qp.solve(f, a) == netsketch::Status::ok);
    CHECK(on_simplex(a, 1e-12));
    CHECK(relative_gap(H, f, a) <= 1e-12);
  }
}

TEST_CASE("simplex_qp: brute-force oracle over all supports for K <= 10") {
  std::mt19937 rng(99);
  int compared = 0;
  for (int rep = 0; rep < 400; ++rep) {
    const Index k = 1 + rep % 10;
    const Index d = (rep % 3 == 0) ? 1 + rep % 4 : k + 2;
    const Problem p = random_problem(rng, k, d, rep);
    netsketch::SimplexQP<double> qp(k);
    REQUIRE(qp.set_hessian(p.H) == netsketch::Status::ok);
    VectorXd a(k);
    REQUIRE(qp.solve(p.f, a) == netsketch::Status::ok);
    const double oracle = brute_force_optimum(p.H, p.f);
    const double value = 0.5 * a.dot(p.H * a) + p.f.dot(a);
    const double scale = p.H.cwiseAbs().maxCoeff() + p.f.cwiseAbs().maxCoeff();
    CHECK_MESSAGE(std::abs(value - oracle) <= 1e-10 * scale,
                  "k=" << k << " d=" << d << " value=" << value << " oracle=" << oracle);
    CHECK(std::abs(qp.objective(p.f, a) - value) <= 1e-9 * scale);
    ++compared;
  }
  CHECK(compared == 400);
}

TEST_CASE("simplex_qp: exactly rank-deficient problems give exact answers") {
  SUBCASE("duplicated examples: the target equals one of them") {
    MatrixXd G(3, 4);
    G << 1, 1, 0, 5,  //
        2, 2, 1, 5,   //
        3, 3, 7, 5;
    const VectorXd b = G.col(0);
    const MatrixXd H = G.transpose() * G;
    const VectorXd f = -G.transpose() * b;
    netsketch::SimplexQP<double> qp(4);
    REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
    VectorXd a(4);
    REQUIRE(qp.solve(f, a) == netsketch::Status::ok);
    CHECK((G * a - b).norm() <= 1e-12 * b.norm());
    CHECK(a(0) + a(1) == doctest::Approx(1.0).epsilon(1e-14));
  }
  SUBCASE("collinear points on a line, target between two of them") {
    // 1-D examples at 0, 1, 2, 4 (rank 1 + the common direction): b = 1.5 is reached exactly.
    MatrixXd G(1, 4);
    G << 0, 1, 2, 4;
    const VectorXd b = VectorXd::Constant(1, 1.5);
    const MatrixXd H = G.transpose() * G;
    const VectorXd f = -G.transpose() * b;
    netsketch::SimplexQP<double> qp(4);
    REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
    VectorXd a(4);
    REQUIRE(qp.solve(f, a) == netsketch::Status::ok);
    CHECK(std::abs((G * a)(0) - 1.5) <= 1e-13);
    CHECK(on_simplex(a, 1e-14));
  }
  SUBCASE("64 examples in 20 dimensions with the target inside the hull: residual exactly zero") {
    std::mt19937 rng(3);
    std::normal_distribution<double> n01;
    for (int rep = 0; rep < 20; ++rep) {
      const MatrixXd G = (MatrixXd::NullaryExpr(20, 64, [&] { return n01(rng); }).array() + 100.0)
                             .matrix();
      VectorXd w = VectorXd::NullaryExpr(64, [&] { return std::abs(n01(rng)); });
      w /= w.sum();
      const VectorXd b = G * w;
      const MatrixXd H = G.transpose() * G;
      const VectorXd f = -G.transpose() * b;
      netsketch::SimplexQP<double> qp(64);
      REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
      VectorXd a(64);
      REQUIRE(qp.solve(f, a) == netsketch::Status::ok);
      // Exact: the hull contains b, so the minimum of ||Ga - b|| is 0 (up to rounding of b).
      CHECK((G * a - b).norm() <= 1e-10 * b.norm());
      CHECK(relative_gap(H, f, a) <= 1e-12);
    }
  }
  SUBCASE("all examples identical: H = c 11^T, every point of the simplex is optimal") {
    const MatrixXd H = MatrixXd::Constant(5, 5, 7.0);
    VectorXd f = VectorXd::Constant(5, -3.0);
    f(3) = -4.0;  // the linear term prefers example 3
    netsketch::SimplexQP<double> qp(5);
    REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
    VectorXd a(5);
    REQUIRE(qp.solve(f, a) == netsketch::Status::ok);
    CHECK(a(3) == doctest::Approx(1.0));
  }
}

TEST_CASE("simplex_qp: only curvature in the simplex plane matters") {
  // H - c 11^T is indefinite for large c, yet on the simplex it changes the objective by a
  // constant: same minimiser. A Hessian indefinite inside the plane is rejected.
  std::mt19937 rng(11);
  const Problem p = random_problem(rng, 6, 9, 0);
  netsketch::SimplexQP<double> qp(6), shifted(6);
  REQUIRE(qp.set_hessian(p.H) == netsketch::Status::ok);
  const MatrixXd Hs = p.H - MatrixXd::Constant(6, 6, 10 * p.H.maxCoeff());
  REQUIRE(shifted.set_hessian(Hs) == netsketch::Status::ok);
  VectorXd a(6), b(6);
  REQUIRE(qp.solve(p.f, a) == netsketch::Status::ok);
  REQUIRE(shifted.solve(p.f, b) == netsketch::Status::ok);
  CHECK((a - b).cwiseAbs().maxCoeff() <= 1e-9);

  MatrixXd indefinite = MatrixXd::Identity(3, 3);
  indefinite(0, 0) = -1;
  netsketch::SimplexQP<double> bad(3);
  CHECK(bad.set_hessian(indefinite) == netsketch::Status::not_positive_semidefinite);
}

TEST_CASE("simplex_qp: warm start equals cold start along a slowly changing sequence") {
  std::mt19937 rng(5);
  std::normal_distribution<double> n01;
  for (const Index k : {3, 8, 10, 16, 40}) {
    const Problem p = random_problem(rng, k, 2 * k, 1);
    netsketch::SimplexQP<double> warm(k), cold(k);
    cold.settings().warm_start = false;
    REQUIRE(warm.set_hessian(p.H) == netsketch::Status::ok);
    REQUIRE(cold.set_hessian(p.H) == netsketch::Status::ok);
    VectorXd b = p.b;
    int warm_frames = 0;
    for (int frame = 0; frame < 200; ++frame) {
      b += VectorXd::NullaryExpr(b.size(), [&] { return 0.3 * n01(rng); });
      const VectorXd f = -p.G.transpose() * b;
      VectorXd aw(k), ac(k);
      REQUIRE(warm.solve(f, aw) == netsketch::Status::ok);
      REQUIRE(cold.solve(f, ac) == netsketch::Status::ok);
      warm_frames += warm.info().warm_started;
      CHECK_FALSE(cold.info().warm_started);
      const double scale = p.H.cwiseAbs().maxCoeff() + f.cwiseAbs().maxCoeff();
      CHECK(std::abs(warm.objective(f, aw) - cold.objective(f, ac)) <= 1e-11 * scale);
      CHECK(relative_gap(p.H, f, aw) <= 1e-12);
    }
    CHECK(warm_frames == 199);
    warm.reset();
    VectorXd a(k);
    REQUIRE(warm.solve(p.f, a) == netsketch::Status::ok);
    CHECK_FALSE(warm.info().warm_started);
  }
}

TEST_CASE("simplex_qp: fixed-size and dynamic solvers give the same answer") {
  std::mt19937 rng(8);
  for (int rep = 0; rep < 50; ++rep) {
    const Problem p = random_problem(rng, 8, 12, rep);
    netsketch::SimplexQP<double, 8> fixed;
    netsketch::SimplexQP<double> dynamic(8);
    netsketch::SimplexQP<double, Eigen::Dynamic, 16> bounded(8);
    const Eigen::Matrix<double, 8, 8> H = p.H;
    const Eigen::Matrix<double, 8, 1> f = p.f;
    REQUIRE(fixed.set_hessian(H) == netsketch::Status::ok);
    REQUIRE(dynamic.set_hessian(p.H) == netsketch::Status::ok);
    REQUIRE(bounded.set_hessian(p.H) == netsketch::Status::ok);
    Eigen::Matrix<double, 8, 1> af;
    VectorXd ad(8);
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 16, 1> ab(8);
    REQUIRE(fixed.solve(f, af) == netsketch::Status::ok);
    REQUIRE(dynamic.solve(p.f, ad) == netsketch::Status::ok);
    REQUIRE(bounded.solve(p.f, ab) == netsketch::Status::ok);
    CHECK((af - ad).cwiseAbs().maxCoeff() <= 1e-12);
    CHECK((ab - ad).cwiseAbs().maxCoeff() <= 1e-12);
  }
}

TEST_CASE_TEMPLATE("simplex_qp: float and double", Scalar, float, double) {
  using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const double tol = std::is_same<Scalar, float>::value ? 2e-5 : 1e-12;
  std::mt19937 rng(21);
  for (int rep = 0; rep < 200; ++rep) {
    const Index k = 1 + rep % 16;
    Problem p = random_problem(rng, k, k + 4, rep);
    // Recentre before casting, as SimplexLeastSquares does: float cannot hold the raw Gram
    // matrix of faces that share a large common part.
    const VectorXd mean = p.G.rowwise().mean();
    p.G.colwise() -= mean;
    p.b -= mean;
    const Mat H = (p.G.transpose() * p.G).template cast<Scalar>();
    const Vec f = (-p.G.transpose() * p.b).template cast<Scalar>();
    netsketch::SimplexQP<Scalar> qp(k);
    REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
    Vec a(k);
    REQUIRE(qp.solve(f, a) == netsketch::Status::ok);
    CHECK(on_simplex(a, 10 * tol));
    CHECK(relative_gap(H, f, a) <= tol);
  }
}

TEST_CASE("simplex_qp: K = 1 always returns the single vertex") {
  netsketch::SimplexQP<double, 1> qp;
  REQUIRE(qp.set_hessian(Eigen::Matrix<double, 1, 1>::Constant(0.0)) == netsketch::Status::ok);
  Eigen::Matrix<double, 1, 1> a, f;
  f << 42.0;
  REQUIRE(qp.solve(f, a) == netsketch::Status::ok);
  CHECK(a(0) == 1.0);
}

TEST_CASE("simplex_qp: invalid input is rejected and outputs stay untouched") {
  const MatrixXd H = MatrixXd::Identity(3, 3);
  netsketch::SimplexQP<double> qp(3);
  VectorXd a = VectorXd::Constant(3, 0.25);
  const VectorXd untouched = a;
  const VectorXd f = VectorXd::Zero(3);

  CHECK(qp.solve(f, a) == netsketch::Status::not_initialized);
  CHECK(qp.set_hessian(MatrixXd::Identity(4, 4)) == netsketch::Status::size_mismatch);
  MatrixXd nan_h = H;
  nan_h(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(qp.set_hessian(nan_h) == netsketch::Status::non_finite_input);
  MatrixXd asym = H;
  asym(0, 1) = 0.5;
  CHECK(qp.set_hessian(asym) == netsketch::Status::not_symmetric);
  CHECK_FALSE(qp.has_hessian());

  REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
  VectorXd bad_f = f;
  bad_f(1) = std::numeric_limits<double>::infinity();
  CHECK(qp.solve(bad_f, a) == netsketch::Status::non_finite_input);
  bad_f(1) = std::numeric_limits<double>::quiet_NaN();
  CHECK(qp.solve(bad_f, a) == netsketch::Status::non_finite_input);
  CHECK(qp.solve(VectorXd::Zero(2), a) == netsketch::Status::size_mismatch);
  VectorXd short_a(2);
  CHECK(qp.solve(f, short_a) == netsketch::Status::size_mismatch);
  CHECK(a == untouched);

  // A rejected Hessian keeps the previous one in force.
  CHECK(qp.set_hessian(nan_h) == netsketch::Status::non_finite_input);
  CHECK(qp.has_hessian());
  REQUIRE(qp.solve(f, a) == netsketch::Status::ok);
  CHECK((a.array() - 1.0 / 3.0).abs().maxCoeff() <= 1e-15);

  // An iteration limit that cannot be met reports not_converged and leaves a alone.
  MatrixXd G = MatrixXd::Random(2, 3);
  netsketch::SimplexQP<double> limited(3);
  limited.settings().max_iterations = 0;
  REQUIRE(limited.set_hessian(G.transpose() * G) == netsketch::Status::ok);
  VectorXd kept = VectorXd::Constant(3, 7.0);
  CHECK(limited.solve(VectorXd::Ones(3), kept) == netsketch::Status::not_converged);
  CHECK(kept == VectorXd::Constant(3, 7.0));
}

TEST_CASE("simplex_qp: construction errors name the argument and the sizes") {
  CHECK_THROWS_WITH_AS(netsketch::SimplexQP<double>(0), "SimplexQP: k: expected >= 1, got 0",
                       netsketch::invalid_argument);
  CHECK_THROWS_WITH_AS((netsketch::SimplexQP<double, 8>(7)), "SimplexQP: k: expected 8, got 7",
                       netsketch::invalid_argument);
  CHECK_THROWS_WITH_AS((netsketch::SimplexQP<double, Eigen::Dynamic, 16>(17)),
                       "SimplexQP: k: expected 1..16, got 17", netsketch::invalid_argument);
}

// Regressions from an adversarial review: each of these failed before its fix.
TEST_CASE("simplex_qp: review regressions") {
  SUBCASE("negative curvature inside the plane hidden below a zero pivot is rejected") {
    const Eigen::Vector3d v(1, 1, -2);
    netsketch::SimplexQP<double> qp(3);
    CHECK(qp.set_hessian(MatrixXd(-0.1 * v * v.transpose())) ==
          netsketch::Status::not_positive_semidefinite);
    const Eigen::Vector4d u(1, 1, 1, -3), w(1, 1, -2, 0);
    netsketch::SimplexQP<double> qp4(4);
    CHECK(qp4.set_hessian(MatrixXd(u * u.transpose() - 0.1 * w * w.transpose())) ==
          netsketch::Status::not_positive_semidefinite);
  }
  SUBCASE("a large common part of f or H keeps the answer on the simplex") {
    std::mt19937 rng(77);
    std::normal_distribution<double> n01;
    for (const double c : {1e6, 1e8}) {
      for (int rep = 0; rep < 50; ++rep) {
        const MatrixXd G = MatrixXd::NullaryExpr(6, 8, [&] { return n01(rng); });
        const MatrixXd H = G.transpose() * G + MatrixXd::Constant(8, 8, c);
        const VectorXd f = VectorXd::NullaryExpr(8, [&] { return n01(rng); }).array() + c;
        netsketch::SimplexQP<double> qp(8);
        REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
        VectorXd a(8);
        REQUIRE(qp.solve(f, a) == netsketch::Status::ok);
        CHECK(std::abs(a.sum() - 1) <= 1e-14);
        CHECK(relative_gap(H, f, a) <= 1e-12);
      }
    }
    netsketch::SimplexQP<double> qp(3);
    REQUIRE(qp.set_hessian(MatrixXd::Identity(3, 3)) == netsketch::Status::ok);
    VectorXd a(3);
    REQUIRE(qp.solve(Eigen::Vector3d(1e16, -3e16, 0), a) == netsketch::Status::ok);
    CHECK(a == Eigen::Vector3d(0, 1, 0));
  }
  SUBCASE("near-duplicate examples converge to the exact answer") {
    for (const double delta : {1e-6, 1e-9, 1e-12, 1e-13, 1e-15}) {
      Eigen::Matrix2d H;
      H << 1, 1 - delta, 1 - delta, 1;
      netsketch::SimplexQP<double, 2> qp;
      REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
      Eigen::Vector2d a;
      REQUIRE_MESSAGE(qp.solve(Eigen::Vector2d::Zero(), a) == netsketch::Status::ok, "delta " << delta);
      CHECK(relative_gap(MatrixXd(H), VectorXd(Eigen::Vector2d::Zero()), VectorXd(a)) <= 1e-15);
    }
    Eigen::Matrix2f Hf;
    Hf << 1, 1 - 1e-4f, 1 - 1e-4f, 1;
    netsketch::SimplexQP<float, 2> qpf;
    REQUIRE(qpf.set_hessian(Hf) == netsketch::Status::ok);
    Eigen::Vector2f af;
    REQUIRE(qpf.solve(Eigen::Vector2f::Zero(), af) == netsketch::Status::ok);
    // A NET-shaped case: a face stored to ~7 digits next to itself, the signal between them.
    std::mt19937 rng(5);
    std::normal_distribution<double> n01;
    int failures = 0;
    for (int rep = 0; rep < 100; ++rep) {
      MatrixXd G = (MatrixXd::NullaryExpr(136, 10, [&] { return n01(rng); }).array() * 5 + 150).matrix();
      G.col(1) = G.col(0).array() * (1 + 1e-7 * VectorXd::NullaryExpr(136, [&] { return n01(rng); }).array());
      const VectorXd b = 0.5 * (G.col(0) + G.col(1));
      const MatrixXd H = G.transpose() * G;
      const VectorXd f = -G.transpose() * b;
      netsketch::SimplexQP<double> qp(10);
      REQUIRE(qp.set_hessian(H) == netsketch::Status::ok);
      VectorXd a(10);
      if (qp.solve(f, a) != netsketch::Status::ok || relative_gap(H, f, a) > 1e-12) ++failures;
    }
    CHECK(failures == 0);
  }
  SUBCASE("overflowing intermediates are reported, not returned as NaN weights") {
    Eigen::Matrix3d H;
    H << 1, 1, 0, 1, 1, 0, 0, 0, 1;
    netsketch::SimplexQP<double> qp(3);
    CHECK(qp.set_hessian(MatrixXd(1e308 * H)) != netsketch::Status::ok);
    REQUIRE(qp.set_hessian(MatrixXd(1e-10 * MatrixXd::Identity(3, 3))) == netsketch::Status::ok);
    VectorXd a = VectorXd::Constant(3, 5.0);
    const netsketch::Status s = qp.solve(Eigen::Vector3d(1e300, -1e300, 0), a);
    if (s == netsketch::Status::ok) {
      CHECK(a == Eigen::Vector3d(0, 1, 0));
    } else {
      CHECK(a == VectorXd::Constant(3, 5.0));
    }
  }
  SUBCASE("no curvature at all: H = 0 is an LP, decided by f at any scale") {
    netsketch::SimplexQP<double> qp(4);
    REQUIRE(qp.set_hessian(MatrixXd::Zero(4, 4)) == netsketch::Status::ok);
    VectorXd a(4);
    REQUIRE(qp.solve(Eigen::Vector4d(3e-20, 1e-20, -2e-20, 5e-20), a) == netsketch::Status::ok);
    CHECK(a == Eigen::Vector4d(0, 0, 1, 0));
    netsketch::SimplexQP<double> tiny(3);
    REQUIRE(tiny.set_hessian(MatrixXd::Constant(3, 3, 1e-14)) == netsketch::Status::ok);
    REQUIRE(tiny.solve(Eigen::Vector3d(2e-14, -1e-14, 0), a.head(3)) == netsketch::Status::ok);
    CHECK(a.head(3) == Eigen::Vector3d(0, 1, 0));
  }
  SUBCASE("settings outside their domain are rejected") {
    netsketch::SimplexQP<double> qp(3);
    REQUIRE(qp.set_hessian(MatrixXd::Identity(3, 3)) == netsketch::Status::ok);
    VectorXd a = VectorXd::Constant(3, 5.0);
    qp.settings().tolerance = std::nan("");
    CHECK(qp.solve(VectorXd::Zero(3), a) == netsketch::Status::invalid_parameter);
    qp.settings().tolerance = -1;
    CHECK(qp.solve(VectorXd::Zero(3), a) == netsketch::Status::invalid_parameter);
    qp.settings().tolerance = 0;
    qp.settings().singular_pivot = 1;
    CHECK(qp.solve(VectorXd::Zero(3), a) == netsketch::Status::invalid_parameter);
    CHECK(a == VectorXd::Constant(3, 5.0));
    qp.settings().singular_pivot = 0;
    CHECK(qp.solve(VectorXd::Zero(3), a) == netsketch::Status::ok);
  }
}
