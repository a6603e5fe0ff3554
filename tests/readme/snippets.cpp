// The README's C++ snippets, compiled exactly as printed (extract_snippets.py copies each out of
// README.md at build time, with #line pointing back at it) and run from the folder that holds the
// data (data/, the repository's root unless NETSKETCH_DATA_DIR says otherwise). Each case gives a
// snippet what the README says is given, then checks what the snippet must have done: a snippet
// that compiles but is wrong when run fails here too.
#include <netsketch/io/example_database_sources.hpp>
#include <netsketch/io/example_pairs.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/netsketch.hpp>
#include <netsketch/pipeline/expression_frames.hpp>

#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using FaceF = Eigen::Matrix2Xf;

double mean_squared(const FaceF& a, const FaceF& b) { return double((a - b).squaredNorm()) / double(a.cols()); }

double mouth_opening(const FaceF& f) { return double((f.col(66) - f.col(62)).norm() / (f.col(45) - f.col(36)).norm()); }

std::vector<FaceF> frames_of(const char* path) {
  const auto track = netsketch::read_track<float>(path);
  std::vector<FaceF> frames;
  for (Eigen::Index f = 0; f < track.size(); ++f) frames.push_back(track.shape(f));
  return frames;
}

// The frame whose mouth is open widest: an expression the sketch must show.
const FaceF& widest_mouth(const std::vector<FaceF>& frames) {
  std::size_t best = 0;
  for (std::size_t f = 1; f < frames.size(); ++f)
    if (mouth_opening(frames[f]) > mouth_opening(frames[best])) best = f;
  return frames[best];
}

}  // namespace

TEST_CASE("README: the NET snippet denoises the target's expression in its canonical frame") {
  // Given: the target's neutral face and a noisy expression of it, both in the target's pixels.
  const FaceF target_neutral_pixels = netsketch::read_pts<float>("data/london/neutral/001.pts");
  const FaceF smiling = netsketch::read_pts<float>("data/london/smiling/001.pts");
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jitter(-4.0f, 4.0f);  // pixels; any noise will do here
  FaceF noisy_pixels = smiling;
  for (Eigen::Index j = 0; j < noisy_pixels.size(); ++j) noisy_pixels.data()[j] += jitter(rng);
  FaceF noisy_face(2, 68), reconstructed(2, 68);
  {
#include "net.inc"
    // The target is one of data/london's people, so its own pair is among the examples: what
    // this checks is the frames, the snippet's point (a face in pixels gives an "ok" output in
    // the wrong frame when passed straight in), not how well NET denoises (tests/model/net.cpp).
    REQUIRE(s == netsketch::Status::ok);
    // The output is in the target's canonical frame, where its own smile is...
    FaceF truth(2, 68);
    REQUIRE(target.transform.apply(smiling, truth) == netsketch::Status::ok);
    CHECK(mean_squared(reconstructed, truth) < 0.5 * mean_squared(noisy_face, truth));
    // ... and not in its pixels, where the snippet's input was.
    CHECK(mean_squared(reconstructed, smiling) > 10 * mean_squared(reconstructed, truth));
  }
}

TEST_CASE("README: the hierarchy snippet animates a sketch, through a second performer and live") {
  // Given, as its comment says: a sketch, the performer's rest frame, a frame from the tracker.
  auto sketch = netsketch::read_sketch_tem<float>("data/london/sketch/001.tem", "data/london/neutral/001.pts");
  const auto frames = frames_of("data/tracks/pexels_woman.lm68.txt");
  const auto second_frames = frames_of("data/tracks/pyfeat_man.lm68.txt");
  const FaceF neutral_frame = frames[std::size_t(netsketch::choose_neutral_frame(frames, netsketch::read_example_database<float>({"data/london"}).examples()))];
  const FaceF second_neutral_frame = second_frames.front();
  FaceF open_mouth = widest_mouth(frames), second_open_mouth = widest_mouth(second_frames);
  float* tracker_xy = open_mouth.data();
  float* second_tracker_xy = second_open_mouth.data();
  const double seconds_since_start = 0.0;
  // The engine's own buffers, filled with NaN: the snippet's step must overwrite all of them.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> landmarks_buffer(2 * 68, nan), strokes_buffer(std::size_t(2 * sketch.point_count()), nan);
  float* engine_landmarks_xy = landmarks_buffer.data();
  float* engine_stroke_xy = strokes_buffer.data();
  const Eigen::Matrix2Xf rest_strokes = sketch.stroke_points();
  {
#include "hierarchy.inc"
    // The first performer's open mouth opened the target's.
    CHECK(mouth_opening(out.landmarks) > mouth_opening(sketch.landmarks) + 0.1);
    // The second performer's step wrote the engine's buffers, as it wrote out2.
    for (float v : landmarks_buffer) REQUIRE(std::isfinite(v));
    for (float v : strokes_buffer) REQUIRE(std::isfinite(v));
    const Eigen::Map<const Eigen::Matrix2Xf> view_landmarks(landmarks_buffer.data(), 2, 68);
    CHECK((view_landmarks - out2.landmarks).cwiseAbs().maxCoeff() < 1e-3f);
    // Live: the sketch took the shown frame's strokes. The snippet ends by taking the open mouth
    // for the rest face: stepping on (an engine's loop, 50 frames a second), the target comes to
    // rest there; with the real rest face back, the same frame opens the target's mouth.
    CHECK(sketch.stroke_points() == shown.sketch_points);
    const double rest_opening = mouth_opening(sketch.landmarks);
    double t = seconds_since_start;
    const auto step_for_a_second = [&] {
      for (int f = 0; f < 50; ++f)
        REQUIRE(live.step(map_interleaved(tracker_xy, 68), t += 0.02, shown) == Status::ok);
    };
    step_for_a_second();
    CHECK(std::abs(mouth_opening(shown.landmarks) - rest_opening) < 0.03);
    CHECK((shown.sketch_points - rest_strokes).cwiseAbs().maxCoeff() < 2.0f);
    FaceF rest_face = neutral_frame;
    REQUIRE(live.recalibrate(map_interleaved(rest_face.data(), 68)) == Status::ok);
    step_for_a_second();
    CHECK(mouth_opening(shown.landmarks) > rest_opening + 0.1);
    CHECK((shown.sketch_points - rest_strokes).cwiseAbs().maxCoeff() > 2.0f);
  }
}

TEST_CASE("README: the QP snippet finds the minimum over the simplex") {
  // Given: a positive semidefinite H (rank 2 of k, so the minimum need not be unique in a), f.
  const Eigen::Index k = 6;
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(2, k);
  const Eigen::MatrixXd H = B.transpose() * B;
  const Eigen::VectorXd f = Eigen::VectorXd::Random(k);
  Eigen::VectorXd a(k);
  {
#include "qp.inc"
    REQUIRE(s == netsketch::Status::ok);
    CHECK(a.minCoeff() >= 0);
    CHECK(std::abs(a.sum() - 1) < 1e-12);
    // No point of the simplex does better: its vertices, and many random points.
    const auto cost = [&](const Eigen::VectorXd& x) { return 0.5 * x.dot(H * x) + f.dot(x); };
    std::mt19937 rng(3);
    std::exponential_distribution<double> draw(1.0);
    for (int trial = 0; trial < 2000 + int(k); ++trial) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(k);
      if (trial < k) x(trial) = 1;
      else for (Eigen::Index i = 0; i < k; ++i) x(i) = draw(rng);
      x /= x.sum();
      CHECK(cost(a) <= cost(x) + 1e-12);
    }
  }
}
