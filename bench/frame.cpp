// The whole per-frame step of the hierarchy, per level set: HierarchicalTransfer::step on the
// real Pexels performance (all 472 frames, cycled) with a real London sketch (face 001, 189
// stroke points), the London smiles plus 40 ICT identities x 6 expressions as the database
// (head motion removed), the neutral and known-expression frames chosen automatically as
// netsketch-animate does. Level 2 uses Offset F_i with K = 10 nearest per expression label.
#include <benchmark/benchmark.h>

#include <netsketch/io/example_pairs.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/tem.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/pipeline/expression_frames.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/pipeline/live_transfer.hpp>

#include <memory>
#include <optional>
#include <vector>

#include "real_problems.hpp"

namespace {

namespace fs = std::filesystem;

template <typename S>
struct Data {
  using Face = netsketch::Shape<S, Eigen::Dynamic, 2>;
  netsketch::ExampleDatabase<S> db{netsketch::ibug68(), {}, netsketch::ExpressionAlignment::stable_points};
  std::vector<Face> frames;
  netsketch::TransferInputs<S> inputs;

  Data() {
    const fs::path dir = netsketch_bench::data_dir();
    for (const std::string& spec : {(dir / "london").string(), (dir / "ict/ict_lm68.txt").string() + ",identities=40,seed=1"})
      for (const auto& p : netsketch::read_database_source<S>(spec)) db.add(p.identity, p.label, p.neutral, p.expression);
    const auto track = netsketch::read_track(dir / "tracks/pexels_woman.lm68.txt");
    for (Eigen::Index f = 0; f < track.size(); ++f) frames.push_back(track.shape(f).template cast<S>());
    inputs.database = &db;
    inputs.source_neutral = frames[static_cast<std::size_t>(netsketch::choose_neutral_frame(frames, db.examples()))];
    const netsketch::SourceAlignment<S> source(inputs.source_neutral);
    for (const auto& c : netsketch::choose_expression_frames(source, frames, db.examples(), db.examples().labels()))
      if (c.frame >= 0) {
        inputs.expression_labels.push_back(c.label);
        inputs.source_expressions.push_back(frames[static_cast<std::size_t>(c.frame)]);
      }
    inputs.target_neutral = netsketch::read_pts(dir / "london/neutral/001.pts").template cast<S>();
    inputs.sketch_points = netsketch::read_tem<S>(dir / "london/sketch/001.tem").points;
  }
  static const Data& get() {
    static const Data d;
    return d;
  }
};

// The timed loop: `step(frame, out)` over the Pexels frames, cycled.
template <typename S, typename Output, typename Step>
void time_steps(benchmark::State& state, const Data<S>& data, Output& out, Step step) {
  std::size_t f = 0;
  for (auto _ : state) {
    const netsketch::Status s = step(data.frames[f], out);
    if (s != netsketch::Status::ok) {
      state.SkipWithError(netsketch::to_string(s));
      break;
    }
    benchmark::DoNotOptimize(out.landmarks.data());
    benchmark::DoNotOptimize(out.sketch_points.data());
    benchmark::ClobberMemory();
    f = (f + 1) % data.frames.size();
  }
}

netsketch::TransferSettings bench_settings() {
  netsketch::TransferSettings settings;
  settings.select_component_parameters = false;  // prepare() cost is not measured here
  return settings;
}

template <typename Transfer>
void BM_Step(benchmark::State& state) {
  using S = typename Transfer::Scalar;
  const Data<S>& data = Data<S>::get();
  Transfer transfer;
  transfer.prepare(data.inputs, bench_settings());
  auto out = transfer.make_output();
  time_steps(state, data, out, [&](const auto& frame, auto& o) { return transfer.step(frame, o); });
  state.counters["known"] = double(data.inputs.expression_labels.size());
  state.counters["stroke_points"] = double(data.inputs.sketch_points.cols());
}

// The same per-frame path through LiveTransfer: the tracker's landmarks smoothed (One Euro per
// region) before the transfer, 25 frames a second.
template <typename Transfer>
void BM_LiveStep(benchmark::State& state) {
  using S = typename Transfer::Scalar;
  const Data<S>& data = Data<S>::get();
  netsketch::LiveTransfer<Transfer> live;
  live.prepare(data.inputs, bench_settings());
  auto out = live.make_output();
  double time = 0;
  time_steps(state, data, out, [&](const auto& frame, auto& o) { return live.step(frame, time += 0.04, o); });
}

// Live calibration: the rest pose replaced (HierarchicalTransfer::recalibrate), cycling through
// the Pexels frames as the new rest pose. One call per frame at most, when the performer asks.
template <typename Transfer>
void BM_Recalibrate(benchmark::State& state) {
  using S = typename Transfer::Scalar;
  const Data<S>& data = Data<S>::get();
  Transfer transfer;
  transfer.prepare(data.inputs, bench_settings());
  std::size_t f = 0;
  for (auto _ : state) {
    const netsketch::Status s = transfer.recalibrate(data.frames[f]);
    if (s != netsketch::Status::ok) {
      state.SkipWithError(netsketch::to_string(s));
      break;
    }
    benchmark::ClobberMemory();
    f = (f + 1) % data.frames.size();
  }
}

// Set-up, what an engine pays once per target against once per performer: the rig (the NETs'
// neighbour searches and F_i fits, the target's known expressions, the sketch warp; fixed K and
// lambda here, a cross-validated selection adds to the rig only) and a performer on it (the
// calibration and copies of the levels' per-frame parts).
template <typename Transfer>
void BM_BuildRig(benchmark::State& state) {
  using S = typename Transfer::Scalar;
  const Data<S>& data = Data<S>::get();
  for (auto _ : state) {
    const typename Transfer::Rig rig(data.inputs, bench_settings());
    benchmark::DoNotOptimize(&rig);
  }
}

template <typename Transfer>
void BM_CreatePerformer(benchmark::State& state) {
  using S = typename Transfer::Scalar;
  const Data<S>& data = Data<S>::get();
  const auto rig = std::make_shared<const typename Transfer::Rig>(data.inputs, bench_settings());
  for (auto _ : state) {
    const typename Transfer::Performer performer(rig, data.inputs.source_neutral, data.inputs.source_expressions);
    benchmark::DoNotOptimize(&performer);
  }
}

template <typename S>
using L1 = netsketch::StructureLevel<S>;
template <typename S>
using L2 = netsketch::ComponentLevel<netsketch::Offset<S>>;
template <typename S>
using L3 = netsketch::RenderLevel<S>;
using netsketch::HierarchicalTransfer;
// The following transfer (netsketch-animate's default; it ignores the known-expression frames).
template <typename S>
using Follow1 = netsketch::DisplacementLevel<S>;
template <typename S>
using Follow2 = netsketch::ComponentRefinementLevel<netsketch::Offset<S>>;

BENCHMARK_TEMPLATE(BM_Step, HierarchicalTransfer<L1<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Step, HierarchicalTransfer<L1<double>, L2<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Step, HierarchicalTransfer<L1<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Step, HierarchicalTransfer<L1<double>, L2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Step, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_LiveStep, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Recalibrate, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_BuildRig, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_CreatePerformer, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_BuildRig, HierarchicalTransfer<L1<double>, L2<double>, L3<double>>)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_CreatePerformer, HierarchicalTransfer<L1<double>, L2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Step, HierarchicalTransfer<L1<float>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Step, HierarchicalTransfer<L1<float>, L2<float>, L3<float>>)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
