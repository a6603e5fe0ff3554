// Per-solve latency of SimplexQP on real per-frame NET problems (London examples, the Pexels
// performance), fixed vs dynamic, cold vs warm, beside a textbook FISTA and ALGLIB's dense QP
// solvers on the same problems, and the E^T s floor. Every solver reports the worst relative
// duality gap it reached over the sequence (max_gap), so speed is compared at known accuracy.
#include "peers.hpp"
#include "real_problems.hpp"

#include <netsketch/core/simplex_least_squares.hpp>
#include <netsketch/core/simplex_qp.hpp>

#include <benchmark/benchmark.h>

#include <map>
#include <tuple>
#include <memory>
#include <utility>

namespace {

using netsketch_bench::RealProblem;

/// The QP form of a real problem: recentred H once, one f per frame (what every solver gets).
struct QPSequence {
  Eigen::MatrixXd H;
  std::vector<Eigen::VectorXd> f;
  Eigen::MatrixXd centered;  // E - m_E 1^T, for the floor
  Eigen::VectorXd mean;
  const RealProblem* problem = nullptr;
};

/// "net": London smiles transferred to a London target, driven by the Pexels performance (Eq. 3).
/// "blend": the performer's own key frames as examples (level 1, Eq. 5): larger supports.
enum class Kind { net, blend };

const QPSequence& sequence(Eigen::Index k, Eigen::Index d, Kind kind) {
  using Key = std::tuple<Eigen::Index, Eigen::Index, Kind>;
  static std::map<Key, std::pair<RealProblem, QPSequence>> cache;
  auto it = cache.find(Key{k, d, kind});
  if (it != cache.end()) return it->second.second;
  RealProblem p = kind == Kind::net ? netsketch_bench::real_problem(k, d)
                                    : netsketch_bench::blend_problem(k, d);
  QPSequence q;
  q.mean = p.E.rowwise().mean();
  q.centered = p.E.colwise() - q.mean;
  const Eigen::VectorXd mean_n = p.N.rowwise().mean();
  const Eigen::MatrixXd nc = p.N.colwise() - mean_n;
  q.H = 2 * (q.centered.transpose() * q.centered + p.lambda * nc.transpose() * nc);
  const Eigen::VectorXd f_fixed = -2 * p.lambda * nc.transpose() * (p.t - mean_n);
  for (const auto& s : p.frames) q.f.push_back(-2 * q.centered.transpose() * (s - q.mean) + f_fixed);
  auto& slot = cache[Key{k, d, kind}];
  slot.first = std::move(p);
  slot.second = std::move(q);
  slot.second.problem = &slot.first;
  return slot.second;
}

template <typename Solve>
double worst_gap(const QPSequence& q, Solve&& solve) {
  Eigen::VectorXd a(q.H.rows()), g(q.H.rows());
  double worst = 0;
  for (const auto& f : q.f) {
    solve(f, a);
    worst = std::max(worst, netsketch_bench::relative_gap(q.H, f, a, g));
  }
  return worst;
}

// --- SimplexQP ------------------------------------------------------------------------------

template <int K>
void qp_fixed(benchmark::State& state, Kind kind, Eigen::Index d, bool warm) {
  const QPSequence& q = sequence(K, d, kind);
  using QP = netsketch::SimplexQP<double, K>;
  auto qp = std::make_unique<QP>();
  qp->settings().warm_start = warm;
  if (qp->set_hessian(typename QP::Matrix(q.H)) != netsketch::Status::ok) {
    state.SkipWithError("set_hessian failed");
    return;
  }
  std::vector<typename QP::Vector> fs(q.f.begin(), q.f.end());
  typename QP::Vector a;
  std::size_t frame = 0;
  for (auto _ : state) {
    const netsketch::Status s = qp->solve(fs[frame], a);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
    if (++frame == fs.size()) frame = 0;
  }
  state.counters["max_gap"] = worst_gap(q, [&](const Eigen::VectorXd& f, Eigen::VectorXd& out) {
    typename QP::Vector af;
    (void)qp->solve(typename QP::Vector(f), af);
    out = af;
  });
}

void qp_dynamic(benchmark::State& state, Kind kind, Eigen::Index k, Eigen::Index d, bool warm) {
  const QPSequence& q = sequence(k, d, kind);
  netsketch::SimplexQP<double> qp(k);
  qp.settings().warm_start = warm;
  if (qp.set_hessian(q.H) != netsketch::Status::ok) {
    state.SkipWithError("set_hessian failed");
    return;
  }
  Eigen::VectorXd a(k);
  std::size_t frame = 0;
  long changes = 0, free_total = 0, iterations = 0;
  int last_free = -1;
  for (auto _ : state) {
    const netsketch::Status s = qp.solve(q.f[frame], a);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
    changes += qp.info().free_count != last_free;
    last_free = qp.info().free_count;
    free_total += last_free;
    iterations += qp.info().iterations;
    if (++frame == q.f.size()) frame = 0;
  }
  // How hard the sequence is: the support size, and how often it changes between frames.
  state.counters["support_changes/frame"] =
      benchmark::Counter(double(changes), benchmark::Counter::kAvgIterations);
  state.counters["iterations/frame"] =
      benchmark::Counter(double(iterations), benchmark::Counter::kAvgIterations);
  state.counters["free/frame"] =
      benchmark::Counter(double(free_total), benchmark::Counter::kAvgIterations);
  state.counters["max_gap"] = worst_gap(q, [&](const Eigen::VectorXd& f, Eigen::VectorXd& out) {
    (void)qp.solve(f, out);
  });
}

// --- peers ------------------------------------------------------------------------------------

void fista(benchmark::State& state, Kind kind, Eigen::Index k, Eigen::Index d) {
  const QPSequence& q = sequence(k, d, kind);
  netsketch_bench::FistaSimplex solver(k);
  solver.set_hessian(q.H);
  Eigen::VectorXd a(k);
  std::size_t frame = 0;
  long iterations = 0;
  const double tolerance = 1e-12;  // the accuracy SimplexQP is held to
  const int max_iterations = 20000;
  for (auto _ : state) {
    iterations += solver.solve(q.f[frame], a, tolerance, max_iterations);
    benchmark::DoNotOptimize(a.data());
    if (++frame == q.f.size()) frame = 0;
  }
  state.counters["iterations/solve"] =
      benchmark::Counter(double(iterations), benchmark::Counter::kAvgIterations);
  state.counters["max_gap"] = worst_gap(q, [&](const Eigen::VectorXd& f, Eigen::VectorXd& out) {
    solver.solve(f, out, tolerance, max_iterations);
  });
}

#if NETSKETCH_BENCH_HAVE_ALGLIB
void alglib(benchmark::State& state, Kind kind, Eigen::Index k, Eigen::Index d,
            netsketch_bench::AlglibSimplexQP::Algorithm algorithm) {
  const QPSequence& q = sequence(k, d, kind);
  // ALGLIB's own stopping rules are scale-dependent and looser than a 1e-12 gap; ask for its
  // tightest, and report the gap it reached.
  netsketch_bench::AlglibSimplexQP solver(q.H, algorithm, 1e-12);
  Eigen::VectorXd a(k);
  std::size_t frame = 0;
  long failures = 0;
  for (auto _ : state) {
    failures += !solver.solve(q.f[frame], a);
    benchmark::DoNotOptimize(a.data());
    if (++frame == q.f.size()) frame = 0;
  }
  state.counters["failures"] = double(failures);
  state.counters["max_gap"] = worst_gap(q, [&](const Eigen::VectorXd& f, Eigen::VectorXd& out) {
    solver.solve(f, out);
  });
}
#endif

// --- the floor and the whole per-frame step ----------------------------------------------------

template <int K, int D>
void floor_fixed(benchmark::State& state, Kind kind) {
  const QPSequence& q = sequence(K, D, kind);
  const Eigen::Matrix<double, D, K> centered = q.centered;
  const Eigen::Matrix<double, D, 1> mean = q.mean;
  std::vector<Eigen::Matrix<double, D, 1>> frames(q.problem->frames.begin(), q.problem->frames.end());
  Eigen::Matrix<double, D, 1> r;
  Eigen::Matrix<double, K, 1> f;
  std::size_t frame = 0;
  for (auto _ : state) {
    r = frames[frame] - mean;
    f.noalias() = centered.transpose() * r;
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
    if (++frame == frames.size()) frame = 0;
  }
}

void floor_dynamic(benchmark::State& state, Kind kind, Eigen::Index k, Eigen::Index d) {
  const QPSequence& q = sequence(k, d, kind);
  Eigen::VectorXd r(d), f(k);
  std::size_t frame = 0;
  for (auto _ : state) {
    r = q.problem->frames[frame] - q.mean;
    f.noalias() = q.centered.transpose() * r;
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
    if (++frame == q.problem->frames.size()) frame = 0;
  }
}

template <int K, int D>
void step_fixed(benchmark::State& state, Kind kind) {
  const QPSequence& q = sequence(K, D, kind);
  const RealProblem& p = *q.problem;
  using LS = netsketch::SimplexLeastSquares<double, K, D>;
  auto ls = std::make_unique<LS>();
  if (ls->set_examples(typename LS::Examples(p.E), typename LS::Examples(p.N),
                       typename LS::Point(p.t), p.lambda) != netsketch::Status::ok) {
    state.SkipWithError("set_examples failed");
    return;
  }
  std::vector<typename LS::Point> frames(p.frames.begin(), p.frames.end());
  typename LS::Weights a;
  std::size_t frame = 0;
  for (auto _ : state) {
    const netsketch::Status s = ls->solve(frames[frame], a);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
    if (++frame == frames.size()) frame = 0;
  }
}

void step_dynamic(benchmark::State& state, Kind kind, Eigen::Index k, Eigen::Index d) {
  const QPSequence& q = sequence(k, d, kind);
  const RealProblem& p = *q.problem;
  netsketch::SimplexLeastSquares<double> ls(k, d);
  if (ls.set_examples(p.E, p.N, p.t, p.lambda) != netsketch::Status::ok) {
    state.SkipWithError("set_examples failed");
    return;
  }
  Eigen::VectorXd a(k);
  std::size_t frame = 0;
  for (auto _ : state) {
    const netsketch::Status s = ls.solve(p.frames[frame], a);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
    if (++frame == p.frames.size()) frame = 0;
  }
}

// --- registration ------------------------------------------------------------------------------

std::string name(const char* what, Kind kind, Eigen::Index k, Eigen::Index d) {
  return std::string(what) + (kind == Kind::net ? "/net" : "/blend") + "/K=" + std::to_string(k) +
         "/d=" + std::to_string(d);
}

template <typename F>
void add(const std::string& n, F f) {
  benchmark::RegisterBenchmark(n.c_str(), f);
}

template <int K>
void register_k() {
#if NETSKETCH_BENCH_HAVE_ALGLIB
  using A = netsketch_bench::AlglibSimplexQP::Algorithm;
#endif
  for (const Kind kind : {Kind::net, Kind::blend}) {
    for (const int d : {20, 136}) {
      add(name("qp_warm_fixed", kind, K, d), [=](benchmark::State& s) { qp_fixed<K>(s, kind, d, true); });
      add(name("qp_warm_dynamic", kind, K, d), [=](benchmark::State& s) { qp_dynamic(s, kind, K, d, true); });
      add(name("qp_cold_fixed", kind, K, d), [=](benchmark::State& s) { qp_fixed<K>(s, kind, d, false); });
      add(name("qp_cold_dynamic", kind, K, d), [=](benchmark::State& s) { qp_dynamic(s, kind, K, d, false); });
      add(name("fista_warm", kind, K, d), [=](benchmark::State& s) { fista(s, kind, K, d); });
#if NETSKETCH_BENCH_HAVE_ALGLIB
      add(name("alglib_bleic_warm", kind, K, d), [=](benchmark::State& s) { alglib(s, kind, K, d, A::bleic); });
      add(name("alglib_dense_aul_warm", kind, K, d), [=](benchmark::State& s) { alglib(s, kind, K, d, A::dense_aul); });
      add(name("alglib_dense_ipm_warm", kind, K, d), [=](benchmark::State& s) { alglib(s, kind, K, d, A::dense_ipm); });
#endif
      add(name("floor_Ets_dynamic", kind, K, d), [=](benchmark::State& s) { floor_dynamic(s, kind, K, d); });
      add(name("step_warm_dynamic", kind, K, d), [=](benchmark::State& s) { step_dynamic(s, kind, K, d); });
    }
    add(name("floor_Ets_fixed", kind, K, 20), [=](benchmark::State& s) { floor_fixed<K, 20>(s, kind); });
    add(name("floor_Ets_fixed", kind, K, 136), [=](benchmark::State& s) { floor_fixed<K, 136>(s, kind); });
    add(name("step_warm_fixed", kind, K, 20), [=](benchmark::State& s) { step_fixed<K, 20>(s, kind); });
    add(name("step_warm_fixed", kind, K, 136), [=](benchmark::State& s) { step_fixed<K, 136>(s, kind); });
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_k<4>();
  register_k<8>();
  register_k<10>();
  register_k<16>();
  register_k<32>();
  register_k<64>();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
