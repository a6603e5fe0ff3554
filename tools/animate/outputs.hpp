/// @file
/// netsketch-animate's files: one SVG per frame (the performer's landmarks beside the animated
/// sketch), landmarks.csv, an HTML page that plays the frames, and a contact sheet; each written
/// under a temporary name and renamed when complete, so that no file looks complete that is not.
#pragma once

#include "common/face_drawing.hpp"
#include "common/atomic_file.hpp"
#include "common/sketch_drawing.hpp"

#include <netsketch/core/sketch.hpp>
#include <netsketch/io/csv.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/svg.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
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

/// The marker a run writes last, into each directory it completed.
inline const char* const done_marker = "DONE";

using tools::AtomicFile;
using tools::write_file;

/// Removes, in `dir`, the files a previous run of the tool wrote there (its own names only, and
/// their .partial forms: a user's files beside them stay), so that nothing of an older run
/// passes for this one's. Returns how many it removed.
inline long remove_previous_outputs(const fs::path& dir) {
  long removed = 0;
  const auto remove = [&](const fs::path& file) {
    for (const fs::path& f : {file, AtomicFile::partial_name(file)}) {
      std::error_code ec;
      if (fs::remove(f, ec)) ++removed;
      else if (ec)
        throw std::runtime_error(f.string() + ": cannot remove the previous run's file: " + ec.message());
    }
  };
  for (const char* name : {done_marker, "landmarks.csv", "animation.html", "contact_sheet.svg",
                           "measures.svg", "sketch.svg", "batch.csv"})
    remove(dir / name);
  const fs::path frames = dir / "frames";
  if (!fs::is_directory(frames)) return removed;
  static const std::regex frame_name("frame_[0-9]+\\.svg(\\.partial)?");
  std::vector<fs::path> old;
  for (const auto& entry : fs::directory_iterator(frames))
    if (std::regex_match(entry.path().filename().string(), frame_name)) old.push_back(entry.path());
  for (const fs::path& f : old) remove(f);
  std::error_code ignored;  // frames/ stays when it holds anything else
  fs::remove(frames, ignored);
  return removed;
}

/// Which frames get an SVG: every `stride`-th track line (1: all; 0: none).
struct FrameSvgs {
  long stride = 1;
  bool writes(long line) const { return stride > 0 && line % stride == 0; }
};

/// A frame the contact sheet shows: its track line and label, and what it drew, once seen.
struct KeyFrame {
  long line = 0;
  std::string label;
  long number = -1;  // the track's frame number (-1: not reached)
  Face source, landmarks;
  Points sketch_points;
};

/// The contact sheet's frames: the neutral, the known expressions and evenly spaced ones (on
/// lines animated with --frame-step `step`), in time order (one per line: of two on a line, the
/// label that sorts first).
inline std::vector<KeyFrame> key_frames(long neutral_line,
                                        const std::vector<std::pair<std::string, long>>& known,
                                        long frame_count, long step = 1) {
  std::vector<std::pair<long, std::string>> keys{{neutral_line, "neutral"}};
  for (const auto& [label, line] : known) keys.emplace_back(line, label);
  for (int i = 1; i <= 4; ++i) keys.emplace_back(i * (frame_count - 1) / 5 / step * step, "");
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end(), [](const auto& a, const auto& b) { return a.first == b.first; }), keys.end());
  std::vector<KeyFrame> out;
  for (const auto& [line, label] : keys) out.push_back({line, label, -1, {}, {}, {}});
  return out;
}

/// Writes a job's files as its frames come: frames/frame_NNNNN.svg and a row of landmarks.csv per
/// frame at once, and keeps only the contact sheet's few key frames, so memory does not grow with
/// the track. landmarks.csv and animation.html stay .partial until finish().
class Writer {
 public:
  Writer(fs::path out, netsketch::Sketch<double> sketch, Face target_neutral, bool renders,
         FrameSvgs svgs, std::vector<KeyFrame> keys)
      : out_(std::move(out)), sketch_(std::move(sketch)), neutral_(std::move(target_neutral)),
        renders_(renders), svgs_(svgs), keys_(std::move(keys)),
        target_view_(fit_view(renders_ ? combined(sketch_) : neutral_, panel_)),
        csv_(out_ / "landmarks.csv") {
    // The neutral sketch as an editable SVG, before any frame moves its points: read back (with
    // the same .pts) it animates exactly like the input it came from (a .tem template, say).
    write_file(out_ / "sketch.svg", netsketch::sketch_svg(sketch_));
    csv_.write(csv_header());
    if (svgs_.stride > 0) {
      fs::create_directories(out_ / "frames");
      html_.emplace(out_ / "animation.html");
      html_->write(html_head());
    }
  }

  /// One frame (track line `line`, video frame `number`): its SVG if asked for, its row of
  /// landmarks.csv, and what the contact sheet needs if it is a key frame.
  void frame(long line, long number, const Face& source, const Face& landmarks,
             const Points& sketch_points) {
    if (svgs_.writes(line)) write_frame_svg(number, source, landmarks, sketch_points);
    row_.clear();
    row_ += std::to_string(number);
    for (Eigen::Index j = 0; j < landmarks.cols(); ++j) {
      row_ += ',';
      netsketch::detail::append_number(row_, landmarks(0, j));
      row_ += ',';
      netsketch::detail::append_number(row_, landmarks(1, j));
    }
    row_ += '\n';
    csv_.write(row_);
    for (KeyFrame& k : keys_)
      if (k.line == line) {
        k.number = number;
        k.source = source;
        k.landmarks = landmarks;
        if (renders_) k.sketch_points = sketch_points;
      }
  }

  /// Completes landmarks.csv and animation.html, and writes contact_sheet.svg.
  void finish() {
    csv_.commit();
    if (html_) {
      html_->write(html_tail());
      html_->commit();
    }
    write_file(out_ / "contact_sheet.svg", contact_sheet().str());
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

  std::string csv_header() const {
    std::vector<std::string> columns{"frame"};
    for (Eigen::Index j = 0; j < neutral_.cols(); ++j) {
      columns.push_back("x" + std::to_string(j));
      columns.push_back("y" + std::to_string(j));
    }
    netsketch::CsvTable csv(columns);
    csv.add_comment("netsketch-animate", "the animated target's feature points, target pixels, one row per track frame");
    return csv.str();
  }

  void write_frame_svg(long number, const Face& source, const Face& landmarks,
                       const Points& sketch_points) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05ld.svg", number);
    netsketch::SvgDocument svg(2 * panel_ + 30, panel_ + 40);
    paper(svg, 2 * panel_ + 30, panel_ + 40);
    draw_source(svg, source, 10, 10);
    draw_target(svg, landmarks, sketch_points, panel_ + 20, 10);
    svg.text(10 + panel_ / 2, panel_ + 30, "performer, frame " + std::to_string(number), 13, "middle");
    svg.text(panel_ + 20 + panel_ / 2, panel_ + 30, "animated sketch", 13, "middle");
    write_file(out_ / "frames" / name, svg.str());
    html_->write(std::string(svgs_written_++ ? "," : "") + "\"" + name + "\"");
  }

  netsketch::SvgDocument contact_sheet() {
    const double cell = 180;
    const double width = cell * static_cast<double>(keys_.size()) + 20, height = 2 * cell + 70;
    netsketch::SvgDocument svg(width, height);
    paper(svg, width, height);
    svg.text(10, 18, "Contact sheet: the performer (top) and the animated sketch (bottom) at key frames", 13);
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      const KeyFrame& k = keys_[i];
      if (k.number < 0) throw std::logic_error("contact sheet: key frame line " + std::to_string(k.line) + " never came");
      const double x = 10 + cell * static_cast<double>(i);
      svg.begin_group(x, 30, cell / panel_);
      draw_source(svg, k.source, 0, 0);
      draw_target(svg, k.landmarks, renders_ ? k.sketch_points : Points(), 0, panel_ + 10);
      svg.end_group();
      const std::string caption = "frame " + std::to_string(k.number) +
                                  (k.label.empty() ? "" : " (" + k.label + ")");
      svg.text(x + cell / 2, 2 * cell + 55, caption, 11, "middle");
    }
    return svg;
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

  // The page plays the frame names listed between head and tail; the slider's range and the
  // first picture come from that list, so the head needs nothing the frames have not told yet.
  std::string html_head() const {
    return "<!doctype html><meta charset=\"utf-8\"><title>netsketch animation</title>\n"
           "<body style=\"font-family:sans-serif\"><h3>netsketch-animate</h3>\n"
           "<img id=\"frame\" width=\"" + std::to_string(static_cast<int>(2 * panel_ + 30)) +
           "\"><br>\n<button id=\"play\">pause</button> <input id=\"pos\" type=\"range\" min=\"0\" "
           "value=\"0\" style=\"width:400px\"> <span id=\"num\"></span>\n<script>\nconst frames = [";
  }
  static std::string html_tail() {
    return "];\nlet i = 0, playing = true;\n"
           "const img = document.getElementById('frame'), pos = document.getElementById('pos'),"
           " num = document.getElementById('num'), play = document.getElementById('play');\n"
           "pos.max = frames.length - 1;\n"
           "function show() { img.src = 'frames/' + frames[i]; pos.value = i; num.textContent = frames[i]; }\n"
           "setInterval(() => { if (playing) { i = (i + 1) % frames.length; show(); } }, 1000 / 24);\n"
           "play.onclick = () => { playing = !playing; play.textContent = playing ? 'pause' : 'play'; };\n"
           "pos.oninput = () => { i = +pos.value; playing = false; play.textContent = 'play'; show(); };\n"
           "show();\n</script>\n";
  }

  fs::path out_;
  netsketch::Sketch<double> sketch_;
  Face neutral_;
  bool renders_;
  FrameSvgs svgs_;
  std::vector<KeyFrame> keys_;
  double panel_ = 300;
  View target_view_;
  AtomicFile csv_;
  std::optional<AtomicFile> html_;
  std::string row_;
  long svgs_written_ = 0;
};

}  // namespace animate
