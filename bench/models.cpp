// Per-frame cost of the models' reconstruct(noisy, out) on real data: the models are built from
// the London smiles of 81 identities (the last identity, the target, left out) in the canonical
// frame (ExampleDatabase: each pair normalised with its neutral's transform), for the whole face
// (68 points, d = 136) and for each component of ibug68() (ExampleDatabase::component: each
// pair centred on its neutral component); the frames are the Pexels performance (each frame
// aligned by its own eye corners) moved onto the target's neutral face, cycled.
//
// One fixture, ModelBench<Model>, serves every model: Build<Model> says how a model is made from
// a Part (the examples, the target's neutral face and the frames of one component). Adding a
// model (NET<Offset>, ...) is one Build specialisation and one NETSKETCH_BENCH_MODEL line.
// The benchmark argument is the part: 0 the whole face, 1.. the components in layout order; the
// label names it, counters give d and what the model kept (rank, modes).
#include <benchmark/benchmark.h>

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/model/active_shape_model.hpp>
#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/model/example_set.hpp>
#include <netsketch/model/morphable_model.hpp>
#include <netsketch/model/net.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "real_problems.hpp"

namespace {

namespace fs = std::filesystem;
using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

/// What every model is built from and run on, for the whole face or one component.
struct Part {
  std::string name;                        ///< "face" or the component's name
  netsketch::ExampleSet<double> examples;  ///< the 82 smiles (pairs), restricted to the part
  Points target_neutral;                   ///< the last identity's aligned neutral, the part's points
  std::vector<Points> frames;              ///< the performance on the target, the part's points
};

const std::vector<Part>& parts() {
  static const std::vector<Part> all = [] {
    const fs::path dir = netsketch_bench::data_dir();
    const netsketch::Layout layout = netsketch::ibug68();
    std::vector<std::string> ids;
    for (const auto& e : fs::directory_iterator(dir / "london/neutral"))
      if (e.path().extension() == ".pts") ids.push_back(e.path().stem().string());
    std::sort(ids.begin(), ids.end());
    netsketch::ExampleDatabase<double> db(layout);
    for (const std::string& id : ids)
      db.add(id, "smiling", netsketch::read_pts(dir / "london/neutral" / (id + ".pts")),
             netsketch::read_pts(dir / "london/smiling" / (id + ".pts")));
    const netsketch::ExampleSet<double>& smiles = db.examples();
    const Points target = smiles.of_identity(ids.back()).neutral(0);
    const auto track = netsketch::read_track(dir / "tracks/pexels_woman.lm68.txt");
    std::vector<Points> frames;
    Points first;
    for (Eigen::Index f = 0; f < track.size(); ++f) {
      const Points face(track.shape(f));
      const Points aligned = netsketch::canonical_transform(face, layout).apply(face);
      if (f == 0) first = aligned;
      frames.push_back(target + (aligned - first));
    }
    std::vector<Part> out;
    out.push_back(Part{"face", smiles.without_identity(ids.back()), target, frames});
    for (int c = 0; c < int(layout.components.size()); ++c) {
      const auto framed = db.component_frame(target, c);
      Part p{layout.components[std::size_t(c)].name,
             db.component(c).without_identity(ids.back()), framed.face, {}};
      for (const Points& f : frames) p.frames.push_back(db.component_of(f, c, framed.transform));
      out.push_back(std::move(p));
    }
    return out;
  }();
  return all;
}

/// How a model is built from a Part, and what to report about it.
template <typename Model>
struct Build;

template <typename S>
struct Build<netsketch::MorphableModel<S>> {
  static netsketch::MorphableModel<S> make(const Part& p) {
    return netsketch::MorphableModel<S>(p.examples);
  }
  static void report(const netsketch::MorphableModel<S>& m, benchmark::State& state) {
    state.counters["rank"] = double(m.rank());
  }
};

template <typename S>
struct Build<netsketch::ActiveShapeModel<S>> {
  static netsketch::ActiveShapeModel<S> make(const Part& p) {
    return netsketch::ActiveShapeModel<S>(p.examples);  // 95% of the variance, 3 sd box
  }
  static void report(const netsketch::ActiveShapeModel<S>& m, benchmark::State& state) {
    state.counters["modes"] = double(m.mode_count());
  }
};

/// NET with K = 10 (lambda 0.1) for the part's target neutral; Policy's Scalar is the model's.
template <typename Policy, int K, int N>
struct Build<netsketch::NET<Policy, K, N>> {
  using S = typename Policy::Scalar;
  static netsketch::NET<Policy, K, N> make(const Part& p) {
    netsketch::ExampleSet<S> examples;
    for (Eigen::Index i = 0; i < p.examples.size(); ++i)
      examples.add(p.examples.identity(i), p.examples.label(i), p.examples.neutral(i).cast<S>(),
                   p.examples.expression(i).cast<S>());
    return netsketch::NET<Policy, K, N>(examples, p.target_neutral.cast<S>(), {10, 0.1});
  }
  static void report(const netsketch::NET<Policy, K, N>& m, benchmark::State& state) {
    state.counters["k"] = double(m.parameters().k);
  }
};

/// Prepares one model and the frames in its Scalar in SetUp; the timed loop is one
/// reconstruct() per iteration, the frames cycled.
template <typename Model>
class ModelBench : public benchmark::Fixture {
 public:
  using Scalar = typename Model::Scalar;
  using Frame = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;

  void SetUp(const benchmark::State& state) override {
    const Part& p = parts().at(std::size_t(state.range(0)));
    model_.emplace(Build<Model>::make(p));
    frames_.clear();
    for (const Points& f : p.frames) frames_.push_back(f.cast<Scalar>());
    out_.setZero(2, p.target_neutral.cols());
  }
  void TearDown(const benchmark::State&) override {
    model_.reset();
    frames_.clear();
  }

  void run(benchmark::State& state) {
    const Part& p = parts().at(std::size_t(state.range(0)));
    std::size_t f = 0;
    for (auto _ : state) {
      const netsketch::Status s = model_->reconstruct(frames_[f], out_);
      if (s != netsketch::Status::ok) {
        state.SkipWithError(netsketch::to_string(s));
        break;
      }
      benchmark::DoNotOptimize(out_.data());
      benchmark::ClobberMemory();
      f = (f + 1) % frames_.size();
    }
    state.SetLabel(p.name);
    state.counters["d"] = double(2 * p.target_neutral.cols());
    Build<Model>::report(*model_, state);
  }

 private:
  std::optional<Model> model_;
  std::vector<Frame> frames_;
  Frame out_;
};

// The whole face and the 7 components of ibug68().
constexpr int part_count = 8;

#define NETSKETCH_BENCH_MODEL(Name, ModelType)                                    \
  BENCHMARK_TEMPLATE_DEFINE_F(ModelBench, Name, ModelType)(benchmark::State & st) { \
    run(st);                                                                      \
  }                                                                               \
  BENCHMARK_REGISTER_F(ModelBench, Name)->DenseRange(0, part_count - 1)

// NET, K = 10: dynamic sizes on every part, float and double; TPS F_i (only set-up differs, the
// per-frame QP is the same size); and compile-time sizes, K = 10 and N = the part's landmarks,
// each registered on its own part.
NETSKETCH_BENCH_MODEL(NET_offset_double, netsketch::NET<netsketch::Offset<double>>);
NETSKETCH_BENCH_MODEL(NET_offset_float, netsketch::NET<netsketch::Offset<float>>);
NETSKETCH_BENCH_MODEL(NET_tps_double, netsketch::NET<netsketch::ThinPlateSpline<double>>);

#define NETSKETCH_BENCH_FIXED_NET(Name, S, N, part)                                       \
  BENCHMARK_TEMPLATE_DEFINE_F(ModelBench, Name, netsketch::NET<netsketch::Offset<S, N>, 10, N>) \
  (benchmark::State & st) { run(st); }                                                  \
  BENCHMARK_REGISTER_F(ModelBench, Name)->Arg(part)

NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_double_face, double, 68, 0);
NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_float_face, float, 68, 0);
NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_double_right_eye, double, 6, 1);
NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_double_left_eye, double, 6, 2);
NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_double_right_brow, double, 5, 3);
NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_double_left_brow, double, 5, 4);
NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_double_nose, double, 9, 5);
NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_double_mouth, double, 20, 6);
NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_double_contour, double, 17, 7);
NETSKETCH_BENCH_FIXED_NET(NET_offset_fixed_float_mouth, float, 20, 6);

NETSKETCH_BENCH_MODEL(MorphableModel_double, netsketch::MorphableModel<double>);
NETSKETCH_BENCH_MODEL(MorphableModel_float, netsketch::MorphableModel<float>);
NETSKETCH_BENCH_MODEL(ActiveShapeModel_double, netsketch::ActiveShapeModel<double>);
NETSKETCH_BENCH_MODEL(ActiveShapeModel_float, netsketch::ActiveShapeModel<float>);

// Offline cost, for scale: building each model for the whole face (0) and the mouth (6).
template <typename Model>
void BM_Build(benchmark::State& state) {
  const Part& p = parts().at(std::size_t(state.range(0)));
  for (auto _ : state) {
    Model m = Build<Model>::make(p);
    benchmark::DoNotOptimize(&m);
  }
  state.SetLabel(p.name);
}
BENCHMARK_TEMPLATE(BM_Build, netsketch::MorphableModel<double>)->Arg(0)->Arg(6)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Build, netsketch::ActiveShapeModel<double>)->Arg(0)->Arg(6)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
