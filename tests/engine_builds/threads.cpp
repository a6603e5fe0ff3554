// Built with -fsanitize=thread (tests/engine_builds/CMakeLists.txt): performers on one shared rig
// created and stepped in parallel threads, as an engine with several animated faces does
// (docs/design.md, "Rig and performer"). ThreadSanitizer reports any data race (a rig member
// written by a step, a shared buffer) and fails the test; the outputs must equal each performer's
// run alone, frame for frame.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <pipeline/pipeline_data.hpp>

#include <memory>
#include <string>
#include <thread>
#include <vector>

#if defined(__SANITIZE_THREAD__)
#define NETSKETCH_TEST_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define NETSKETCH_TEST_TSAN 1
#endif
#endif

namespace {

using Face = Eigen::Matrix2Xd;
using Transfer = netsketch::HierarchicalTransfer<netsketch::DisplacementLevel<double>,
                                                 netsketch::ComponentRefinementLevel<netsketch::Offset<double>>,
                                                 netsketch::RenderLevel<double>>;
using Rig = Transfer::Rig;

// One performer's run: every frame of a track, each output's stroke points kept.
struct Run {
  std::vector<Face> frames;
  Face neutral;
  std::vector<Eigen::Matrix2Xd> sketches;
  int failures = 0;
};

void perform(const std::shared_ptr<const Rig>& rig, Run& run) {
  Transfer::Performer performer(rig, run.neutral);
  auto out = performer.make_output();
  for (std::size_t f = 0; f < run.frames.size(); ++f) {
    if (performer.step(run.frames[f], out) != netsketch::Status::ok) {
      ++run.failures;
      continue;
    }
    run.sketches.push_back(out.sketch_points);
  }
}

}  // namespace

TEST_CASE("threads: performers on one rig step in parallel, each as it would alone") {
#ifndef NETSKETCH_TEST_TSAN
  FAIL("tests/engine_builds/threads.cpp must be compiled with -fsanitize=thread");
#endif
  netsketch::TransferSettings settings;
  settings.select_component_parameters = false;  // fixed K, lambda: the rig builds in seconds
  const netsketch::TransferInputs<double> in = netsketch_test::pipeline_inputs();
  const auto rig = std::make_shared<const Rig>(in, settings);

  std::vector<Run> alone, together;
  for (const char* track : netsketch_test::shipped_tracks) {
    Run run;
    run.frames = netsketch_test::track_frames(track);
    run.neutral = run.frames.front();
    alone.push_back(run);
  }
  alone.push_back(alone.front());  // two performers on one track: one more reader of the same data
  together = alone;
  for (Run& run : alone) perform(rig, run);

  std::vector<std::thread> threads;
  for (Run& run : together) threads.emplace_back([&rig, &run] { perform(rig, run); });
  for (std::thread& t : threads) t.join();

  for (std::size_t p = 0; p < alone.size(); ++p) {
    CAPTURE(p);
    CHECK(together[p].failures == alone[p].failures);
    REQUIRE(together[p].sketches.size() == alone[p].sketches.size());
    CHECK(alone[p].sketches.size() > 50);
    int differing = 0;
    for (std::size_t f = 0; f < alone[p].sketches.size(); ++f)
      differing += together[p].sketches[f] != alone[p].sketches[f];
    CHECK(differing == 0);
  }
}
