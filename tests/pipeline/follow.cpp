// Tests for the following transfer (pipeline/displacement_level.hpp,
// component_refinement_level.hpp, component_nets.hpp) and the rest-frame choice
// (pipeline/rest_pose.hpp, face_measures.hpp), on the real London + ICT database and the real
// tracks: closed forms (level 1 alone is the displacement transfer, a frame at rest gives the
// target's own neutral face, unexplained_motion 1 is level 1's face), the measures' definitions,
// and, measured on a real performance against the paper's transfer, that the sketch follows.
#include "pipeline/pipeline_data.hpp"
#include "test_errors.hpp"

#include <netsketch/pipeline/face_measures.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/pipeline/identity_distance.hpp>
#include <netsketch/pipeline/rest_pose.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using netsketch::ComponentRefinementLevel;
using netsketch::DisplacementLevel;
using netsketch::HierarchicalTransfer;
using netsketch::Status;
using Face = Eigen::Matrix2Xd;

namespace {

using FollowL1 = HierarchicalTransfer<DisplacementLevel<double>>;
using FollowL12 =
    HierarchicalTransfer<DisplacementLevel<double>, ComponentRefinementLevel<netsketch::Offset<double>>>;
using PaperL12 = HierarchicalTransfer<netsketch::StructureLevel<double>,
                                      netsketch::ComponentLevel<netsketch::Offset<double>>>;

netsketch::TransferSettings follow_settings(double unexplained) {
  netsketch::TransferSettings s;
  s.select_component_parameters = false;  // the selection has its own tests
  s.component = {10, 0.1};
  s.unexplained_motion = unexplained;
  return s;
}

// Pearson's correlation of two series.
double follow_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = double(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  return sab / std::sqrt(saa * sbb);
}

// The standard deviation of a series.
double follow_spread(const std::vector<double>& a) {
  double mean = 0, sq = 0;
  for (double v : a) mean += v / double(a.size());
  for (double v : a) sq += (v - mean) * (v - mean) / double(a.size());
  return std::sqrt(sq);
}

}  // namespace

TEST_CASE("pipeline/face_measures: the definitions, on a face built to known distances") {
  Face f = netsketch_test::london("neutral", "001");
  f.col(36) << 10, 50;
  f.col(45) << 30, 50;  // IOD 20
  f.col(62) << 20, 80;
  f.col(66) << 20, 83;  // opening 3
  f.col(48) << 12, 81;
  f.col(54) << 28, 81;  // width 16
  f.col(19) << 14, 40;
  f.col(24) << 26, 42;
  f.col(37) << 13, 48;
  f.col(44) << 27, 48;  // brows (41 - 48) = -7
  f.col(41) << 13, 52;
  f.col(38) << 15, 48;
  f.col(40) << 15, 51;
  f.col(43) << 25, 48;
  f.col(47) << 25, 50;
  f.col(46) << 27, 52;  // lids 4, 3, 2, 4: mean 3.25
  const netsketch::FaceMeasures m = netsketch::measure_face(f);
  CHECK(m.mouth_opening == doctest::Approx(3.0 / 20));
  CHECK(m.mouth_width == doctest::Approx(16.0 / 20));
  CHECK(m.brow_height == doctest::Approx(-7.0 / 20));
  CHECK(m.eye_opening == doctest::Approx(3.25 / 20));
  // Scale free, and undefined where it cannot be measured.
  const netsketch::FaceMeasures twice = netsketch::measure_face((2.0 * f).eval());
  CHECK(twice.mouth_opening == doctest::Approx(m.mouth_opening));
  CHECK(twice.brow_height == doctest::Approx(m.brow_height));
  CHECK_FALSE(netsketch::measure_face(f.leftCols(67).eval()).finite());
  Face collapsed = f;
  collapsed.col(45) = collapsed.col(36);
  CHECK_FALSE(netsketch::measure_face(collapsed).finite());
}

TEST_CASE("pipeline/displacement_level: level 1 alone is the displacement transfer") {
  const auto in = netsketch_test::pipeline_inputs();
  FollowL1 transfer;
  transfer.prepare(in, follow_settings(0));
  auto out = transfer.make_output();
  CHECK(out.weights.size() == 0);
  const auto& ctx = transfer.context();
  const netsketch::SourceAlignment<double>& source = transfer.calibration().alignment;
  const auto& track = netsketch_test::pexels();
  double largest = 0;
  for (Eigen::Index f = 0; f < track.size(); f += 97) {
    REQUIRE(transfer.step(track.shape(f), out) == Status::ok);
    // The oracle: the frame without its head motion, its displacement from the neutral added
    // to the target's canonical neutral, back in the target's pixels.
    Face aligned(2, 68), expected(2, 68);
    netsketch::Similarity<double, 2> head;
    REQUIRE(source.align(track.shape(f), aligned, head) == Status::ok);
    const Face canonical = ctx.target_neutral + aligned - source.neutral_canonical();
    REQUIRE(ctx.target_canonical.inverse().apply(canonical, expected) == Status::ok);
    largest = std::max(largest, (out.landmarks - expected).cwiseAbs().maxCoeff());
  }
  CHECK(largest < 1e-9);
}

TEST_CASE("pipeline/component_refinement_level: at rest the target is its own neutral face") {
  const auto in = netsketch_test::pipeline_inputs();
  FollowL12 transfer;
  transfer.prepare(in, follow_settings(0));
  auto out = transfer.make_output();
  // The rest pairs synthesise the target's neutral exactly, and the neutral frame moves nothing.
  REQUIRE(transfer.step(in.source_neutral, out) == Status::ok);
  CHECK((out.landmarks - in.target_neutral).cwiseAbs().maxCoeff() < 1e-6);
  // Without the rest pairs (the paper's ComponentLevel has none) the same frame is a blend of
  // full expressions: the check above would fail.
  PaperL12 paper;
  netsketch::TransferSettings paper_settings = follow_settings(0);
  paper_settings.head_pose = netsketch::HeadPoseFit::similarity;
  paper.prepare(in, paper_settings);
  auto paper_out = paper.make_output();
  REQUIRE(paper.step(in.source_neutral, paper_out) == Status::ok);
  CHECK((paper_out.landmarks - in.target_neutral).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("pipeline/component_refinement_level: unexplained_motion 1 gives level 1's face, and is checked") {
  const auto in = netsketch_test::pipeline_inputs();
  FollowL1 level1;
  level1.prepare(in, follow_settings(0));
  FollowL12 all_kept;
  netsketch::TransferSettings keep_all = follow_settings(1);
  keep_all.component_motion.clear();
  all_kept.prepare(in, keep_all);
  auto a = level1.make_output();
  auto b = all_kept.make_output();
  const auto& track = netsketch_test::pexels();
  for (Eigen::Index f = 0; f < track.size(); f += 211) {
    REQUIRE(level1.step(track.shape(f), a) == Status::ok);
    REQUIRE(all_kept.step(track.shape(f), b) == Status::ok);
    CHECK((a.landmarks - b.landmarks).cwiseAbs().maxCoeff() < 1e-9);
  }
  // With the default component_motion, the contour and the nose are NET's alone.
  FollowL12 identity_kept;
  identity_kept.prepare(in, follow_settings(1));
  auto c = identity_kept.make_output();
  REQUIRE(identity_kept.step(track.shape(211), c) == Status::ok);
  REQUIRE(all_kept.step(track.shape(211), b) == Status::ok);
  CHECK((c.landmarks.leftCols(17) - b.landmarks.leftCols(17)).cwiseAbs().maxCoeff() > 1e-3);
  CHECK((c.landmarks.middleCols(48, 20) - b.landmarks.middleCols(48, 20)).cwiseAbs().maxCoeff() < 1e-9);
  const auto prepare_error = [&](const std::vector<netsketch::ComponentMotion>& motion) {
    netsketch::TransferSettings s = follow_settings(0.5);
    s.component_motion = motion;
    FollowL12 t;
    return netsketch_test::message_of([&] { t.prepare(in, s); }, Status::invalid_parameter);
  };
  CHECK(prepare_error({{"ears", 0.0, 1}}).find("component_motion: the layout 'ibug68' has no component 'ears'") !=
        std::string::npos);
  CHECK(prepare_error({{"mouth", 0.0, 1}, {"mouth", 1.0, 1}}).find("component 'mouth' is given twice") !=
        std::string::npos);
  CHECK(prepare_error({{"mouth", 1.5, 1}}).find("component_motion 'mouth': unexplained_motion: expected a value in [0, 1], got 1.5") !=
        std::string::npos);
  for (double bad_gain : {-1.0, std::nan(""), HUGE_VAL})
    CHECK(prepare_error({{"mouth", std::nullopt, bad_gain}}).find("component_motion 'mouth': gain: expected a finite value >= 0") !=
          std::string::npos);
  for (double bad : {-0.1, 1.5, std::nan("")}) {
    FollowL12 t;
    CHECK(netsketch_test::message_of([&] { t.prepare(in, follow_settings(bad)); },
                                     Status::invalid_parameter)
              .find("unexplained_motion: expected a value in [0, 1]") != std::string::npos);
  }
}

TEST_CASE("pipeline/hierarchical_transfer: recalibrate is a transfer prepared with that rest pose") {
  // Oracle: prepared with frame 12 as the performer's neutral, then recalibrated to frame 400,
  // the transfer gives what one prepared with frame 400 gives, on every frame.
  const auto& track = netsketch_test::pexels();
  auto in = netsketch_test::pipeline_inputs();
  in.source_neutral = track.shape(12);
  FollowL12 live;
  live.prepare(in, follow_settings(0.5));
  auto in400 = in;
  in400.source_neutral = track.shape(400);
  FollowL12 fresh;
  fresh.prepare(in400, follow_settings(0.5));
  auto a = live.make_output(), b = fresh.make_output();
  REQUIRE(live.step(track.shape(300), a) == Status::ok);
  const Face before = a.landmarks;
  REQUIRE(live.recalibrate(track.shape(400)) == Status::ok);
  for (Eigen::Index f = 0; f < track.size(); f += 97) {
    REQUIRE(live.step(track.shape(f), a) == Status::ok);
    REQUIRE(fresh.step(track.shape(f), b) == Status::ok);
    CHECK((a.landmarks - b.landmarks).cwiseAbs().maxCoeff() < 1e-9);
  }
  // The new rest pose gives the target's own neutral; the old one no longer does.
  REQUIRE(live.step(track.shape(400), a) == Status::ok);
  CHECK((a.landmarks - in.target_neutral).cwiseAbs().maxCoeff() < 1e-6);
  // A bad rest pose is refused and changes nothing.
  Face nan_face = track.shape(300);
  nan_face(1, 40) = std::nan("");
  Face collapsed = track.shape(300);
  collapsed.col(45) = collapsed.col(36);
  CHECK(live.recalibrate(nan_face) == Status::non_finite_input);
  CHECK(live.recalibrate(collapsed) == Status::degenerate_input);
  CHECK(live.recalibrate(Face(track.shape(300).leftCols(67))) == Status::size_mismatch);
  REQUIRE(live.step(track.shape(300), a) == Status::ok);
  REQUIRE(fresh.step(track.shape(300), b) == Status::ok);
  CHECK((a.landmarks - b.landmarks).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((a.landmarks - before).cwiseAbs().maxCoeff() > 1e-3);
  FollowL12 unprepared;
  CHECK(unprepared.recalibrate(track.shape(0)) == Status::not_initialized);
}

TEST_CASE("pipeline/transfer_context: a slightly crossed closing pair of the target is closed, a failed fit refused") {
  auto in = netsketch_test::pipeline_inputs();
  const double iod = (in.target_neutral.col(45) - in.target_neutral.col(36)).norm();
  // The lower inner lip 1% of the eye distance above the upper one: closed at their mean height.
  in.target_neutral(1, 66) = in.target_neutral(1, 62) - 0.01 * iod;
  FollowL12 t;
  t.prepare(in, follow_settings(0.75));
  const auto& ctx = t.context();
  REQUIRE(ctx.target_closed_pairs.size() == 1);
  CHECK(ctx.target_closed_pairs[0].upper == 62);
  CHECK(ctx.target_closed_pairs[0].lower == 66);
  CHECK(ctx.target_closed_pairs[0].crossing == doctest::Approx(0.01).epsilon(0.01));  // canonical: the head is rolled a little
  CHECK(ctx.target_neutral(1, 62) == doctest::Approx(ctx.target_neutral(1, 66)));
  // Beyond max_neutral_crossing: refused, naming the points.
  in.target_neutral(1, 66) = in.target_neutral(1, 62) - 0.1 * iod;
  FollowL12 u;
  CHECK(netsketch_test::message_of([&] { u.prepare(in, follow_settings(0.75)); }, Status::degenerate_input)
            .find("target neutral: points 62 and 66 cross") != std::string::npos);
  // close_crossed_pairs false: the face exactly as given, crossed and all.
  netsketch::TransferSettings as_given = follow_settings(0.75);
  as_given.close_crossed_pairs = false;
  FollowL12 w;
  w.prepare(in, as_given);
  CHECK(w.context().target_closed_pairs.empty());
  CHECK(w.context().target_neutral(1, 66) < w.context().target_neutral(1, 62) - 0.05 * 120);  // canonical IOD 120
  // The real London faces: 070's mouth is a failed fit (its lower inner lip 13% of the eye
  // distance above the upper), 067's lips cross by 1.5%, 001's not at all.
  for (const char* id : {"001", "067", "070"}) {
    CAPTURE(id);
    in.target_neutral = netsketch_test::london("neutral", id);
    FollowL12 v;
    if (std::string(id) == "070") {
      CHECK(netsketch_test::message_of([&] { v.prepare(in, follow_settings(0.75)); }, Status::degenerate_input)
                .find("a failed landmark fit?") != std::string::npos);
      continue;
    }
    v.prepare(in, follow_settings(0.75));
    CHECK(v.context().target_closed_pairs.empty() == (std::string(id) == "001"));
  }
}

TEST_CASE("pipeline/component_refinement_level: a component's own share of unexplained motion") {
  // Globally NET alone, the mouth all kept: the mouth is level 1's, the eyes NET's alone.
  const auto in = netsketch_test::pipeline_inputs();
  FollowL1 level1;
  level1.prepare(in, follow_settings(0));
  netsketch::TransferSettings mouth_kept = follow_settings(0);
  mouth_kept.component_motion = {{"mouth", 1.0, 1}};
  FollowL12 mixed, net_alone;
  mixed.prepare(in, mouth_kept);
  netsketch::TransferSettings none = follow_settings(0);
  none.component_motion.clear();
  net_alone.prepare(in, none);
  auto a = level1.make_output(), b = mixed.make_output(), c = net_alone.make_output();
  const auto& track = netsketch_test::pexels();
  for (Eigen::Index f = 50; f < track.size(); f += 150) {
    REQUIRE(level1.step(track.shape(f), a) == Status::ok);
    REQUIRE(mixed.step(track.shape(f), b) == Status::ok);
    REQUIRE(net_alone.step(track.shape(f), c) == Status::ok);
    CHECK((a.landmarks.middleCols(48, 20) - b.landmarks.middleCols(48, 20)).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((c.landmarks.middleCols(36, 12) - b.landmarks.middleCols(36, 12)).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((c.landmarks.middleCols(48, 20) - b.landmarks.middleCols(48, 20)).cwiseAbs().maxCoeff() > 1e-3);
  }
}

TEST_CASE("pipeline/component_refinement_level: expression gain damps and exaggerates, clamped to the examples' reach") {
  const auto in = netsketch_test::pipeline_inputs();
  const auto with_mouth_gain = [&](double gain) {
    netsketch::TransferSettings s = follow_settings(0.5);
    s.component_motion.push_back({"mouth", std::nullopt, gain});
    return s;
  };
  FollowL12 plain, still, half, triple;
  plain.prepare(in, with_mouth_gain(1));
  still.prepare(in, with_mouth_gain(0));
  half.prepare(in, with_mouth_gain(0.5));
  triple.prepare(in, with_mouth_gain(3));
  // The mouth's example reach, from the level itself: positive and the same for every gain.
  const auto& reach = triple.level<2>().example_reach();
  REQUIRE(reach.size() == 7);
  const double mouth_reach = reach[5];  // iBUG 68's components: eyes, brows, nose, mouth, contour
  CHECK(mouth_reach > 0);
  CHECK(plain.level<2>().example_reach()[5] == mouth_reach);
  auto p = plain.make_output(), z = still.make_output(), h = half.make_output(), t = triple.make_output();
  // The target's neutral in its own pixels: the transfer's output for the rest frame.
  const Face neutral_mouth = in.target_neutral.middleCols(48, 20);
  const auto& track = netsketch_test::pexels();
  const double canonical_scale = plain.context().target_canonical.scale();
  int clamped = 0, unclamped = 0, beyond_reach = 0;
  for (Eigen::Index f = 0; f < track.size(); f += 23) {
    REQUIRE(plain.step(track.shape(f), p) == Status::ok);
    REQUIRE(still.step(track.shape(f), z) == Status::ok);
    REQUIRE(half.step(track.shape(f), h) == Status::ok);
    REQUIRE(triple.step(track.shape(f), t) == Status::ok);
    const Face d1 = p.landmarks.middleCols(48, 20) - neutral_mouth;
    // Other components do not see the mouth's gain.
    CHECK((t.landmarks.leftCols(48) - p.landmarks.leftCols(48)).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((z.landmarks.middleCols(48, 20) - neutral_mouth).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((h.landmarks.middleCols(48, 20) - (neutral_mouth + 0.5 * d1)).cwiseAbs().maxCoeff() < 1e-9);
    // Gain 3: along the ungained motion, 3 times as far unless that passes the reach.
    const double moved = d1.norm() * canonical_scale;  // canonical units
    const double expected = std::min(3 * moved, std::max(moved, mouth_reach));
    const Face d3 = t.landmarks.middleCols(48, 20) - neutral_mouth;
    CHECK(d3.norm() * canonical_scale == doctest::Approx(expected).epsilon(1e-9));
    CHECK((d3 - d1 * (d3.norm() / std::max(d1.norm(), 1e-300))).cwiseAbs().maxCoeff() < 1e-9);
    (3 * moved > std::max(moved, mouth_reach) ? clamped : unclamped) += 1;
    beyond_reach += moved > mouth_reach;
  }
  // Both sides of the clamp were reached on the track.
  MESSAGE("gain 3 on the mouth: " << clamped << " frames clamped, " << unclamped << " not, "
          << beyond_reach << " beyond the reach ungained");
  CHECK(clamped > 0);
  CHECK(unclamped > 0);
  // A mouth whose ungained motion is already beyond the reach (the performer's "O" four times
  // over, all of it kept): gain 3 leaves it as it is, never pulls it back to the reach.
  const auto mouth_all_kept = [&](double gain) {
    netsketch::TransferSettings s = follow_settings(0.5);
    s.component_motion.push_back({"mouth", 1.0, gain});
    return s;
  };
  FollowL12 wide1, wide3;
  wide1.prepare(in, mouth_all_kept(1));
  wide3.prepare(in, mouth_all_kept(3));
  Face far = in.source_neutral;
  far.middleCols(48, 20) += 4 * (track.shape(188).middleCols(48, 20) - in.source_neutral.middleCols(48, 20));
  auto w1 = wide1.make_output(), w3 = wide3.make_output();
  REQUIRE(wide1.step(far, w1) == Status::ok);
  REQUIRE(wide3.step(far, w3) == Status::ok);
  CHECK((w1.landmarks.middleCols(48, 20) - neutral_mouth).norm() * canonical_scale > mouth_reach);
  CHECK((w3.landmarks - w1.landmarks).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("pipeline/component_refinement_level: the sketch follows the performer better than the paper's transfer") {
  // The pyfeat track (talking, smiling, brows) with its rest frame; every 3rd frame.
  const std::vector<Face> frames = netsketch_test::track_frames("pyfeat_man");
  const netsketch::FramePlausibility<double> plausibility(frames);
  const netsketch::RestPose<double> rest(frames, plausibility);
  const Eigen::Index neutral = netsketch::choose_rest_frame(frames, rest);
  REQUIRE(neutral >= 0);
  auto in = netsketch_test::pipeline_inputs();
  in.source_neutral = frames[std::size_t(neutral)];
  // The performer's measures after the 2D similarity (the yardstick, as netsketch-animate
  // reads it), and the paper's expression choice with the paper's alignment.
  const netsketch::SourceAlignment<double> source(in.source_neutral, netsketch::ibug68(),
                                                  netsketch::HeadPoseFit::similarity);
  in.expression_labels.clear();
  in.source_expressions.clear();
  for (const auto& c : netsketch::choose_expression_frames(source, frames, in.database->examples(),
                                                           in.database->examples().labels()))
    if (c.frame >= 0) {
      in.expression_labels.push_back(c.label);
      in.source_expressions.push_back(frames[std::size_t(c.frame)]);
    }
  FollowL12 follow;
  follow.prepare(in, follow_settings(netsketch::TransferSettings{}.unexplained_motion));
  PaperL12 paper;
  netsketch::TransferSettings paper_settings = follow_settings(0);
  paper_settings.head_pose = netsketch::HeadPoseFit::similarity;
  paper.prepare(in, paper_settings);
  auto fo = follow.make_output();
  auto po = paper.make_output();
  std::vector<double> src_open, src_brow, fol_open, fol_brow, pap_open, pap_brow;
  for (std::size_t f = 0; f < frames.size(); f += 3) {
    REQUIRE(follow.step(frames[f], fo) == Status::ok);
    REQUIRE(paper.step(frames[f], po) == Status::ok);
    Face aligned(2, 68);
    netsketch::Similarity<double, 2> head;
    REQUIRE(source.align(frames[f], aligned, head) == Status::ok);
    const auto s = netsketch::measure_face(aligned), a = netsketch::measure_face(fo.landmarks),
               b = netsketch::measure_face(po.landmarks);
    src_open.push_back(s.mouth_opening), src_brow.push_back(s.brow_height);
    fol_open.push_back(a.mouth_opening), fol_brow.push_back(a.brow_height);
    pap_open.push_back(b.mouth_opening), pap_brow.push_back(b.brow_height);
  }
  const double follow_open = follow_correlation(src_open, fol_open);
  const double follow_brow = follow_correlation(src_brow, fol_brow);
  const double paper_brow = follow_correlation(src_brow, pap_brow);
  MESSAGE("pyfeat_man, mouth opening / brow height correlation: following " << follow_open << " / "
          << follow_brow << ", paper " << follow_correlation(src_open, pap_open) << " / " << paper_brow);
  CHECK(follow_open > 0.9);
  CHECK(follow_brow > 0.9);
  CHECK(follow_brow > paper_brow + 0.3);
  // Issue 11's amplitude band: the sketch moves about as much as the performer, neither
  // compressed (the examples' hull) nor exaggerated.
  const double open_amp = follow_spread(fol_open) / follow_spread(src_open);
  const double brow_amp = follow_spread(fol_brow) / follow_spread(src_brow);
  MESSAGE("amplitude, mouth opening / brow height: following " << open_amp << " / " << brow_amp
          << ", paper " << follow_spread(pap_open) / follow_spread(src_open) << " / "
          << follow_spread(pap_brow) / follow_spread(src_brow));
  CHECK(open_amp >= 0.7);
  CHECK(open_amp <= 1.4);
  CHECK(brow_amp >= 0.7);
  CHECK(brow_amp <= 1.4);
}

TEST_CASE("pipeline/rest_pose: the chosen frame has closed lips and resting brows, on every shipped track") {
  for (const std::string name : netsketch_test::shipped_tracks) {
    CAPTURE(name);
    const std::vector<Face> frames = netsketch_test::track_frames(name);
    const netsketch::FramePlausibility<double> plausibility(frames);
    const netsketch::RestPose<double> rest(frames, plausibility);
    const Eigen::Index chosen = netsketch::choose_rest_frame(frames, rest);
    REQUIRE(chosen >= 0);
    std::vector<double> opening, brow;
    for (const Face& f : frames)
      if (const auto m = rest.measure(f); m.finite())
        opening.push_back(m.mouth_opening), brow.push_back(m.brow_height);
    const netsketch::FaceMeasures m = rest.measure(frames[std::size_t(chosen)]);
    // Lips among the track's most closed tenth; brows within one spread of their rest height.
    std::vector<double> sorted = opening;
    std::sort(sorted.begin(), sorted.end());
    CHECK(m.mouth_opening <= sorted[(sorted.size() - 1) / 10]);
    CHECK(std::abs(m.brow_height - rest.rest().brow_height) <= rest.spread().brow_height);
    // No frame scores lower, and an implausible frame cannot be chosen.
    for (const Face& f : frames) CHECK(rest.distance(f) >= rest.distance(frames[std::size_t(chosen)]));
    Face collapsed = frames[std::size_t(chosen)];
    collapsed.col(45) = collapsed.col(36);
    CHECK(std::isinf(rest.distance(collapsed)));
  }
}

TEST_CASE("pipeline/rest_pose: bad settings and an unusable sample name the problem") {
  const std::vector<Face> frames = netsketch_test::track_frames("pyfeat_man");
  const netsketch::FramePlausibility<double> plausibility(frames);
  netsketch::RestPoseSettings s;
  s.closed_quantile = 2;
  CHECK(netsketch_test::message_of([&] { netsketch::RestPose<double>(frames, plausibility, s); },
                                   Status::invalid_parameter)
            .find("RestPoseSettings: quantiles must be in [0, 1]") != std::string::npos);
  const std::vector<Face> lost(3, Face::Constant(2, 68, std::nan("")));
  CHECK(netsketch_test::message_of([&] { netsketch::RestPose<double>(lost, plausibility); },
                                   Status::degenerate_input)
            .find("rest pose: no plausible, measurable iBUG 68 frame") != std::string::npos);
}

TEST_CASE("pipeline/follow: the 3D head pose keeps more of the target's identity on every shipped track") {
  const std::vector<int> rigid = netsketch::identity_points();
  // Measured against the same transfer with the 2D similarity: the target's rigid points
  // (netsketch::identity_distance, issue 11's measure) stay nearer its own neutral face when the
  // performer's head turns are taken out in 3D, and the mouth still follows.
  double total[2] = {0, 0};
  for (const std::string name : netsketch_test::shipped_tracks) {
    CAPTURE(name);
    const std::vector<Face> frames = netsketch_test::track_frames(name);
    const netsketch::FramePlausibility<double> plausibility(frames);
    const Eigen::Index rest = netsketch::choose_rest_frame(frames, netsketch::RestPose<double>(frames, plausibility));
    REQUIRE(rest >= 0);
    auto in = netsketch_test::pipeline_inputs("009");
    in.source_neutral = frames[std::size_t(rest)];
    in.expression_labels.clear();
    in.source_expressions.clear();
    double distance[2] = {0, 0}, open_r[2] = {0, 0};
    for (int fit = 0; fit < 2; ++fit) {
      netsketch::TransferSettings settings = follow_settings(netsketch::TransferSettings{}.unexplained_motion);
      settings.head_pose = fit == 0 ? netsketch::HeadPoseFit::similarity : netsketch::HeadPoseFit::rotation_3d;
      FollowL12 follow;
      follow.prepare(in, settings);
      auto out = follow.make_output();
      const netsketch::SourceAlignment<double> yardstick(in.source_neutral, netsketch::ibug68(),
                                                         netsketch::HeadPoseFit::similarity);
      std::vector<double> source_open, target_open;
      long count = 0;
      for (std::size_t f = 0; f < frames.size(); f += 4) {
        REQUIRE(follow.step(frames[f], out) == Status::ok);
        distance[fit] += netsketch::identity_distance(out.landmarks, in.target_neutral, rigid);
        ++count;
        Face aligned(2, 68);
        netsketch::Similarity<double, 2> head;
        REQUIRE(yardstick.align(frames[f], aligned, head) == Status::ok);
        source_open.push_back(netsketch::measure_face(aligned).mouth_opening);
        target_open.push_back(netsketch::measure_face(out.landmarks).mouth_opening);
      }
      distance[fit] /= double(count);
      open_r[fit] = follow_correlation(source_open, target_open);
    }
    MESSAGE(name << " -> London 009: identity distance similarity " << distance[0] << ", rotation_3d "
                 << distance[1] << "; mouth opening r " << open_r[0] << " / " << open_r[1]);
    CHECK(distance[1] < distance[0]);
    CHECK(open_r[1] > 0.95);
    total[0] += distance[0], total[1] += distance[1];
  }
  CHECK(total[1] < 0.9 * total[0]);  // pexels_woman gains least in this setting
}
