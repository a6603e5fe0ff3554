/// @file
/// FramePlausibility: whether a tracked frame can be a real face of its performance, judged
/// against a few statistics of the track (medians of a sample of its frames). Automatic choices
/// of exemplar frames (expression_frames.hpp) take only plausible frames.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// What FramePlausibility::judge says of a frame, first failed check first.
enum class FrameVerdict {
  plausible = 0,
  lost,             ///< not the layout's landmark count, or a non-finite point
  degenerate_eyes,  ///< outer eye corners (nearly) coincide: a collapsed fit
  mirrored,         ///< the eye corners and the nose turn the other way than in most of the track
  far_pose,         ///< the face is far from where the track's faces are, or of another size
  far_shape,        ///< with the head pose taken out, far from the track's median shape
};

/// A short, stable name ("degenerate_eyes"). Never allocates.
constexpr const char* to_string(FrameVerdict v) noexcept {
  switch (v) {
    case FrameVerdict::plausible: return "plausible";
    case FrameVerdict::lost: return "lost";
    case FrameVerdict::degenerate_eyes: return "degenerate_eyes";
    case FrameVerdict::mirrored: return "mirrored";
    case FrameVerdict::far_pose: return "far_pose";
    case FrameVerdict::far_shape: return "far_shape";
  }
  return "unknown";
}

/// The thresholds. Every "far" measure m is judged against the sample's median and median
/// absolute deviation (MAD): a frame is far when |m - median| > max(outlier_mads * MAD, floor).
/// The MAD term follows a performance that moves or changes a lot; the floor keeps the ordinary
/// frames of a still one (MAD near 0, a few pixels of tracker noise) in. The floors are far above
/// what a tracker's real frames show and far below what a lost fit gives (docs/design.md,
/// "Plausible frames").
struct PlausibilitySettings {
  /// Degenerate eyes: outer eye corner distance below this fraction of the track's median. Half
  /// is a head turned about 60 degrees away, already a poor exemplar; a collapsed fit is near 0.
  double min_eye_distance = 0.5;
  double outlier_mads = 10;
  /// Shape: RMS distance over the points to the median shape after a similarity fit, in eye
  /// distances. An expression moves the points by a small fraction of that.
  double shape_floor = 0.25;
  /// Pose: distance of the points' centroid from the track's median centroid, in the track's
  /// median eye distances (outer corner to outer corner, about two thirds of a face's width).
  double shift_floor = 4;
  /// Pose: |log| of the face's size (RMS radius about the centroid) over the track's median:
  /// log 2, a face half or twice as large.
  double log_size_floor = 0.6931471805599453;
};

/// Per-track statistics and the per-frame check. Build it once from a sample of the track's
/// frames (all of them, or a bounded subset for a streamed track: every m-th frame, or the first
/// few hundred), then judge() any frame. Building is O(sample) (medians by nth_element); judge()
/// is O(points), allocates nothing and never throws.
template <typename Scalar_>
class FramePlausibility {
 public:
  using Scalar = Scalar_;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  /// Offline, from a sample of the track's frames in pixels. Uses the layout's outer eye corners
  /// and the centroid of its component "nose". Throws netsketch::invalid_argument when the
  /// layout is invalid or has no "nose" component, or when no frame of the sample has the
  /// layout's count of finite points with distinct eye corners. Allocates.
  FramePlausibility(const std::vector<Face>& sample, const Layout& layout = ibug68(),
                    const PlausibilitySettings& settings = {})
      : layout_(layout), settings_(settings) {
    check_layout(layout_);
    check_settings(settings_);
    const Component* nose = find_component(layout_, "nose");
    if (!nose)
      detail::raise_invalid_argument("frame plausibility: layout '" + layout_.name +
                                         "' has no component 'nose' (the mirror check needs it)",
                                     Status::invalid_parameter);
    nose_ = nose->points;
    std::vector<const Face*> usable;
    for (const Face& f : sample)
      if (usable_for_statistics(f, layout_)) usable.push_back(&f);
    if (usable.empty())
      detail::raise_invalid_argument(
          "frame plausibility: no frame of the " + std::to_string(sample.size()) + " given has " +
              std::to_string(layout_.point_count) + " finite points with distinct eye corners",
          Status::degenerate_input);
    learn_eyes(usable);
    learn_pose(usable);
    learn_shape(usable);
  }

  /// Whether a frame can take part in the statistics: the layout's count of finite points, with
  /// distinct outer eye corners. The constructor needs one such frame in its sample. Never
  /// allocates, never throws.
  template <typename D>
  static bool usable_for_statistics(const Eigen::MatrixBase<D>& f, const Layout& layout) noexcept {
    return f.rows() == 2 && f.cols() == layout.point_count && all_finite(f) &&
           (f.col(layout.eye_corners[1]) - f.col(layout.eye_corners[0])).norm() > 0;
  }

  /// Per frame: the first check the frame fails, or plausible. Never allocates, never throws.
  template <typename D>
  FrameVerdict judge(const Eigen::MatrixBase<D>& frame) const noexcept {
    if (!readable(frame)) return FrameVerdict::lost;
    if (!(eye_distance(frame) >= settings_.min_eye_distance * median_eye_distance_))
      return FrameVerdict::degenerate_eyes;
    if (orientation(frame) != orientation_) return FrameVerdict::mirrored;
    if (shift_.far(shift(frame)) || log_size_.far(log_size(frame))) return FrameVerdict::far_pose;
    const double d = shape_distance(frame);
    if (!netsketch::is_finite(d) || shape_.far(d)) return FrameVerdict::far_shape;
    return FrameVerdict::plausible;
  }
  template <typename D>
  bool plausible(const Eigen::MatrixBase<D>& frame) const noexcept {
    return judge(frame) == FrameVerdict::plausible;
  }

  double median_eye_distance() const noexcept { return median_eye_distance_; }
  /// +1 or -1: the sign most of the sample's eye-corner/nose triangles have.
  int orientation() const noexcept { return orientation_; }
  /// The coordinate-wise median of the sample in the canonical eye-corner frame.
  const Face& median_shape() const noexcept { return median_shape_; }

 private:
  /// A measure's median and the deviation beyond which it is far.
  struct Spread {
    double median = 0, allowed = 0;
    bool far(double v) const noexcept { return !(std::abs(v - median) <= allowed); }
  };

  static double median_of(std::vector<double> v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  }
  Spread spread_of(const std::vector<double>& values, double floor) const {
    Spread s;
    s.median = median_of(values);
    std::vector<double> deviation;
    deviation.reserve(values.size());
    for (double v : values) deviation.push_back(std::abs(v - s.median));
    s.allowed = std::max(settings_.outlier_mads * median_of(deviation), floor);
    return s;
  }

  template <typename D>
  bool readable(const Eigen::MatrixBase<D>& f) const noexcept {
    return f.rows() == 2 && f.cols() == layout_.point_count && all_finite(f);
  }
  template <typename D>
  double eye_distance(const Eigen::MatrixBase<D>& f) const noexcept {
    return static_cast<double>((f.col(layout_.eye_corners[1]) - f.col(layout_.eye_corners[0])).norm());
  }
  /// The sign of the triangle right eye corner -> left eye corner -> nose centroid.
  template <typename D>
  int orientation(const Eigen::MatrixBase<D>& f) const noexcept {
    Eigen::Matrix<double, 2, 1> nose = Eigen::Matrix<double, 2, 1>::Zero();
    for (int p : nose_) nose += f.col(p).template cast<double>();
    nose /= static_cast<double>(nose_.size());
    const Eigen::Matrix<double, 2, 1> right = f.col(layout_.eye_corners[0]).template cast<double>();
    const Eigen::Matrix<double, 2, 1> across = f.col(layout_.eye_corners[1]).template cast<double>() - right;
    const Eigen::Matrix<double, 2, 1> down = nose - right;
    return across(0) * down(1) - across(1) * down(0) >= 0 ? 1 : -1;
  }
  template <typename D>
  static Eigen::Matrix<double, 2, 1> centroid(const Eigen::MatrixBase<D>& f) noexcept {
    return f.template cast<double>().rowwise().mean();
  }
  template <typename D>
  static double rms_radius(const Eigen::MatrixBase<D>& f) noexcept {
    const Eigen::Matrix<double, 2, 1> c = centroid(f);
    double sum = 0;
    for (Eigen::Index j = 0; j < f.cols(); ++j) sum += (f.col(j).template cast<double>() - c).squaredNorm();
    return std::sqrt(sum / static_cast<double>(f.cols()));
  }
  template <typename D>
  double shift(const Eigen::MatrixBase<D>& f) const noexcept {
    return (centroid(f) - median_centroid_).norm() / median_eye_distance_;
  }
  template <typename D>
  double log_size(const Eigen::MatrixBase<D>& f) const noexcept {
    return std::log(rms_radius(f) / median_radius_);
  }
  /// RMS over the points of the frame fitted onto the median shape, in the median's eye
  /// distances; infinite when no fit exists (all points coincide).
  template <typename D>
  double shape_distance(const Eigen::MatrixBase<D>& f) const noexcept {
    Similarity<Scalar, 2> fit;
    if (similarity_procrustes(f.template cast<Scalar>(), median_shape_, fit) != Status::ok)
      return HUGE_VAL;
    double sum = 0;
    for (Eigen::Index j = 0; j < f.cols(); ++j) {
      const Eigen::Matrix<Scalar, 2, 1> p = f.col(j).template cast<Scalar>();
      sum += static_cast<double>(
          (fit.scale() * (fit.rotation() * p) + fit.translation() - median_shape_.col(j)).squaredNorm());
    }
    return std::sqrt(sum / static_cast<double>(f.cols())) / median_shape_eyes_;
  }

  void learn_eyes(const std::vector<const Face*>& usable) {
    std::vector<double> eyes;
    int positive = 0;
    for (const Face* f : usable) eyes.push_back(eye_distance(*f)), positive += orientation(*f) > 0;
    median_eye_distance_ = median_of(eyes);
    orientation_ = 2 * positive >= static_cast<int>(usable.size()) ? 1 : -1;
  }
  void learn_pose(const std::vector<const Face*>& usable) {
    std::vector<double> x, y, radius;
    for (const Face* f : usable) {
      const Eigen::Matrix<double, 2, 1> c = centroid(*f);
      x.push_back(c(0)), y.push_back(c(1)), radius.push_back(rms_radius(*f));
    }
    median_centroid_ = {median_of(x), median_of(y)};
    median_radius_ = median_of(radius);
    std::vector<double> shifts, sizes;
    for (const Face* f : usable) shifts.push_back(shift(*f)), sizes.push_back(log_size(*f));
    shift_ = spread_of(shifts, settings_.shift_floor);
    log_size_ = spread_of(sizes, settings_.log_size_floor);
  }
  /// The median shape of the frames that pass the eye and mirror checks (of all usable frames in
  /// the odd sample where none does), each in the canonical eye-corner frame so the medians
  /// compare like points; then the spread of the distances to it.
  void learn_shape(const std::vector<const Face*>& usable) {
    std::vector<Face> canonical;
    for (const bool strict : {true, false}) {
      for (const Face* f : usable) {
        if (strict && (eye_distance(*f) < settings_.min_eye_distance * median_eye_distance_ ||
                       orientation(*f) != orientation_))
          continue;
        Similarity<Scalar, 2> to_canonical;
        if (canonical_transform(*f, layout_, to_canonical) != Status::ok) continue;
        Face c(2, f->cols());
        if (to_canonical.apply(*f, c) == Status::ok) canonical.push_back(std::move(c));
      }
      if (!canonical.empty()) break;
    }
    if (canonical.empty())  // usable frames have distinct corners: only an overflow gets here
      detail::raise_invalid_argument("frame plausibility: no frame of the sample can be put in the "
                                     "canonical frame",
                                     Status::degenerate_input);
    median_shape_.resize(2, layout_.point_count);
    std::vector<double> coordinate(canonical.size());
    for (Eigen::Index j = 0; j < median_shape_.cols(); ++j)
      for (Eigen::Index r = 0; r < 2; ++r) {
        for (std::size_t i = 0; i < canonical.size(); ++i) coordinate[i] = static_cast<double>(canonical[i](r, j));
        median_shape_(r, j) = static_cast<Scalar>(median_of(coordinate));
      }
    median_shape_eyes_ = eye_distance(median_shape_);
    std::vector<double> distances;
    for (const Face* f : usable) {
      const double d = shape_distance(*f);
      if (netsketch::is_finite(d)) distances.push_back(d);
    }
    shape_ = spread_of(distances, settings_.shape_floor);
  }

  static void check_settings(const PlausibilitySettings& s) {
    const auto positive = [](const char* name, double v, bool below_one) {
      if (!(v > 0 && netsketch::is_finite(v) && (!below_one || v < 1)))
        detail::raise_invalid_argument(std::string("frame plausibility: ") + name + ": expected a " +
                                           (below_one ? "value in (0, 1)" : "finite value > 0") +
                                           ", got " + std::to_string(v),
                                       Status::invalid_parameter);
    };
    positive("min_eye_distance", s.min_eye_distance, true);
    positive("outlier_mads", s.outlier_mads, false);
    positive("shape_floor", s.shape_floor, false);
    positive("shift_floor", s.shift_floor, false);
    positive("log_size_floor", s.log_size_floor, false);
  }

  Layout layout_;
  PlausibilitySettings settings_;
  std::vector<int> nose_;
  double median_eye_distance_ = 0;
  int orientation_ = 1;
  Eigen::Matrix<double, 2, 1> median_centroid_ = Eigen::Matrix<double, 2, 1>::Zero();
  double median_radius_ = 0;
  Spread shift_, log_size_, shape_;
  Face median_shape_;
  double median_shape_eyes_ = 1;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
