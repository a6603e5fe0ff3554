/// @file
/// netsketch-animate's files: one SVG per frame (the performer's landmarks beside the animated
/// sketch), landmarks.csv, an HTML page that plays the frames, and a contact sheet.
#pragma once

#include "../../examples/face_drawing.hpp"
#include "../sketch_drawing.hpp"

#include <netsketch/io/csv.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/svg.hpp>
#include <netsketch/pipeline/sketch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace animate {

namespace fs = std::filesystem;
using Face = netsketch::Shape<double>;
using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

using tools::draw_sketch;
using tools::fit_view;
using tools::through;
using tools::View;

class Writer {
 public:
  Writer(fs::path out, netsketch::Sketch<double> sketch, Face target_neutral, bool renders)
      : out_(std::move(out)), sketch_(std::move(sketch)), neutral_(std::move(target_neutral)),
        renders_(renders), target_view_(fit_view(renders_ ? combined(sketch_) : neutral_, panel_)) {
    // The neutral sketch as an editable SVG, before any frame moves its points: read back (with
    // the same .pts) it animates exactly like the input it came from (a .tem template, say).
    netsketch::write_sketch_svg(out_ / "sketch.svg", sketch_);
  }

  /// One frame: frames/frame_NNNNN.svg and its row of landmarks.csv.
  void frame(long number, const Face& source, const Face& landmarks, const Points& sketch_points) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05ld.svg", number);
    names_.push_back(name);
    netsketch::SvgDocument svg(2 * panel_ + 30, panel_ + 40);
    paper(svg, 2 * panel_ + 30, panel_ + 40);
    draw_source(svg, source, 10, 10);
    draw_target(svg, landmarks, sketch_points, panel_ + 20, 10);
    svg.text(10 + panel_ / 2, panel_ + 30, "performer, frame " + std::to_string(number), 13, "middle");
    svg.text(panel_ + 20 + panel_ / 2, panel_ + 30, "animated sketch", 13, "middle");
    svg.save(out_ / "frames" / name);
    std::vector<netsketch::CsvField> row{static_cast<long long>(number)};
    for (Eigen::Index j = 0; j < landmarks.cols(); ++j) {
      row.emplace_back(landmarks(0, j));
      row.emplace_back(landmarks(1, j));
    }
    rows_.push_back(std::move(row));
    sources_.push_back(source);
    landmarks_.push_back(landmarks);
    if (renders_) sketches_.push_back(sketch_points);
  }

  /// landmarks.csv, animation.html, contact_sheet.svg and sketch.svg (the input sketch as SVG).
  void finish(const std::vector<std::pair<std::string, long>>& known, long neutral_line,
              const std::vector<long>& numbers) {
    std::vector<std::string> columns{"frame"};
    for (Eigen::Index j = 0; j < neutral_.cols(); ++j) {
      columns.push_back("x" + std::to_string(j));
      columns.push_back("y" + std::to_string(j));
    }
    netsketch::CsvTable csv(columns);
    csv.add_comment("netsketch-animate", "the animated target's feature points, target pixels, one row per track frame");
    for (auto& r : rows_) csv.add_row(std::move(r));
    csv.save(out_ / "landmarks.csv");
    write_html();
    // Key frames: the neutral, the known expressions, and evenly spaced ones, in time order.
    std::vector<std::pair<long, std::string>> keys{{neutral_line, "neutral"}};
    for (const auto& [label, line] : known) keys.emplace_back(line, label);
    const long n = static_cast<long>(sources_.size());
    for (int i = 1; i <= 4; ++i) keys.emplace_back(i * (n - 1) / 5, "");
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end(), [](const auto& a, const auto& b) { return a.first == b.first; }), keys.end());
    const double cell = 180;
    const double width = cell * static_cast<double>(keys.size()) + 20, height = 2 * cell + 70;
    netsketch::SvgDocument svg(width, height);
    paper(svg, width, height);
    svg.text(10, 18, "Contact sheet: the performer (top) and the animated sketch (bottom) at key frames", 13);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const auto line = static_cast<std::size_t>(keys[i].first);
      const double x = 10 + cell * static_cast<double>(i);
      svg.begin_group(x, 30, cell / panel_);
      draw_source(svg, sources_[line], 0, 0);
      draw_target(svg, landmarks_[line], renders_ ? sketches_[line] : Points(), 0, panel_ + 10);
      svg.end_group();
      const std::string caption = "frame " + std::to_string(numbers[line]) +
                                  (keys[i].second.empty() ? "" : " (" + keys[i].second + ")");
      svg.text(x + cell / 2, 2 * cell + 55, caption, 11, "middle");
    }
    svg.save(out_ / "contact_sheet.svg");
  }

 private:
  static Points combined(const netsketch::Sketch<double>& s) {
    Points p(2, s.point_count() + s.landmarks.cols());
    p << s.stroke_points(), s.landmarks;
    return p;
  }
  static void paper(netsketch::SvgDocument& svg, double w, double h) {
    netsketch::SvgStyle style = netsketch::SvgStyle::line("none", 0);
    style.fill = "white";
    svg.rect(0, 0, w, h, style);
  }
  void draw_source(netsketch::SvgDocument& svg, const Face& source, double x, double y) const {
    svg.begin_group(x, y);
    svg.rect(0, 0, panel_, panel_, netsketch::SvgStyle::line("#dddddd", 1));
    examples::draw_face(svg, through(fit_view(source, panel_, 0.15), source),
                        netsketch::SvgStyle::line("#1f77b4", 1.5));
    svg.end_group();
  }
  void draw_target(netsketch::SvgDocument& svg, const Face& landmarks, const Points& sketch_points,
                   double x, double y) {
    svg.begin_group(x, y);
    svg.rect(0, 0, panel_, panel_, netsketch::SvgStyle::line("#dddddd", 1));
    if (renders_ && sketch_points.cols() == sketch_.point_count()) {
      (void)sketch_.assign_points(sketch_points);
      draw_sketch(svg, sketch_, target_view_);
    } else {
      examples::draw_face(svg, through(target_view_, landmarks), netsketch::SvgStyle::line("#222", 1.5));
    }
    svg.end_group();
  }
  void write_html() const {
    std::ofstream html(out_ / "animation.html");
    html << "<!doctype html><meta charset=\"utf-8\"><title>netsketch animation</title>\n"
            "<body style=\"font-family:sans-serif\"><h3>netsketch-animate</h3>\n"
            "<img id=\"frame\" width=\"" << 2 * panel_ + 30 << "\" src=\"frames/" << names_.front()
         << "\"><br>\n<button id=\"play\">pause</button> <input id=\"pos\" type=\"range\" min=\"0\" max=\""
         << names_.size() - 1 << "\" value=\"0\" style=\"width:400px\"> <span id=\"num\"></span>\n"
            "<script>\nconst frames = [";
    for (std::size_t i = 0; i < names_.size(); ++i) html << (i ? "," : "") << "\"" << names_[i] << "\"";
    html << "];\nlet i = 0, playing = true;\n"
            "const img = document.getElementById('frame'), pos = document.getElementById('pos'),"
            " num = document.getElementById('num'), play = document.getElementById('play');\n"
            "function show() { img.src = 'frames/' + frames[i]; pos.value = i; num.textContent = frames[i]; }\n"
            "setInterval(() => { if (playing) { i = (i + 1) % frames.length; show(); } }, 1000 / 24);\n"
            "play.onclick = () => { playing = !playing; play.textContent = playing ? 'pause' : 'play'; };\n"
            "pos.oninput = () => { i = +pos.value; playing = false; play.textContent = 'play'; show(); };\n"
            "show();\n</script>\n";
    if (!html) throw std::runtime_error((out_ / "animation.html").string() + ": cannot write");
  }

  fs::path out_;
  netsketch::Sketch<double> sketch_;
  Face neutral_;
  bool renders_;
  double panel_ = 300;
  View target_view_;
  std::vector<std::string> names_;
  std::vector<std::vector<netsketch::CsvField>> rows_;
  std::vector<Face> sources_, landmarks_;
  std::vector<Points> sketches_;
};

}  // namespace animate
