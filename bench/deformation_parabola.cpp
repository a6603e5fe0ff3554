// Structure curves on real faces (London neutral + smiling, iBUG 68): the parabola fit of a whole
// face (8 curves, 12 arcs), sampling the U / V point sets, and the ParabolaOffset policy's per-call
// fit and apply. One call per iteration, cycling over the 82 identities so that the timings
// include the data-dependent iteration counts.
#include <benchmark/benchmark.h>

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/deformation/parabola.hpp>
#include <netsketch/deformation/parabola_offset.hpp>
#include <netsketch/io/pts.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "real_problems.hpp"

namespace {

struct LondonFaces {
  std::vector<Eigen::Matrix2Xd> neutral;  // canonical frame, by each neutral's eye corners
  std::vector<Eigen::Matrix2Xd> smiling;  // by the same person's neutral transform
};

const LondonFaces& london_faces() {
  static const LondonFaces faces = [] {
    const auto dir = netsketch_bench::data_dir() / "london";
    std::vector<std::string> ids;
    for (const auto& e : netsketch_bench::fs::directory_iterator(dir / "neutral"))
      if (e.path().extension() == ".pts") ids.push_back(e.path().stem().string());
    std::sort(ids.begin(), ids.end());
    const netsketch::Layout layout = netsketch::ibug68();
    LondonFaces f;
    for (const auto& id : ids) {
      const auto pair = netsketch::normalize_pair(netsketch::read_pts(dir / "neutral" / (id + ".pts")),
                                                  netsketch::read_pts(dir / "smiling" / (id + ".pts")),
                                                  layout);
      f.neutral.push_back(pair.neutral);
      f.smiling.push_back(pair.expression);
    }
    if (f.neutral.size() < 2) {
      std::fprintf(stderr, "netsketch bench: need London faces in %s\n", dir.string().c_str());
      std::exit(2);
    }
    return f;
  }();
  return faces;
}

template <typename T>
std::vector<netsketch::Shape<T>> cast_all(const std::vector<Eigen::Matrix2Xd>& v) {
  std::vector<netsketch::Shape<T>> out;
  for (const auto& s : v) out.push_back(s.cast<T>());
  return out;
}

// W^S of one whole face: 8 curves, 12 Levenberg-Marquardt arc fits.
template <typename T>
void BM_ParabolaFitFace(benchmark::State& state) {
  const auto faces = cast_all<T>(london_faces().neutral);
  const netsketch::StructureCurves<T> sc(netsketch::ibug68());
  auto w = sc.make_parameters();
  std::size_t i = 0;
  for (auto _ : state) {
    const netsketch::Status s = sc.fit(faces[i], w);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(w.data());
    i = (i + 1) % faces.size();
  }
}
BENCHMARK_TEMPLATE(BM_ParabolaFitFace, double);
BENCHMARK_TEMPLATE(BM_ParabolaFitFace, float);

// The same with every landmark's curve coordinates (what re-synthesis needs).
void BM_ParabolaFitFaceCoordinates(benchmark::State& state) {
  const auto& faces = london_faces().smiling;
  const netsketch::StructureCurves<double> sc(netsketch::ibug68());
  auto w = sc.make_parameters();
  auto coords = sc.make_coordinates();
  std::size_t i = 0;
  for (auto _ : state) {
    const netsketch::Status s = sc.fit(faces[i], w, coords);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(coords.data());
    i = (i + 1) % faces.size();
  }
}
BENCHMARK(BM_ParabolaFitFaceCoordinates);

// U or V of Eq. 9-10: M points on each of the 12 arcs.
void BM_ParabolaSample(benchmark::State& state) {
  const netsketch::StructureCurves<double> sc(netsketch::ibug68());
  const auto w = sc.fit(london_faces().neutral.front());
  const auto t = netsketch::StructureCurves<double>::interior_parameters(state.range(0));
  Eigen::Matrix2Xd out(2, sc.sample_count(state.range(0)));
  for (auto _ : state) {
    const netsketch::Status s = sc.sample(w, t, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points"] = double(out.cols());
}
BENCHMARK(BM_ParabolaSample)->Arg(8)->Arg(32);

// ParabolaOffset::fit: the neighbour's smile parameters and their local difference.
void BM_ParabolaOffsetFit(benchmark::State& state) {
  const auto& f = london_faces();
  std::vector<netsketch::ParabolaOffset<double>> policies;
  for (std::size_t i = 0; i < 16; ++i) policies.emplace_back(f.neutral[i]);
  auto ws = policies.front().make_workspace();
  std::size_t i = 0;
  for (auto _ : state) {
    const netsketch::Status s = policies[i].fit(f.smiling[i], ws);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(ws.delta.data());
    i = (i + 1) % policies.size();
  }
}
BENCHMARK(BM_ParabolaOffsetFit);

// ParabolaOffset::apply: a neighbour's smile onto another face (fit of the query's curves plus
// re-synthesis of its 68 landmarks).
void BM_ParabolaOffsetApply(benchmark::State& state) {
  const auto& f = london_faces();
  const netsketch::ParabolaOffset<double> policy(f.neutral[0]);
  auto ws = policy.make_workspace();
  if (policy.fit(f.smiling[0], ws) != netsketch::Status::ok) state.SkipWithError("fit failed");
  Eigen::Matrix2Xd out(2, 68);
  std::size_t i = 1;
  for (auto _ : state) {
    const netsketch::Status s = policy.apply(ws, f.neutral[i], out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out.data());
    i = i + 1 < f.neutral.size() ? i + 1 : 1;
  }
}
BENCHMARK(BM_ParabolaOffsetApply);

// Level 1's special case 2 in parameter space: W_tar + (W_exp - W_neu) in the target's frames.
void BM_ParabolaOffsetApplyParameters(benchmark::State& state) {
  const auto& f = london_faces();
  const netsketch::ParabolaOffset<double> policy(f.neutral[0]);
  auto ws = policy.make_workspace();
  if (policy.fit(f.smiling[0], ws) != netsketch::Status::ok) state.SkipWithError("fit failed");
  const auto w = policy.curves().fit(f.neutral[1]);
  auto out = policy.curves().make_parameters();
  for (auto _ : state) {
    const netsketch::Status s = policy.apply_parameters(ws, w, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ParabolaOffsetApplyParameters);

}  // namespace
