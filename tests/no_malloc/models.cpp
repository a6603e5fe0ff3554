#include "no_malloc_guard.hpp"
// The baselines' per-frame reconstruct() (morphable model, ASM, Blanz's displacement transfer)
// allocates nothing, for float and double, on the success path and on every early return. Set-up
// (the constructors) allocates and happens outside the scope.
#include <doctest/doctest.h>

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/model/active_shape_model.hpp>
#include <netsketch/model/displacement_transfer.hpp>
#include <netsketch/model/example_set.hpp>
#include <netsketch/model/morphable_model.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "test_data.hpp"

using netsketch_test::NoAllocationScope;

namespace {

// The London smiles in the canonical frame (offline: allocates).
const netsketch::ExampleSet<double>& smiles() {
  static const netsketch::ExampleSet<double> set = [] {
    const netsketch::Layout layout = netsketch::ibug68();
    netsketch::ExampleSet<double> out;
    for (const std::string& id : netsketch_test::london_ids()) {
      const auto pair = netsketch::normalize_pair(netsketch_test::london("neutral", id),
                                                  netsketch_test::london("smiling", id), layout);
      out.add(id, "smiling", pair.neutral, pair.expression);
    }
    return out;
  }();
  return set;
}

// Runs `model` over real frames (the held-out identity's smile and neutral, and a blend), into
// a plain matrix, a Map, a block and in place, then through the error paths, all inside the scope.
template <typename T, typename Model>
void model_reconstruct_without_allocating(Model& model, const netsketch::ExampleSet<double>& frames_of) {
  using FramePoints = Eigen::Matrix<T, 2, Eigen::Dynamic>;
  const Eigen::Index n = frames_of.points();
  std::vector<FramePoints> frames;
  for (Eigen::Index i = 0; i < frames_of.size(); ++i) {
    frames.push_back(frames_of.expression(i).cast<T>());
    frames.push_back(frames_of.neutral(i).cast<T>());
    frames.push_back(FramePoints((0.5 * (frames_of.neutral(i) + frames_of.expression(i))).cast<T>()));
  }
  FramePoints out(2, n), in_place = frames.front(), bad = frames.front(), small(2, n - 1);
  bad(1, n / 2) = std::numeric_limits<T>::quiet_NaN();
  std::vector<T> buffer(static_cast<std::size_t>(2 * n));
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> big(4, n + 3);
  int failures = 0;
  netsketch::Status bad_status = netsketch::Status::ok, small_status = netsketch::Status::ok;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    for (const FramePoints& f : frames) {
      failures += model.reconstruct(f, out) != netsketch::Status::ok;
      failures += model.reconstruct(f, netsketch::map_interleaved(buffer.data(), n)) !=
                  netsketch::Status::ok;
      failures += model.reconstruct(f, big.block(1, 2, 2, n)) != netsketch::Status::ok;
    }
    failures += model.reconstruct(in_place, in_place) != netsketch::Status::ok;
    bad_status = model.reconstruct(bad, out);
    small_status = model.reconstruct(frames.front(), small);
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(bad_status == netsketch::Status::non_finite_input);
  CHECK(small_status == netsketch::Status::size_mismatch);
  CHECK(allocations == 0);
}

std::vector<int> component_points(const std::string& name) {
  for (const auto& c : netsketch::ibug68().components)
    if (c.name == name) return c.points;
  FAIL("no component " << name);
  return {};
}

template <typename T>
void models_without_allocating() {
  const auto training = smiles().without_identity("001");
  const auto held_out = smiles().of_identity("001");
  {
    netsketch::MorphableModel<T> mm(training);
    model_reconstruct_without_allocating<T>(mm, held_out);
    CHECK(mm.weights().size() == training.size());
  }
  {
    netsketch::ActiveShapeModel<T> model(training);
    model_reconstruct_without_allocating<T>(model, held_out);
    CHECK(model.mode_count() > 0);
  }
  // Per component (the covariance path of the ASM, a full-rank morphable model).
  const std::vector<int> mouth = component_points("mouth");
  {
    netsketch::MorphableModel<T> mm(training.select_points(mouth));
    model_reconstruct_without_allocating<T>(mm, held_out.select_points(mouth));
  }
  {
    netsketch::ActiveShapeModel<T> model(training.select_points(mouth));
    model_reconstruct_without_allocating<T>(model, held_out.select_points(mouth));
  }
  {
    const auto source = smiles().of_identity("002");
    netsketch::DisplacementTransfer<T> blanz(held_out.neutral(0), source.neutral(0));
    model_reconstruct_without_allocating<T>(blanz, source);
  }
}

}  // namespace

TEST_CASE("no_malloc: morphable model, ASM and displacement transfer reconstruct, float and double") {
  models_without_allocating<double>();
  models_without_allocating<float>();
}
