// Rig files (io/rig_file.hpp): every field written and read back bit for bit; every truncation,
// every one-bit flip, another byte order or version refused with a message; a rig built from a
// baked file animates exactly as the rig it was baked from (real data).
#include "pipeline/pipeline_data.hpp"
#include "test_data.hpp"

#include <doctest/doctest.h>
#include <netsketch/deformation/offset.hpp>
#include <netsketch/io/rig_file.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace {

using BakedTransfer = netsketch::HierarchicalTransfer<netsketch::DisplacementLevel<double>,
                                                      netsketch::ComponentRefinementLevel<netsketch::Offset<double>>,
                                                      netsketch::RenderLevel<double>>;

// Settings with every field away from its default, so that a field the file forgot shows.
netsketch::TransferSettings baked_unusual_settings() {
  netsketch::TransferSettings s;
  s.synthesis_k = 7;
  s.curve_samples = 3;
  s.curve_regularization = 2e-3;
  s.component = {12, 0.25};
  s.select_component_parameters = false;
  s.component_parameters = {{3, 0.5}, {4, 0.0}, {5, 1.5}, {6, 0.25}, {7, 2}, {8, 3}, {9, 0.125}};
  s.refine_components = false;
  s.unexplained_motion = 0.5;
  s.component_motion = {{"mouth", std::nullopt, 1.5}, {"nose", 0.25, 0.5}};
  s.neighbours_per_label = false;
  s.selection.k = {2, 4};
  s.selection.lambda = {0.5};
  s.selection.variance = 4;
  s.selection.trials = 3;
  s.selection.seed = 0xfedcba9876543210ULL;
  s.selection.folds = 5;
  s.reapply_head_motion = true;
  s.head_motion = {0.5, 2, 3};
  s.sketch_smoothing = 11;
  s.max_neutral_crossing = 0.07;
  s.close_crossed_pairs = false;
  s.head_pose = netsketch::HeadPoseFit::similarity;  // not the default, so a field left unread shows
  return s;
}

// A small rig: three London pairs, two strokes (a closed polyline, a cubic Bezier).
netsketch::BakedRig baked_small_rig() {
  netsketch::BakedRig rig;
  rig.method = "paper", rig.levels = "1,3", rig.deformation = "tps";
  rig.database = netsketch::ExampleDatabase<double>(netsketch::ibug68(), {}, netsketch::ExpressionAlignment::stable_points);
  const std::vector<std::string> ids = netsketch_test::london_ids();
  for (std::size_t i = 0; i < 3; ++i)
    rig.database.add(ids[i], "smiling", netsketch_test::london("neutral", ids[i]),
                     netsketch_test::london("smiling", ids[i]));
  rig.settings = baked_unusual_settings();
  rig.sketch.width = 640, rig.sketch.height = 480.5;
  rig.sketch.landmarks = netsketch_test::london("neutral", ids[3]);
  netsketch::Stroke<double> line;
  line.points = Eigen::Matrix2Xd::Random(2, 5) * 100;
  line.closed = true, line.width = 2.5, line.layer = -3, line.color = "#ff0000", line.name = "line 1";
  netsketch::Stroke<double> curve;
  curve.kind = netsketch::StrokeKind::cubic_bezier;
  curve.points = Eigen::Matrix2Xd::Random(2, 7) * 100;
  curve.points(0, 0) = -0.0;
  curve.width = 0.75, curve.layer = 4, curve.name = "curve \xc3\xa9";
  rig.sketch.strokes = {line, curve};
  rig.sources = {"--sketch a.svg", "--database london"};
  return rig;
}

const unsigned char* baked_bytes(const std::string& s) { return reinterpret_cast<const unsigned char*>(s.data()); }

// The header's checksum recomputed over the payload: a file damaged where the checksum cannot
// tell, to reach the checks behind it.
void baked_rechecksum(std::string& file) {
  const std::uint64_t h = netsketch::detail::fnv1a64(baked_bytes(file) + netsketch::rig_file_header_bytes,
                                                     file.size() - netsketch::rig_file_header_bytes);
  for (int i = 0; i < 8; ++i) file[std::size_t(24 + i)] = char((h >> (8 * i)) & 0xff);
}

netsketch::Status baked_decode(const std::string& file, std::string& message) {
  netsketch::BakedRig out;
  return netsketch::decode_rig(baked_bytes(file), file.size(), out, message);
}

}  // namespace

TEST_CASE("rig file: every field read back bit for bit") {
  const netsketch::BakedRig rig = baked_small_rig();
  const std::string file = netsketch::encode_rig(rig);
  netsketch::BakedRig back;
  std::string message = "stale";
  REQUIRE(netsketch::decode_rig(baked_bytes(file), file.size(), back, message) == netsketch::Status::ok);
  CHECK(message.empty());
  // Written again, the same bytes: every field the writer writes came back as it was.
  CHECK(netsketch::encode_rig(back) == file);
  // And the fields themselves (a field the writer forgot would pass the check above).
  CHECK(back.method == "paper");
  CHECK(back.levels == "1,3");
  CHECK(back.deformation == "tps");
  CHECK(back.sources == rig.sources);
  CHECK(back.writer == rig.writer);
  REQUIRE(back.database.size() == 3);
  CHECK(back.database.alignment() == netsketch::ExpressionAlignment::stable_points);
  CHECK(back.database.stable_points() == rig.database.stable_points());
  for (Eigen::Index i = 0; i < 3; ++i) {
    CHECK(back.database.examples().identity(i) == rig.database.examples().identity(i));
    CHECK(back.database.examples().label(i) == rig.database.examples().label(i));
    CHECK(back.database.examples().neutral(i) == rig.database.examples().neutral(i));
    CHECK(back.database.examples().expression(i) == rig.database.examples().expression(i));
    CHECK(back.database.transform(i).matrix() == rig.database.transform(i).matrix());
  }
  const netsketch::TransferSettings& s = back.settings;
  const netsketch::TransferSettings e = baked_unusual_settings();
  CHECK(s.synthesis_k == e.synthesis_k);
  CHECK(s.curve_samples == e.curve_samples);
  CHECK(s.curve_regularization == e.curve_regularization);
  CHECK(s.component.k == e.component.k);
  CHECK(s.component.lambda == e.component.lambda);
  CHECK(s.select_component_parameters == e.select_component_parameters);
  REQUIRE(s.component_parameters.size() == 7);
  for (std::size_t c = 0; c < 7; ++c) {
    CHECK(s.component_parameters[c].k == e.component_parameters[c].k);
    CHECK(s.component_parameters[c].lambda == e.component_parameters[c].lambda);
  }
  CHECK(s.refine_components == e.refine_components);
  CHECK(s.unexplained_motion == e.unexplained_motion);
  REQUIRE(s.component_motion.size() == 2);
  CHECK(s.component_motion[0].component == "mouth");
  CHECK(!s.component_motion[0].unexplained_motion);
  CHECK(s.component_motion[0].gain == 1.5);
  CHECK(s.component_motion[1].unexplained_motion == 0.25);
  CHECK(s.neighbours_per_label == e.neighbours_per_label);
  CHECK(s.selection.k == e.selection.k);
  CHECK(s.selection.lambda == e.selection.lambda);
  CHECK(s.selection.variance == e.selection.variance);
  CHECK(s.selection.trials == e.selection.trials);
  CHECK(s.selection.seed == e.selection.seed);
  CHECK(s.selection.folds == e.selection.folds);
  CHECK(s.reapply_head_motion == e.reapply_head_motion);
  CHECK(s.head_motion.min_scale == e.head_motion.min_scale);
  CHECK(s.head_motion.max_scale == e.head_motion.max_scale);
  CHECK(s.head_motion.max_shift == e.head_motion.max_shift);
  CHECK(s.sketch_smoothing == e.sketch_smoothing);
  CHECK(s.max_neutral_crossing == e.max_neutral_crossing);
  CHECK(s.close_crossed_pairs == e.close_crossed_pairs);
  CHECK(s.head_pose == e.head_pose);
  CHECK(back.sketch.width == 640);
  CHECK(back.sketch.height == 480.5);
  CHECK(back.sketch.landmarks == rig.sketch.landmarks);
  REQUIRE(back.sketch.strokes.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto &a = back.sketch.strokes[i], &b = rig.sketch.strokes[i];
    CHECK(a.kind == b.kind);
    CHECK(a.points == b.points);
    CHECK(a.closed == b.closed);
    CHECK(a.width == b.width);
    CHECK(a.layer == b.layer);
    CHECK(a.color == b.color);
    CHECK(a.name == b.name);
  }
  CHECK(std::signbit(back.sketch.strokes[1].points(0, 0)));  // -0 stays -0
}

TEST_CASE("rig file: every truncation and every one-bit flip is refused with a message") {
  const std::string file = netsketch::encode_rig(baked_small_rig());
  REQUIRE(file.size() > 1000);
  std::size_t refused = 0;
  for (std::size_t n = 0; n < file.size(); ++n) {
    std::string message;
    const std::string cut = file.substr(0, n);
    refused += baked_decode(cut, message) != netsketch::Status::ok && !message.empty();
  }
  CHECK(refused == file.size());
  refused = 0;
  for (std::size_t i = 0; i < file.size(); ++i) {
    std::string flipped = file, message;
    flipped[i] = char(flipped[i] ^ (1 << (i % 8)));
    refused += baked_decode(flipped, message) != netsketch::Status::ok && !message.empty();
  }
  CHECK(refused == file.size());
}

TEST_CASE("rig file: every truncation of the payload behind a header that matches it is refused") {
  // The header's size and checksum cannot tell these from a good file: only the payload's own
  // bounded reads can, at every byte.
  const std::string payload =
      netsketch::encode_rig(baked_small_rig()).substr(netsketch::rig_file_header_bytes);
  std::size_t refused = 0, named = 0;
  for (std::size_t n = 0; n < payload.size(); ++n) {
    std::string message;
    refused += baked_decode(netsketch::detail::with_rig_header(payload.substr(0, n)), message) == netsketch::Status::degenerate_input;
    named += message.find("at byte ") != std::string::npos;
  }
  CHECK(refused == payload.size());
  CHECK(named == payload.size());
  std::string message;
  CHECK(baked_decode(netsketch::detail::with_rig_header(payload), message) == netsketch::Status::ok);
}

TEST_CASE("rig file: settings the rig's build would refuse are refused when read, named") {
  const auto refused_for = [](auto change, const std::string& expected) {
    netsketch::BakedRig rig = baked_small_rig();
    change(rig);
    std::string message;
    const netsketch::Status s = baked_decode(netsketch::encode_rig(rig), message);
    CAPTURE(message);
    CHECK(s == netsketch::Status::degenerate_input);
    CHECK(message.find(expected) != std::string::npos);
  };
  refused_for([](netsketch::BakedRig& r) { r.settings.component_parameters.resize(3); },
              "settings.component_parameters: expected 0 or 7 (one per component), got 3");
  refused_for([](netsketch::BakedRig& r) { r.settings.unexplained_motion = 1.5; }, "settings.unexplained_motion");
  refused_for([](netsketch::BakedRig& r) { r.settings.component_motion.push_back({"ears", 0.5, 1}); },
              "no component 'ears'");
  refused_for([](netsketch::BakedRig& r) { r.settings.component_motion.push_back({"mouth", 0.5, 1}); },
              "'mouth' is given twice");
  refused_for([](netsketch::BakedRig& r) { r.settings.component_motion[1].gain = -1; }, "gain: expected >= 0");
  refused_for([](netsketch::BakedRig& r) { r.settings.head_motion.min_scale = 2; }, "settings.head_motion");
  refused_for([](netsketch::BakedRig& r) { r.settings.selection.trials = 0; }, "settings.selection.trials");
  refused_for([](netsketch::BakedRig& r) { r.settings.sketch_smoothing = -1; }, "sketch_smoothing");
  refused_for([](netsketch::BakedRig& r) { r.settings.head_pose = static_cast<netsketch::HeadPoseFit>(2); },
              "settings.head_pose: expected 0 (similarity) or 1 (rotation_3d), got 2");
  refused_for([](netsketch::BakedRig& r) { r.sketch.landmarks.col(45) = r.sketch.landmarks.col(36); },
              "the outer eye corners coincide");
}

TEST_CASE("rig file: another version, byte order, appended bytes or a foreign file, each named") {
  const std::string file = netsketch::encode_rig(baked_small_rig());
  std::string message;
  std::string newer = file;
  newer[12] = static_cast<char>(netsketch::rig_file_version + 1);
  CHECK(baked_decode(newer, message) == netsketch::Status::invalid_parameter);
  CHECK(message.find("format version " + std::to_string(netsketch::rig_file_version + 1)) != std::string::npos);
  CHECK(message.find("newer") != std::string::npos);
  std::string older = file;  // version 1 had no settings.head_pose
  older[12] = 1;
  CHECK(baked_decode(older, message) == netsketch::Status::invalid_parameter);
  CHECK(message.find("format version 1") != std::string::npos);
  CHECK(message.find("rebake") != std::string::npos);
  std::string big = file;
  for (int i = 0; i < 4; ++i) big[std::size_t(8 + i)] = file[std::size_t(11 - i)];
  CHECK(baked_decode(big, message) == netsketch::Status::invalid_parameter);
  CHECK(message.find("big-endian") != std::string::npos);
  CHECK(baked_decode(file + "x", message) == netsketch::Status::degenerate_input);
  CHECK(message.find("bytes appended") != std::string::npos);
  CHECK(baked_decode(file.substr(0, file.size() - 1), message) == netsketch::Status::degenerate_input);
  CHECK(message.find("truncated") != std::string::npos);
  CHECK(baked_decode("<svg xmlns=\"http://www.w3.org/2000/svg\"/>", message) == netsketch::Status::degenerate_input);
  CHECK(message.find("not a rig file") != std::string::npos);
}

TEST_CASE("rig file: a damage the checksum cannot see is still refused where it is") {
  const std::string file = netsketch::encode_rig(baked_small_rig());
  std::string message;
  // The method's text: 'paper' -> 'papes', with a checksum that matches.
  const std::size_t at = file.find("paper");
  REQUIRE(at != std::string::npos);
  std::string other = file;
  other[at + 4] = 's';
  baked_rechecksum(other);
  CHECK(baked_decode(other, message) == netsketch::Status::degenerate_input);
  CHECK(message.find("method: expected follow or paper, got 'papes'") != std::string::npos);
  CHECK(message.find("at byte " + std::to_string(at - 4)) != std::string::npos);
  // A database aligned by its neutrals' transforms, which the pipeline refuses: the flag just
  // before the stable points' count and the points 27, 28, 29, 30 (little-endian, as above).
  std::string neutral_aligned = file;
  const std::int32_t bridge[4] = {27, 28, 29, 30};
  std::string points(sizeof bridge, '\0');
  std::memcpy(&points[0], bridge, sizeof bridge);
  const std::size_t points_at = neutral_aligned.find(points);
  REQUIRE(points_at != std::string::npos);
  REQUIRE(points_at >= 5);
  const std::size_t flag_at = points_at - 5;
  REQUIRE(neutral_aligned[flag_at] == '\1');
  neutral_aligned[flag_at] = '\0';
  baked_rechecksum(neutral_aligned);
  CHECK(baked_decode(neutral_aligned, message) == netsketch::Status::degenerate_input);
  CHECK(message.find("database alignment: expected 1 (stable points") != std::string::npos);
  CHECK(message.find("at byte " + std::to_string(flag_at)) != std::string::npos);
  // Stable points other than the layout's (28 for 27), which the pipeline refuses too.
  std::string other_points = file;
  const std::int32_t moved = 28;
  std::memcpy(&other_points[points_at], &moved, sizeof moved);
  baked_rechecksum(other_points);
  CHECK(baked_decode(other_points, message) == netsketch::Status::degenerate_input);
  CHECK(message.find("database stable points: expected iBUG 68's 8") != std::string::npos);
  CHECK(message.find("at byte " + std::to_string(points_at)) != std::string::npos);
  // A stroke's width of 0, which the sketch's own check refuses.
  netsketch::BakedRig thin = baked_small_rig();
  thin.sketch.strokes[1].width = 0;
  CHECK(baked_decode(netsketch::encode_rig(thin), message) == netsketch::Status::degenerate_input);
  CHECK(message.find("width: expected a finite number > 0") != std::string::npos);
  // A database point that is not finite.
  netsketch::BakedRig nan = baked_small_rig();
  std::string poisoned = netsketch::encode_rig(nan);
  const double first = nan.database.examples().neutral(0)(0, 0);
  std::string pattern(8, '\0');
  std::memcpy(&pattern[0], &first, 8);  // little-endian machines only: the file's own order
  const std::size_t p = poisoned.find(pattern);
  REQUIRE(p != std::string::npos);
  const double not_finite = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&poisoned[p], &not_finite, 8);
  baked_rechecksum(poisoned);
  CHECK(baked_decode(poisoned, message) == netsketch::Status::degenerate_input);
  CHECK(message.find("database pair 0 ('" + nan.database.examples().identity(0) + "', smiling): non_finite_input") !=
        std::string::npos);
}

TEST_CASE("rig file: a rig built from its baked file animates exactly as the rig it was baked from") {
  const netsketch::ExampleDatabase<double>& db = netsketch_test::pipeline_database<double>();
  netsketch::BakedRig baked;
  baked.database = db;
  baked.sketch = netsketch::read_sketch<double>(netsketch_test::require_data("london/sketch/001.tem"),
                                                netsketch_test::require_data("london/neutral/001.pts"));
  netsketch::TransferSettings settings;  // the selection on, on a small grid (it has its own tests)
  settings.selection.lambda = {0.03, 0.3};
  settings.selection.folds = 4;
  settings.selection.trials = 1;
  const auto original = std::make_shared<const BakedTransfer::Rig>(netsketch::rig_inputs(baked), settings);
  baked.settings = settings;
  for (const auto& c : original->level<2>().components()) baked.settings.component_parameters.push_back(c.parameters);
  const std::string file = netsketch::encode_rig(baked);
  netsketch::BakedRig loaded;
  std::string message;
  REQUIRE(netsketch::decode_rig(baked_bytes(file), file.size(), loaded, message) == netsketch::Status::ok);
  const auto rebuilt = std::make_shared<const BakedTransfer::Rig>(netsketch::rig_inputs(loaded), loaded.settings);
  // The choice was made once, not again: the same K and lambda per component.
  const auto& a = original->level<2>().components();
  const auto& b = rebuilt->level<2>().components();
  REQUIRE(a.size() == b.size());
  for (std::size_t c = 0; c < a.size(); ++c) {
    CHECK(a[c].parameters.k == b[c].parameters.k);
    CHECK(a[c].parameters.lambda == b[c].parameters.lambda);
  }
  const std::vector<Eigen::Matrix2Xd> frames = netsketch_test::track_frames("pyfeat_man");
  BakedTransfer::Performer from_original(original, frames[71]), from_rebuilt(rebuilt, frames[71]);
  auto out_a = from_original.make_output(), out_b = from_rebuilt.make_output();
  long equal = 0, steps = 0;
  double moved = 0;
  for (std::size_t f = 0; f < frames.size(); ++f, ++steps) {
    REQUIRE(from_original.step(frames[f], out_a) == netsketch::Status::ok);
    REQUIRE(from_rebuilt.step(frames[f], out_b) == netsketch::Status::ok);
    equal += out_a.landmarks == out_b.landmarks && out_a.sketch_points == out_b.sketch_points;
    moved = std::max(moved, (out_a.landmarks - baked.sketch.landmarks).cwiseAbs().maxCoeff());
  }
  CHECK(equal == steps);
  CHECK(moved > 1);  // the frames animated the sketch: the equality is not of still faces
  CHECK(steps > 50);
}
