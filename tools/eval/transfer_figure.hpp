/// @file
/// The animation experiments' figure (the paper's Fig. 10): for a few targets that have a sketch,
/// the source pair and the target's sketch as each method animates it, warped by a thin-plate
/// spline from the target's neutral feature points to the method's result.
#pragma once

#include "common/sketch_drawing.hpp"
#include "transfer.hpp"

#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/svg.hpp>

#include "common/face_drawing.hpp"

namespace eval {

/// The sketch file stem of an identity when it comes from the pair directory that holds
/// `sketch_dir` ("london/001" for DIR/london/sketch: "001"), else nothing: an ICT identity
/// "ict/001" must not get London 001's sketch.
inline std::optional<std::string> sketch_stem(const std::string& identity, const fs::path& sketch_dir) {
  const std::string prefix = fs::absolute(sketch_dir).lexically_normal().parent_path().filename().string() + "/";
  if (identity.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  return identity.substr(prefix.size());
}

/// The target's sketch in the canonical frame, or nothing when `dir` has no ID.tem for it (its
/// feature points: dir/../neutral/ID.pts, the London layout).
inline std::optional<netsketch::Sketch<double>> canonical_sketch(const netsketch::ExampleDatabase<double>& db,
                                                                const fs::path& dir, const std::string& identity) {
  const std::optional<std::string> stem = sketch_stem(identity, dir);
  if (!stem) return std::nullopt;
  const std::string& id = *stem;
  const fs::path tem = dir / (id + ".tem"), pts = dir.parent_path() / "neutral" / (id + ".pts");
  if (!fs::exists(tem) || !fs::exists(pts)) return std::nullopt;
  netsketch::Sketch<double> sketch = netsketch::read_sketch_tem<double>(tem, pts);
  const netsketch::FramedFace<double> framed = db.normalize(sketch.landmarks, pts.string());
  tools::Points points = sketch.stroke_points();
  if (framed.transform.apply(points, points) != netsketch::Status::ok ||
      sketch.assign_points(points) != netsketch::Status::ok)
    throw std::runtime_error(tem.string() + ": cannot map the sketch to the canonical frame");
  sketch.landmarks = framed.face;
  return sketch;
}

/// `sketch` warped by the spline taking its neutral feature points to `face`, smoothed like
/// level 3 (TransferSettings::sketch_smoothing, canonical units).
inline netsketch::Sketch<double> warped(const netsketch::Sketch<double>& sketch, const Face& face) {
  const netsketch::ThinPlateSpline<double> tps(sketch.landmarks,
                                               netsketch::TransferSettings{}.sketch_smoothing);
  const auto evaluator = tps.make_evaluator(sketch.stroke_points());
  tools::Points points(2, sketch.point_count());
  netsketch::Sketch<double> out = sketch;
  if (evaluator.apply(face, points) != netsketch::Status::ok || out.assign_points(points) != netsketch::Status::ok)
    throw std::runtime_error("figure: the sketch warp failed");
  return out;
}

inline std::string percent_and_mse(double sdr, double mse) {
  char text[64];
  std::snprintf(text, sizeof text, "SDR %.1f%%, MSE %.1f", 100 * sdr, mse);
  return text;
}

inline void save_transfer_figure(const std::string& path, const netsketch::ExampleDatabase<double>& db,
                                 const TransferResult& r, const TransferOptions& options,
                                 const fs::path& sketch_dir) {
  const std::vector<std::string>& methods = options.methods;
  const Set& all = db.examples();
  std::vector<std::pair<std::size_t, netsketch::Sketch<double>>> rows;
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < r.cases.size(); ++i)
    if (const auto stem = sketch_stem(all.identity(r.cases[i].target), sketch_dir))
      if (fs::exists(sketch_dir / (*stem + ".tem"))) candidates.push_back(i);
  if (candidates.empty())
    throw std::invalid_argument("--figure: no target has a sketch in " + sketch_dir.string() +
                                " (--sketches DIR: London-style ID.tem beside ../neutral/ID.pts)");
  for (std::size_t i : evenly_spaced(candidates, 4))
    if (auto s = canonical_sketch(db, sketch_dir, all.identity(r.cases[i].target))) rows.emplace_back(i, *s);
  const double cell = 190, top = 50;
  const double width = cell * static_cast<double>(methods.size() + 1) + 20;
  const double height = top + (cell + 30) * static_cast<double>(rows.size());
  netsketch::SvgDocument svg(width, height);
  netsketch::SvgStyle paper = netsketch::SvgStyle::line("none", 0);
  paper.fill = "white";
  svg.rect(0, 0, width, height, paper);
  svg.text(10, 18, "Each target animated by one other person's pair (left), noise variance " +
                       examples::short_number(options.variances.front()) +
                       " (trial 1 drawn); SDR (Eq. 14) and MSE to the real expression, mean over trials", 12);
  svg.text(10 + cell / 2, 40, "source pair", 12, "middle");
  for (std::size_t m = 0; m < methods.size(); ++m)
    svg.text(10 + cell * (static_cast<double>(m) + 1.5), 40, find_transfer_method(methods[m])->title, 12, "middle");
  for (std::size_t row = 0; row < rows.size(); ++row) {
    const auto& [index, sketch] = rows[row];
    const TransferCase& c = r.cases[index];
    const double y = top + (cell + 30) * static_cast<double>(row);
    const tools::View source_view = tools::fit_view(all.neutral(c.source), cell, 0.12);
    svg.begin_group(10, y, 1.0);
    examples::draw_face(svg, tools::through(source_view, all.neutral(c.source)), netsketch::SvgStyle::line("#999", 1.0, 1.0, "3 2"));
    examples::draw_face(svg, tools::through(source_view, all.expression(c.source)), netsketch::SvgStyle::line("#222", 1.2));
    svg.text(cell / 2, cell + 14, all.identity(c.source) + " (" + c.label + ") -> " + all.identity(c.target), 11, "middle");
    svg.end_group();
    const tools::View view = tools::fit_view(sketch.stroke_points(), cell, 0.05);
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const CaseScores& s = r.per_case[index];
      svg.begin_group(10 + cell * static_cast<double>(m + 1), y, 1.0);
      tools::draw_sketch(svg, warped(sketch, s.shown[m]), view);
      if (methods[m] != "neutral")
        svg.text(cell / 2, cell + 14, percent_and_mse(s.sdr[m][0], s.mse[m][0]), 11, "middle");
      svg.end_group();
    }
  }
  svg.save(path);
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace eval
