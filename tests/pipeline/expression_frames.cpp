// Tests for pipeline/expression_frames.hpp on the real London + ICT database and the shipped
// tracks: each label gets the frame that shows its mean change, and bad frames (collapsed eyes, a
// mirrored fit, a teleported or overdone face) are never chosen as the neutral or an exemplar.
#include "pipeline/bad_frames.hpp"
#include "pipeline/pipeline_data.hpp"

#include <netsketch/pipeline/expression_frames.hpp>
#include <netsketch/pipeline/source_alignment.hpp>

#include <doctest/doctest.h>

#include <limits>
#include <string>
#include <vector>

using Face = Eigen::Matrix2Xd;
using netsketch::Status;

TEST_CASE("pipeline/expression_frames: each label gets the frame that shows its mean change") {
  const auto& db = netsketch_test::pipeline_database();
  const auto& track = netsketch_test::pexels();
  const netsketch::SourceAlignment<double> source(track.shape(0));
  // Synthetic performance: the neutral frame plus each label's mean change at frame 3 + 2l.
  const std::vector<std::string> labels{"surprise", "happiness", "anger"};
  std::vector<Face> frames(10, Face(track.shape(0)));
  for (std::size_t l = 0; l < labels.size(); ++l) {
    const auto pairs = db.examples().with_label(labels[l]);
    Face mean = Face::Zero(2, 68);
    for (Eigen::Index i = 0; i < pairs.size(); ++i) mean += pairs.expression(i) - pairs.neutral(i);
    mean /= double(pairs.size());
    // Back to the frame's pixels: canonical change / the neutral's canonical scale.
    frames[3 + 2 * l] = Face(track.shape(0)) + (source.canonical().rotation().transpose() * mean) /
                                                   source.canonical().scale();
  }
  const auto chosen = netsketch::choose_expression_frames(source, frames, db.examples(), labels);
  REQUIRE(chosen.size() == 3);
  for (std::size_t l = 0; l < labels.size(); ++l) {
    CHECK(chosen[l].label == labels[l]);
    CHECK(chosen[l].frame == Eigen::Index(3 + 2 * l));
    CHECK(chosen[l].score > 0.99);
  }
  CHECK(netsketch::choose_neutral_frame(frames, db.examples()) != 3);
  CHECK_THROWS_AS(netsketch::choose_expression_frames(source, frames, db.examples(), {"joy"}),
                  netsketch::invalid_argument);
}

namespace {

// The database's mean change for `label`, in the pixels of `source`'s neutral frame.
Face mean_change_pixels(const netsketch::SourceAlignment<double>& source, const std::string& label) {
  const auto pairs = netsketch_test::pipeline_database().examples().with_label(label);
  Face mean = Face::Zero(2, 68);
  for (Eigen::Index i = 0; i < pairs.size(); ++i) mean += pairs.expression(i) - pairs.neutral(i);
  mean /= double(pairs.size());
  return (source.canonical().rotation().transpose() * mean) / source.canonical().scale();
}

// The frame every chooser would love: the database's mean neutral face, put where `neutral` is.
Face ideal_neutral(const Face& neutral) {
  const auto& examples = netsketch_test::pipeline_database().examples();
  Face mean = Face::Zero(2, 68);
  for (Eigen::Index i = 0; i < examples.size(); ++i) mean += examples.neutral(i);
  mean /= double(examples.size());
  netsketch::Similarity<double, 2> to_pixels;
  REQUIRE(netsketch::similarity_procrustes(mean, neutral, to_pixels) == Status::ok);
  Face out(2, 68);
  REQUIRE(to_pixels.apply(mean, out) == Status::ok);
  return out;
}

}  // namespace

TEST_CASE("pipeline/expression_frames: collapsed, mirrored, teleported or garbage frames are never chosen") {
  // Each bad frame is made from the frame that matches best (the mean neutral, or the neutral
  // frame plus a label's mean change), so that without the plausibility check it would win: a
  // teleported one always did, a collapsed or mirrored one on some tracks and labels.
  using namespace netsketch_test;
  const auto& examples = pipeline_database().examples();
  const std::vector<std::string> labels = examples.labels();
  for (const std::string name : shipped_tracks) {
    CAPTURE(name);
    const std::vector<Face> frames = track_frames(name);
    const Eigen::Index neutral = netsketch::choose_neutral_frame(frames, examples);
    REQUIRE(neutral >= 0);
    const Face& neutral_frame = frames[static_cast<std::size_t>(neutral)];
    // All the bad frames in one track, after the real ones, as a tracker delivers them: each is
    // made to be among the best candidates for its own choice, so one the check let through
    // would be chosen on some track and label (one choice per track, not one per bad frame:
    // under the sanitizers this test was among the suite's slowest).
    const Eigen::Index bad_line = static_cast<Eigen::Index>(frames.size());
    const Face ideal = ideal_neutral(neutral_frame);
    std::vector<Face> with_bad_neutrals = frames;
    for (const Face& bad : {collapsed_eyes(ideal), mirrored(ideal), teleported(ideal, 50)})
      with_bad_neutrals.push_back(bad);
    CHECK(netsketch::choose_neutral_frame(with_bad_neutrals, examples) == neutral);

    const netsketch::SourceAlignment<double> source(neutral_frame);
    const auto before = netsketch::choose_expression_frames(source, frames, examples, labels);
    std::vector<Face> with = frames;
    for (const std::string& label : labels) {
      const Face change = mean_change_pixels(source, label);
      const Face best = neutral_frame + change;
      for (const Face& bad : {collapsed_eyes(best), mirrored(best), teleported(best, 50),
                              Face(neutral_frame + 50 * change)})
        with.push_back(bad);
    }
    const auto chosen = netsketch::choose_expression_frames(source, with, examples, labels);
    REQUIRE(chosen.size() == labels.size());
    for (std::size_t l = 0; l < labels.size(); ++l) {
      CAPTURE(labels[l]);
      CHECK(chosen[l].frame < bad_line);  // none of the injected frames
      CHECK(chosen[l].frame == before[l].frame);
    }
  }
}

TEST_CASE("pipeline/expression_frames: choose_calibration_frames is the neutral choice, then each label's") {
  const auto& db = netsketch_test::pipeline_database();
  const std::vector<Face> frames = netsketch_test::track_frames("pexels_woman");
  const std::vector<std::string> labels = db.examples().labels();
  for (const netsketch::HeadPoseFit fit : {netsketch::HeadPoseFit::rotation_3d, netsketch::HeadPoseFit::similarity}) {
    const netsketch::CalibrationFrames<double> got = netsketch::choose_calibration_frames(frames, db.examples(), labels, fit);
    // The oracle: the two choices called one after the other.
    const Eigen::Index neutral = netsketch::choose_neutral_frame(frames, db.examples());
    REQUIRE(neutral >= 0);
    CHECK(got.neutral == frames[std::size_t(neutral)]);
    const netsketch::SourceAlignment<double> source(frames[std::size_t(neutral)], netsketch::ibug68(), fit);
    std::vector<std::string> want_labels;
    std::vector<Face> want_frames;
    for (const auto& c : netsketch::choose_expression_frames(source, frames, db.examples(), labels))
      if (c.frame >= 0) want_labels.push_back(c.label), want_frames.push_back(frames[std::size_t(c.frame)]);
    CHECK(got.labels == want_labels);
    REQUIRE(got.expressions.size() == want_frames.size());
    for (std::size_t l = 0; l < want_frames.size(); ++l) CHECK(got.expressions[l] == want_frames[l]);
    CHECK(got.labels.size() >= 3);  // Pexels shows most of the six
  }
  // A label no frame shows is left out; the others keep the order asked.
  const netsketch::SourceAlignment<double> source(frames[0]);
  std::vector<Face> synthetic(6, frames[0]);
  synthetic[2] = frames[0] + mean_change_pixels(source, "surprise");
  synthetic[4] = frames[0] + mean_change_pixels(source, "happiness");
  const auto some = netsketch::choose_calibration_frames(synthetic, db.examples(), {"happiness", "anger", "surprise"});
  CHECK(some.labels == std::vector<std::string>{"happiness", "surprise"});
  REQUIRE(some.expressions.size() == 2);
  CHECK(some.expressions[0] == synthetic[4]);
  CHECK(some.expressions[1] == synthetic[2]);
  // No plausible frame: nothing can be the neutral one, and the message says so.
  const std::vector<Face> garbage(4, Face::Constant(2, 68, std::numeric_limits<double>::quiet_NaN()));
  CHECK_THROWS_WITH_AS(netsketch::choose_calibration_frames(garbage, db.examples(), labels),
                       doctest::Contains("choose_calibration_frames: no frame of the 4 given can be the neutral one"),
                       netsketch::invalid_argument);
}
