// Tests for the rig/performer split (pipeline/transfer_rig.hpp, performer.hpp,
// source_calibration.hpp) on the real London + ICT database and the real tracks: the rig depends
// on no performer (a performer on another's rig steps exactly as on a rig of its own), needs no
// database once built, one performer's recalibration leaves the others alone, and a prepare()
// that fails leaves the transfer as it was. tests/engine_builds/threads.cpp steps performers of
// one rig in parallel under ThreadSanitizer.
#include "pipeline/pipeline_data.hpp"
#include "test_errors.hpp"

#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/pipeline/performer.hpp>

#include <doctest/doctest.h>

#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace {

using Face = Eigen::Matrix2Xd;
using RigFollow = netsketch::HierarchicalTransfer<netsketch::DisplacementLevel<double>,
                                                  netsketch::ComponentRefinementLevel<netsketch::Offset<double>>,
                                                  netsketch::RenderLevel<double>>;
using RigPaper = netsketch::HierarchicalTransfer<netsketch::StructureLevel<double>,
                                                 netsketch::ComponentLevel<netsketch::Offset<double>>,
                                                 netsketch::RenderLevel<double>>;

netsketch::TransferSettings rig_settings() {
  netsketch::TransferSettings s;
  s.select_component_parameters = false;  // the selection has its own tests
  s.component = {10, 0.1};
  return s;
}

// Exactly equal outputs (the same arithmetic in the same order).
bool same_output(const netsketch::TransferOutput<double>& a, const netsketch::TransferOutput<double>& b) {
  return a.landmarks == b.landmarks && a.sketch_points == b.sketch_points && a.weights == b.weights;
}

// The py-feat performance's rest frame, as the tools choose it.
Face pyfeat_rest(const std::vector<Face>& frames) {
  const Eigen::Index rest =
      netsketch::choose_neutral_frame(frames, netsketch_test::pipeline_database<double>().examples());
  REQUIRE(rest >= 0);
  return frames[static_cast<std::size_t>(rest)];
}

}  // namespace

TEST_CASE("Performer: on another performer's rig, each steps exactly as on a rig of its own") {
  // The rig holds nothing of a performer: the py-feat performer on the rig prepared with the
  // Pexels performer's neutral gives, frame for frame, what a transfer prepared with its own
  // neutral gives, while the Pexels one steps in between.
  const netsketch::TransferInputs<double> pexels_in = netsketch_test::pipeline_inputs();
  RigFollow pexels_transfer;
  pexels_transfer.prepare(pexels_in, rig_settings());
  const std::vector<Face> pyfeat = netsketch_test::track_frames("pyfeat_man");
  netsketch::TransferInputs<double> pyfeat_in = pexels_in;
  pyfeat_in.source_neutral = pyfeat_rest(pyfeat);
  RigFollow own;
  own.prepare(pyfeat_in, rig_settings());
  RigFollow::Performer shared(pexels_transfer.shared_rig(), pyfeat_in.source_neutral);
  CHECK(&shared.rig() == &pexels_transfer.rig());
  auto from_shared = shared.make_output(), from_own = own.make_output(), other = pexels_transfer.make_output();
  const auto& pexels = netsketch_test::pexels();
  int compared = 0, differing = 0;
  for (std::size_t f = 0; f < pyfeat.size(); ++f) {
    REQUIRE(pexels_transfer.step(pexels.shape(static_cast<Eigen::Index>(f % pexels.size())), other) ==
            netsketch::Status::ok);
    REQUIRE(shared.step(pyfeat[f], from_shared) == netsketch::Status::ok);
    REQUIRE(own.step(pyfeat[f], from_own) == netsketch::Status::ok);
    ++compared;
    differing += !same_output(from_shared, from_own);
  }
  CHECK(compared > 50);
  CHECK(differing == 0);
}

TEST_CASE("Performer: the paper's transfer, a performer with the transfer's own frames steps as it does") {
  const netsketch::TransferInputs<double> in = netsketch_test::pipeline_inputs();
  RigPaper transfer;
  transfer.prepare(in, rig_settings());
  RigPaper::Performer second(transfer.shared_rig(), in.source_neutral, in.source_expressions);
  auto a = transfer.make_output(), b = second.make_output();
  REQUIRE(b.weights.size() == Eigen::Index(in.expression_labels.size() + 1));
  const auto& track = netsketch_test::pexels();
  int differing = 0;
  for (Eigen::Index f = 0; f < track.size(); f += 7) {
    REQUIRE(transfer.step(track.shape(f), a) == netsketch::Status::ok);
    REQUIRE(second.step(track.shape(f), b) == netsketch::Status::ok);
    differing += !same_output(a, b);
  }
  CHECK(differing == 0);
  // Its known-expression frames are the performer's: one per label of the rig.
  std::vector<Face> fewer = in.source_expressions;
  fewer.pop_back();
  const std::string count = netsketch_test::message_of(
      [&] { RigPaper::Performer bad(transfer.shared_rig(), in.source_neutral, fewer); },
      netsketch::Status::size_mismatch);
  CHECK(count.find("expression_labels: expected one per source expression frame") != std::string::npos);
  const std::string without = netsketch_test::message_of(
      [&] { RigPaper::Performer bad(transfer.shared_rig(), in.source_neutral); },
      netsketch::Status::size_mismatch);
  CHECK(without.find("level 1: source expressions: expected one frame per known expression") !=
        std::string::npos);
  // The following transfer reads no known frame: a performer without them is whole.
  RigFollow follow;
  follow.prepare(in, rig_settings());
  RigFollow::Performer plain(follow.shared_rig(), in.source_neutral);
  auto from_plain = plain.make_output(), from_follow = follow.make_output();
  REQUIRE(plain.step(track.shape(100), from_plain) == netsketch::Status::ok);
  REQUIRE(follow.step(track.shape(100), from_follow) == netsketch::Status::ok);
  CHECK(same_output(from_plain, from_follow));
  const std::string none = netsketch_test::message_of(
      [&] { RigPaper::Performer bad(nullptr, in.source_neutral, in.source_expressions); },
      netsketch::Status::not_initialized);
  CHECK(none.find("Performer: rig") != std::string::npos);
}

TEST_CASE("TransferRig: needs no database once built") {
  // The database is destroyed before the first step: a rig that kept a pointer into it would
  // read freed memory (AddressSanitizer reports it in build-sanitize/).
  const netsketch::TransferInputs<double> in = netsketch_test::pipeline_inputs();
  auto database = std::make_unique<netsketch::ExampleDatabase<double>>(*in.database);
  netsketch::RigInputs<double> rig_in = in;
  rig_in.database = database.get();
  auto rig = std::make_shared<const RigFollow::Rig>(rig_in, rig_settings());
  database.reset();
  RigFollow::Performer performer(rig, in.source_neutral);
  RigFollow reference;
  reference.prepare(in, rig_settings());
  auto a = performer.make_output(), b = reference.make_output();
  const auto& track = netsketch_test::pexels();
  int differing = 0;
  for (Eigen::Index f = 0; f < track.size(); f += 31) {
    REQUIRE(performer.step(track.shape(f), a) == netsketch::Status::ok);
    REQUIRE(reference.step(track.shape(f), b) == netsketch::Status::ok);
    differing += !same_output(a, b);
  }
  CHECK(differing == 0);
}

TEST_CASE("Performer: recalibrating one performer leaves the others on the rig as they were") {
  const netsketch::TransferInputs<double> in = netsketch_test::pipeline_inputs();
  RigFollow transfer;
  transfer.prepare(in, rig_settings());
  RigFollow::Performer first(transfer.shared_rig(), in.source_neutral),
      second(transfer.shared_rig(), in.source_neutral);
  const auto& track = netsketch_test::pexels();
  const Face frame = track.shape(300);
  auto before = first.make_output(), after = first.make_output(), moved = first.make_output();
  REQUIRE(second.step(frame, before) == netsketch::Status::ok);
  // The first performer takes a frame with the mouth open as its rest pose: its output for the
  // frame changes, the second's does not.
  REQUIRE(first.recalibrate(track.shape(420)) == netsketch::Status::ok);
  REQUIRE(first.step(frame, moved) == netsketch::Status::ok);
  REQUIRE(second.step(frame, after) == netsketch::Status::ok);
  CHECK((moved.landmarks - before.landmarks).cwiseAbs().maxCoeff() > 1.0);  // pixels
  CHECK((after.landmarks - before.landmarks).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((after.sketch_points - before.sketch_points).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("HierarchicalTransfer::prepare: when it throws, the transfer is as it was") {
  // Level 3 refuses a sketch without stroke points, after levels 1 and 2 were prepared: the
  // transfer keeps stepping as the one prepared before.
  const netsketch::TransferInputs<double> in = netsketch_test::pipeline_inputs();
  netsketch::TransferInputs<double> no_strokes = in;
  no_strokes.sketch_points.resize(2, 0);
  RigFollow never;
  CHECK(netsketch_test::message_of([&] { never.prepare(no_strokes, rig_settings()); },
                                   netsketch::Status::degenerate_input)
            .find("level 3: the sketch has no stroke points") != std::string::npos);
  CHECK_FALSE(never.prepared());
  auto none = never.make_output();
  CHECK(never.step(in.source_neutral, none) == netsketch::Status::not_initialized);

  RigFollow transfer;
  transfer.prepare(in, rig_settings());
  const Face frame = netsketch_test::pexels().shape(420);
  auto a = transfer.make_output(), b = transfer.make_output();
  REQUIRE(transfer.step(frame, a) == netsketch::Status::ok);
  CHECK(netsketch_test::message_of([&] { transfer.prepare(no_strokes, rig_settings()); },
                                   netsketch::Status::degenerate_input)
            .find("level 3: the sketch has no stroke points") != std::string::npos);
  REQUIRE(transfer.step(frame, b) == netsketch::Status::ok);
  CHECK((a.landmarks - b.landmarks).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((a.sketch_points - b.sketch_points).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("Performer::step into a TransferOutputView: the caller's buffers get the output, cast to their type") {
  const netsketch::TransferInputs<double> in = netsketch_test::pipeline_inputs();
  RigFollow transfer;
  transfer.prepare(in, rig_settings());
  RigFollow::Performer into_double(transfer.shared_rig(), in.source_neutral),
      into_float(transfer.shared_rig(), in.source_neutral);
  const Eigen::Index n = 68, m = in.sketch_points.cols();
  std::vector<double> landmarks(2 * n), strokes(2 * m);
  std::vector<float> landmarks_f(2 * n), strokes_f(2 * m);
  auto view = netsketch::view_output(landmarks.data(), n, strokes.data(), m);
  auto view_f = netsketch::view_output(landmarks_f.data(), n, strokes_f.data(), m);
  auto expected = transfer.make_output();
  const auto& track = netsketch_test::pexels();
  int differing = 0;
  for (Eigen::Index f = 0; f < track.size(); f += 23) {
    REQUIRE(transfer.step(track.shape(f), expected) == netsketch::Status::ok);
    REQUIRE(into_double.step(track.shape(f), view) == netsketch::Status::ok);
    REQUIRE(into_float.step(track.shape(f), view_f) == netsketch::Status::ok);
    differing += view.landmarks != expected.landmarks || view.sketch_points != expected.sketch_points;
    differing += view_f.landmarks != expected.landmarks.cast<float>() ||
                 view_f.sketch_points != expected.sketch_points.cast<float>();
  }
  CHECK(differing == 0);
  // The buffers keep the last good frame: a lost face, or a view of the wrong size.
  const std::vector<double> kept = strokes;
  Face lost = track.shape(5);
  lost(0, 3) = std::numeric_limits<double>::quiet_NaN();
  CHECK(into_double.step(lost, view) == netsketch::Status::non_finite_input);
  auto short_view = netsketch::view_output(landmarks.data(), n, strokes.data(), m - 1);
  CHECK(into_double.step(track.shape(5), short_view) == netsketch::Status::size_mismatch);
  CHECK(strokes == kept);
}

TEST_CASE("TransferRig: level<N>() is the paper's level N wherever it sits; at<I>() counts from 0") {
  using netsketch::DisplacementLevel;
  using netsketch::RenderLevel;
  using Skipping = netsketch::TransferRig<DisplacementLevel<double>, RenderLevel<double>>;
  // Without level 2, level 3 is the second level: level<3>() finds it, at<1>() too.
  static_assert(std::is_same_v<decltype(std::declval<const Skipping&>().level<3>()), const RenderLevel<double>&>);
  static_assert(std::is_same_v<decltype(std::declval<const Skipping&>().at<1>()), const RenderLevel<double>&>);
  static_assert(std::is_same_v<decltype(std::declval<const Skipping&>().level<1>()), const DisplacementLevel<double>&>);
  static_assert(netsketch::detail::position_of_level<3, 1, 3>() == 1);
  static_assert(netsketch::detail::position_of_level<2, 1, 3>() == -1);
  static_assert(netsketch::detail::levels_rise<1, 2, 3>() && netsketch::detail::levels_rise<1, 3>());
  static_assert(!netsketch::detail::levels_rise<1, 3, 2>() && !netsketch::detail::levels_rise<1, 2, 2>());

  // On a built rig they name the same objects.
  RigFollow transfer;
  transfer.prepare(netsketch_test::pipeline_inputs(), rig_settings());
  const auto& rig = transfer.rig();
  CHECK(static_cast<const void*>(&rig.level<1>()) == static_cast<const void*>(&rig.at<0>()));
  CHECK(static_cast<const void*>(&rig.level<2>()) == static_cast<const void*>(&std::get<1>(rig.levels())));
  CHECK(static_cast<const void*>(&rig.level<3>()) == static_cast<const void*>(&rig.at<2>()));
  CHECK(&transfer.level<2>() == &rig.level<2>());
  CHECK(transfer.level<2>().components().size() == 7);  // iBUG 68's components
}
