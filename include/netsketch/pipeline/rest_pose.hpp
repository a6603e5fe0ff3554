/// @file
/// RestPose: which frame of a performance is the performer's face at rest (lips closed, brows
/// and eyes where they usually are), judged against the performer's own frames. The following
/// transfer measures every frame from that zero, so a wrong one (a frame with the mouth open)
/// shifts the whole animation.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/pipeline/face_measures.hpp>
#include <netsketch/pipeline/frame_plausibility.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The choice's knobs.
struct RestPoseSettings {
  /// The track's closed mouths: its frames whose mouth opening is at most this quantile of the
  /// sample's. The rest mouth width and brow height are their medians over those frames: in
  /// speech the pauses, in a smiling take the quiet moments, a rest face in most. The rest eye
  /// opening is the median over all frames: a closed-mouth smile narrows the eyes, and blinks
  /// are brief.
  double closed_quantile = 0.25;
  /// The rest mouth opening: this (low) quantile of the sample's, a robust "most closed".
  double rest_opening_quantile = 0.05;
  /// Only frames whose mouth opening is at most this quantile of the sample's can be chosen: a
  /// rest face has its lips closed (or at their most closed) before anything else, even where the
  /// track's closed-mouth frames narrow the eyes.
  double candidate_quantile = 0.1;
  /// How much more an open mouth counts than a width, brow or eye off its rest (each in units of
  /// its own spread over the track): a rest face's lips are closed above all.
  double opening_weight = 4;
  /// The least spread of a measure (IOD units), so a still track's tiny spreads do not turn
  /// tracker noise into large distances.
  double spread_floor = 0.005;
};

/// Built once from a sample of the track's frames (pixels) and its FramePlausibility; then
/// distance() scores any frame, 0 for a face exactly at rest, in squared spreads. Every frame is
/// measured with its head roll and scale taken out (a similarity on the stable points onto the
/// track's median shape), so a tilted head does not read as a raised brow.
template <typename Scalar_>
class RestPose {
 public:
  using Scalar = Scalar_;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  /// Offline: allocates; throws netsketch::invalid_argument when no frame of the sample is
  /// plausible and measurable, or for settings out of range.
  RestPose(const std::vector<Face>& sample, const FramePlausibility<Scalar>& plausibility,
           const RestPoseSettings& settings = {})
      : plausibility_(&plausibility), settings_(settings) {
    check(settings);
    reference_ = plausibility.median_shape().template cast<double>();
    weights_.setZero(reference_.cols());
    if (reference_.cols() == 68)
      for (int p : ibug68().stable_points) weights_(p) = 1;
    std::vector<FaceMeasures> all;
    for (const Face& f : sample)
      if (const FaceMeasures m = measure(f); m.finite()) all.push_back(m);
    if (all.empty())
      detail::raise_invalid_argument("rest pose: no plausible, measurable iBUG 68 frame in the sample",
                                     Status::degenerate_input);
    std::vector<double> opening;
    for (const FaceMeasures& m : all) opening.push_back(m.mouth_opening);
    const double closed = quantile(opening, settings.closed_quantile);
    std::vector<FaceMeasures> quiet;
    for (const FaceMeasures& m : all)
      if (m.mouth_opening <= closed) quiet.push_back(m);
    rest_.mouth_opening = quantile(opening, settings.rest_opening_quantile);
    candidate_opening_ = quantile(opening, settings.candidate_quantile);
    rest_.mouth_width = median(quiet, &FaceMeasures::mouth_width);
    rest_.brow_height = median(quiet, &FaceMeasures::brow_height);
    rest_.eye_opening = median(all, &FaceMeasures::eye_opening);
    spread_.mouth_opening = spread(all, &FaceMeasures::mouth_opening);
    spread_.mouth_width = spread(all, &FaceMeasures::mouth_width);
    spread_.brow_height = spread(all, &FaceMeasures::brow_height);
    spread_.eye_opening = spread(all, &FaceMeasures::eye_opening);
  }

  /// A frame's measures with the head's roll and scale taken out; all NaN for a frame that is not
  /// plausible or cannot be aligned. Never allocates, never throws.
  template <typename D>
  FaceMeasures measure(const Eigen::MatrixBase<D>& frame) const noexcept {
    if (frame.cols() != 68 || reference_.cols() != 68 || !plausibility_->plausible(frame)) return {};
    Eigen::Matrix<double, 2, 68> f = frame.template cast<double>();
    Similarity<double, 2> to_reference;
    if (similarity_procrustes(f, reference_, weights_, to_reference) != Status::ok) return {};
    Eigen::Matrix<double, 2, 68> aligned;
    if (to_reference.apply(f, aligned) != Status::ok) return {};
    return measure_face(aligned);
  }

  /// How far a frame is from rest (infinity above the candidates' mouth opening): opening_weight x (its opening above the rest opening)^2 plus
  /// (width, brow height and eye opening off their rest values)^2, each over its spread. Infinity
  /// for a frame measure() rejects. Never allocates, never throws.
  template <typename D>
  double distance(const Eigen::MatrixBase<D>& frame) const noexcept {
    return distance(measure(frame));
  }

  double distance(const FaceMeasures& m) const noexcept {
    if (!m.finite() || m.mouth_opening > candidate_opening_) return std::numeric_limits<double>::infinity();
    const auto z = [](double v, double rest, double spread) { return (v - rest) / spread; };
    const double open = std::max(0.0, z(m.mouth_opening, rest_.mouth_opening, spread_.mouth_opening));
    const double width = z(m.mouth_width, rest_.mouth_width, spread_.mouth_width);
    const double brow = z(m.brow_height, rest_.brow_height, spread_.brow_height);
    const double eye = z(m.eye_opening, rest_.eye_opening, spread_.eye_opening);
    return settings_.opening_weight * open * open + width * width + brow * brow + eye * eye;
  }

  /// The rest values, and each measure's spread over the sample (1.4826 MAD, at least
  /// spread_floor).
  const FaceMeasures& rest() const noexcept { return rest_; }
  const FaceMeasures& spread() const noexcept { return spread_; }

 private:
  static void check(const RestPoseSettings& s) {
    const auto in_unit = [](double q) { return q >= 0 && q <= 1; };
    if (!in_unit(s.closed_quantile) || !in_unit(s.rest_opening_quantile) ||
        !in_unit(s.candidate_quantile))
      detail::raise_invalid_argument("RestPoseSettings: quantiles must be in [0, 1], got " +
                                         std::to_string(s.closed_quantile) + ", " +
                                         std::to_string(s.rest_opening_quantile) + " and " +
                                         std::to_string(s.candidate_quantile),
                                     Status::invalid_parameter);
    if (!(s.opening_weight >= 0 && netsketch::is_finite(s.opening_weight)) ||
        !(s.spread_floor > 0 && netsketch::is_finite(s.spread_floor)))
      detail::raise_invalid_argument("RestPoseSettings: opening_weight >= 0 and spread_floor > 0, "
                                         "both finite, got " + std::to_string(s.opening_weight) +
                                         " and " + std::to_string(s.spread_floor),
                                     Status::invalid_parameter);
  }
  static double quantile(std::vector<double> v, double q) {
    const auto k = static_cast<std::size_t>(std::floor(q * double(v.size() - 1)));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  }
  static double median(const std::vector<FaceMeasures>& all, double FaceMeasures::*field) {
    std::vector<double> v;
    for (const FaceMeasures& m : all) v.push_back(m.*field);
    return quantile(std::move(v), 0.5);
  }
  double spread(const std::vector<FaceMeasures>& all, double FaceMeasures::*field) const {
    const double mid = median(all, field);
    std::vector<double> dev;
    for (const FaceMeasures& m : all) dev.push_back(std::abs(m.*field - mid));
    return std::max(settings_.spread_floor, 1.4826 * quantile(std::move(dev), 0.5));
  }

  const FramePlausibility<Scalar>* plausibility_;
  RestPoseSettings settings_;
  Eigen::Matrix<double, 2, Eigen::Dynamic> reference_;
  Eigen::VectorXd weights_;
  FaceMeasures rest_, spread_;
  double candidate_opening_ = 0;
};

/// The frame nearest rest (RestPose::distance), the first of equal ones; -1 when no frame is
/// plausible and measurable. O(frames); allocates nothing beyond what RestPose holds.
template <typename Scalar>
Eigen::Index choose_rest_frame(const std::vector<Shape<Scalar, Eigen::Dynamic, 2>>& frames_pixels,
                               const RestPose<Scalar>& rest) {
  Eigen::Index best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < frames_pixels.size(); ++f) {
    const double d = rest.distance(frames_pixels[f]);
    if (d < best_distance) best = static_cast<Eigen::Index>(f), best_distance = d;
  }
  return best;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
