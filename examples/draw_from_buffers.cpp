// draw_from_buffers: an engine's frame loop, drawn from its own buffers alone.
//
// The engine holds float buffers: the tracker's landmarks, the animated feature points and the
// sketch's stroke points (interleaved x, y), and the strokes as ranges over the point buffer
// (Sketch::stroke_ranges: first point, count, kind, closed, width, layer). The transfer writes
// each frame straight into those buffers (Performer::step with a TransferOutputView), and the
// renderer (here: SVG paths) needs nothing else. A second performer on the same rig steps the same
// frames into a TransferOutput; the buffers must hold exactly what it holds, else the example
// fails.
//
//   draw_from_buffers [--data DIR] [--track NAME] [--sketch ID] [--frames N] --out DIR
//
// --track: a track of DIR/tracks/ (default pexels_woman); --sketch: a London face (default 001);
// --frames: how many frames are drawn, evenly over the track (1 to 50, default 4).
#include "common/options.hpp"

#include <netsketch/core/sketch.hpp>
#include <netsketch/deformation/offset.hpp>
#include <netsketch/io/example_database_sources.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/pipeline/expression_frames.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using Transfer = netsketch::HierarchicalTransfer<netsketch::DisplacementLevel<float>,
                                                 netsketch::ComponentRefinementLevel<netsketch::Offset<float>>,
                                                 netsketch::RenderLevel<float>>;

namespace {

// The canvas: the sketch's neutral points' box, a fifth wider on every side (room for the
// expressions).
struct Canvas {
  double x, y, width, height;
};
Canvas canvas_of(const netsketch::Sketch<float>::Points& points) {
  const double x0 = points.row(0).minCoeff(), x1 = points.row(0).maxCoeff();
  const double y0 = points.row(1).minCoeff(), y1 = points.row(1).maxCoeff();
  const double margin = 0.2 * std::max(x1 - x0, y1 - y0);
  return {x0 - margin, y0 - margin, x1 - x0 + 2 * margin, y1 - y0 + 2 * margin};
}

// One frame as SVG paths, from the point buffer and the ranges only, lower layers first.
std::string draw(const std::vector<float>& xy, const std::vector<netsketch::StrokeRange>& ranges,
                 const Canvas& c) {
  std::vector<std::size_t> order(ranges.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return ranges[a].layer < ranges[b].layer; });
  char number[160];
  std::snprintf(number, sizeof number,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"%.1f %.1f %.1f %.1f\" width=\"400\">\n",
                c.x, c.y, c.width, c.height);
  std::string svg = std::string(number) + "<rect x=\"" + std::to_string(c.x) + "\" y=\"" + std::to_string(c.y) +
                    "\" width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const auto point = [&](Eigen::Index j) {
    std::snprintf(number, sizeof number, "%.2f %.2f", double(xy[2 * std::size_t(j)]), double(xy[2 * std::size_t(j) + 1]));
    return std::string(number);
  };
  for (std::size_t i : order) {
    const netsketch::StrokeRange& r = ranges[i];
    if (r.count == 0) continue;
    std::string d = "M " + point(r.first);
    if (r.count == 1) d += " l 0.01 0";  // a dot: a round cap on a tiny segment
    const bool bezier = r.kind == netsketch::StrokeKind::cubic_bezier;
    for (Eigen::Index j = 1; j < r.count; ++j)
      d += (bezier ? ((j - 1) % 3 == 0 ? " C " : " ") : " L ") + point(r.first + j);
    if (r.closed && r.count > 1) d += " Z";
    std::snprintf(number, sizeof number, "%.3g", r.width);
    svg += "<path d=\"" + d + "\" fill=\"none\" stroke=\"#222\" stroke-width=\"" + number +
           "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>\n";
  }
  return svg + "</svg>\n";
}

}  // namespace

int main(int argc, char** argv) try {
  examples::Options opt(argc, argv,
                        "draw_from_buffers [--data DIR] [--track NAME] [--sketch ID] [--frames N] --out DIR");
  const fs::path data = opt.data_dir();
  const fs::path out = opt.required("--out");
  const std::string track_name = opt.get("--track", "pexels_woman");
  const std::string sketch_id = opt.get("--sketch", "001");
  const long drawn = opt.get_int("--frames", 4, 1, 50);
  opt.finish();

  // Offline, in a tool or at load time: the database, the sketch, the rig, the performers.
  // netsketch-animate's default database: the London pairs and 40 ICT identities.
  const netsketch::ExampleDatabase<float> db = netsketch::read_example_database<float>(
      {(data / "london").string(), (data / "ict/ict_lm68.txt").string() + ",identities=40,seed=1"});
  const auto sketch = netsketch::read_sketch_tem<float>(data / "london/sketch" / (sketch_id + ".tem"),
                                                        data / "london/neutral" / (sketch_id + ".pts"));
  const auto track = netsketch::read_track(data / "tracks" / (track_name + ".lm68.txt"));
  std::vector<netsketch::Shape<float>> frames;
  for (Eigen::Index f = 0; f < track.size(); ++f) frames.push_back(track.shape(f).cast<float>());
  const Eigen::Index rest = netsketch::choose_neutral_frame(frames, db.examples());
  if (rest < 0) throw std::invalid_argument(track_name + ": no frame can serve as the rest pose");
  netsketch::RigInputs<float> in;
  in.database = &db;
  in.target_neutral = sketch.landmarks;
  in.sketch_points = sketch.stroke_points();
  const auto rig = std::make_shared<const Transfer::Rig>(in);
  Transfer::Performer engine(rig, frames[std::size_t(rest)]), reference(rig, frames[std::size_t(rest)]);

  // The engine's buffers, sized once.
  const std::vector<netsketch::StrokeRange> ranges = sketch.stroke_ranges();
  const Eigen::Index n = sketch.landmarks.cols(), m = sketch.point_count();
  std::vector<float> tracker_xy(2 * std::size_t(n)), landmarks_xy(2 * std::size_t(n)), sketch_xy(2 * std::size_t(m));
  auto view = netsketch::view_output(landmarks_xy.data(), n, sketch_xy.data(), m);
  auto expected = reference.make_output();
  const Canvas canvas = canvas_of(in.sketch_points);

  fs::create_directories(out);
  long differing = 0, lost = 0, written = 0;
  const Eigen::Index every = std::max<Eigen::Index>(1, track.size() / drawn);
  for (Eigen::Index f = 0; f < track.size(); ++f) {
    // Per frame: the tracker fills its buffer; the transfer writes the engine's.
    Eigen::Map<netsketch::Shape<float>>(tracker_xy.data(), 2, n) = frames[std::size_t(f)];
    const netsketch::Status s = engine.step(netsketch::map_interleaved(tracker_xy.data(), n), view);
    if (s != netsketch::Status::ok || reference.step(frames[std::size_t(f)], expected) != netsketch::Status::ok) {
      ++lost;
      continue;
    }
    differing += view.landmarks != expected.landmarks || view.sketch_points != expected.sketch_points;
    if (f % every == 0 && written < drawn) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05ld.svg", long(f));
      std::ofstream file(out / name);
      file << draw(sketch_xy, ranges, canvas);
      if (!(file.flush())) throw std::runtime_error((out / name).string() + ": cannot write");
      ++written;
    }
  }
  std::printf("%ld frames of %s stepped into the engine's buffers (%ld strokes over %ld points), %ld lost; "
              "%ld drawn into %s from the buffers and ranges alone\n",
              long(track.size()), track_name.c_str(), long(ranges.size()), long(m), lost, written,
              out.string().c_str());
  std::printf("buffers equal to the TransferOutput of a second performer on the rig: %s\n",
              differing == 0 ? "every frame" : "NO");
  return differing == 0 && written > 0 ? 0 : 1;
} catch (const std::bad_alloc&) {
  std::fprintf(stderr, "draw_from_buffers: out of memory\n");
  return 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "draw_from_buffers: %s\n", e.what());
  return 1;
}
