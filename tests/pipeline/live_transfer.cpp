// Tests for pipeline/live_transfer.hpp on the real Pexels performance and London target: the
// smoothing halves the jitter of a still face under tracker noise, a lost face is held, then
// eased to exactly the target's neutral, and a returning face comes back without a jump; the
// settings are checked, naming the region.
#include "pipeline/pipeline_data.hpp"
#include "test_errors.hpp"

#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/pipeline/live_transfer.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>

using netsketch::Status;

namespace {

using LiveFollow = netsketch::LiveTransfer<netsketch::HierarchicalTransfer<
    netsketch::DisplacementLevel<double>, netsketch::ComponentRefinementLevel<netsketch::Offset<double>>,
    netsketch::RenderLevel<double>>>;

netsketch::TransferSettings live_fast_settings() {
  netsketch::TransferSettings s;
  s.select_component_parameters = false;
  s.component = {10, 0.1};
  return s;
}

// Deterministic tracker noise: a uniform in [-a, a] per coordinate (an LCG; no <random>).
Eigen::Matrix2Xd noisy(const Eigen::Matrix2Xd& f, double a, std::uint64_t& state) {
  Eigen::Matrix2Xd out = f;
  for (Eigen::Index j = 0; j < f.cols(); ++j)
    for (int i = 0; i < 2; ++i) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      out(i, j) += a * (2.0 * double(state >> 11) / double(1ULL << 53) - 1.0);
    }
  return out;
}

// Mean squared second difference of a series of outputs' landmarks.
double second_difference_energy(const std::vector<Eigen::Matrix2Xd>& s) {
  double sum = 0;
  for (std::size_t t = 2; t < s.size(); ++t) sum += (s[t] - 2 * s[t - 1] + s[t - 2]).squaredNorm();
  return sum / double(s.size() - 2);
}

}  // namespace

TEST_CASE("pipeline/live_transfer: smoothing at least halves the jitter of a still, noisy face") {
  const auto in = netsketch_test::pipeline_inputs();
  std::vector<Eigen::Matrix2Xd> smooth, raw;
  for (bool smoothing : {true, false}) {
    LiveFollow live;
    netsketch::LiveSettings ls;
    ls.smoothing = smoothing;
    live.prepare(in, live_fast_settings(), ls);
    auto out = live.make_output();
    std::uint64_t state = 42;
    for (int t = 0; t < 50; ++t) {
      // 1 px of noise on a face whose eye distance is about 100 px: a webcam tracker's.
      REQUIRE(live.step(noisy(in.source_neutral, 1.0, state), t / 25.0, out) == Status::ok);
      (smoothing ? smooth : raw).push_back(out.landmarks);
    }
  }
  const double ratio = second_difference_energy(smooth) / second_difference_energy(raw);
  MESSAGE("jitter with smoothing / without: " << ratio);
  CHECK(ratio < 0.5);
}

TEST_CASE("pipeline/live_transfer: a lost face is held, eased to the neutral, and resumes without a jump") {
  const auto in = netsketch_test::pipeline_inputs();
  LiveFollow live;
  netsketch::LiveSettings ls;  // hold 0.25 s, ease 0.5 s, resume 0.2 s
  live.prepare(in, live_fast_settings(), ls);
  auto out = live.make_output();
  CHECK((out.landmarks - in.target_neutral).cwiseAbs().maxCoeff() < 1e-9);  // before any frame: the neutral face
  const auto& track = netsketch_test::pexels();
  const Eigen::Index open = 188;  // the performer's "O" mouth
  double t = 0;
  for (int i = 0; i < 20; ++i, t += 0.04) REQUIRE(live.step(track.shape(open), t, out) == Status::ok);
  const Eigen::Matrix2Xd tracked = out.landmarks;
  CHECK((tracked - in.target_neutral).cwiseAbs().maxCoeff() > 1.0);  // the mouth is open
  Eigen::Matrix2Xd gone = track.shape(open);
  gone(0, 0) = std::numeric_limits<double>::quiet_NaN();
  // Held for hold_seconds.
  REQUIRE(live.step(gone, t, out) == Status::non_finite_input);
  CHECK(out.landmarks == tracked);
  REQUIRE(live.lost(t + 0.2, out) == Status::ok);  // the engine can say it too
  CHECK(out.landmarks == tracked);
  // Half way through the ease: between the two.
  REQUIRE(live.step(gone, t + 0.5, out) == Status::non_finite_input);
  const double mid = (out.landmarks - in.target_neutral).norm() / (tracked - in.target_neutral).norm();
  CHECK(mid > 0.2);
  CHECK(mid < 0.8);
  // After 1 s lost: exactly the neutral face, sketch included.
  REQUIRE(live.step(gone, t + 1.0, out) == Status::non_finite_input);
  CHECK((out.landmarks - in.target_neutral).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((out.sketch_points - in.sketch_points).cwiseAbs().maxCoeff() < 1e-9);
  CHECK_FALSE(live.tracking());
  // The face returns: the first frame hardly moves from the neutral, resume_seconds later it is
  // the transfer's own result.
  t += 1.04;
  REQUIRE(live.step(track.shape(open), t, out) == Status::ok);
  CHECK((out.landmarks - in.target_neutral).norm() < 0.1 * (tracked - in.target_neutral).norm());
  for (int i = 0; i < 10; ++i) REQUIRE(live.step(track.shape(open), t += 0.04, out) == Status::ok);
  CHECK((out.landmarks - tracked).cwiseAbs().maxCoeff() < 1e-6);
  // Time must advance.
  CHECK(live.step(track.shape(open), t, out) == Status::invalid_parameter);
  CHECK(live.lost(t - 1, out) == Status::invalid_parameter);
}

TEST_CASE("pipeline/live_transfer: recalibrating while tracking moves to the new zero without a jump") {
  const auto in = netsketch_test::pipeline_inputs();
  const auto& track = netsketch_test::pexels();
  LiveFollow live, reference;
  netsketch::LiveSettings ls;
  ls.smoothing = false;  // the blend alone
  live.prepare(in, live_fast_settings(), ls);
  auto rest_in = in;
  rest_in.source_neutral = track.shape(400);
  reference.prepare(rest_in, live_fast_settings(), ls);
  auto out = live.make_output(), ref = reference.make_output();
  double t = 0;
  for (int i = 0; i < 10; ++i, t += 0.04) REQUIRE(live.step(track.shape(300), t, out) == Status::ok);
  const Eigen::Matrix2Xd shown = out.landmarks;
  REQUIRE(live.recalibrate(track.shape(400)) == Status::ok);
  double tr = 0;  // the reference's own clock
  for (int i = 0; i < 10; ++i, tr += 0.04) REQUIRE(reference.step(track.shape(300), tr, ref) == Status::ok);
  const double step_size = (ref.landmarks - shown).norm();
  REQUIRE(step_size > 1.0);  // the two zeros differ visibly
  // The first frame after: a small part of the way; resume_seconds later: the new calibration's.
  REQUIRE(live.step(track.shape(300), t, out) == Status::ok);
  CHECK((out.landmarks - shown).norm() < 0.2 * step_size);
  for (int i = 0; i < 6; ++i) REQUIRE(live.step(track.shape(300), t += 0.04, out) == Status::ok);
  CHECK((out.landmarks - ref.landmarks).cwiseAbs().maxCoeff() < 1e-9);
  Eigen::Matrix2Xd bad = track.shape(400);
  bad(0, 3) = std::numeric_limits<double>::infinity();
  CHECK(live.recalibrate(bad) == Status::non_finite_input);
  LiveFollow unprepared;
  CHECK(unprepared.recalibrate(track.shape(400)) == Status::not_initialized);
}

TEST_CASE("pipeline/live_transfer: settings are checked, naming the region") {
  const auto in = netsketch_test::pipeline_inputs();
  netsketch::LiveSettings ls;
  ls.region_smoothing = {{"ears", {}}};
  LiveFollow live;
  CHECK(netsketch_test::message_of([&] { live.prepare(in, live_fast_settings(), ls); },
                                   Status::invalid_parameter)
            .find("region_smoothing: the layout 'ibug68' has no component 'ears'") != std::string::npos);
  ls.region_smoothing = {{"mouth", {0.0, 1.0, 1.0}}};
  CHECK(netsketch_test::message_of([&] { live.prepare(in, live_fast_settings(), ls); },
                                   Status::invalid_parameter)
            .find("region_smoothing 'mouth'") != std::string::npos);
  ls = {};
  ls.ease_seconds = -1;
  CHECK(netsketch_test::message_of([&] { live.prepare(in, live_fast_settings(), ls); },
                                   Status::invalid_parameter)
            .find("ease_seconds") != std::string::npos);
  LiveFollow unprepared;
  auto out = LiveFollow().make_output();
  CHECK(unprepared.step(in.source_neutral, 0.0, out) == Status::not_initialized);
}
