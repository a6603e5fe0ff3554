/// @file
/// What netsketch-animate reports about its result: does the target follow the source, and does
/// it still look like itself?
#pragma once

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace animate {

using Face = netsketch::Shape<double>;

/// Mouth opening (inner lips 62-66 distance) relative to the outer eye-corner distance (36-45):
/// scale free, so source and target faces of different sizes compare.
inline double mouth_opening(const Face& f) {
  return (f.col(66) - f.col(62)).norm() / (f.col(45) - f.col(36)).norm();
}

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

 private:
  double still_;
  long n_ = 0;
  double mean_a_ = 0, mean_b_ = 0, saa_ = 0, sbb_ = 0, sab_ = 0;
};

/// RMS distance, after a similarity fitted on the stable points, between a face and a reference
/// face on the points that move least with expression, relative to the reference's eye distance:
/// how far the animated target's identity drifted from its own neutral face.
inline double stable_distance(const Face& face, const Face& reference) {
  const std::vector<int> stable = netsketch::ibug68_stable_points();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(face.cols());
  for (int p : stable) w(p) = 1;
  const auto t = netsketch::similarity_procrustes(face, reference, w);
  Face aligned(2, face.cols());
  (void)t.apply(face, aligned);
  double sum = 0;
  for (int p : stable) sum += (aligned.col(p) - reference.col(p)).squaredNorm();
  return std::sqrt(sum / static_cast<double>(stable.size())) /
         (reference.col(45) - reference.col(36)).norm();
}

/// Does level 3's warp fold the sketch? The warp's Jacobian determinant at every stroke point, by
/// central differences through a spline built like RenderLevel's (the target's neutral feature
/// points, TransferSettings::sketch_regularization, canonical units): a determinant <= 0 means
/// the strokes around that point are turned inside out. Also how far the warp carries the feature
/// points from where they should be (the lag regularisation costs), relative to the eye distance.
class WarpCheck {
 public:
  using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

  explicit WarpCheck(const netsketch::TransferContext<double>& ctx)
      : spline_(ctx.target_neutral, ctx.settings.sketch_regularization),
        strokes_(spline_.make_evaluator(stencil(ctx.sketch_canonical))),
        landmarks_(spline_.make_evaluator(ctx.target_neutral)),
        moved_(2, 4 * ctx.sketch_canonical.cols()),
        warped_landmarks_(2, ctx.target_neutral.cols()),
        eye_distance_((ctx.target_neutral.col(45) - ctx.target_neutral.col(36)).norm()) {}

  /// The stroke points where the warp to `face` (canonical) folds.
  long folded_points(const Face& face) {
    if (strokes_.apply(face, moved_) != netsketch::Status::ok) return static_cast<long>(moved_.cols() / 4);
    long folded = 0;
    for (Eigen::Index j = 0; j < moved_.cols() / 4; ++j) {
      const Eigen::Vector2d dx = moved_.col(4 * j) - moved_.col(4 * j + 1);
      const Eigen::Vector2d dy = moved_.col(4 * j + 2) - moved_.col(4 * j + 3);
      if (dx(0) * dy(1) - dx(1) * dy(0) <= 0) ++folded;
    }
    return folded;
  }

  /// RMS distance between the warped neutral feature points and `face`, over the eye distance.
  double lag(const Face& face) {
    if (landmarks_.apply(face, warped_landmarks_) != netsketch::Status::ok) return INFINITY;
    return std::sqrt((warped_landmarks_ - face).squaredNorm() / double(face.cols())) / eye_distance_;
  }

 private:
  static constexpr double step = 0.25;  // canonical units (the 300 x 300 frame): well under a stroke's detail
  static Points stencil(const Points& p) {
    Points out(2, 4 * p.cols());
    for (Eigen::Index j = 0; j < p.cols(); ++j) {
      out.col(4 * j) = p.col(j) + Eigen::Vector2d(step, 0);
      out.col(4 * j + 1) = p.col(j) - Eigen::Vector2d(step, 0);
      out.col(4 * j + 2) = p.col(j) + Eigen::Vector2d(0, step);
      out.col(4 * j + 3) = p.col(j) - Eigen::Vector2d(0, step);
    }
    return out;
  }

  netsketch::ThinPlateSpline<double> spline_;
  netsketch::ThinPlateSpline<double>::Evaluator strokes_, landmarks_;
  Points moved_, warped_landmarks_;
  double eye_distance_;
};

}  // namespace animate
