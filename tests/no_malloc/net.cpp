#include "no_malloc_guard.hpp"
// NET's and the blendshapes' per-frame reconstruct allocates nothing: dynamic sizes (allocated
// once in the constructor), fixed sizes (no heap at all), float and double, over a sequence of
// noisy real smiles (warm starts, active-set changes), a bad frame, and an engine's interleaved
// float buffer through Eigen::Map. Construction happens outside the scope.
#include <doctest/doctest.h>

#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/model/blendshapes.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/net.hpp>

#include <Eigen/Core>

#include <limits>
#include <random>
#include <vector>

#include "model/london_database.hpp"

using netsketch_test::NoAllocationScope;

namespace {

template <typename S>
netsketch::ExampleSet<S> cast_set(const netsketch::ExampleSet<double>& in) {
  netsketch::ExampleSet<S> out;
  for (Eigen::Index i = 0; i < in.size(); ++i)
    out.add(in.identity(i), in.label(i), in.neutral(i).cast<S>(), in.expression(i).cast<S>());
  return out;
}

// Noisy versions of the target's real smile, drawn before the scope.
template <typename S>
std::vector<Eigen::Matrix<S, 2, Eigen::Dynamic>> frames(const Eigen::Matrix2Xd& smile) {
  std::mt19937_64 rng(3);
  std::vector<Eigen::Matrix<S, 2, Eigen::Dynamic>> out;
  for (double v : {0.0, 4.0, 16.0, 1.0, 9.0, 25.0}) {
    Eigen::Matrix2Xd f = smile;
    netsketch::add_gaussian_noise(f, v, rng);
    out.push_back(f.cast<S>());
  }
  return out;
}

template <typename Model, typename S>
void net_reconstruct_without_allocating(Model& model, const Eigen::Matrix2Xd& smile) {
  const auto sequence = frames<S>(smile);
  Eigen::Matrix<S, 2, Eigen::Dynamic> out(2, smile.cols()), bad = sequence[0];
  bad(1, 7) = std::numeric_limits<S>::quiet_NaN();
  std::vector<S> engine(static_cast<std::size_t>(2 * smile.cols()));
  int failures = 0;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    for (const auto& f : sequence) failures += model.reconstruct(f, out) != netsketch::Status::ok;
    failures += model.reconstruct(bad, out) != netsketch::Status::non_finite_input;
    // An engine's interleaved xy buffer, written in place.
    auto xy = netsketch::map_interleaved(engine.data(), smile.cols());
    xy = sequence[2];
    failures += model.reconstruct(xy, xy) != netsketch::Status::ok;
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(allocations == 0);
}

}  // namespace

TEST_CASE_TEMPLATE("no_malloc: NET::reconstruct and Blendshapes::reconstruct", S, float, double) {
  const auto& all = netsketch_test::london_database().examples();
  const netsketch::ExampleSet<S> rest = cast_set<S>(all.without_identity(all.identity(0)));
  const Eigen::Matrix<S, 2, Eigen::Dynamic> neutral = all.neutral(0).cast<S>();
  {
    netsketch::NET<netsketch::Offset<S>> net(rest, neutral, {40, 0.1});
    net_reconstruct_without_allocating<decltype(net), S>(net, all.expression(0));
  }
  {
    netsketch::NET<netsketch::Offset<S, 68>, 10, 68> fixed(rest, neutral, {10, 1.0});
    net_reconstruct_without_allocating<decltype(fixed), S>(fixed, all.expression(0));
  }
  {
    netsketch::NET<netsketch::ThinPlateSpline<S>> tps(rest, neutral, {10, 0.1});
    net_reconstruct_without_allocating<decltype(tps), S>(tps, all.expression(0));
  }
  {
    std::vector<Eigen::Matrix<S, 2, Eigen::Dynamic>> own;
    for (Eigen::Index i = 0; i < 6; ++i) own.push_back(rest.expression(i));
    netsketch::Blendshapes<S> blend(own);
    net_reconstruct_without_allocating<decltype(blend), S>(blend, all.expression(0));
  }
}

TEST_CASE_TEMPLATE("no_malloc: NET reads casts and sums and strided Maps without allocating", S,
                   float, double) {
  // What SimplexReconstruction's comment promises: any input read coefficient by coefficient
  // (a matrix product is not: Eigen evaluates it into a heap temporary at every read).
  const auto& all = netsketch_test::london_database().examples();
  const netsketch::ExampleSet<S> rest = cast_set<S>(all.without_identity(all.identity(0)));
  const Eigen::Matrix<S, 2, Eigen::Dynamic> neutral = all.neutral(0).cast<S>();
  netsketch::NET<netsketch::Offset<S>, 10, 68> net(rest, neutral, {10, 0.5});
  const Eigen::Matrix2Xd& smile = all.expression(0);
  const Eigen::Matrix<S, 2, Eigen::Dynamic> smile_s = smile.cast<S>();
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> storage =
      Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>::Zero(5, 3 * 68);
  using Strided = Eigen::Map<Eigen::Matrix<S, 2, Eigen::Dynamic>, 0, Eigen::Stride<Eigen::Dynamic, 2>>;
  Strided strided(storage.data(), 2, 68, Eigen::Stride<Eigen::Dynamic, 2>(15, 2));
  Eigen::Matrix<S, 2, Eigen::Dynamic> out(2, 68);
  int failures = 0;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    failures += net.reconstruct(smile, out) != netsketch::Status::ok;  // double into a float model
    failures += net.reconstruct(smile.cast<S>(), out) != netsketch::Status::ok;
    failures += net.reconstruct(S(2) * smile_s - smile_s, out) != netsketch::Status::ok;
    failures += net.reconstruct(smile_s, strided) != netsketch::Status::ok;
    failures += net.reconstruct(strided, strided) != netsketch::Status::ok;
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(allocations == 0);
}
