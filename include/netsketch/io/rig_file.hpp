/// @file
/// Baked rigs: a transfer's rig-side inputs prepared offline (netsketch-bake) and written to one
/// binary file, which the runtime loads with no database files, no text parsing and no
/// cross-validation (docs/data.md, "Rig files", has the byte layout).
///
/// A rig file holds what TransferRig is built from, with the choices that are expensive to make
/// already made: the transfer's composition (netsketch-animate's --method, --levels and
/// --deformation), the example database's pairs in the canonical frame bit for bit, the
/// TransferSettings with level 2's per-component K and lambda fixed (the cross-validation's
/// result), and the target's sketch (strokes and neutral feature points). Building the rig from
/// it is then what prepare() does after that choice (each NET's synthesised examples), so a
/// loaded rig animates exactly as the one it was baked from (tests/io/rig_file.cpp).
///
/// Reading never throws for a bad file: a truncated, damaged, foreign-endian or newer file is
/// a Status and a message naming the byte and what was expected. What the reader cannot know
/// (a setting that only prepare() judges, in a file that was not damaged but written by hand)
/// is left to the rig's own checks, which throw (or, without exceptions, abort) naming it.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/sketch.hpp>
#include <netsketch/detail/byte_io.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/pipeline/transfer_context.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// A rig's inputs as a rig file holds them.
struct BakedRig {
  /// The transfer's levels, named as netsketch-animate's options: method follow (level 1 the
  /// performer's displacement) or paper (structure curves), levels 1 / 1,2 / 1,3 / 1,2,3, and
  /// level 2's deformation offset or tps.
  std::string method = "follow", levels = "1,2,3", deformation = "offset";
  ExampleDatabase<double> database;
  /// With component_parameters set when level 2 chose them (the bake's cross-validation).
  TransferSettings settings;
  Sketch<double> sketch;  ///< the target: strokes, and its neutral feature points (landmarks)
  /// Where it was baked from (the tool's inputs), for reports; not used to build anything.
  std::vector<std::string> sources;
  std::string writer = "netsketch " NETSKETCH_VERSION_STRING;
};

/// The rig file's format version this library writes and reads.
/// Version 2 added settings.head_pose (version 1 rigs were aligned by the 2D similarity).
inline constexpr std::uint32_t rig_file_version = 2;
/// The first 8 bytes of every rig file (a non-ASCII byte first, as PNG does, so that no text
/// file starts so).
inline constexpr unsigned char rig_file_magic[8] = {0x89, 'N', 'S', 'K', 'R', 'I', 'G', '\n'};
/// The header: magic, byte-order mark, version, payload size, payload checksum.
inline constexpr std::size_t rig_file_header_bytes = 32;

namespace detail {

inline constexpr std::uint32_t rig_byte_order_mark = 0x01020304;
// Bounds on what a file may declare, so that a damaged count is refused before it is allocated.
inline constexpr std::size_t rig_max_text = 1 << 16;
inline constexpr std::size_t rig_max_items = std::size_t(1) << 24;
inline constexpr std::uint64_t rig_max_payload = std::uint64_t(1) << 32;

inline bool one_of(const std::string& s, std::initializer_list<const char*> allowed) {
  for (const char* a : allowed)
    if (s == a) return true;
  return false;
}

inline void write_points(ByteWriter& w, const Eigen::Matrix2Xd& p) {
  w.u32(static_cast<std::uint32_t>(p.cols()));
  for (Eigen::Index j = 0; j < p.cols(); ++j) w.f64(p(0, j)), w.f64(p(1, j));
}

inline bool read_points(ByteReader& r, Eigen::Matrix2Xd& out, const char* what) {
  std::size_t n = 0;
  if (!r.count(n, what, rig_max_items, 16)) return false;
  out.resize(2, Eigen::Index(n));
  for (Eigen::Index j = 0; j < out.cols(); ++j)
    if (!r.f64(out(0, j), what) || !r.f64(out(1, j), what)) return false;
  return true;
}

// Reads a count of exactly `expected` points (a face of the layout).
inline bool read_face(ByteReader& r, Eigen::Matrix2Xd& out, const char* what, Eigen::Index expected) {
  const std::size_t start = r.offset();
  if (!read_points(r, out, what)) return false;
  if (out.cols() != expected)
    return r.fail_at(start, std::string(what) + ": expected " + std::to_string(expected) +
                                " points, got " + std::to_string(out.cols()));
  return true;
}

inline bool read_index(ByteReader& r, Eigen::Index& out, const char* what, std::int64_t min) {
  const std::size_t start = r.offset();
  std::int64_t v = 0;
  if (!r.i64(v, what)) return false;
  if (v < min || v > std::int64_t(rig_max_items))
    return r.fail_at(start, std::string(what) + ": expected an integer in [" + std::to_string(min) + ", " +
                                std::to_string(rig_max_items) + "], got " + std::to_string(v));
  out = Eigen::Index(v);
  return true;
}

// A number the settings need finite (the rig's own checks judge its range).
inline bool read_finite(ByteReader& r, double& out, const char* what) {
  const std::size_t start = r.offset();
  if (!r.f64(out, what)) return false;
  if (!netsketch::is_finite(out)) return r.fail_at(start, std::string(what) + ": expected a finite number");
  return true;
}

inline void write_settings(ByteWriter& w, const TransferSettings& s) {
  w.i64(s.synthesis_k);
  w.i64(s.curve_samples);
  w.f64(s.curve_regularization);
  w.i64(s.component.k), w.f64(s.component.lambda);
  w.u8(s.select_component_parameters);
  w.u32(static_cast<std::uint32_t>(s.component_parameters.size()));
  for (const NETParameters& p : s.component_parameters) w.i64(p.k), w.f64(p.lambda);
  w.u8(s.refine_components);
  w.f64(s.unexplained_motion);
  w.u32(static_cast<std::uint32_t>(s.component_motion.size()));
  for (const ComponentMotion& m : s.component_motion) {
    w.text(m.component);
    w.u8(m.unexplained_motion.has_value());
    w.f64(m.unexplained_motion.value_or(0.0));
    w.f64(m.gain);
  }
  w.u8(s.neighbours_per_label);
  w.u32(static_cast<std::uint32_t>(s.selection.k.size()));
  for (Eigen::Index k : s.selection.k) w.i64(k);
  w.u32(static_cast<std::uint32_t>(s.selection.lambda.size()));
  for (double l : s.selection.lambda) w.f64(l);
  w.f64(s.selection.variance);
  w.i32(s.selection.trials);
  w.u64(s.selection.seed);
  w.i64(s.selection.folds);
  w.u8(s.reapply_head_motion);
  w.f64(s.head_motion.min_scale), w.f64(s.head_motion.max_scale), w.f64(s.head_motion.max_shift);
  w.f64(s.sketch_smoothing);
  w.f64(s.max_neutral_crossing);
  w.u8(s.close_crossed_pairs);
  w.u8(static_cast<std::uint8_t>(s.head_pose));
}

inline bool read_head_pose(ByteReader& r, HeadPoseFit& out) {
  const std::size_t at = r.offset();
  std::uint8_t v = 0;
  if (!r.u8(v, "settings.head_pose")) return false;
  if (v > static_cast<std::uint8_t>(HeadPoseFit::rotation_3d))
    return r.fail_at(at, "settings.head_pose: expected 0 (similarity) or 1 (rotation_3d), got " + std::to_string(v));
  out = static_cast<HeadPoseFit>(v);
  return true;
}

inline bool read_settings(ByteReader& r, TransferSettings& s) {
  std::size_t n = 0;
  if (!read_index(r, s.synthesis_k, "settings.synthesis_k", 1) ||
      !read_index(r, s.curve_samples, "settings.curve_samples", 1) ||
      !read_finite(r, s.curve_regularization, "settings.curve_regularization") ||
      !read_index(r, s.component.k, "settings.component.k", 1) ||
      !read_finite(r, s.component.lambda, "settings.component.lambda") ||
      !r.flag(s.select_component_parameters, "settings.select_component_parameters") ||
      !r.count(n, "settings.component_parameters", rig_max_items, 16))
    return false;
  s.component_parameters.assign(n, NETParameters{});
  for (NETParameters& p : s.component_parameters)
    if (!read_index(r, p.k, "settings.component_parameters k", 1) ||
        !read_finite(r, p.lambda, "settings.component_parameters lambda"))
      return false;
  if (!r.flag(s.refine_components, "settings.refine_components") ||
      !read_finite(r, s.unexplained_motion, "settings.unexplained_motion") ||
      !r.count(n, "settings.component_motion", rig_max_items, 21))
    return false;
  s.component_motion.assign(n, ComponentMotion{});
  for (ComponentMotion& m : s.component_motion) {
    bool has = false;
    double share = 0;
    if (!r.text(m.component, "settings.component_motion component", rig_max_text) ||
        !r.flag(has, "settings.component_motion has unexplained_motion") ||
        !read_finite(r, share, "settings.component_motion unexplained_motion") ||
        !read_finite(r, m.gain, "settings.component_motion gain"))
      return false;
    m.unexplained_motion = has ? std::optional<double>(share) : std::nullopt;
  }
  if (!r.flag(s.neighbours_per_label, "settings.neighbours_per_label") ||
      !r.count(n, "settings.selection.k", rig_max_items, 8))
    return false;
  s.selection.k.assign(n, 0);
  for (Eigen::Index& k : s.selection.k)
    if (!read_index(r, k, "settings.selection.k", 1)) return false;
  if (!r.count(n, "settings.selection.lambda", rig_max_items, 8)) return false;
  s.selection.lambda.assign(n, 0.0);
  for (double& l : s.selection.lambda)
    if (!read_finite(r, l, "settings.selection.lambda")) return false;
  std::int32_t trials = 0;
  return read_finite(r, s.selection.variance, "settings.selection.variance") &&
         r.i32(trials, "settings.selection.trials") && (s.selection.trials = trials, true) &&
         r.u64(s.selection.seed, "settings.selection.seed") &&
         read_index(r, s.selection.folds, "settings.selection.folds", 0) &&
         r.flag(s.reapply_head_motion, "settings.reapply_head_motion") &&
         read_finite(r, s.head_motion.min_scale, "settings.head_motion.min_scale") &&
         read_finite(r, s.head_motion.max_scale, "settings.head_motion.max_scale") &&
         read_finite(r, s.head_motion.max_shift, "settings.head_motion.max_shift") &&
         read_finite(r, s.sketch_smoothing, "settings.sketch_smoothing") &&
         read_finite(r, s.max_neutral_crossing, "settings.max_neutral_crossing") &&
         r.flag(s.close_crossed_pairs, "settings.close_crossed_pairs") && read_head_pose(r, s.head_pose);
}

// What the rig's build would refuse in a settings block that reads well: the same rules as the
// levels' own checks (TransferContext, ComponentNets, ComponentRefinementLevel, RenderLevel,
// select_parameters), judged here so that a file is refused with a Status instead of reaching a
// check that throws (or, without exceptions, aborts). Empty when they hold, else why.
inline std::string settings_problem(const TransferSettings& s) {
  const Layout layout = ibug68();
  const auto share = [](double v) { return v >= 0 && v <= 1; };
  if (!s.component_parameters.empty() && s.component_parameters.size() != layout.components.size())
    return "settings.component_parameters: expected 0 or " + std::to_string(layout.components.size()) +
           " (one per component), got " + std::to_string(s.component_parameters.size());
  if (s.component.lambda < 0) return "settings.component.lambda: expected >= 0";
  for (const NETParameters& p : s.component_parameters)
    if (p.lambda < 0) return "settings.component_parameters lambda: expected >= 0";
  if (s.curve_regularization < 0) return "settings.curve_regularization: expected >= 0";
  if (!share(s.unexplained_motion)) return "settings.unexplained_motion: expected a value in [0, 1]";
  std::vector<std::string> named;
  for (const ComponentMotion& m : s.component_motion) {
    bool known = false;
    for (const Component& c : layout.components) known = known || c.name == m.component;
    if (!known) return "settings.component_motion: no component '" + m.component + "' in " + layout.name;
    if (std::find(named.begin(), named.end(), m.component) != named.end())
      return "settings.component_motion: component '" + m.component + "' is given twice";
    named.push_back(m.component);
    if (m.unexplained_motion && !share(*m.unexplained_motion))
      return "settings.component_motion '" + m.component + "': unexplained_motion: expected a value in [0, 1]";
    if (m.gain < 0) return "settings.component_motion '" + m.component + "': gain: expected >= 0";
  }
  if (s.selection.k.empty() || s.selection.lambda.empty())
    return "settings.selection: expected at least one candidate K and lambda";
  for (double l : s.selection.lambda)
    if (l < 0) return "settings.selection.lambda: expected values >= 0";
  if (s.selection.variance < 0) return "settings.selection.variance: expected >= 0";
  if (s.selection.trials < 1) return "settings.selection.trials: expected >= 1";
  const HeadMotionBounds& h = s.head_motion;
  if (!(h.min_scale > 0 && h.min_scale <= 1 && h.max_scale >= 1 && h.max_shift > 0))
    return "settings.head_motion: expected min_scale in (0, 1], max_scale >= 1, max_shift > 0";
  if (s.sketch_smoothing < 0) return "settings.sketch_smoothing: expected >= 0";
  if (s.max_neutral_crossing < 0) return "settings.max_neutral_crossing: expected >= 0";
  return {};
}

inline void write_database(ByteWriter& w, const ExampleDatabase<double>& db) {
  w.text(db.layout().name);
  w.u32(static_cast<std::uint32_t>(db.layout().point_count));
  const CanonicalFrame& f = db.frame();
  for (double v : {f.width, f.height, f.right_eye_target.x(), f.right_eye_target.y(),
                   f.left_eye_target.x(), f.left_eye_target.y()})
    w.f64(v);
  w.u8(db.alignment() == ExpressionAlignment::stable_points ? 1 : 0);
  w.u32(static_cast<std::uint32_t>(db.stable_points().size()));
  for (int p : db.stable_points()) w.i32(p);
  const ExampleSet<double>& pairs = db.examples();
  w.u32(static_cast<std::uint32_t>(pairs.size()));
  for (Eigen::Index i = 0; i < pairs.size(); ++i) {
    w.text(pairs.identity(i));
    w.text(pairs.label(i));
    write_points(w, pairs.neutral(i));
    write_points(w, pairs.expression(i));
    const Similarity<double, 2>& t = db.transform(i);
    w.f64(t.scale());
    for (int k = 0; k < 4; ++k) w.f64(t.rotation()(k % 2, k / 2));
    w.f64(t.translation().x()), w.f64(t.translation().y());
  }
}

inline bool read_database(ByteReader& r, ExampleDatabase<double>& out) {
  std::string layout;
  std::uint32_t points = 0;
  std::size_t start = r.offset();
  if (!r.text(layout, "database layout", rig_max_text)) return false;
  Layout ibug = ibug68();  // the one layout a rig holds today, built once for the checks below
  if (layout != ibug.name)
    return r.fail_at(start, "database layout: expected '" + ibug.name + "', got '" + layout + "'");
  start = r.offset();
  if (!r.u32(points, "database point count")) return false;
  if (int(points) != ibug.point_count)
    return r.fail_at(start, "database point count: expected " + std::to_string(ibug.point_count) +
                                ", got " + std::to_string(points));
  CanonicalFrame f;
  const std::size_t frame_at = r.offset();
  double v[6];
  for (double& x : v)
    if (!read_finite(r, x, "database canonical frame")) return false;
  f.width = v[0], f.height = v[1], f.right_eye_target = {v[2], v[3]}, f.left_eye_target = {v[4], v[5]};
  if (!(f.width > 0 && f.height > 0) || f.right_eye_target == f.left_eye_target)
    return r.fail_at(frame_at, "database canonical frame: expected a positive size and two "
                                                     "distinct eye targets");
  bool stable = false;
  std::size_t n = 0;
  start = r.offset();
  if (!r.flag(stable, "database alignment")) return false;
  if (!stable)  // the pipeline's own rule (TransferContext), which would throw
    return r.fail_at(start, "database alignment: expected 1 (stable points, as the pipeline aligns "
                            "its frames), got 0 (the neutral's transform)");
  if (!r.count(n, "database stable points", rig_max_items, 4)) return false;
  std::vector<int> stable_points(n);
  start = r.offset();
  for (int& p : stable_points) {
    std::int32_t q = 0;
    if (!r.i32(q, "database stable point")) return false;
    if (q < 0 || q >= int(points))
      return r.fail_at(r.offset() - 4, "database stable point: expected an index in [0, " +
                                           std::to_string(points) + "), got " + std::to_string(q));
    p = q;
  }
  // The pipeline's own rule (TransferContext), which would throw: the frames are aligned on the
  // layout's stable points, so the pairs must be too.
  if (stable_points != ibug.stable_points)
    return r.fail_at(start, "database stable points: expected iBUG 68's " +
                                std::to_string(ibug.stable_points.size()) +
                                " (nose bridge and eye corners, as the pipeline aligns its frames)");
  out = ExampleDatabase<double>(std::move(ibug), f, ExpressionAlignment::stable_points, stable_points);
  start = r.offset();
  if (!r.count(n, "database pair count", rig_max_items, 2 * 4 + 2 * (4 + 16 * std::size_t(points)) + 7 * 8))
    return false;
  if (n == 0) return r.fail_at(start, "database pair count: expected at least 1 pair, got 0");
  for (std::size_t i = 0; i < n; ++i) {
    std::string identity, label;
    Eigen::Matrix2Xd neutral, expression;
    double scale = 0, rotation[4], translation[2];
    start = r.offset();
    if (!r.text(identity, "database pair identity", rig_max_text) ||
        !r.text(label, "database pair label", rig_max_text) ||
        !read_face(r, neutral, "database pair neutral", points) ||
        !read_face(r, expression, "database pair expression", points) || !r.f64(scale, "database pair transform"))
      return false;
    for (double& x : rotation)
      if (!r.f64(x, "database pair transform")) return false;
    for (double& x : translation)
      if (!r.f64(x, "database pair transform")) return false;
    Similarity<double, 2> t;
    Eigen::Matrix2d R;
    R << rotation[0], rotation[2], rotation[1], rotation[3];
    Status s = t.assign(scale, R, Eigen::Vector2d(translation[0], translation[1]));
    if (s == Status::ok) s = out.add_normalized(identity, label, neutral, expression, t);
    if (s != Status::ok)
      return r.fail_at(start, "database pair " + std::to_string(i) + " ('" + identity + "', " + label +
                                  "): " + to_string(s));
  }
  return true;
}

inline void write_sketch(ByteWriter& w, const Sketch<double>& sketch) {
  w.f64(sketch.width), w.f64(sketch.height);
  write_points(w, sketch.landmarks);
  w.u32(static_cast<std::uint32_t>(sketch.strokes.size()));
  for (const Stroke<double>& s : sketch.strokes) {
    w.u8(s.kind == StrokeKind::cubic_bezier ? 1 : 0);
    w.u8(s.closed);
    w.f64(s.width);
    w.i32(s.layer);
    w.text(s.color);
    w.text(s.name);
    write_points(w, s.points);
  }
}

inline bool read_sketch(ByteReader& r, Sketch<double>& out) {
  std::size_t n = 0;
  const std::size_t canvas = r.offset();
  if (!r.f64(out.width, "sketch width") || !r.f64(out.height, "sketch height")) return false;
  if (!(netsketch::is_finite(out.width) && netsketch::is_finite(out.height) && out.width >= 0 && out.height >= 0))
    return r.fail_at(canvas, "sketch canvas: expected a finite width and height >= 0 (0: unknown)");
  const std::size_t landmarks = r.offset();
  if (!read_face(r, out.landmarks, "sketch landmarks", ibug68().point_count)) return false;
  if (!all_finite(out.landmarks)) return r.fail_at(landmarks, "sketch landmarks: a coordinate is not finite");
  const std::array<int, 2> eyes = ibug68().eye_corners;
  if (out.landmarks.col(eyes[0]) == out.landmarks.col(eyes[1]))
    return r.fail_at(landmarks, "sketch landmarks: the outer eye corners coincide (no face can be aligned on them)");
  if (!r.count(n, "sketch stroke count", rig_max_items, 1 + 1 + 8 + 4 + 4 + 4 + 4)) return false;
  const std::size_t start = r.offset();
  // Pushed as read, not assigned up front: a damaged count then costs no more memory than the
  // bytes that are really there.
  for (std::size_t i = 0; i < n; ++i) {
    Stroke<double>& s = out.strokes.emplace_back();
    std::uint8_t kind = 0;
    const std::size_t at = r.offset();
    if (!r.u8(kind, "sketch stroke kind")) return false;
    if (kind > 1) return r.fail_at(at, "sketch stroke kind: expected 0 (polyline) or 1 (cubic Bezier), got " + std::to_string(kind));
    s.kind = kind == 1 ? StrokeKind::cubic_bezier : StrokeKind::polyline;
    std::int32_t layer = 0;
    if (!r.flag(s.closed, "sketch stroke closed") || !r.f64(s.width, "sketch stroke width") ||
        !r.i32(layer, "sketch stroke layer") || !r.text(s.color, "sketch stroke color", rig_max_text) ||
        !r.text(s.name, "sketch stroke name", rig_max_text) || !read_points(r, s.points, "sketch stroke points"))
      return false;
    s.layer = layer;
  }
  // The sketch's own check (the strokes: the canvas and landmarks passed above), its message
  // kept rather than thrown.
  std::string why;
  const Status s = check_sketch_(out, [&](Status, auto&& make_message) { why = make_message(); });
  return s == Status::ok || r.fail_at(start, why);
}

}  // namespace detail

namespace detail {

/// A file of `payload`: the header (signature, byte-order mark, version, the payload's size and
/// checksum), then the payload. (The tests and the fuzz target put a header on payloads of their
/// own with it.)
inline std::string with_rig_header(const std::string& payload) {
  ByteWriter file;
  for (unsigned char c : rig_file_magic) file.u8(c);
  file.u32(rig_byte_order_mark);
  file.u32(rig_file_version);
  file.u64(payload.size());
  file.u64(fnv1a64(reinterpret_cast<const unsigned char*>(payload.data()), payload.size()));
  file.bytes() += payload;
  return std::move(file.bytes());
}

}  // namespace detail

/// The file's bytes: header, then the payload. Allocates.
inline std::string encode_rig(const BakedRig& rig) {
  detail::ByteWriter payload;
  payload.text(rig.writer);
  payload.u32(static_cast<std::uint32_t>(rig.sources.size()));
  for (const std::string& s : rig.sources) payload.text(s);
  payload.text(rig.method), payload.text(rig.levels), payload.text(rig.deformation);
  detail::write_database(payload, rig.database);
  detail::write_settings(payload, rig.settings);
  detail::write_sketch(payload, rig.sketch);
  return detail::with_rig_header(payload.bytes());
}

namespace detail {

// The header's checks, on its first `available` bytes (all 32 when the file has them) of a file
// of `file_size` bytes: the signature, the byte order, the version and the payload's size, so a
// file can be judged before its payload is read (read_rig_file). Writes the payload checksum.
inline Status check_rig_header(const unsigned char* data, std::size_t available, std::uint64_t file_size,
                               std::uint64_t& checksum, std::string& message) {
  const auto refuse = [&](Status s, std::string why) {
    message = std::move(why);
    return s;
  };
  for (std::size_t i = 0; i < 8; ++i)
    if (i >= available || data[i] != rig_file_magic[i])
      return refuse(Status::degenerate_input,
                    file_size < 8 ? "not a rig file: " + std::to_string(file_size) + " bytes, shorter than the 8-byte signature"
                                  : "not a rig file: the first 8 bytes are not the rig signature \\x89NSKRIG\\n");
  ByteReader header(data, std::min(available, rig_file_header_bytes));
  std::uint8_t skip = 0;
  for (int i = 0; i < 8; ++i) (void)header.u8(skip, "signature");
  std::uint32_t order = 0, version = 0;
  std::uint64_t payload_size = 0;
  if (!header.u32(order, "byte-order mark") || !header.u32(version, "format version") ||
      !header.u64(payload_size, "payload size") || !header.u64(checksum, "payload checksum"))
    return refuse(Status::degenerate_input, "truncated header: " + header.error());
  if (order != rig_byte_order_mark)
    return refuse(Status::invalid_parameter,
                  order == 0x04030201 ? std::string("at byte 8: written in big-endian byte order; this "
                                                    "format is little-endian (rebake it with netsketch-bake)")
                                      : "at byte 8: byte-order mark: expected 04 03 02 01, got another value (a damaged file?)");
  if (version != rig_file_version)
    return refuse(Status::invalid_parameter,
                  "at byte 12: format version " + std::to_string(version) + ", but this netsketch (" +
                      NETSKETCH_VERSION_STRING + ") reads version " + std::to_string(rig_file_version) +
                      (version > rig_file_version ? ": a newer netsketch baked it" : "") +
                      " (rebake it with this netsketch-bake)");
  const std::uint64_t body = file_size - rig_file_header_bytes;
  if (payload_size != body)
    return refuse(Status::degenerate_input,
                  "at byte 16: the header says " + std::to_string(payload_size) + " payload bytes, the file has " +
                      std::to_string(body) + (payload_size > body ? " (truncated)" : " (bytes appended)"));
  return Status::ok;
}

}  // namespace detail

/// Reads a rig file's bytes into `out`: `ok`; `invalid_parameter` for another byte order or
/// format version; `degenerate_input` for anything else (not a rig file, truncated, damaged, a
/// value out of its range), with `message` saying which byte and what was expected. `out` is only written
/// when the whole file was read. Never throws (std::bad_alloc aside: a count the file declares is
/// checked against the bytes left before anything is allocated for it).
[[nodiscard]] inline Status decode_rig(const unsigned char* data, std::size_t size, BakedRig& out,
                                       std::string& message) {
  const auto refuse = [&](Status s, std::string why) {
    message = std::move(why);
    return s;
  };
  std::uint64_t checksum = 0;
  const Status header = detail::check_rig_header(data, size, size, checksum, message);
  if (header != Status::ok) return header;
  const std::size_t body = size - rig_file_header_bytes;
  const unsigned char* payload = data + rig_file_header_bytes;
  if (detail::fnv1a64(payload, body) != checksum)
    return refuse(Status::degenerate_input, "at byte 24: the payload's checksum does not match (a damaged file)");
  detail::ByteReader r(payload, body, rig_file_header_bytes);
  BakedRig rig;
  std::size_t n = 0;
  if (r.text(rig.writer, "writer", detail::rig_max_text) && r.count(n, "source count", 1024, 4)) {
    for (std::size_t i = 0; i < n; ++i)
      if (!r.text(rig.sources.emplace_back(), "source", detail::rig_max_text)) break;
  }
  std::size_t at = r.offset();
  if (r.text(rig.method, "method", detail::rig_max_text) && !detail::one_of(rig.method, {"follow", "paper"}))
    r.fail_at(at, "method: expected follow or paper, got '" + rig.method + "'");
  at = r.offset();
  if (r.text(rig.levels, "levels", detail::rig_max_text) && !detail::one_of(rig.levels, {"1", "1,2", "1,3", "1,2,3"}))
    r.fail_at(at, "levels: expected 1, 1,2, 1,3 or 1,2,3, got '" + rig.levels + "'");
  at = r.offset();
  if (r.text(rig.deformation, "deformation", detail::rig_max_text) && !detail::one_of(rig.deformation, {"offset", "tps"}))
    r.fail_at(at, "deformation: expected offset or tps, got '" + rig.deformation + "'");
  if (r.ok() && detail::read_database(r, rig.database)) {
    const std::size_t settings_at = r.offset();
    if (detail::read_settings(r, rig.settings)) {
      const std::string problem = detail::settings_problem(rig.settings);
      if (problem.empty()) (void)detail::read_sketch(r, rig.sketch);
      else r.fail_at(settings_at, problem);
    }
  }
  if (r.ok() && r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " bytes after the sketch, the payload's last part");
  if (!r.ok()) return refuse(Status::degenerate_input, r.error());
  out = std::move(rig);
  message.clear();
  return Status::ok;
}

/// Reads the rig file at `path` (decode_rig), with the path in the message.
[[nodiscard]] inline Status read_rig_file(const std::filesystem::path& path, BakedRig& out, std::string& message) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    message = "rig file " + path.string() + ": cannot open for reading";
    return Status::invalid_parameter;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  const auto refuse = [&](Status st, const std::string& why) {
    message = "rig file " + path.string() + ": " + why;
    return st;
  };
  if (size < 0) return refuse(Status::invalid_parameter, "cannot tell its size (not a regular file?)");
  // The header first: a file that is not a rig (a video given by mistake) is refused before its
  // bytes are read into memory.
  unsigned char head[rig_file_header_bytes] = {};
  const std::size_t head_bytes = static_cast<std::size_t>(std::min<std::streamoff>(size, std::streamoff(sizeof head)));
  if (!in.read(reinterpret_cast<char*>(head), std::streamsize(head_bytes))) return refuse(Status::invalid_parameter, "read failed");
  std::uint64_t checksum = 0;
  const Status header = detail::check_rig_header(head, head_bytes, std::uint64_t(size), checksum, message);
  if (header != Status::ok) return refuse(header, message);
  std::string bytes;
  if (std::uint64_t(size) > detail::rig_max_payload || std::uint64_t(size) > bytes.max_size())
    return refuse(Status::degenerate_input, "larger than 4 GiB, which no rig is");
  bytes.resize(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  if (!in.read(&bytes[0], size)) return refuse(Status::invalid_parameter, "read failed");
  const Status s = decode_rig(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), out, message);
  if (s != Status::ok) message = "rig file " + path.string() + ": " + message;
  return s;
}

/// Writes `rig` to `path`: to "<path>.partial" first, renamed over `path` only when complete, so
/// a failed write never leaves a file that looks like a rig. `ok`, or `invalid_parameter` with
/// the file named in `message`.
[[nodiscard]] inline Status write_rig_file(const std::filesystem::path& path, const BakedRig& rig,
                                           std::string& message) {
  const std::string bytes = encode_rig(rig);
  const std::filesystem::path partial = path.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) {
      message = partial.string() + ": cannot open for writing";
      return Status::invalid_parameter;
    }
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      message = partial.string() + ": write failed (a full disk?)";
      return Status::invalid_parameter;
    }
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    message = path.string() + ": cannot rename " + partial.string() + " to it: " + ec.message();
    return Status::invalid_parameter;
  }
  message.clear();
  return Status::ok;
}

/// What a rig's levels are built from: the baked database, the sketch's neutral feature points
/// and its stroke points. `rig` must outlive the call that builds the rig from them (the
/// database is read there, not kept). The expression labels (the paper's level 1) are the
/// performer's to add.
inline RigInputs<double> rig_inputs(const BakedRig& rig) {
  RigInputs<double> in;
  in.database = &rig.database;
  in.target_neutral = rig.sketch.landmarks;
  in.sketch_points = rig.sketch.stroke_points();
  return in;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
