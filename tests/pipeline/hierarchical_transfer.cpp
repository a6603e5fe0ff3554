// Tests for pipeline/hierarchical_transfer.hpp and its levels (structure, component, render),
// with source_alignment.hpp's removal of head motion, on the real London + ICT database and the
// real Pexels performance: closed forms (the neutral frame gives the target's neutral face, a known
// expression frame gives exactly that expression's weights), invariance to head motion, the
// target following the source, and frames with a lost face or an implausible head motion.
// The choice of exemplar frames has its own file (expression_frames.cpp).
#include "pipeline/bad_frames.hpp"
#include "pipeline/pipeline_data.hpp"
#include "test_errors.hpp"

#include <netsketch/deformation/warp_folds.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>

#include <doctest/doctest.h>

#include <cmath>

using netsketch::ComponentLevel;
using netsketch::HierarchicalTransfer;
using netsketch::RenderLevel;
using netsketch::Status;
using netsketch::StructureLevel;
using netsketch::ThinPlateSpline;
using netsketch_test::pexels;
using netsketch_test::pipeline_inputs;
using Face = Eigen::Matrix2Xd;

namespace {

using Full = HierarchicalTransfer<StructureLevel<double>, ComponentLevel<netsketch::Offset<double>>,
                                  RenderLevel<double>>;

netsketch::TransferSettings fast_settings() {
  netsketch::TransferSettings s;
  s.select_component_parameters = false;  // the selection has its own tests
  s.component = {10, 0.1};
  return s;
}

// A similarity applied to a face: how a head moves in the image.
Face moved(const Face& f, double scale, double angle, const Eigen::Vector2d& shift) {
  const netsketch::Similarity<double, 2> t(scale, angle, shift);
  Face out(2, f.cols());
  REQUIRE(t.apply(f, out) == Status::ok);
  return out;
}

double mouth_opening(const Face& f) {
  return (f.col(66) - f.col(62)).norm() / (f.col(45) - f.col(36)).norm();
}

}  // namespace

TEST_CASE("pipeline/source_alignment: head motion is removed, expression kept") {
  const auto& track = pexels();
  // A motion in the image plane is taken out exactly by either head pose.
  for (const netsketch::HeadPoseFit fit : {netsketch::HeadPoseFit::rotation_3d, netsketch::HeadPoseFit::similarity}) {
    const netsketch::SourceAlignment<double> source(track.shape(0), netsketch::ibug68(), fit);
    Face a(2, 68), b(2, 68);
    netsketch::Similarity<double, 2> head;
    REQUIRE(source.align(track.shape(0), a, head) == Status::ok);
    CHECK((a - source.neutral_canonical()).cwiseAbs().maxCoeff() < 1e-9);
    REQUIRE(source.align(track.shape(300), a, head) == Status::ok);
    REQUIRE(source.align(moved(track.shape(300), 1.3, 0.4, {20, -7}), b, head) == Status::ok);
    CHECK((a - b).cwiseAbs().maxCoeff() < 1e-8);
  }
  // The similarity's head motion, re-applied, puts its aligned face where the moved frame's head
  // is (rotation_3d's aligned face is also turned to the rest pose's view, which `head`, a 2D
  // similarity, cannot undo).
  const netsketch::SourceAlignment<double> source(track.shape(0), netsketch::ibug68(),
                                                  netsketch::HeadPoseFit::similarity);
  Face a(2, 68), b(2, 68);
  netsketch::Similarity<double, 2> head_a, head_b;
  REQUIRE(source.align(track.shape(0), a, head_a) == Status::ok);
  CHECK((a - source.neutral_canonical()).cwiseAbs().maxCoeff() < 1e-9);
  const Face frame = track.shape(300);
  REQUIRE(source.align(frame, a, head_a) == Status::ok);
  REQUIRE(source.align(moved(frame, 1.3, 0.4, {20, -7}), b, head_b) == Status::ok);
  CHECK((a - b).cwiseAbs().maxCoeff() < 1e-8);
  // The head motion, re-applied, puts the aligned face where the moved frame's head is.
  Face back(2, 68), expected(2, 68);
  REQUIRE(head_b.apply(b, back) == Status::ok);
  REQUIRE(source.canonical().apply(moved(frame, 1.3, 0.4, {20, -7}), expected) == Status::ok);
  CHECK((back - expected).cwiseAbs().maxCoeff() < 1e-7);
  Face nan = frame;
  nan(0, 5) = std::nan("");
  const Face before = a;
  CHECK(source.align(nan, a, head_a) == Status::non_finite_input);
  CHECK(a == before);
}

TEST_CASE("pipeline/hierarchical_transfer: level 1 gives the known expressions' closed forms") {
  HierarchicalTransfer<StructureLevel<double>> level1;
  const auto in = pipeline_inputs();
  level1.prepare(in, fast_settings());
  auto out = level1.make_output();
  REQUIRE(out.weights.size() == Eigen::Index(in.expression_labels.size() + 1));
  // The neutral frame: b = e_0 and the target's own neutral face, in its pixels.
  REQUIRE(level1.step(in.source_neutral, out) == Status::ok);
  CHECK(out.weights(0) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK((out.landmarks - in.target_neutral).cwiseAbs().maxCoeff() < 1e-6);
  // A known-expression frame: exactly that expression's weight, and the target's synthesised
  // expression (special case 2) for it.
  for (Eigen::Index e = 0; e < Eigen::Index(in.expression_labels.size()); ++e) {
    REQUIRE(level1.step(in.source_expressions[static_cast<std::size_t>(e)], out) == Status::ok);
    CHECK(out.weights(e + 1) == doctest::Approx(1.0).epsilon(1e-6));
    const Face& known = level1.level<1>().target_expressions()[static_cast<std::size_t>(e + 1)];
    Face known_pixels(2, 68);
    REQUIRE(level1.context().target_canonical.inverse().apply(known, known_pixels) == Status::ok);
    CHECK((out.landmarks - known_pixels).cwiseAbs().maxCoeff() < 1e-4);
  }
}

TEST_CASE("pipeline/hierarchical_transfer: the output does not depend on the performer's head motion") {
  Full transfer;
  const auto in = pipeline_inputs();
  transfer.prepare(in, fast_settings());
  auto a = transfer.make_output(), b = transfer.make_output();
  const Face frame = pexels().shape(420);
  REQUIRE(transfer.step(frame, a) == Status::ok);
  REQUIRE(transfer.step(moved(frame, 0.8, -0.3, {-40, 25}), b) == Status::ok);
  CHECK((a.landmarks - b.landmarks).cwiseAbs().maxCoeff() < 1e-6);
  CHECK((a.sketch_points - b.sketch_points).cwiseAbs().maxCoeff() < 1e-6);

  // With reapply_head_motion the target moves with the head instead.
  netsketch::TransferSettings s = fast_settings();
  s.reapply_head_motion = true;
  Full follow;
  follow.prepare(in, s);
  auto c = follow.make_output();
  REQUIRE(follow.step(in.source_neutral, c) == Status::ok);
  const Face still = c.landmarks;
  REQUIRE(follow.step(moved(in.source_neutral, 1.0, 0.2, {0, 0}), c) == Status::ok);
  // A pure rotation of the head turns the target's face by the same angle.
  const Eigen::Vector2d d0 = still.col(45) - still.col(36), d1 = c.landmarks.col(45) - c.landmarks.col(36);
  CHECK(std::atan2(d1(1), d1(0)) - std::atan2(d0(1), d0(0)) == doctest::Approx(0.2).epsilon(1e-6));
}

TEST_CASE("pipeline/hierarchical_transfer: the animated target follows the real performance") {
  Full transfer;
  const auto in = pipeline_inputs();
  transfer.prepare(in, fast_settings());
  auto out = transfer.make_output();
  const auto& track = pexels();
  std::vector<double> source, target;
  const netsketch::SourceAlignment<double>& align = transfer.calibration().alignment;
  for (Eigen::Index f = 0; f < track.size(); f += 2) {
    REQUIRE(transfer.step(track.shape(f), out) == Status::ok);
    REQUIRE(out.landmarks.allFinite());
    REQUIRE(out.sketch_points.allFinite());
    REQUIRE(out.sketch_points.cols() == in.sketch_points.cols());  // no stroke point lost
    Face aligned(2, 68);
    netsketch::Similarity<double, 2> head;
    REQUIRE(align.align(track.shape(f), aligned, head) == Status::ok);
    source.push_back(mouth_opening(aligned));
    target.push_back(mouth_opening(out.landmarks));
  }
  double ms = 0, mt = 0;
  for (std::size_t i = 0; i < source.size(); ++i) ms += source[i], mt += target[i];
  ms /= double(source.size());
  mt /= double(source.size());
  double sst = 0, sss = 0, stt = 0;
  for (std::size_t i = 0; i < source.size(); ++i)
    sst += (source[i] - ms) * (target[i] - mt), sss += (source[i] - ms) * (source[i] - ms),
        stt += (target[i] - mt) * (target[i] - mt);
  const double r = sst / std::sqrt(sss * stt);
  MESSAGE("mouth opening correlation, target vs source: " << r);
  CHECK(r > 0.7);
}

// Level 3 measured through the pipeline itself: every stroke point of the London sketch becomes
// four points half a pixel away (x +- h, y +- h), which level 3 warps like any stroke point; the
// warp's Jacobian determinant at the stroke point is then a central difference of the outputs
// (deformation/warp_folds.hpp). A determinant <= 0 turns the strokes there inside out.
namespace {
long frames_with_a_fold(const std::string& target, double sketch_smoothing) {
  auto in = pipeline_inputs(target);
  in.sketch_points = netsketch::fold_stencil(in.sketch_points, 0.5);
  netsketch::TransferSettings s = fast_settings();
  s.sketch_smoothing = sketch_smoothing;
  Full transfer;
  transfer.prepare(in, s);
  auto out = transfer.make_output();
  long folded = 0;
  for (Eigen::Index f = 0; f < pexels().size(); ++f) {
    REQUIRE(transfer.step(pexels().shape(f), out) == Status::ok);
    Eigen::Index points = 0;
    REQUIRE(netsketch::count_folds(out.sketch_points, points) == Status::ok);
    folded += points > 0;
  }
  return folded;
}
}  // namespace

TEST_CASE("pipeline/hierarchical_transfer: the default sketch smoothing never folds the strokes") {
  // Exact interpolation (eta 0) folds the strokes around the lips whenever the closed mouth opens
  // (dlib's inner-lip points nearly coincide); the default eta leaves no fold on the whole track.
  // Sketch 002 needs more smoothing than 001 (at eta 10 it still folds), so both are checked.
  // Exact interpolation is run on 001 only (that it folds is what makes the check meaningful;
  // docs/results.md has the counts for both sketches on all three tracks).
  const long exact = frames_with_a_fold("001", 0.0);
  MESSAGE("sketch 001, frames with a fold over the Pexels track at eta 0: " << exact);
  CHECK(exact > 50);
  for (const std::string target : {"001", "002"}) {
    const long smoothed = frames_with_a_fold(target, netsketch::TransferSettings{}.sketch_smoothing);
    MESSAGE("sketch " << target << ", frames with a fold over the Pexels track, default eta: " << smoothed);
    CHECK(smoothed == 0);
  }
}

TEST_CASE("pipeline/hierarchical_transfer: level 2's chosen parameters fed back reproduce the transfer") {
  // The selected K and lambda per component, given back as component_parameters (no selection
  // then), must give the same frames; a wrong count is named.
  const auto in = pipeline_inputs();
  netsketch::TransferSettings selected;  // cross-validation per component, as by default
  // A smaller grid and fewer folds than the default's: the property holds for any selection, and
  // the default's costs 15 s under the sanitizers.
  selected.selection.k = {1, 5, 20};
  selected.selection.lambda = {0.0, 0.1, 1.0};
  selected.selection.folds = 4;
  selected.selection.trials = 1;
  Full a;
  a.prepare(in, selected);
  netsketch::TransferSettings fixed = selected;
  fixed.select_component_parameters = false;
  fixed.component.lambda = 100.0;  // must be ignored in favour of component_parameters
  for (const auto& comp : a.level<2>().components()) fixed.component_parameters.push_back(comp.parameters);
  REQUIRE(fixed.component_parameters.size() == 7);
  Full b;
  b.prepare(in, fixed);
  auto oa = a.make_output(), ob = b.make_output();
  for (Eigen::Index f = 0; f < pexels().size(); f += 47) {
    REQUIRE(a.step(pexels().shape(f), oa) == Status::ok);
    REQUIRE(b.step(pexels().shape(f), ob) == Status::ok);
    CHECK(oa.landmarks == ob.landmarks);
  }
  fixed.component_parameters.pop_back();
  Full c;
  CHECK(netsketch_test::message_of([&] { c.prepare(in, fixed); }, Status::size_mismatch)
            .find("component_parameters: expected one per component (7), got 6") != std::string::npos);
}

TEST_CASE("pipeline/hierarchical_transfer: a lost face or a bad frame repeats the last good output") {
  Full transfer;
  const auto in = pipeline_inputs();
  transfer.prepare(in, fast_settings());
  auto out = transfer.make_output();
  REQUIRE(transfer.step(pexels().shape(100), out) == Status::ok);
  const auto good = out;
  Face nan = pexels().shape(101);
  nan(1, 40) = std::nan("");
  CHECK(transfer.step(nan, out) == Status::non_finite_input);
  CHECK(transfer.step(pexels().shape(101).leftCols(67), out) == Status::size_mismatch);
  CHECK(transfer.step(Face::Constant(2, 68, 3.0), out) == Status::degenerate_input);
  CHECK(out.landmarks == good.landmarks);
  CHECK(out.sketch_points == good.sketch_points);
  CHECK(out.weights == good.weights);
  auto wrong = out;
  wrong.sketch_points.resize(2, 3);
  CHECK(transfer.step(pexels().shape(101), wrong) == Status::size_mismatch);
  Full unprepared;
  CHECK(unprepared.step(pexels().shape(101), out) == Status::not_initialized);
}

TEST_CASE("pipeline/hierarchical_transfer: with reapply_head_motion a teleported or blown-up frame is lost") {
  const auto in = pipeline_inputs();
  netsketch::TransferSettings s = fast_settings();
  s.reapply_head_motion = true;
  Full transfer;
  transfer.prepare(in, s);
  auto out = transfer.make_output();
  const Face frame = pexels().shape(200);
  REQUIRE(transfer.step(frame, out) == Status::ok);
  const auto good = out;
  const std::vector<Face> implausible{
      netsketch_test::teleported(frame, 1e4 / netsketch_test::eye_distance(frame)),  // 10^4 px
      netsketch_test::scaled(frame, 1000), netsketch_test::scaled(frame, 1e-3),
      moved(frame, 1000, 0.0, {0, 0})};  // about the image origin: scaled and thrown away
  for (std::size_t i = 0; i < implausible.size(); ++i) {
    CAPTURE(i);
    CHECK(transfer.step(implausible[i], out) == Status::implausible_head_motion);
    CHECK(out.landmarks == good.landmarks);
    CHECK(out.sketch_points == good.sketch_points);
    CHECK(out.weights == good.weights);
  }
  CHECK(std::string(netsketch::to_string(Status::implausible_head_motion)) == "implausible_head_motion");
  // A plausible head motion passes and moves the target with it.
  REQUIRE(transfer.step(moved(frame, 1.3, 0.4, {20, -7}), out) == Status::ok);
  CHECK((out.landmarks - good.landmarks).cwiseAbs().maxCoeff() > 10);
  // The bounds decide: with a tight max_shift the neutral frame itself passes, the same frame
  // moved does not.
  netsketch::TransferSettings tight = s;
  tight.head_motion.max_shift = 0.01;
  Full strict;
  strict.prepare(in, tight);
  auto strict_out = strict.make_output();
  CHECK(strict.step(in.source_neutral, strict_out) == Status::ok);
  CHECK(strict.step(moved(in.source_neutral, 1.0, 0.0, {20, -7}), strict_out) ==
        Status::implausible_head_motion);
  // Without reapply_head_motion the head motion never reaches the output: not judged.
  Full still;
  still.prepare(in, fast_settings());
  auto a = still.make_output(), b = still.make_output();
  REQUIRE(still.step(frame, a) == Status::ok);
  REQUIRE(still.step(implausible[0], b) == Status::ok);
  CHECK((a.landmarks - b.landmarks).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("pipeline/hierarchical_transfer: head motion bounds are checked in prepare, naming the bound") {
  using netsketch_test::message_of;
  const auto in = pipeline_inputs();
  const auto refused = [&](void (*spoil)(netsketch::HeadMotionBounds&)) {
    netsketch::TransferSettings s = fast_settings();
    spoil(s.head_motion);
    Full t;
    return message_of([&] { t.prepare(in, s); }, Status::invalid_parameter);
  };
  CHECK(refused([](netsketch::HeadMotionBounds& b) { b.min_scale = 2; })
            .find("head_motion.min_scale: expected a value in (0, 1], got 2") != std::string::npos);
  CHECK(refused([](netsketch::HeadMotionBounds& b) { b.min_scale = 0; }).find("head_motion.min_scale") !=
        std::string::npos);
  CHECK(refused([](netsketch::HeadMotionBounds& b) { b.max_scale = 0.5; })
            .find("head_motion.max_scale: expected a finite value >= 1, got 0.5") != std::string::npos);
  CHECK(refused([](netsketch::HeadMotionBounds& b) { b.max_shift = std::nan(""); })
            .find("head_motion.max_shift: expected a finite value > 0") != std::string::npos);
}

TEST_CASE("pipeline/hierarchical_transfer: offline errors name the input") {
  using netsketch_test::message_of;
  auto in = pipeline_inputs();
  in.expression_labels.back() = "joy";
  Full a;
  CHECK(message_of([&] { a.prepare(in, fast_settings()); }, Status::invalid_parameter)
            .find("no example of 'joy'") != std::string::npos);
  in = pipeline_inputs();
  in.target_neutral = Face(in.target_neutral.leftCols(60));  // evaluated first: no aliasing
  CHECK(message_of([&] { a.prepare(in, fast_settings()); }, Status::size_mismatch)
            .find("target neutral: expected 68 landmarks, got 60") != std::string::npos);
  in = pipeline_inputs();
  in.expression_labels.pop_back();
  CHECK(message_of([&] { a.prepare(in, fast_settings()); }, Status::size_mismatch)
            .find("expression_labels") != std::string::npos);
  // A database aligned by its neutrals' transforms only (ExampleDatabase's default, the paper's
  // models') keeps the head motion between two photos, which the levels would take for expression.
  netsketch::ExampleDatabase<double> neutral_aligned;
  for (const char* id : {"001", "002", "003"})
    neutral_aligned.add(id, "smiling", netsketch_test::london("neutral", id), netsketch_test::london("smiling", id));
  in = pipeline_inputs();
  in.database = &neutral_aligned;
  CHECK(message_of([&] { a.prepare(in, fast_settings()); }, Status::invalid_parameter)
            .find("database: expected pairs aligned with ExpressionAlignment::stable_points") != std::string::npos);
  // Nor pairs aligned on other points than the frames are.
  netsketch::ExampleDatabase<double> other_points(netsketch::ibug68(), {}, netsketch::ExpressionAlignment::stable_points,
                                                  {27, 30, 36, 45});
  for (const char* id : {"001", "002", "003"})
    other_points.add(id, "smiling", netsketch_test::london("neutral", id), netsketch_test::london("smiling", id));
  in.database = &other_points;
  CHECK(message_of([&] { a.prepare(in, fast_settings()); }, Status::invalid_parameter)
            .find("database: expected pairs aligned on the layout's stable points") != std::string::npos);
  in = pipeline_inputs();
  netsketch::TransferSettings negative = fast_settings();
  negative.sketch_smoothing = -1;
  CHECK(message_of([&] { a.prepare(in, negative); }, Status::invalid_parameter)
            .find("sketch_smoothing: expected a finite value >= 0") != std::string::npos);
  in.database = nullptr;
  CHECK(message_of([&] { a.prepare(in, fast_settings()); }, Status::degenerate_input)
            .find("database") != std::string::npos);
}
