/// @file
/// What netsketch-animate reports about its result: does the target follow the source, and does
/// it still look like itself?
#pragma once

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/deformation/warp_folds.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/pipeline/face_measures.hpp>
#include <netsketch/pipeline/identity_distance.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace animate {

using Face = netsketch::Shape<double>;

/// Pearson's correlation of two series, accumulated one pair at a time (Welford's updates: no
/// series is kept, and no large sums cancel). Undefined when either series does not move: a
/// standard deviation at or below `still` (the series' own units) is taken for no movement. A
/// static track's mouth still "moves" by rounding noise (about 1e-15 of the eye distance, grown
/// at most a thousandfold through the transfer), and the correlation of that noise is any number
/// in [-1, 1]: with mouth openings in eye distances, the default 1e-9 sits far above that noise
/// and far below any real movement (a tracker's 0.01 px on a 100 px eye distance is 1e-4).
class Correlation {
 public:
  explicit Correlation(double still = 1e-9) : still_(still) {}

  void add(double a, double b) {
    ++n_;
    const double da = a - mean_a_, db = b - mean_b_;
    mean_a_ += da / double(n_);
    mean_b_ += db / double(n_);
    saa_ += da * (a - mean_a_);
    sbb_ += db * (b - mean_b_);
    sab_ += da * (b - mean_b_);
  }

  /// The correlation, or nothing when it is undefined (fewer than two pairs, or a still series).
  std::optional<double> value() const {
    if (n_ < 2) return std::nullopt;
    const double n = double(n_);
    if (std::sqrt(saa_ / n) <= still_ || std::sqrt(sbb_ / n) <= still_) return std::nullopt;
    return std::clamp(sab_ / std::sqrt(saa_ * sbb_), -1.0, 1.0);
  }

  /// The amplitude: the second series' standard deviation over the first's, or nothing when the
  /// first does not move (fewer than two pairs, or its deviation at or below `still`).
  std::optional<double> amplitude() const {
    if (n_ < 2 || std::sqrt(saa_ / double(n_)) <= still_) return std::nullopt;
    return std::sqrt(sbb_ / saa_);
  }

 private:
  double still_;
  long n_ = 0;
  double mean_a_ = 0, mean_b_ = 0, saa_ = 0, sbb_ = 0, sab_ = 0;
};

/// The points an expression hardly moves (netsketch::identity_points: iBUG 68's contour, nose and
/// eye corners).
inline const std::vector<int>& rigid_points() {
  static const std::vector<int> rigid = netsketch::identity_points();
  return rigid;
}

/// The similarity fitted (least squares) on the rigid points of `face` onto `reference`'s.
inline netsketch::Similarity<double, 2> rigid_fit(const Face& face, const Face& reference) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(face.cols());
  for (int p : rigid_points()) w(p) = 1;
  return netsketch::similarity_procrustes(face, reference, w);
}

/// The identity distance (netsketch::identity_distance on the rigid points).
inline double identity_distance(const Face& face, const Face& reference) {
  return netsketch::identity_distance(face, reference, rigid_points());
}

/// Blanz's displacement transfer as the measures define it: the frame rigid_fit onto the track's
/// first frame, its displacement from that frame scaled by the ratio of the eye distances
/// (|p36 - p45|) onto the target's neutral face.
inline Face blanz_transfer(const Face& frame, const Face& first, const Face& target_neutral) {
  Face aligned(2, frame.cols());
  (void)rigid_fit(frame, first).apply(frame, aligned);
  const double ratio = (target_neutral.col(45) - target_neutral.col(36)).norm() /
                       (first.col(45) - first.col(36)).norm();
  return target_neutral + ratio * (aligned - first);
}

/// The performer's and the target's mouth opening and brow raise over the frames, each as its
/// change from its own neutral face (eye distances; a raise is the brow height's decrease, since
/// y grows downwards), for measures.svg. Memory is bounded whatever the track's length: at most
/// `capacity` samples; when full, every other one is dropped and only every 2nd (then 4th, ...)
/// later frame is kept.
class Timeline {
 public:
  static constexpr std::size_t capacity = 2048;
  struct Sample {
    double frame, source_opening, target_opening, source_raise, target_raise;
  };

  Timeline(const netsketch::FaceMeasures& source_rest, const netsketch::FaceMeasures& target_rest)
      : source_rest_(source_rest), target_rest_(target_rest) {}

  void add(double frame, const netsketch::FaceMeasures& source, const netsketch::FaceMeasures& target) {
    if (seen_++ % stride_ != 0) return;
    samples_.push_back({frame, source.mouth_opening - source_rest_.mouth_opening,
                        target.mouth_opening - target_rest_.mouth_opening,
                        source_rest_.brow_height - source.brow_height,
                        target_rest_.brow_height - target.brow_height});
    if (samples_.size() < capacity) return;
    for (std::size_t i = 0; 2 * i < samples_.size(); ++i) samples_[i] = samples_[2 * i];
    samples_.resize(capacity / 2);
    stride_ *= 2;
  }

  const std::vector<Sample>& samples() const { return samples_; }
  /// Every how many frames a sample is kept now (1 until `capacity` frames were seen).
  long stride() const { return stride_; }

 private:
  netsketch::FaceMeasures source_rest_, target_rest_;
  std::vector<Sample> samples_;
  long seen_ = 0, stride_ = 1;
};

/// How the smoothing trades jitter for lag, from each frame's smoothed and unsmoothed output
/// (the target's landmarks), as the frames pass (no series is kept):
/// - jitter: the mean squared second difference of the smoothed output over the unsmoothed's, on
///   still stretches (frames where the unsmoothed output moved less than `still` eye distances,
///   RMS over the landmarks, since the frame before): there a second difference is noise;
/// - lag: the shift k in [0, max_lag] frames that best correlates the smoothed mouth opening with
///   the unsmoothed one k frames earlier (the mouth moves fastest and most).
class SmoothingCheck {
 public:
  static constexpr int max_lag = 6;

  SmoothingCheck(double eye_distance, double still = 0.01) : iod_(eye_distance), still_(still) {}

  void add(const Face& smoothed, const Face& plain) {
    if (seen_ >= 2) {
      const double speed = std::sqrt((plain - plain1_).squaredNorm() / double(plain.cols())) / iod_;
      if (speed < still_) {
        smoothed_energy_ += (smoothed - 2 * smoothed1_ + smoothed2_).squaredNorm();
        plain_energy_ += (plain - 2 * plain1_ + plain2_).squaredNorm();
      }
    }
    if (seen_ >= 1) smoothed2_ = smoothed1_, plain2_ = plain1_;
    smoothed1_ = smoothed, plain1_ = plain;
    const double open = netsketch::measure_face(smoothed).mouth_opening;
    opening_[seen_ % (max_lag + 1)] = netsketch::measure_face(plain).mouth_opening;
    for (int k = 0; k <= max_lag && k <= seen_; ++k)
      shifted_[k].add(opening_[(seen_ - k) % (max_lag + 1)], open);
    ++seen_;
  }

  /// Nothing when no still stretch had unsmoothed jitter.
  std::optional<double> jitter_ratio() const {
    if (!(plain_energy_ > 0)) return std::nullopt;
    return smoothed_energy_ / plain_energy_;
  }

  /// The best shift (0 when the mouth does not move).
  long lag() const {
    long best = 0;
    double best_r = -2;
    for (int k = 0; k <= max_lag; ++k)
      if (const auto r = shifted_[k].value(); r && *r > best_r) best_r = *r, best = k;
    return best;
  }

 private:
  double iod_, still_;
  long seen_ = 0;
  Face smoothed1_, smoothed2_, plain1_, plain2_;
  double smoothed_energy_ = 0, plain_energy_ = 0;
  double opening_[max_lag + 1] = {};
  Correlation shifted_[max_lag + 1];
};

/// Does level 3's warp fold the sketch? The warp's Jacobian determinant at every stroke point, by
/// central differences through a spline built like RenderLevel's (the target's neutral feature
/// points, TransferSettings::sketch_smoothing, canonical units): a determinant <= 0 means
/// the strokes around that point are turned inside out. Also how far the warp carries the feature
/// points from where they should be (the lag regularisation costs), relative to the eye distance.
class WarpCheck {
 public:
  using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

  explicit WarpCheck(const netsketch::TransferContext<double>& ctx)
      : spline_(ctx.target_neutral, ctx.settings.sketch_smoothing),
        strokes_(spline_.make_evaluator(netsketch::fold_stencil(ctx.sketch_canonical, step))),
        landmarks_(spline_.make_evaluator(ctx.target_neutral)),
        moved_(2, 4 * ctx.sketch_canonical.cols()),
        warped_landmarks_(2, ctx.target_neutral.cols()),
        eye_distance_((ctx.target_neutral.col(ctx.layout.eye_corners[1]) -
                       ctx.target_neutral.col(ctx.layout.eye_corners[0]))
                          .norm()) {}

  /// The stroke points where the warp to `face` (canonical) folds.
  long folded_points(const Face& face) {
    Eigen::Index folded = moved_.cols() / 4;  // every point, when the warp fails
    if (strokes_.apply(face, moved_) == netsketch::Status::ok)
      (void)netsketch::count_folds(moved_, folded);  // ok: the stencil's size
    return static_cast<long>(folded);
  }

  /// RMS distance between the warped neutral feature points and `face`, over the eye distance.
  double lag(const Face& face) {
    if (landmarks_.apply(face, warped_landmarks_) != netsketch::Status::ok) return INFINITY;
    return std::sqrt((warped_landmarks_ - face).squaredNorm() / double(face.cols())) / eye_distance_;
  }

 private:
  static constexpr double step = 0.25;  // canonical units (the 300 x 300 frame): well under a stroke's detail

  netsketch::ThinPlateSpline<double> spline_;
  netsketch::ThinPlateSpline<double>::Evaluator strokes_, landmarks_;
  Points moved_, warped_landmarks_;
  double eye_distance_;
};

}  // namespace animate
