#include "no_malloc_guard.hpp"
// HierarchicalTransfer::step allocates nothing: all three levels, float and double, over real
// frames of the Pexels performance, a lost face, and an engine's interleaved float buffer.
#include <doctest/doctest.h>

#include <netsketch/pipeline/hierarchical_transfer.hpp>

#include <limits>
#include <vector>

#include "pipeline/pipeline_data.hpp"

using netsketch_test::NoAllocationScope;

TEST_CASE_TEMPLATE("no_malloc: HierarchicalTransfer::step, all three levels", S, float, double) {
  // Offset F_i in level 2 (the default); TPS F_i only changes prepare().
  using namespace netsketch;
  HierarchicalTransfer<StructureLevel<S>, ComponentLevel<Offset<S>>, RenderLevel<S>> transfer;
  TransferSettings settings;
  settings.select_component_parameters = false;
  transfer.prepare(netsketch_test::pipeline_inputs<S>(), settings);
  auto out = transfer.make_output();
  std::vector<Eigen::Matrix<S, 2, Eigen::Dynamic>> frames;
  for (Eigen::Index f = 0; f < netsketch_test::pexels().size(); f += 47)
    frames.push_back(netsketch_test::pexels().shape(f).cast<S>());
  auto lost = frames[0];
  lost(0, 0) = std::numeric_limits<S>::quiet_NaN();
  std::vector<S> engine(136);
  int failures = 0;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    for (const auto& f : frames) failures += transfer.step(f, out) != Status::ok;
    failures += transfer.step(lost, out) != Status::non_finite_input;
    auto xy = map_interleaved(engine.data(), 68);
    xy = frames[3];
    failures += transfer.step(xy, out) != Status::ok;
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(allocations == 0);
}
