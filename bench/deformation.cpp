// Per-frame cost of the thin-plate spline and radial basis policies on real data: a London
// neutral face (dlib 68 points, or a 24-point subset) as the fixed source, the 82 London smiling
// faces cycled as per-frame targets, and the lab's line sketch of the source face (the .tem
// template's 44 polylines resampled to about 2000 stroke samples) as the warped points.
//   fit        per-frame solve for a new target (the factorisation is done once, offline)
//   evaluator  the precomputed M x n warp of the fixed stroke samples: one product per frame
//   direct     apply(): kernel evaluations at every sample, for comparison
#include <benchmark/benchmark.h>

#include <netsketch/deformation/radial_basis.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/io/pts.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "real_problems.hpp"

namespace {

namespace fs = std::filesystem;
namespace k = netsketch::kernels;
using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "netsketch bench_deformation: %s\n", what.c_str());
  std::exit(2);
}

std::vector<std::string> identities(const fs::path& dir) {
  std::vector<std::string> ids;
  for (const auto& e : fs::directory_iterator(dir / "london/neutral"))
    if (e.path().extension() == ".pts") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  return ids;
}

// A Psychomorph .tem sketch: 189 points, then 44 lines (flag, count, point indices), each
// resampled at uniform arc length so that all lines together carry about `total` samples.
Points stroke_samples(const fs::path& file, Eigen::Index total) {
  std::ifstream in(file);
  long count = 0;
  if (!(in >> count) || count <= 0) die("cannot read " + file.string());
  Points p(2, count);
  for (long i = 0; i < count; ++i) in >> p(0, i) >> p(1, i);
  long lines = 0;
  in >> lines;
  std::vector<std::vector<long>> polylines;
  for (long l = 0; l < lines; ++l) {
    long flag = 0, n = 0;
    in >> flag >> n;
    std::vector<long> idx(static_cast<std::size_t>(n));
    for (auto& i : idx) in >> i;
    if (flag == 1 && !idx.empty()) idx.push_back(idx.front());  // closed
    polylines.push_back(idx);
  }
  if (!in) die("malformed line data in " + file.string());
  auto length = [&](const std::vector<long>& idx) {
    double len = 0;
    for (std::size_t i = 1; i < idx.size(); ++i) len += (p.col(idx[i]) - p.col(idx[i - 1])).norm();
    return len;
  };
  double all = 0;
  for (const auto& l : polylines) all += length(l);
  std::vector<Eigen::Vector2d> out;
  for (const auto& l : polylines) {
    const double len = length(l);
    if (len == 0) {  // a single point (the pupils)
      out.push_back(p.col(l.front()));
      continue;
    }
    const long n = std::max(2L, std::lround(double(total) * len / all));
    std::size_t seg = 1;
    double start = 0;  // arc length at the start of segment seg
    for (long s = 0; s < n; ++s) {
      const double at = len * double(s) / double(n - 1);
      while (seg + 1 < l.size() &&
             start + (p.col(l[seg]) - p.col(l[seg - 1])).norm() < at) {
        start += (p.col(l[seg]) - p.col(l[seg - 1])).norm();
        ++seg;
      }
      const Eigen::Vector2d a = p.col(l[seg - 1]), b = p.col(l[seg]);
      const double sl = (b - a).norm();
      out.push_back(sl > 0 ? Eigen::Vector2d(a + (b - a) * std::min(1.0, (at - start) / sl))
                           : Eigen::Vector2d(a));
    }
  }
  Points samples(2, Eigen::Index(out.size()));
  for (std::size_t i = 0; i < out.size(); ++i) samples.col(Eigen::Index(i)) = out[i];
  return samples;
}

// 24 of the 68 points: jaw, brows, nose, eye corners and mouth, about what level 1 samples.
Points subset24(const Points& face) {
  static const int idx[24] = {0,  4,  8,  12, 16, 17, 19, 21, 22, 24, 26, 27,
                              30, 31, 33, 35, 36, 39, 42, 45, 48, 51, 54, 57};
  Points s(2, 24);
  for (int i = 0; i < 24; ++i) s.col(i) = face.col(idx[i]);
  return s;
}

struct Data {
  Points source;                 // 001 neutral
  std::vector<Points> targets;   // the 82 smiling faces
  Points strokes;                // about 2000 samples of 001's sketch
};

const Data& data() {
  static const Data d = [] {
    const fs::path dir = netsketch_bench::data_dir();
    Data out;
    const auto ids = identities(dir);
    out.source = netsketch::read_pts<double>(dir / "london/neutral" / (ids.front() + ".pts"));
    for (const auto& id : ids)
      out.targets.push_back(netsketch::read_pts<double>(dir / "london/smiling" / (id + ".pts")));
    out.strokes = stroke_samples(dir / "london/sketch" / (ids.front() + ".tem"), 2000);
    return out;
  }();
  return d;
}

template <typename S>
std::vector<Eigen::Matrix<S, 2, Eigen::Dynamic>> targets_of(bool subset) {
  std::vector<Eigen::Matrix<S, 2, Eigen::Dynamic>> out;
  for (const auto& t : data().targets) out.push_back((subset ? subset24(t) : t).template cast<S>());
  return out;
}

void check(netsketch::Status s, benchmark::State& state) {
  if (s != netsketch::Status::ok) state.SkipWithError(netsketch::to_string(s));
}

// --- thin-plate spline --------------------------------------------------------------------------

template <typename S>
void BM_TpsFit(benchmark::State& state) {
  const bool subset = state.range(0) == 24;
  const Points src = subset ? subset24(data().source) : data().source;
  const netsketch::ThinPlateSpline<S> tps(src.cast<S>());
  auto ws = tps.make_workspace();
  const auto targets = targets_of<S>(subset);
  std::size_t f = 0;
  for (auto _ : state) {
    check(tps.fit(targets[f], ws), state);
    benchmark::DoNotOptimize(ws.coefficients.data());
    benchmark::ClobberMemory();
    f = (f + 1) % targets.size();
  }
  state.counters["points"] = double(src.cols());
}
BENCHMARK_TEMPLATE(BM_TpsFit, double)->Arg(68)->Arg(24);
BENCHMARK_TEMPLATE(BM_TpsFit, float)->Arg(68)->Arg(24);

// Per frame with the precomputed evaluator: target -> warped stroke samples (needs no fit).
template <typename S>
void BM_TpsEvaluator(benchmark::State& state) {
  const bool subset = state.range(0) == 24;
  const Points src = subset ? subset24(data().source) : data().source;
  const netsketch::ThinPlateSpline<S> tps(src.cast<S>());
  const auto ev = tps.make_evaluator(data().strokes.cast<S>());
  Eigen::Matrix<S, 2, Eigen::Dynamic> out(2, ev.size());
  const auto targets = targets_of<S>(subset);
  std::size_t f = 0;
  for (auto _ : state) {
    check(ev.apply(targets[f], out), state);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    f = (f + 1) % targets.size();
  }
  state.counters["samples"] = double(ev.size());
}
BENCHMARK_TEMPLATE(BM_TpsEvaluator, double)->Arg(68)->Arg(24);
BENCHMARK_TEMPLATE(BM_TpsEvaluator, float)->Arg(68)->Arg(24);

// Per frame without the evaluator: fit, then apply() at every stroke sample.
template <typename S>
void BM_TpsFitApplyDirect(benchmark::State& state) {
  const bool subset = state.range(0) == 24;
  const Points src = subset ? subset24(data().source) : data().source;
  const netsketch::ThinPlateSpline<S> tps(src.cast<S>());
  auto ws = tps.make_workspace();
  const Eigen::Matrix<S, 2, Eigen::Dynamic> strokes = data().strokes.cast<S>();
  Eigen::Matrix<S, 2, Eigen::Dynamic> out(2, strokes.cols());
  const auto targets = targets_of<S>(subset);
  std::size_t f = 0;
  for (auto _ : state) {
    check(tps.fit(targets[f], ws), state);
    check(tps.apply(ws, strokes, out), state);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    f = (f + 1) % targets.size();
  }
  state.counters["samples"] = double(strokes.cols());
}
BENCHMARK_TEMPLATE(BM_TpsFitApplyDirect, double)->Arg(68)->Arg(24)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_TpsFitApplyDirect, float)->Arg(68)->Unit(benchmark::kMicrosecond);

// Offline costs, for scale: the constructor (factorisation + solve operator) and the evaluator.
void BM_TpsSetup(benchmark::State& state) {
  const bool subset = state.range(0) == 24;
  const Points src = subset ? subset24(data().source) : data().source;
  for (auto _ : state) {
    netsketch::ThinPlateSpline<double> tps(src);
    benchmark::DoNotOptimize(&tps);
  }
}
BENCHMARK(BM_TpsSetup)->Arg(68)->Arg(24)->Unit(benchmark::kMicrosecond);

void BM_TpsMakeEvaluator(benchmark::State& state) {
  const netsketch::ThinPlateSpline<double> tps(data().source);
  for (auto _ : state) {
    auto ev = tps.make_evaluator(data().strokes);
    benchmark::DoNotOptimize(&ev);
  }
  state.counters["samples"] = double(data().strokes.cols());
}
BENCHMARK(BM_TpsMakeEvaluator)->Unit(benchmark::kMicrosecond);

// --- radial basis kernels (68 points, double) ---------------------------------------------------

template <typename Kernel>
Kernel kernel_for() {
  return Kernel{std::is_same<Kernel, k::Polyharmonic3>::value ||
                        std::is_same<Kernel, k::ThinPlate>::value
                    ? 1.0
                    : 1.0 / 50};  // about a tenth of the face: well conditioned at eta = 0
}

template <typename Kernel>
void BM_RbfFit(benchmark::State& state) {
  const netsketch::RadialBasis<Kernel, double> rbf(data().source, kernel_for<Kernel>());
  auto ws = rbf.make_workspace();
  const auto targets = targets_of<double>(false);
  std::size_t f = 0;
  for (auto _ : state) {
    check(rbf.fit(targets[f], ws), state);
    benchmark::DoNotOptimize(ws.coefficients.data());
    benchmark::ClobberMemory();
    f = (f + 1) % targets.size();
  }
}
BENCHMARK_TEMPLATE(BM_RbfFit, k::Gaussian);
BENCHMARK_TEMPLATE(BM_RbfFit, k::Multiquadric);
BENCHMARK_TEMPLATE(BM_RbfFit, k::InverseMultiquadric);
BENCHMARK_TEMPLATE(BM_RbfFit, k::Polyharmonic3);
BENCHMARK_TEMPLATE(BM_RbfFit, k::ThinPlate);

template <typename Kernel>
void BM_RbfApplyDirect(benchmark::State& state) {
  const netsketch::RadialBasis<Kernel, double> rbf(data().source, kernel_for<Kernel>());
  auto ws = rbf.make_workspace();
  Points out(2, data().strokes.cols());
  const auto targets = targets_of<double>(false);
  std::size_t f = 0;
  for (auto _ : state) {
    check(rbf.fit(targets[f], ws), state);
    check(rbf.apply(ws, data().strokes, out), state);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    f = (f + 1) % targets.size();
  }
  state.counters["samples"] = double(out.cols());
}
BENCHMARK_TEMPLATE(BM_RbfApplyDirect, k::Gaussian)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_RbfApplyDirect, k::Multiquadric)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_RbfApplyDirect, k::InverseMultiquadric)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_RbfApplyDirect, k::Polyharmonic3)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_RbfApplyDirect, k::ThinPlate)->Unit(benchmark::kMicrosecond);

// The evaluator does not depend on the kernel (it is the same M x n product); one for the record.
void BM_RbfEvaluatorGaussian(benchmark::State& state) {
  const netsketch::RadialBasis<k::Gaussian, double> rbf(data().source, kernel_for<k::Gaussian>());
  const auto ev = rbf.make_evaluator(data().strokes);
  Points out(2, ev.size());
  const auto targets = targets_of<double>(false);
  std::size_t f = 0;
  for (auto _ : state) {
    check(ev.apply(targets[f], out), state);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    f = (f + 1) % targets.size();
  }
}
BENCHMARK(BM_RbfEvaluatorGaussian);

}  // namespace
