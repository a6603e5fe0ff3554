// Tests for pipeline/frame_plausibility.hpp on the three shipped tracks: every real frame is
// plausible, and a frame with its eye corners collapsed, a mirrored copy, a teleported, a blown-up
// or a garbage frame is judged for what it is; a sample of the track judges like the whole track.
#include "pipeline/bad_frames.hpp"
#include "pipeline/pipeline_data.hpp"
#include "test_errors.hpp"

#include <netsketch/pipeline/frame_plausibility.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using netsketch::FramePlausibility;
using netsketch::FrameVerdict;
using Face = Eigen::Matrix2Xd;
using netsketch_test::collapsed_eyes;
using netsketch_test::garbage;
using netsketch_test::mirrored;
using netsketch_test::scaled;
using netsketch_test::shipped_tracks;
using netsketch_test::teleported;
using netsketch_test::track_frames;

namespace {

const netsketch::Layout& layout() { return netsketch_test::ibug68_layout(); }

}  // namespace

TEST_CASE("pipeline/frame_plausibility: every frame of the shipped tracks is plausible") {
  // The automatic choices on the shipped tracks must not change: no real frame is filtered.
  for (const std::string name : shipped_tracks) {
    const std::vector<Face> frames = track_frames(name);
    const FramePlausibility<double> check(frames);
    long implausible = 0;
    for (const Face& f : frames) implausible += !check.plausible(f);
    CAPTURE(name);
    CHECK(implausible == 0);
    CHECK(check.orientation() == 1);  // dlib's point 36 is image-left of 45, the nose below
    CHECK(check.median_eye_distance() > 0);
  }
}

TEST_CASE("pipeline/frame_plausibility: collapsed, mirrored, teleported, blown-up and garbage frames") {
  for (const std::string name : shipped_tracks) {
    CAPTURE(name);
    std::vector<Face> frames = track_frames(name);
    const Face real = frames[frames.size() / 3];
    // The bad frames are part of the track they are judged against, as a tracker delivers them.
    const std::vector<std::pair<Face, FrameVerdict>> bad{
        {collapsed_eyes(real), FrameVerdict::degenerate_eyes},
        {mirrored(real), FrameVerdict::mirrored},
        {teleported(real, 50), FrameVerdict::far_pose},
        {scaled(real, 1000), FrameVerdict::far_pose},
        {scaled(real, 0.1), FrameVerdict::degenerate_eyes},  // a face far away: its eyes too close
    };
    const Face thrown = garbage(real, 7);
    for (const auto& b : bad) frames.push_back(b.first);
    frames.push_back(thrown);
    const FramePlausibility<double> check(frames);
    CHECK(check.judge(real) == FrameVerdict::plausible);
    for (std::size_t i = 0; i < bad.size(); ++i) {
      CAPTURE(i);
      CHECK(check.judge(bad[i].first) == bad[i].second);
    }
    // Thrown points may also collapse or turn the eye corners: any verdict but plausible.
    CHECK(check.judge(thrown) != FrameVerdict::plausible);
    // Inside the floors stays plausible: a face 1.9 times as large, moved 2.85 eye distances.
    CHECK(check.judge(teleported(scaled(real, 1.9), 1.5)) == FrameVerdict::plausible);
    // Lost faces: a NaN, a wrong count.
    Face nan = real;
    nan(1, 30) = std::numeric_limits<double>::quiet_NaN();
    CHECK(check.judge(nan) == FrameVerdict::lost);
    CHECK(check.judge(Face(real.leftCols(67))) == FrameVerdict::lost);
  }
}

TEST_CASE("pipeline/frame_plausibility: a sample of the track judges like the whole track") {
  // A streamed track learns its statistics from a bounded sample: every 10th frame here.
  for (const std::string name : shipped_tracks) {
    CAPTURE(name);
    const std::vector<Face> frames = track_frames(name);
    std::vector<Face> sample;
    for (std::size_t f = 0; f < frames.size(); f += 10) sample.push_back(frames[f]);
    const FramePlausibility<double> whole(frames), sampled(sample);
    const Face real = frames[frames.size() / 2];
    for (const Face& f : {real, collapsed_eyes(real), mirrored(real), teleported(real, 50),
                          scaled(real, 1000), garbage(real, 3)})
      CHECK(sampled.judge(f) == whole.judge(f));
    CHECK(sampled.median_eye_distance() == doctest::Approx(whole.median_eye_distance()).epsilon(0.05));
  }
}

TEST_CASE("pipeline/frame_plausibility: the median shape is the track's, and bad frames do not move it") {
  std::vector<Face> frames = track_frames("pyfeat_man");
  const FramePlausibility<double> clean(frames);
  // One frame in five replaced by a mirrored copy: the medians stay with the real majority.
  for (std::size_t f = 0; f < frames.size(); f += 5) frames[f] = mirrored(frames[f]);
  const FramePlausibility<double> dirty(frames);
  CHECK(dirty.orientation() == clean.orientation());
  CHECK((dirty.median_shape() - clean.median_shape()).cwiseAbs().maxCoeff() < 2.0);  // px of 300
  CHECK(dirty.judge(frames[0]) == FrameVerdict::mirrored);
  CHECK(dirty.judge(frames[1]) == FrameVerdict::plausible);
}

TEST_CASE("pipeline/frame_plausibility: errors name the setting, the layout or the sample") {
  using netsketch::Status;
  using netsketch_test::message_of;
  const std::vector<Face> frames = track_frames("pyfeat_man");
  netsketch::PlausibilitySettings s;
  s.min_eye_distance = 1.5;
  CHECK(message_of([&] { (void)FramePlausibility<double>(frames, layout(), s); }, Status::invalid_parameter)
            .find("min_eye_distance: expected a value in (0, 1), got 1.5") != std::string::npos);
  s = {};
  s.shape_floor = std::numeric_limits<double>::infinity();
  CHECK(message_of([&] { (void)FramePlausibility<double>(frames, layout(), s); }, Status::invalid_parameter)
            .find("shape_floor: expected a finite value > 0") != std::string::npos);
  netsketch::Layout no_nose = layout();
  no_nose.components.erase(no_nose.components.begin() + 4);  // "nose"
  REQUIRE(netsketch::find_component(no_nose, "nose") == nullptr);
  CHECK(message_of([&] { (void)FramePlausibility<double>(frames, no_nose); }, Status::invalid_parameter)
            .find("has no component 'nose'") != std::string::npos);
  const std::vector<Face> lost{Face::Constant(2, 68, 5.0), Face(frames[0].leftCols(60))};
  CHECK(message_of([&] { (void)FramePlausibility<double>(lost); }, Status::degenerate_input)
            .find("no frame of the 2 given has 68 finite points with distinct eye corners") !=
        std::string::npos);
}
