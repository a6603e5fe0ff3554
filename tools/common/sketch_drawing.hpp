/// @file
/// Drawing sketches into SVG panels for the tools: a view that fits points into a square panel,
/// and the strokes in layer order with Bezier pieces flattened.
#pragma once

#include <netsketch/core/sketch.hpp>
#include <netsketch/io/svg.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace tools {

using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

/// A box and the scale that fits it into a panel.
struct View {
  double x0, y0, scale;
};

/// The box around `points` with a margin, fitted into a `size` x `size` panel.
inline View fit_view(const Points& points, double size, double margin = 0.08) {
  const Eigen::Vector2d lo = points.rowwise().minCoeff(), hi = points.rowwise().maxCoeff();
  const double extent = std::max(hi(0) - lo(0), hi(1) - lo(1)) * (1 + 2 * margin);
  const Eigen::Vector2d centre = (lo + hi) / 2;
  return {centre(0) - extent / 2, centre(1) - extent / 2, size / std::max(extent, 1e-9)};
}

/// Maps points through a view.
inline Points through(const View& v, const Points& p) {
  Points out = p;
  out.row(0) = (p.row(0).array() - v.x0) * v.scale;
  out.row(1) = (p.row(1).array() - v.y0) * v.scale;
  return out;
}

/// Draws the strokes in layer order (stable: equal layers keep their order), cubic Bezier
/// pieces flattened to 12 segments each, widths scaled with the view.
inline void draw_sketch(netsketch::SvgDocument& svg, const netsketch::Sketch<double>& sketch,
                        const View& view) {
  std::vector<std::size_t> order(sketch.strokes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return sketch.strokes[a].layer < sketch.strokes[b].layer;
  });
  for (std::size_t i : order) {
    const auto& stroke = sketch.strokes[i];
    Points p = stroke.points;
    if (stroke.kind == netsketch::StrokeKind::cubic_bezier && p.cols() >= 4) {
      const Eigen::Index pieces = (p.cols() - 1) / 3;
      Points flat(2, pieces * 12 + 1);
      for (Eigen::Index k = 0; k < pieces; ++k)
        for (int s = 0; s < 12; ++s) {
          const double t = s / 12.0, u = 1 - t;
          flat.col(k * 12 + s) = u * u * u * p.col(3 * k) + 3 * u * u * t * p.col(3 * k + 1) +
                                 3 * u * t * t * p.col(3 * k + 2) + t * t * t * p.col(3 * k + 3);
        }
      flat.col(pieces * 12) = p.col(3 * pieces);
      p = flat;
    }
    const Points q = through(view, p);
    const double width = std::max(0.6, stroke.width * view.scale);
    if (q.cols() == 1)
      svg.circle(q(0, 0), q(1, 0), width, stroke.color);
    else
      svg.polyline(q, stroke.closed, netsketch::SvgStyle::line(stroke.color, width));
  }
}

}  // namespace tools
