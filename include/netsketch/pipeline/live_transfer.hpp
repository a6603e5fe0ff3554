/// @file
/// LiveTransfer<Transfer>: a prepared transfer as a live performance needs it. The tracker's
/// landmarks smoothed by timestamps (OneEuroFilter, settings per face region), a lost face held
/// and then eased back to the target's neutral, and a returning face blended in without a jump.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/one_euro_filter.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The live behaviour's knobs. Times are in seconds, the smoothing's speeds in the performer's
/// neutral eye distances per second.
struct LiveSettings {
  bool smoothing = true;
  /// Every landmark's filter, unless its region (a component of the layout, by name) is in
  /// region_smoothing. docs/results.md section 6 measures these: jitter on still stretches
  /// against lag on fast motion.
  OneEuroSettings smoothing_default{3.0, 8.0, 1.0};
  /// The brows and eyes move fast and little (a twitch, a blink): a higher cutoff; the contour
  /// and the nose hardly express: a lower one.
  std::vector<std::pair<std::string, OneEuroSettings>> region_smoothing{
      {"right_brow", {4.0, 10.0, 1.0}}, {"left_brow", {4.0, 10.0, 1.0}},
      {"right_eye", {4.0, 10.0, 1.0}},  {"left_eye", {4.0, 10.0, 1.0}},
      {"face_contour", {1.5, 2.0, 1.0}}, {"nose", {1.5, 2.0, 1.0}}};
  double hold_seconds = 0.25;    ///< a lost face: the last output is held this long, then ...
  double ease_seconds = 0.5;     ///< ... eased to the target's neutral over this long
  double resume_seconds = 0.2;   ///< a returning face: from the shown output to the new one
};

/// Wraps a transfer (HierarchicalTransfer<...>). Per frame, step(frame, time, out): the frame
/// smoothed, the transfer's step on it, and `out` written whatever happens: the new result
/// (blended in after a loss), or while the face is lost the held, then easing output. Unlike
/// HierarchicalTransfer::step, `out` changes on a lost frame too; the status still says what the
/// frame was. An engine whose tracker reports a loss itself calls lost(time, out).
template <typename Transfer>
class LiveTransfer {
 public:
  using Scalar = typename Transfer::Scalar;
  using Output = TransferOutput<Scalar>;

  /// Offline: the transfer's prepare(), then the filters and the neutral output. Allocates;
  /// throws netsketch::invalid_argument for a transfer's bad input, invalid smoothing settings
  /// (naming the region) or a negative or non-finite time. Nothing changes when it throws.
  void prepare(const TransferInputs<Scalar>& in, const TransferSettings& settings = {},
               const LiveSettings& live = {}) {
    check(live);
    Transfer transfer;
    transfer.prepare(in, settings);
    adopt(std::move(transfer), in.source_neutral, live);
  }

  /// Offline: one live performer on a rig built before (Transfer::prepare(rig, ...)): an engine
  /// builds the rig once and gives each performer its own LiveTransfer. Allocates; throws as
  /// above; nothing changes when it throws.
  void prepare(std::shared_ptr<const typename Transfer::Rig> rig,
               const Shape<Scalar, Eigen::Dynamic, 2>& source_neutral,
               const std::vector<Shape<Scalar, Eigen::Dynamic, 2>>& source_expressions = {},
               const LiveSettings& live = {}) {
    check(live);
    Transfer transfer;
    transfer.prepare(std::move(rig), source_neutral, source_expressions);
    adopt(std::move(transfer), source_neutral, live);
  }

  Output make_output() const { return neutral_; }

  /// Per frame, at `time` seconds (increasing). Returns the transfer's status (or the filter's:
  /// invalid_parameter for a time that does not advance); `out` is written in every case but
  /// not_initialized and size_mismatch. Never allocates, never throws.
  template <typename DF>
  [[nodiscard]] Status step(const Eigen::MatrixBase<DF>& frame_pixels, double time,
                            Output& out) noexcept {
    if (!prepared()) return Status::not_initialized;
    if (!same_sizes(out)) return Status::size_mismatch;
    if (!(time > last_time_) || !netsketch::is_finite(time)) return Status::invalid_parameter;
    Status s = Status::ok;
    if (live_.smoothing) {
      s = filter_.filter(frame_pixels, time, smoothed_);
      if (s == Status::ok) s = transfer_.step(smoothed_, raw_);
    } else {
      s = transfer_.step(frame_pixels, raw_);
    }
    if (s != Status::ok) {
      mark_lost(time);
      out = shown_;
      return s;
    }
    last_time_ = time;
    if (state_ == State::lost) state_ = State::resuming, resume_since_ = time, held_ = shown_;
    if (state_ == State::resuming) {
      const double w = ramp((time - resume_since_) / live_.resume_seconds);
      blend(held_, raw_, w, shown_);
      if (w >= 1) state_ = State::tracking;
    } else {
      shown_ = raw_;
    }
    out = shown_;
    return Status::ok;
  }

  /// The face is lost at `time` (the tracker said so): the held, then easing output. Returns
  /// not_initialized, size_mismatch, invalid_parameter (time not advancing) or ok. Never
  /// allocates, never throws.
  [[nodiscard]] Status lost(double time, Output& out) noexcept {
    if (!prepared()) return Status::not_initialized;
    if (!same_sizes(out)) return Status::size_mismatch;
    if (!(time > last_time_) || !netsketch::is_finite(time)) return Status::invalid_parameter;
    mark_lost(time);
    out = shown_;
    return Status::ok;
  }

  /// Live calibration (HierarchicalTransfer::recalibrate): the performer's rest pose replaced,
  /// e.g. a frame the performer marked, or RestPose's choice among the first seconds' frames.
  /// The output does not jump to the new zero: the next frames blend from what is shown over
  /// resume_seconds. Returns the transfer's status; nothing changes on error. Never allocates,
  /// never throws.
  template <typename DF>
  [[nodiscard]] Status recalibrate(const Eigen::MatrixBase<DF>& rest_pixels) noexcept {
    if (!prepared()) return Status::not_initialized;
    const Status s = transfer_.recalibrate(rest_pixels);
    if (s != Status::ok) return s;
    if (state_ != State::lost) state_ = State::resuming, resume_since_ = last_time_, held_ = shown_;
    return Status::ok;
  }

  const Transfer& transfer() const noexcept { return transfer_; }
  bool tracking() const noexcept { return state_ != State::lost; }

 private:
  enum class State { tracking, lost, resuming };

  // The filters and the neutral output for a prepared transfer, all built before anything is
  // replaced.
  void adopt(Transfer&& transfer, const Shape<Scalar, Eigen::Dynamic, 2>& source_neutral,
             const LiveSettings& live) {
    const Layout& layout = transfer.context().layout;
    const auto iod = static_cast<double>(
        (source_neutral.col(layout.eye_corners[1]) - source_neutral.col(layout.eye_corners[0])).norm());
    OneEuroFilter<Scalar> filter;
    filter.resize(layout.point_count, iod);
    for (Eigen::Index j = 0; j < layout.point_count; ++j) filter.set(j, live.smoothing_default);
    for (const auto& region : live.region_smoothing) {
      const std::string& name = region.first;  // a named variable: lambdas cannot capture bindings
      const auto c = std::find_if(layout.components.begin(), layout.components.end(),
                                  [&](const Component& comp) { return comp.name == name; });
      if (c == layout.components.end())
        detail::raise_invalid_argument("region_smoothing: the layout '" + layout.name +
                                           "' has no component '" + name + "'",
                                       Status::invalid_parameter);
      for (int p : c->points) filter.set(p, region.second);
    }
    // The target's neutral as the transfer uses it (a crossed closing pair closed), in pixels;
    // the sketch's points from the rig's canonical ones (the input's to rounding: a rig keeps
    // no pixels of its own).
    Output neutral = transfer.make_output();
    const TransferContext<Scalar>& ctx = transfer.context();
    const Similarity<Scalar, 2> to_pixels = ctx.target_canonical.inverse();
    (void)to_pixels.apply(ctx.target_neutral, neutral.landmarks);
    if (neutral.sketch_points.cols() > 0) (void)to_pixels.apply(ctx.sketch_canonical, neutral.sketch_points);
    neutral.weights.setZero();
    if (neutral.weights.size() > 0) neutral.weights(0) = Scalar(1);  // StructureLevel: "neutral"

    // Every copy that allocates is made before anything is replaced; the moves below do not
    // throw.
    LiveSettings settings = live;
    Shape<Scalar, Eigen::Dynamic, 2> smoothed = Shape<Scalar, Eigen::Dynamic, 2>::Zero(2, layout.point_count);
    Output raw = neutral, held = neutral, shown = neutral;
    transfer_ = std::move(transfer);
    live_ = std::move(settings);
    filter_ = std::move(filter);
    smoothed_ = std::move(smoothed);
    raw_ = std::move(raw);
    held_ = std::move(held);
    shown_ = std::move(shown);
    neutral_ = std::move(neutral);
    state_ = State::lost;     // nothing tracked yet: the neutral face is shown ...
    lost_since_ = -INFINITY;  // ... as if lost long ago
    last_time_ = -INFINITY;   // a prepared-again transfer starts a new clock
  }

  static void check(const LiveSettings& live) {
    const auto bad = [](const std::string& what) {
      detail::raise_invalid_argument("LiveSettings: " + what, Status::invalid_parameter);
    };
    if (!valid(live.smoothing_default))
      bad("smoothing_default: expected min_cutoff, d_cutoff > 0 and beta >= 0, all finite");
    for (const auto& [name, s] : live.region_smoothing)
      if (!valid(s))
        bad("region_smoothing '" + name + "': expected min_cutoff, d_cutoff > 0 and beta >= 0, all finite");
    for (double t : {live.hold_seconds, live.ease_seconds, live.resume_seconds})
      if (!(t >= 0 && netsketch::is_finite(t)))
        bad("hold_seconds, ease_seconds and resume_seconds: expected finite values >= 0, got " +
            std::to_string(t));
  }

  bool prepared() const noexcept { return neutral_.landmarks.cols() > 0; }
  bool same_sizes(const Output& out) const noexcept {
    return out.landmarks.cols() == neutral_.landmarks.cols() && out.landmarks.rows() == 2 &&
           out.sketch_points.cols() == neutral_.sketch_points.cols() &&
           out.weights.size() == neutral_.weights.size();
  }

  // 0 below 0, 1 above 1, smooth (zero slope at both ends) between; 1 for a zero duration
  // (x = +-inf or NaN from 0/0 counts as done).
  static double ramp(double x) noexcept {
    if (!(x < 1)) return 1;
    if (x <= 0) return 0;
    return x * x * (3 - 2 * x);
  }

  static void blend(const Output& from, const Output& to, double w, Output& into) noexcept {
    const auto a = static_cast<Scalar>(w);
    into.landmarks = from.landmarks + a * (to.landmarks - from.landmarks);
    into.sketch_points = from.sketch_points + a * (to.sketch_points - from.sketch_points);
    into.weights = from.weights + a * (to.weights - from.weights);
  }

  void mark_lost(double time) noexcept {
    if (state_ != State::lost) state_ = State::lost, lost_since_ = time, held_ = shown_;
    filter_.reset();
    last_time_ = std::max(last_time_, time);
    const double since = time - lost_since_;
    blend(held_, neutral_, ramp((since - live_.hold_seconds) / live_.ease_seconds), shown_);
  }

  Transfer transfer_;
  LiveSettings live_;
  OneEuroFilter<Scalar> filter_;
  Shape<Scalar, Eigen::Dynamic, 2> smoothed_;
  Output raw_, shown_, held_, neutral_;
  State state_ = State::lost;
  double lost_since_ = 0, resume_since_ = 0, last_time_ = -INFINITY;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
