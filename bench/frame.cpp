// The whole per-frame step of the hierarchy, per level set (and through the C interface): HierarchicalTransfer::step on the
// real Pexels performance (all 472 frames, cycled) with a real London sketch (face 001, 189
// stroke points), the London smiles plus 40 ICT identities x 6 expressions as the database
// (head motion removed), the neutral and known-expression frames chosen automatically as
// netsketch-animate does. Level 2 uses Offset F_i with K = 10 nearest per expression label.
#include <benchmark/benchmark.h>

#include <netsketch/io/example_database_sources.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/rig_file.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/tem.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/pipeline/expression_frames.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/pipeline/live_transfer.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "real_problems.hpp"

#if NETSKETCH_BENCH_HAVE_C_API
#include <netsketch.h>
#endif

namespace {

namespace fs = std::filesystem;

// netsketch-animate's default database: the London pairs and 40 ICT identities.
std::vector<std::string> database_sources() {
  const fs::path dir = netsketch_bench::data_dir();
  return {(dir / "london").string(), (dir / "ict/ict_lm68.txt").string() + ",identities=40,seed=1"};
}

template <typename S>
struct Data {
  using Face = netsketch::Shape<S, Eigen::Dynamic, 2>;
  netsketch::ExampleDatabase<S> db = netsketch::read_example_database<S>(database_sources());
  std::vector<Face> frames;
  netsketch::TransferInputs<S> inputs;

  Data() {
    const fs::path dir = netsketch_bench::data_dir();
    const auto track = netsketch::read_track(dir / "tracks/pexels_woman.lm68.txt");
    for (Eigen::Index f = 0; f < track.size(); ++f) frames.push_back(track.shape(f).template cast<S>());
    inputs.database = &db;
    auto calibration = netsketch::choose_calibration_frames(frames, db.examples(), db.examples().labels());
    inputs.source_neutral = std::move(calibration.neutral);
    inputs.expression_labels = std::move(calibration.labels);
    inputs.source_expressions = std::move(calibration.expressions);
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

// The live step with each head pose (state.range(0): 0 the 2D similarity, 1 the 3D pose, the
// default), side by side in one run: what the 3D pose fit costs per frame.
template <typename Transfer>
void BM_LiveStepHeadPose(benchmark::State& state) {
  using S = typename Transfer::Scalar;
  const Data<S>& data = Data<S>::get();
  netsketch::TransferSettings settings = bench_settings();
  settings.head_pose = state.range(0) == 0 ? netsketch::HeadPoseFit::similarity : netsketch::HeadPoseFit::rotation_3d;
  netsketch::LiveTransfer<Transfer> live;
  live.prepare(data.inputs, settings);
  auto out = live.make_output();
  double time = 0;
  time_steps(state, data, out, [&](const auto& frame, auto& o) { return live.step(frame, time += 0.04, o); });
  state.SetLabel(netsketch::to_string(settings.head_pose));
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

// A rig from the data files (what an engine pays without a baked rig: reading and aligning the
// database, reading the sketch, the rig's NETs; with fixed K and lambda, and with them
// cross-validated as by default) against the rig loaded from its baked file's bytes
// (decode_rig, then the NETs from the choice the file holds). The rig's file size is a counter.
struct BakedInputs {
  std::vector<std::string> database = database_sources();
  fs::path sketch = netsketch_bench::data_dir() / "london/sketch/001.tem";
  fs::path landmarks = netsketch_bench::data_dir() / "london/neutral/001.pts";
  std::string file;  // the rig baked from these, with cross-validated K and lambda
  template <typename Transfer>
  static const BakedInputs& get() {
    static const BakedInputs in = [] {
      BakedInputs b;
      netsketch::BakedRig baked;
      baked.database = netsketch::read_example_database<double>(b.database);
      baked.sketch = netsketch::read_sketch<double>(b.sketch, b.landmarks);
      const typename Transfer::Rig rig(netsketch::rig_inputs(baked));
      baked.settings.component_parameters.clear();
      for (const auto& c : rig.template level<2>().components()) baked.settings.component_parameters.push_back(c.parameters);
      b.file = netsketch::encode_rig(baked);
      return b;
    }();
    return in;
  }
};

// `selected`: level 2's K and lambda cross-validated, as netsketch-bake and netsketch-animate
// do by default (else fixed, bench_settings()).
template <typename Transfer, bool selected>
void BM_RigFromFiles(benchmark::State& state) {
  const BakedInputs& in = BakedInputs::get<Transfer>();
  for (auto _ : state) {
    const netsketch::ExampleDatabase<double> db = netsketch::read_example_database<double>(in.database);
    const netsketch::Sketch<double> sketch = netsketch::read_sketch<double>(in.sketch, in.landmarks);
    netsketch::RigInputs<double> inputs;
    inputs.database = &db;
    inputs.target_neutral = sketch.landmarks;
    inputs.sketch_points = sketch.stroke_points();
    netsketch::TransferSettings settings = bench_settings();
    settings.select_component_parameters = selected;
    const typename Transfer::Rig rig(inputs, settings);
    benchmark::DoNotOptimize(&rig);
  }
}

template <typename Transfer>
void BM_RigFromBakedFile(benchmark::State& state) {
  const BakedInputs& in = BakedInputs::get<Transfer>();
  for (auto _ : state) {
    netsketch::BakedRig baked;
    std::string message;
    if (netsketch::decode_rig(reinterpret_cast<const unsigned char*>(in.file.data()), in.file.size(), baked,
                              message) != netsketch::Status::ok) {
      state.SkipWithError(message.c_str());
      break;
    }
    const typename Transfer::Rig rig(netsketch::rig_inputs(baked), baked.settings);
    benchmark::DoNotOptimize(&rig);
  }
  state.counters["file_bytes"] = double(in.file.size());
}

// decode_rig alone: the file's share of the load.
template <typename Transfer>
void BM_RigDecode(benchmark::State& state) {
  const BakedInputs& in = BakedInputs::get<Transfer>();
  for (auto _ : state) {
    netsketch::BakedRig baked;
    std::string message;
    const netsketch::Status s =
        netsketch::decode_rig(reinterpret_cast<const unsigned char*>(in.file.data()), in.file.size(), baked, message);
    benchmark::DoNotOptimize(s);
  }
}

#if NETSKETCH_BENCH_HAVE_C_API
// The C interface's step (include/netsketch.h, through the shared library) against the same
// call in C++: both a LiveTransfer over the following transfer in double, on one rig's inputs
// (the database above, sketch 001's strokes as read_sketch_tem gives them, K = 10, lambda =
// 0.1), the Pexels frames from the same neutral. The C call adds the float buffers' casts.
struct CApiInputs {
  std::vector<std::string> database = database_sources();
  fs::path sketch, landmarks;
  CApiInputs() {
    const fs::path dir = netsketch_bench::data_dir();
    sketch = dir / "london/sketch/001.tem";
    landmarks = dir / "london/neutral/001.pts";
  }
};

void BM_CApiStep(benchmark::State& state) {
  const Data<double>& data = Data<double>::get();
  const CApiInputs in;
  std::vector<const char*> database;
  for (const std::string& s : in.database) database.push_back(s.c_str());
  const std::string sketch = in.sketch.string(), landmarks = in.landmarks.string();
  netsketch_rig_sources sources = netsketch_rig_sources_default();
  sources.database = database.data();
  sources.database_count = database.size();
  sources.sketch = sketch.c_str();
  sources.landmarks = landmarks.c_str();
  sources.k = 10;
  sources.lambda = 0.1;
  char message[512];
  netsketch_rig* rig = nullptr;
  netsketch_performer* performer = nullptr;
  if (netsketch_rig_build(&sources, &rig, message, sizeof message) != NETSKETCH_OK) {
    state.SkipWithError(message);
    return;
  }
  const Eigen::Matrix2Xf neutral = data.inputs.source_neutral.cast<float>();
  if (netsketch_performer_create(rig, neutral.data(), 68, nullptr, &performer, message, sizeof message) != NETSKETCH_OK) {
    state.SkipWithError(message);
    netsketch_rig_release(rig);
    return;
  }
  std::vector<Eigen::Matrix2Xf> frames;
  for (const auto& f : data.frames) frames.push_back(f.cast<float>());
  const std::size_t m = netsketch_rig_sketch_point_count(rig);
  std::vector<float> out_landmarks(2 * 68), out_sketch(2 * m);
  std::size_t f = 0;
  double time = 0;
  for (auto _ : state) {
    const netsketch_status s = netsketch_performer_step(performer, frames[f].data(), 68, time += 0.04,
                                                        out_landmarks.data(), 68, out_sketch.data(), m);
    if (s != NETSKETCH_OK) {
      state.SkipWithError(netsketch_status_string(s));
      break;
    }
    benchmark::DoNotOptimize(out_sketch.data());
    benchmark::ClobberMemory();
    f = (f + 1) % frames.size();
  }
  state.counters["stroke_points"] = double(m);
  netsketch_performer_release(performer);
  netsketch_rig_release(rig);
}

template <typename Transfer>
void BM_CApiTwinLiveStep(benchmark::State& state) {
  const Data<double>& data = Data<double>::get();
  const CApiInputs in;
  const netsketch::ExampleDatabase<double> db = netsketch::read_example_database<double>(in.database);
  const netsketch::Sketch<double> sketch = netsketch::read_sketch_tem<double>(in.sketch, in.landmarks);
  netsketch::RigInputs<double> rig_inputs;
  rig_inputs.database = &db;
  rig_inputs.target_neutral = sketch.landmarks;
  rig_inputs.sketch_points = sketch.stroke_points();
  const auto rig = std::make_shared<const typename Transfer::Rig>(rig_inputs, bench_settings());
  netsketch::LiveTransfer<Transfer> live;
  live.prepare(rig, data.inputs.source_neutral);
  auto out = live.make_output();
  double time = 0;
  time_steps(state, data, out, [&](const auto& frame, auto& o) { return live.step(frame, time += 0.04, o); });
  state.counters["stroke_points"] = double(sketch.point_count());
}
#endif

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
BENCHMARK_TEMPLATE(BM_LiveStepHeadPose, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)
    ->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
#if NETSKETCH_BENCH_HAVE_C_API
BENCHMARK_TEMPLATE(BM_CApiTwinLiveStep, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CApiStep)->Unit(benchmark::kMicrosecond);
#endif
BENCHMARK_TEMPLATE(BM_Recalibrate, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_BuildRig, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_CreatePerformer, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_RigFromFiles, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>, false)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_RigFromFiles, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>, true)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_RigFromBakedFile, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_RigDecode, HierarchicalTransfer<Follow1<double>, Follow2<double>, L3<double>>)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_BuildRig, HierarchicalTransfer<L1<double>, L2<double>, L3<double>>)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_CreatePerformer, HierarchicalTransfer<L1<double>, L2<double>, L3<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Step, HierarchicalTransfer<L1<float>>)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Step, HierarchicalTransfer<L1<float>, L2<float>, L3<float>>)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
