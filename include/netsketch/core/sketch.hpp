/// @file
/// The target sketch of level 3: strokes (polylines and cubic Bezier curves) drawn over a face,
/// with the face's neutral feature points in the same frame.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/detail/report.hpp>
#include <netsketch/detail/number_text.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>
#include <string>
#include <type_traits>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// How a stroke's points are read.
enum class StrokeKind {
  polyline,      ///< the points are the vertices
  cubic_bezier,  ///< P0 C C P1 C C P2 ...: 3m + 1 points for m >= 1 curve segments
};

/// One line of a sketch. Level 3 warps the points and keeps everything else, so a warped cubic
/// Bezier is the Bezier of the warped control points (exact for affine warps, the usual
/// approximation otherwise).
template <typename Scalar = double>
struct Stroke {
  StrokeKind kind = StrokeKind::polyline;
  /// polyline: the vertices; cubic_bezier: P0 C C P1 C C P2 ... (3m + 1 points).
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> points;
  /// A straight segment from the last point back to the first (SVG's Z, a <polygon>). A
  /// one-point stroke is a dot and never closed.
  bool closed = false;
  double width = 1.0;  ///< stroke width in the sketch's units (finite, > 0)
  int layer = 0;       ///< drawing order: lower first; equal layers keep their order
  std::string color = "#222222";
  std::string name;  ///< the element id, "line 12" of a template...: for messages
};

/// One stroke's place in the point buffer of Sketch::stroke_points() (and so of level 3's
/// TransferOutput::sketch_points, which keeps its order), with what a renderer needs to draw it
/// from that buffer alone: points [first, first + count) are the stroke's, read as `kind`.
struct StrokeRange {
  Eigen::Index first = 0;  ///< the stroke's first point: a column of the buffer
  Eigen::Index count = 0;  ///< its number of points
  StrokeKind kind = StrokeKind::polyline;
  bool closed = false;     ///< a segment from the last point back to the first
  double width = 1.0;      ///< in the sketch's units
  int layer = 0;           ///< drawing order: lower first; equal layers in the ranges' order
};

/// A line sketch with its neutral feature points: what level 3 deforms.
template <typename Scalar = double>
struct Sketch {
  static_assert(std::is_floating_point_v<Scalar>, "Sketch: Scalar must be floating point");
  using Points = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;

  std::vector<Stroke<Scalar>> strokes;
  /// The neutral feature points of the sketched face (68, iBUG, for the London set), in the
  /// strokes' frame. May be empty (a sketch read without them).
  Points landmarks;
  double width = 0, height = 0;  ///< the canvas (e.g. the photo's pixels); 0 when unknown

  /// Total number of stroke points. Never allocates.
  Eigen::Index point_count() const noexcept {
    Eigen::Index n = 0;
    for (const auto& s : strokes) n += s.points.cols();
    return n;
  }

  /// All strokes' points, concatenated in stroke order (2 x point_count()): the points level 3
  /// warps. Offline: allocates the result.
  Points stroke_points() const {
    Points all(2, point_count());
    Eigen::Index at = 0;
    for (const auto& s : strokes) {
      all.middleCols(at, s.points.cols()) = s.points;
      at += s.points.cols();
    }
    return all;
  }

  /// The strokes as ranges over stroke_points(), in stroke order: contiguous, covering the
  /// buffer exactly. A renderer draws a frame from one interleaved point buffer (the transfer's
  /// output, written where it wants it: Performer::step with a TransferOutputView) and these.
  /// Offline: allocates the result.
  std::vector<StrokeRange> stroke_ranges() const {
    std::vector<StrokeRange> ranges;
    ranges.reserve(strokes.size());
    Eigen::Index at = 0;
    for (const auto& s : strokes) {
      ranges.push_back({at, s.points.cols(), s.kind, s.closed, s.width, s.layer});
      at += s.points.cols();
    }
    return ranges;
  }

  /// Per frame: copies `points` (2 x point_count(), e.g. the warped stroke_points()) back into
  /// the strokes, in the same order. Returns size_mismatch for another size and
  /// non_finite_input for a NaN or an infinity, leaving the sketch untouched in both cases.
  /// Never allocates (the strokes keep their sizes), never throws.
  template <class D>
  [[nodiscard]] Status assign_points(const Eigen::MatrixBase<D>& points) noexcept {
    if (points.rows() != 2 || points.cols() != point_count()) return Status::size_mismatch;
    for (Eigen::Index j = 0; j < points.cols(); ++j)
      if (!netsketch::is_finite(points(0, j)) ||
          !netsketch::is_finite(points(1, j)))
        return Status::non_finite_input;
    Eigen::Index at = 0;
    for (auto& s : strokes) {
      s.points = points.middleCols(at, s.points.cols()).template cast<Scalar>();
      at += s.points.cols();
    }
    return Status::ok;
  }
};

namespace detail {

inline std::string number_text_(double v) {
  std::string text;
  append_number(text, v);
  return text;
}

inline std::string stroke_label_(std::size_t i, const std::string& name) {
  std::string label = "sketch: stroke " + std::to_string(i);
  if (!name.empty()) label += " ('" + name + "')";
  return label;
}

// Written once for the validator and the throwing check (see report.hpp).
template <typename Scalar, typename Report>
Status check_sketch_(const Sketch<Scalar>& sketch, Report report) {
  if (sketch.strokes.empty()) {
    report(Status::degenerate_input,
           [] { return std::string("sketch: expected at least 1 stroke, got 0"); });
    return Status::degenerate_input;
  }
  const double canvas[2] = {sketch.width, sketch.height};
  const char* canvas_name[2] = {"width", "height"};
  for (int k = 0; k < 2; ++k)
    if (!netsketch::is_finite(canvas[k]) || canvas[k] < 0) {
      report(Status::invalid_parameter, [&] {
        return std::string("sketch: ") + canvas_name[k] +
               ": expected a finite canvas size >= 0 (0: unknown), got " + number_text_(canvas[k]);
      });
      return Status::invalid_parameter;
    }
  for (std::size_t i = 0; i < sketch.strokes.size(); ++i) {
    const Stroke<Scalar>& s = sketch.strokes[i];
    const Eigen::Index n = s.points.cols();
    if (s.kind != StrokeKind::polyline && s.kind != StrokeKind::cubic_bezier) {
      report(Status::invalid_parameter,
             [&] { return stroke_label_(i, s.name) + ": unknown StrokeKind"; });
      return Status::invalid_parameter;
    }
    if (n == 0) {
      report(Status::degenerate_input,
             [&] { return stroke_label_(i, s.name) + ": expected at least 1 point, got 0"; });
      return Status::degenerate_input;
    }
    if (s.kind == StrokeKind::cubic_bezier && (n < 4 || (n - 1) % 3 != 0)) {
      report(Status::size_mismatch, [&] {
        return stroke_label_(i, s.name) +
               ": a cubic Bezier stroke needs 3m + 1 points (m >= 1 segments), got " +
               std::to_string(n);
      });
      return Status::size_mismatch;
    }
    for (Eigen::Index j = 0; j < n; ++j)
      if (!netsketch::is_finite(s.points(0, j)) ||
          !netsketch::is_finite(s.points(1, j))) {
        report(Status::non_finite_input, [&] {
          return stroke_label_(i, s.name) + ": point " + std::to_string(j) + " is not finite";
        });
        return Status::non_finite_input;
      }
    if (!netsketch::is_finite(s.width) || s.width <= 0) {
      report(Status::invalid_parameter, [&] {
        return stroke_label_(i, s.name) + ": width: expected a finite number > 0, got " +
               number_text_(s.width);
      });
      return Status::invalid_parameter;
    }
  }
  for (Eigen::Index j = 0; j < sketch.landmarks.cols(); ++j)
    if (!netsketch::is_finite(sketch.landmarks(0, j)) ||
        !netsketch::is_finite(sketch.landmarks(1, j))) {
      report(Status::non_finite_input,
             [&] { return "sketch: landmark " + std::to_string(j) + " is not finite"; });
      return Status::non_finite_input;
    }
  return Status::ok;
}

}  // namespace detail

/// Validator: `ok`; `degenerate_input` (no strokes, a stroke without points); `size_mismatch` (a
/// cubic Bezier stroke whose point count is not 3m + 1, m >= 1); `non_finite_input` (a stroke
/// point or a landmark); `invalid_parameter` (a width that is not finite and > 0, a canvas size
/// that is not finite and >= 0). Never allocates, never throws.
template <typename Scalar>
Status validate_sketch(const Sketch<Scalar>& sketch) noexcept {
  return detail::check_sketch_(sketch, detail::IgnoreIssue{});
}

/// Throwing check: the same verdict as validate_sketch, as a netsketch::invalid_argument naming
/// the stroke ("sketch: stroke 3 ('brow'): point 2 is not finite").
template <typename Scalar>
void check_sketch(const Sketch<Scalar>& sketch) {
  (void)detail::check_sketch_(sketch, detail::RaiseIssue{});
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
