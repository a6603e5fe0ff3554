/// @file
/// A small SVG line chart for the tools' curves (MSE against noise, SDR against noise).
#pragma once

#include <netsketch/io/svg.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace tools {

struct Series {
  std::string name;
  std::string color;
  std::vector<double> x, y;
  bool dashed = false;
};

/// Axis ticks at 1, 2 or 5 times a power of ten, about `count` of them over [lo, hi].
inline std::vector<double> nice_ticks(double lo, double hi, int count = 6) {
  const double span = std::max(hi - lo, 1e-12);
  const double raw = span / count, p = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / p < 1.5 ? p : raw / p < 3.5 ? 2 * p : raw / p < 7.5 ? 5 * p : 10 * p;
  std::vector<double> out;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push_back(v);
  return out;
}

inline std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

/// A white page of width x height with the title at (left, 24): every plot's start.
inline netsketch::SvgDocument canvas(double width, double height, double left, const std::string& title) {
  netsketch::SvgDocument svg(width, height);
  netsketch::SvgStyle paper = netsketch::SvgStyle::line("none", 0);
  paper.fill = "white";
  svg.rect(0, 0, width, height, paper);
  svg.text(left, 24, title, 15);
  return svg;
}
inline netsketch::SvgStyle grid_style() { return netsketch::SvgStyle::line("#dddddd", 1); }
inline netsketch::SvgStyle axis_style() { return netsketch::SvgStyle::line("#333333", 1.2); }

/// Draws the series as polylines with dots, axes from 0 (y) and a legend; saves to `file`.
inline void save_line_plot(const std::filesystem::path& file, const std::string& title,
                           const std::string& x_label, const std::string& y_label,
                           const std::vector<Series>& series) {
  const double width = 640, height = 420, left = 70, right = 170, top = 40, bottom = 55;
  double x_lo = 1e300, x_hi = -1e300, y_hi = 0;
  for (const Series& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      if (std::isfinite(s.y[i])) y_hi = std::max(y_hi, s.y[i]);
    }
  if (x_lo > x_hi) x_lo = 0, x_hi = 1;
  if (x_hi == x_lo) x_hi = x_lo + 1;
  const std::vector<double> y_ticks = nice_ticks(0, y_hi > 0 ? y_hi * 1.05 : 1);
  const double y_top = y_ticks.back() < y_hi ? y_hi : y_ticks.back();
  const double pw = width - left - right, ph = height - top - bottom;
  const auto X = [&](double x) { return left + (x - x_lo) / (x_hi - x_lo) * pw; };
  const auto Y = [&](double y) { return top + ph - y / y_top * ph; };

  netsketch::SvgDocument svg = canvas(width, height, left, title);
  const auto grid = grid_style(), axis = axis_style();
  for (double t : y_ticks) {
    svg.line(left, Y(t), left + pw, Y(t), grid);
    svg.text(left - 8, Y(t) + 4, tick_label(t), 11, "end");
  }
  for (double t : nice_ticks(x_lo, x_hi, 8)) {
    svg.line(X(t), top, X(t), top + ph, grid);
    svg.text(X(t), top + ph + 18, tick_label(t), 11, "middle");
  }
  svg.line(left, top + ph, left + pw, top + ph, axis);
  svg.line(left, top, left, top + ph, axis);
  svg.text(left + pw / 2, height - 12, x_label, 12, "middle");
  svg.text(16, top - 10, y_label, 12);
  double legend_y = top + 10;
  for (const Series& s : series) {
    Eigen::Matrix2Xd points(2, static_cast<Eigen::Index>(s.x.size()));
    for (std::size_t i = 0; i < s.x.size(); ++i)
      points.col(static_cast<Eigen::Index>(i)) << X(s.x[i]), Y(s.y[i]);
    const auto style = netsketch::SvgStyle::line(s.color, 2, 1.0, s.dashed ? "6 4" : "");
    svg.polyline(points, false, style);
    svg.dots(points, 3, s.color);
    svg.line(left + pw + 15, legend_y, left + pw + 40, legend_y, style);
    svg.text(left + pw + 46, legend_y + 4, s.name, 12);
    legend_y += 20;
  }
  svg.save(file);
}

/// One panel of a stacked time plot: its own y range (from the data, zero included) and label.
struct Panel {
  std::string y_label;
  std::vector<Series> series;  // drawn as lines, without dots (many points)
};

/// Panels stacked over one shared x axis (e.g. frames): each with its own y range, a zero line
/// and a legend. Returns the document (the caller saves it, e.g. through an atomic writer).
inline netsketch::SvgDocument stacked_plot(const std::string& title, const std::string& x_label,
                                           const std::vector<Panel>& panels) {
  const double width = 900, left = 70, right = 150, top = 62, bottom = 50, panel_h = 200, gap = 40;
  const double height = top + bottom + double(panels.size()) * (panel_h + gap) - gap;
  const double pw = width - left - right;
  double x_lo = 1e300, x_hi = -1e300;
  for (const Panel& panel : panels)
    for (const Series& s : panel.series)
      for (double x : s.x) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
  if (x_lo > x_hi) x_lo = 0, x_hi = 1;
  if (x_hi == x_lo) x_hi = x_lo + 1;
  const auto X = [&](double x) { return left + (x - x_lo) / (x_hi - x_lo) * pw; };
  netsketch::SvgDocument svg = canvas(width, height, left, title);
  const auto grid = grid_style(), axis = axis_style();
  const std::vector<double> x_ticks = nice_ticks(x_lo, x_hi, 10);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& panel = panels[k];
    const double y0 = top + double(k) * (panel_h + gap);
    double lo = 0, hi = 0;
    for (const Series& s : panel.series)
      for (double y : s.y)
        if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
    if (hi - lo < 1e-12) hi = lo + 1;
    const std::vector<double> ticks = nice_ticks(lo, hi, 4);
    const auto Y = [&](double y) { return y0 + panel_h - (y - lo) / (hi - lo) * panel_h; };
    for (double t : ticks) {
      svg.line(left, Y(t), left + pw, Y(t), std::abs(t) < 1e-9 * (hi - lo) ? axis : grid);
      svg.text(left - 8, Y(t) + 4, tick_label(t), 11, "end");
    }
    for (double t : x_ticks) svg.line(X(t), y0, X(t), y0 + panel_h, grid);
    svg.line(left, y0, left, y0 + panel_h, axis);
    svg.text(left, y0 - 6, panel.y_label, 12);
    double legend_y = y0 + 10;
    for (const Series& s : panel.series) {
      Eigen::Matrix2Xd points(2, static_cast<Eigen::Index>(s.x.size()));
      for (std::size_t i = 0; i < s.x.size(); ++i)
        points.col(static_cast<Eigen::Index>(i)) << X(s.x[i]), Y(s.y[i]);
      const auto style = netsketch::SvgStyle::line(s.color, 1.5, 1.0, s.dashed ? "6 4" : "");
      svg.polyline(points, false, style);
      svg.line(left + pw + 15, legend_y, left + pw + 40, legend_y, style);
      svg.text(left + pw + 46, legend_y + 4, s.name, 12);
      legend_y += 20;
    }
  }
  const double bottom_y = top + double(panels.size()) * (panel_h + gap) - gap;
  for (double t : x_ticks) svg.text(X(t), bottom_y + 18, tick_label(t), 11, "middle");
  svg.line(left, bottom_y, left + pw, bottom_y, axis);
  svg.text(left + pw / 2, height - 12, x_label, 12, "middle");
  return svg;
}

}  // namespace tools
