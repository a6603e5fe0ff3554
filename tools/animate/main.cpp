// netsketch-animate: the main job. A target sketch (a London .tem template or an SVG, with its
// neutral feature points) animated by a real performance track through the three levels of the
// hierarchy (METHOD.md, section 5), written as SVG frames a person can look at.
#include "../../examples/options.hpp"
#include "../eval/common.hpp"
#include "measures.hpp"
#include "outputs.hpp"

#include <netsketch/io/example_pairs.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/pipeline/expression_frames.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Face = netsketch::Shape<double>;
using netsketch::ComponentLevel;
using netsketch::RenderLevel;
using netsketch::StructureLevel;

const char* usage =
    "netsketch-animate --track FILE --sketch FILE(.tem|.svg) --landmarks FILE.pts --out DIR\n"
    "    [--database SRC ...] [--neutral-frame auto|N] [--expression-frames LABEL=F,...]\n"
    "    [--levels 1,2,3] [--k auto|N] [--lambda auto|L] [--reapply-head-motion 0|1]\n"
    "    [--max-frames N] [--data DIR]\n"
    "  SRC: a pair directory or an ICT model file with options (see netsketch-eval); default the\n"
    "  London pairs plus 40 ICT identities x the six basic expressions. Frame numbers are the\n"
    "  track's (video) frame indices. --expression-frames smiling=300,surprise=220 fixes level 1's\n"
    "  known expressions; by default every label of the database gets the frame that best matches\n"
    "  its mean expression change. --levels: 1, 1,2, 1,3 or 1,2,3.";

struct Job {
  std::vector<Face> frames;                 // the track, pixels
  std::vector<long> frame_numbers;
  netsketch::TransferInputs<double> inputs;
  netsketch::TransferSettings settings;
  netsketch::Sketch<double> sketch;
  fs::path out;
  long neutral_line = 0;
  std::vector<std::pair<std::string, long>> known;  // label, track line
};

/// Runs the prepared transfer over every frame, writing the outputs; returns the frame count.
template <typename Transfer>
void animate_all(Job& job) {
  const auto start = std::chrono::steady_clock::now();
  Transfer transfer;
  transfer.prepare(job.inputs, job.settings);
  const double prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("prepared in %.2f s\n", prepare_s);
  animate::Writer writer(job.out, job.sketch, job.inputs.target_neutral, Transfer::renders);
  auto out = transfer.make_output();
  // Before the first good frame there is nothing to repeat: start from the target's neutral.
  out.landmarks = job.inputs.target_neutral;
  if constexpr (Transfer::renders) out.sketch_points = job.inputs.sketch_points;
  std::vector<double> source_mouth, target_mouth, identity_ours, identity_blanz;
  long failed = 0;
  double step_seconds = 0;
  const netsketch::SourceAlignment<double>& source = transfer.context().source;
  for (std::size_t f = 0; f < job.frames.size(); ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    const netsketch::Status s = transfer.step(job.frames[f], out);
    step_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s != netsketch::Status::ok) {
      ++failed;
      std::fprintf(stderr, "frame %ld: %s (the last good frame is repeated)\n", job.frame_numbers[f],
                   netsketch::to_string(s));
    }
    writer.frame(job.frame_numbers[f], job.frames[f], out.landmarks, out.sketch_points);
    // Measures: mouth opening, and identity on the stable points against Blanz's transfer.
    Face aligned(2, 68);
    netsketch::Similarity<double, 2> head;
    if (source.align(job.frames[f], aligned, head) == netsketch::Status::ok) {
      source_mouth.push_back(animate::mouth_opening(aligned));
      target_mouth.push_back(animate::mouth_opening(out.landmarks));
      const Face blanz = transfer.context().target_neutral + (aligned - source.neutral_canonical());
      identity_blanz.push_back(animate::stable_distance(blanz, transfer.context().target_neutral));
      identity_ours.push_back(animate::stable_distance(out.landmarks, job.inputs.target_neutral));
    }
    if ((f + 1) % 50 == 0 || f + 1 == job.frames.size())
      std::fprintf(stderr, "\r  frame %zu / %zu", f + 1, job.frames.size()), std::fflush(stderr);
  }
  std::fprintf(stderr, "\n");
  writer.finish(job.known, job.neutral_line, job.frame_numbers);
  double ours = 0, blanz = 0;
  for (std::size_t i = 0; i < identity_ours.size(); ++i)
    ours += identity_ours[i] / double(identity_ours.size()), blanz += identity_blanz[i] / double(identity_ours.size());
  std::printf("%zu frames, %ld repeated after a failed step; %.1f us per step (the transfer alone)\n",
              job.frames.size(), failed, 1e6 * step_seconds / double(job.frames.size()));
  std::printf("mouth opening (inner lips / eye distance), target vs source: correlation %.3f\n",
              animate::correlation(source_mouth, target_mouth));
  std::printf("identity drift on the stable points (RMS / eye distance): ours %.4f, Blanz %.4f\n",
              ours, blanz);
  std::printf("wrote %s/frames/*.svg, landmarks.csv, animation.html, contact_sheet.svg\n",
              job.out.string().c_str());
}

long line_of(const netsketch::Track<double>& track, const std::string& name, long frame_number) {
  const Eigen::Index line = track.find(frame_number);
  if (line < 0)
    throw std::invalid_argument(name + ": the track has no frame " + std::to_string(frame_number) +
                                " (frames without a face are absent)");
  return static_cast<long>(line);
}

int run(int argc, char** argv) {
  examples::Options options(argc, argv, usage);
  const fs::path track_path = options.required("--track");
  const fs::path sketch_path = options.required("--sketch");
  const fs::path landmarks_path = options.required("--landmarks");
  Job job;
  job.out = options.required("--out");
  const std::string neutral_text = options.get("--neutral-frame", "auto");
  const std::string known_text = options.get("--expression-frames", "");
  const std::string levels = options.get("--levels", "1,2,3");
  const std::string k_text = options.get("--k", "auto"), lambda_text = options.get("--lambda", "auto");
  job.settings.reapply_head_motion = options.get_int("--reapply-head-motion", 0) != 0;
  const long max_frames = options.get_int("--max-frames", 0);
  (void)options.get("--data", "");  // read by data_dir() below when no --database is given
  std::vector<std::string> specs = options.get_all("--database");
  if (specs.empty()) {
    const fs::path data = options.data_dir();
    specs = {(data / "london").string(), (data / "ict/ict_lm68.txt").string() + ",identities=40,seed=1"};
  }
  options.finish();
  if (levels != "1" && levels != "1,2" && levels != "1,3" && levels != "1,2,3")
    throw std::invalid_argument("--levels: expected 1, 1,2, 1,3 or 1,2,3, got '" + levels + "'");
  if (k_text != "auto" || lambda_text != "auto") {
    job.settings.select_component_parameters = false;
    if (k_text != "auto") job.settings.component.k = std::stol(k_text);
    if (lambda_text != "auto") job.settings.component.lambda = std::stod(lambda_text);
    if (k_text == "auto" || lambda_text == "auto")
      throw std::invalid_argument("--k and --lambda: give both or neither (auto selects both)");
  }

  // The database, aligned like the performance: head motion removed on the stable points.
  netsketch::ExampleDatabase<double> db(netsketch::ibug68(), {}, netsketch::ExpressionAlignment::stable_points);
  for (const std::string& spec : specs)
    for (const auto& pair : netsketch::read_database_source<double>(spec))
      db.add(pair.identity, pair.label, pair.neutral, pair.expression);
  std::printf("database: %lld pairs (%s)\n", static_cast<long long>(db.size()),
              [&] { std::string s; for (const auto& l : db.examples().labels()) s += (s.empty() ? "" : ", ") + l; return s; }().c_str());

  const netsketch::Track<double> track = netsketch::read_track(track_path);
  if (track.empty()) throw std::invalid_argument("--track: " + track_path.string() + " has no frame");
  const Eigen::Index count = max_frames > 0 ? std::min<Eigen::Index>(max_frames, track.size()) : track.size();
  for (Eigen::Index i = 0; i < count; ++i) {
    job.frames.push_back(track.shape(i));
    job.frame_numbers.push_back(static_cast<long>(track.frame(i)));
  }

  job.sketch = sketch_path.extension() == ".tem" ? netsketch::read_sketch_tem<double>(sketch_path, landmarks_path)
                                                 : netsketch::read_sketch_svg<double>(sketch_path, landmarks_path);

  // Level 1's source examples: the neutral frame and the known-expression frames.
  job.neutral_line = neutral_text == "auto"
                         ? static_cast<long>(netsketch::choose_neutral_frame(job.frames, db.examples()))
                         : line_of(track, "--neutral-frame", std::stol(neutral_text));
  const netsketch::SourceAlignment<double> source(job.frames[static_cast<std::size_t>(job.neutral_line)]);
  std::vector<std::string> labels;
  std::vector<long> lines;
  if (!known_text.empty()) {
    for (const std::string& item : eval::split(known_text)) {
      const auto eq = item.find('=');
      if (eq == std::string::npos)
        throw std::invalid_argument("--expression-frames: expected LABEL=FRAME, got '" + item + "'");
      labels.push_back(item.substr(0, eq));
      lines.push_back(line_of(track, "--expression-frames", std::stol(item.substr(eq + 1))));
    }
  } else {
    labels = db.examples().labels();
    std::vector<Face> candidates = job.frames;
    for (const auto& choice : netsketch::choose_expression_frames(source, candidates, db.examples(), labels)) {
      if (choice.frame < 0) {
        std::printf("  %-10s no frame matches (best score %.2f): not used\n", choice.label.c_str(), choice.score);
        continue;
      }
      job.known.emplace_back(choice.label, static_cast<long>(choice.frame));
    }
    labels.clear();
    for (const auto& [l, f] : job.known) labels.push_back(l), lines.push_back(f);
  }
  job.known.clear();
  for (std::size_t i = 0; i < labels.size(); ++i) job.known.emplace_back(labels[i], lines[i]);
  std::printf("neutral frame %ld%s\n", job.frame_numbers[static_cast<std::size_t>(job.neutral_line)],
              neutral_text == "auto" ? " (chosen: nearest the database's mean neutral face)" : "");
  for (const auto& [label, line] : job.known)
    std::printf("  %-10s frame %ld%s\n", label.c_str(), job.frame_numbers[static_cast<std::size_t>(line)],
                known_text.empty() ? " (chosen)" : "");

  job.inputs.database = &db;
  job.inputs.source_neutral = job.frames[static_cast<std::size_t>(job.neutral_line)];
  for (const auto& [label, line] : job.known) {
    job.inputs.expression_labels.push_back(label);
    job.inputs.source_expressions.push_back(job.frames[static_cast<std::size_t>(line)]);
  }
  job.inputs.target_neutral = job.sketch.landmarks;
  job.inputs.sketch_points = job.sketch.stroke_points();
  fs::create_directories(job.out / "frames");

  using L1 = StructureLevel<double>;
  using L2 = ComponentLevel<netsketch::ThinPlateSpline<double>>;
  using L3 = RenderLevel<double>;
  if (levels == "1") animate_all<netsketch::HierarchicalTransfer<L1>>(job);
  else if (levels == "1,2") animate_all<netsketch::HierarchicalTransfer<L1, L2>>(job);
  else if (levels == "1,3") animate_all<netsketch::HierarchicalTransfer<L1, L3>>(job);
  else animate_all<netsketch::HierarchicalTransfer<L1, L2, L3>>(job);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "netsketch-animate: error: %s\n", e.what());
    return 1;
  }
}
