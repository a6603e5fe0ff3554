// netsketch-animate: the main job. A target sketch (a London .tem template or an SVG, with its
// neutral feature points) animated by a real performance track through the three levels of the
// hierarchy (METHOD.md, section 5), written as SVG frames a person can look at. Several tracks
// or sketches make a batch: every track x sketch is a job, and the jobs run on all cores.
#include "../../examples/options.hpp"
#include "../eval/common.hpp"
#include "measures.hpp"
#include "outputs.hpp"

#include <netsketch/io/csv.hpp>
#include <netsketch/io/example_pairs.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/pipeline/expression_frames.hpp>
#include <netsketch/pipeline/frame_plausibility.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <new>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Face = netsketch::Shape<double>;
using Clock = std::chrono::steady_clock;
using Database = netsketch::ExampleDatabase<double>;
using Sketch = netsketch::Sketch<double>;
using netsketch::ComponentLevel;
using netsketch::HierarchicalTransfer;
using netsketch::RenderLevel;
using netsketch::StructureLevel;

const char* usage =
    "netsketch-animate --track FILE --sketch FILE(.tem|.svg) --landmarks FILE.pts --out DIR\n"
    "    [--database SRC ...] [--neutral-frame auto|N] [--expression-frames LABEL=F,...]\n"
    "    [--levels 1,2,3] [--deformation offset|tps] [--k auto|N] [--lambda auto|L]\n"
    "    [--reapply-head-motion 0|1] [--sketch-smoothing ETA] [--max-frames N] [--data DIR]\n"
    "  SRC: a pair directory or an ICT model file with options (see netsketch-eval; identities 1\n"
    "  to 100000); default the London pairs plus 40 ICT identities x the six basic expressions.\n"
    "  Frame numbers are the track's (video) frame indices (0 to 2^63-1). --expression-frames\n"
    "  smiling=300,surprise=220 fixes level 1's known expressions (labels of the database, each\n"
    "  once, on distinct frames); by default every label of the database gets the frame that best\n"
    "  matches its mean expression change, and the neutral frame is the one nearest the database's\n"
    "  mean neutral face, both among the plausible frames only (no collapsed, mirrored or\n"
    "  teleported fit). --levels: 1, 1,2, 1,3 or 1,2,3. --deformation: level 2's F_i, offset (the\n"
    "  default: a TPS cannot open dlib's coincident closed lips) or tps (the paper's). --k N\n"
    "  --lambda L: level 2's NET, N of each label's nearest pairs (1 to the pairs of the\n"
    "  database's largest label; a label with fewer gives all its pairs), L in [0, 1e6]; give both\n"
    "  or neither. --sketch-smoothing: level 3's eta (TransferSettings::sketch_regularization) in\n"
    "  [0, 1e6]; 0 follows the feature points exactly but folds strokes where closed lips open.\n"
    "  --reapply-head-motion 1 puts the performer's head motion on the sketch; a frame whose head\n"
    "  is scaled beyond [1/4, 4] or moved more than 8 eye distances from the neutral frame's is\n"
    "  then lost (the last good frame is repeated). --max-frames N (1 to 10^9): the first N track\n"
    "  lines only.\n"
    "  Batch: repeat --track, and --sketch with its --landmarks (paired in order). Every track x\n"
    "  sketch is a job; the jobs run in parallel on all cores, each into\n"
    "  DIR/<track stem>__<sketch stem>/ (the files of a single job), with one row per job in\n"
    "  DIR/batch.csv. Every track gets its own automatic neutral and expression frames\n"
    "  (--neutral-frame and --expression-frames are frame numbers of a single track).";

/// The options' ranges (see the usage text).
using FrameIndex = netsketch::Track<double>::FrameIndex;
constexpr long max_frames_limit = 1000000000;
constexpr FrameIndex max_frame_number = std::numeric_limits<FrameIndex>::max();

/// printf into a std::string.
[[gnu::format(printf, 1, 2)]] std::string formatted(const char* format, ...) {
  std::va_list args, copy;
  va_start(args, format);
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string text(static_cast<std::size_t>(std::max(n, 0)) + 1, '\0');
  std::vsnprintf(text.data(), text.size(), format, args);
  va_end(args);
  text.pop_back();
  return text;
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// A job's report, line by line. A single job prints each line at once. A job of a batch keeps
/// its lines until flush() and prints them in one piece, each prefixed by the job's name, so
/// jobs running in parallel do not interleave.
class Report {
 public:
  explicit Report(std::string job = "") : prefix_(job.empty() ? job : job + ": ") {}
  bool buffered() const { return !prefix_.empty(); }
  void out(const std::string& line) { add(stdout, line); }
  void err(const std::string& line) { add(stderr, line); }
  /// Prints the kept lines under a lock every report shares.
  void flush() {
    static std::mutex mutex;
    const std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [stream, line] : lines_) std::fputs(line.c_str(), stream);
    std::fflush(stdout);
    std::fflush(stderr);
    lines_.clear();
  }

 private:
  void add(std::FILE* stream, const std::string& line) {
    if (buffered())
      lines_.emplace_back(stream, prefix_ + line + "\n");
    else
      std::fprintf(stream, "%s\n", line.c_str());
  }
  std::string prefix_;
  std::vector<std::pair<std::FILE*, std::string>> lines_;
};

/// What the options ask for.
struct Request {
  std::vector<fs::path> tracks;
  std::vector<std::pair<fs::path, fs::path>> sketches;  // a sketch and its landmarks
  fs::path out;
  std::vector<std::string> sources;  // --database
  std::optional<FrameIndex> neutral;  // --neutral-frame N; none: auto
  std::vector<std::pair<std::string, FrameIndex>> known;  // --expression-frames LABEL=N
  std::string levels, deformation;
  netsketch::TransferSettings settings;
  bool fixed_k = false;  // --k N --lambda L (else level 2 selects them)
  long max_frames = 0;   // 0: every track line
};

/// One performance: the track's frames (up to --max-frames) and level 1's source examples (the
/// neutral and the known-expression frames, as lines of `frames`), with the report lines that
/// say which they are.
struct Performance {
  fs::path path;
  std::vector<Face> frames;
  std::vector<long> numbers;  // the track's (video) frame numbers
  long neutral_line = 0;
  std::vector<std::pair<std::string, long>> known;  // label, line
  std::vector<std::string> choice;
};

/// One job: a performance animating one sketch into one directory.
struct Job {
  std::string name;  // <track stem>__<sketch stem> in a batch, else empty
  fs::path sketch_path, out;
  const Performance* performance = nullptr;
  Sketch sketch;
  netsketch::TransferInputs<double> inputs;
};

/// What a job measured: its report's numbers and its row of batch.csv.
struct Outcome {
  std::size_t frames = 0;
  long failed = 0;
  double us_per_step = 0, prepare_s = 0, correlation = 0, drift_ours = 0, drift_blanz = 0;
  double largest_source_mouth = 0, largest_target_mouth = 0;
  long folded_frames = 0;  // level 3: frames whose sketch warp folds somewhere (-1: no level 3)
  double largest_lag = 0;  // level 3: the warp's largest feature-point lag / eye distance
};

/// The per-frame measures: performer's and target's mouth opening, and the identity drift on
/// the stable points of ours and of Blanz's displacement transfer.
struct Measures {
  std::vector<double> source_mouth, target_mouth, ours, blanz;

  /// One frame; a frame the source alignment rejects is left out.
  void add(const netsketch::TransferContext<double>& ctx, const Face& frame, const Face& target,
           const Face& target_neutral) {
    Face aligned(2, frame.cols());
    netsketch::Similarity<double, 2> head;
    if (ctx.source.align(frame, aligned, head) != netsketch::Status::ok) return;
    source_mouth.push_back(animate::mouth_opening(aligned));
    target_mouth.push_back(animate::mouth_opening(target));
    const Face transferred = ctx.target_neutral + (aligned - ctx.source.neutral_canonical());
    blanz.push_back(animate::stable_distance(transferred, ctx.target_neutral));
    ours.push_back(animate::stable_distance(target, target_neutral));
  }

  void summarize(Outcome& o) const {
    for (std::size_t i = 0; i < ours.size(); ++i)
      o.drift_ours += ours[i] / double(ours.size()), o.drift_blanz += blanz[i] / double(ours.size());
    o.correlation = animate::correlation(source_mouth, target_mouth);
    for (double m : source_mouth) o.largest_source_mouth = std::max(o.largest_source_mouth, m);
    for (double m : target_mouth) o.largest_target_mouth = std::max(o.largest_target_mouth, m);
  }
};

/// Runs the prepared transfer over every frame of the job, writing its files.
template <typename Transfer>
Outcome animate_all(const Job& job, const netsketch::TransferSettings& settings, Report& report) {
  const Performance& p = *job.performance;
  const auto start = Clock::now();
  Transfer transfer;
  transfer.prepare(job.inputs, settings);
  Outcome outcome;
  outcome.prepare_s = seconds_since(start);
  report.out(formatted("prepared in %.2f s", outcome.prepare_s));
  animate::Writer writer(job.out, job.sketch, job.inputs.target_neutral, Transfer::renders);
  auto out = transfer.make_output();
  // Before the first good frame there is nothing to repeat: start from the target's neutral.
  out.landmarks = job.inputs.target_neutral;
  if constexpr (Transfer::renders) out.sketch_points = job.inputs.sketch_points;
  Measures measures;
  std::optional<animate::WarpCheck> warp;
  if constexpr (Transfer::renders) warp.emplace(transfer.context());
  else outcome.folded_frames = -1;
  double step_seconds = 0;
  for (std::size_t f = 0; f < p.frames.size(); ++f) {
    const auto t0 = Clock::now();
    const netsketch::Status s = transfer.step(p.frames[f], out);
    step_seconds += seconds_since(t0);
    if (s != netsketch::Status::ok) {
      ++outcome.failed;
      report.err(formatted("frame %ld: %s (the last good frame is repeated)", p.numbers[f],
                           netsketch::to_string(s)));
    }
    writer.frame(p.numbers[f], p.frames[f], out.landmarks, out.sketch_points);
    measures.add(transfer.context(), p.frames[f], out.landmarks, job.inputs.target_neutral);
    if (warp && s == netsketch::Status::ok) {
      outcome.folded_frames += warp->folded_points(transfer.frame().face) > 0;
      outcome.largest_lag = std::max(outcome.largest_lag, warp->lag(transfer.frame().face));
    }
    if (!report.buffered() && ((f + 1) % 50 == 0 || f + 1 == p.frames.size()))
      std::fprintf(stderr, "\r  frame %zu / %zu", f + 1, p.frames.size()), std::fflush(stderr);
  }
  if (!report.buffered()) std::fprintf(stderr, "\n");
  writer.finish(p.known, p.neutral_line, p.numbers);
  outcome.frames = p.frames.size();
  outcome.us_per_step = 1e6 * step_seconds / double(p.frames.size());
  measures.summarize(outcome);
  return outcome;
}

template <typename Deformation>
Outcome animate_levels(const Job& job, const Request& r, Report& report) {
  using L1 = StructureLevel<double>;
  using L2 = ComponentLevel<Deformation>;
  using L3 = RenderLevel<double>;
  const netsketch::TransferSettings& s = r.settings;
  if (r.levels == "1") return animate_all<HierarchicalTransfer<L1>>(job, s, report);
  if (r.levels == "1,2") return animate_all<HierarchicalTransfer<L1, L2>>(job, s, report);
  if (r.levels == "1,3") return animate_all<HierarchicalTransfer<L1, L3>>(job, s, report);
  return animate_all<HierarchicalTransfer<L1, L2, L3>>(job, s, report);
}

/// One job from start to end: the performance's choice, the animation, the measures.
Outcome run_job(const Job& job, const Request& r, Report& report) {
  for (const std::string& line : job.performance->choice) report.out(line);
  fs::create_directories(job.out / "frames");
  const Outcome o = r.deformation == "tps"
                        ? animate_levels<netsketch::ThinPlateSpline<double>>(job, r, report)
                        : animate_levels<netsketch::Offset<double>>(job, r, report);
  report.out(formatted("%zu frames, %ld repeated after a failed step; %.1f us per step (the transfer "
                       "alone)", o.frames, o.failed, o.us_per_step));
  report.out(formatted("mouth opening (inner lips / eye distance), target vs source: correlation %.3f",
                       o.correlation));
  report.out(formatted("largest mouth opening: target %.3f, source %.3f", o.largest_target_mouth,
                       o.largest_source_mouth));
  report.out(formatted("identity drift on the stable points (RMS / eye distance): ours %.4f, "
                       "Blanz %.4f", o.drift_ours, o.drift_blanz));
  if (o.folded_frames >= 0)
    report.out(formatted("sketch warp (level 3, eta %g): %ld frames fold somewhere; feature points "
                         "lag by at most %.4f eye distances", r.settings.sketch_regularization,
                         o.folded_frames, o.largest_lag));
  report.out(formatted("wrote %s/frames/*.svg, landmarks.csv, animation.html, contact_sheet.svg, sketch.svg",
                       job.out.string().c_str()));
  return o;
}

/// A track's (video) frame number, as --neutral-frame and --expression-frames give it.
FrameIndex frame_number(const std::string& name, const std::string& text) {
  return examples::parse_value<FrameIndex>(name, text, 0, max_frame_number);
}

/// --expression-frames LABEL=F,...: each label once, each frame once (two labels on one frame
/// would make level 1's weights ambiguous). The labels are checked against the database later.
std::vector<std::pair<std::string, FrameIndex>> parse_known(const std::string& text) {
  const std::string name = "--expression-frames";
  std::vector<std::pair<std::string, FrameIndex>> known;
  for (const std::string& item : examples::split_items(name, text)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument(name + ": expected LABEL=FRAME, got '" + item + "'");
    const std::string label = item.substr(0, eq);
    const FrameIndex frame = frame_number(name + " (" + label + ")", item.substr(eq + 1));
    for (const auto& [l, f] : known) {
      if (l == label) throw std::invalid_argument(name + ": label '" + label + "' is given twice");
      if (f == frame)
        throw std::invalid_argument(name + ": frame " + std::to_string(frame) +
                                    " is given for both '" + l + "' and '" + label + "'");
    }
    known.emplace_back(label, frame);
  }
  return known;
}

/// --levels, --deformation, --k and --lambda, and what a batch refuses.
void check_request(Request& r, const examples::Options& options, const std::string& k,
                   const std::string& lambda) {
  if (options.has("--deformation") && r.levels.find('2') == std::string::npos)
    throw std::invalid_argument("--deformation: level 2's F_i, but --levels " + r.levels +
                                " has no level 2");
  if (options.has("--sketch-smoothing") && r.levels.find('3') == std::string::npos)
    throw std::invalid_argument("--sketch-smoothing: level 3's warp, but --levels " + r.levels +
                                " has no level 3");
  if (r.tracks.size() > 1 && (r.neutral || !r.known.empty()))
    throw std::invalid_argument(
        std::string(r.neutral ? "--neutral-frame" : "--expression-frames") +
        ": frame numbers of one track, but " + std::to_string(r.tracks.size()) +
        " --track files are given (each track chooses its own frames)");
  if (k != "auto" || lambda != "auto") {
    if (k == "auto" || lambda == "auto")
      throw std::invalid_argument("--k and --lambda: give both or neither (auto selects both)");
    if (r.levels.find('2') == std::string::npos)
      throw std::invalid_argument("--k and --lambda: level 2's NET, but --levels " + r.levels +
                                  " has no level 2");
    r.fixed_k = true;
    r.settings.select_component_parameters = false;
    r.settings.component.k =
        examples::parse_value<long>("--k (auto or an integer)", k, 1, eval::ranges::max_k);
    r.settings.component.lambda = examples::parse_value<double>("--lambda (auto or a number)",
                                                                lambda, 0, eval::ranges::max_lambda);
  }
}

Request parse(int argc, char** argv) {
  examples::Options options(argc, argv, usage);
  Request r;
  const std::vector<std::string> tracks = options.get_all("--track");
  const std::vector<std::string> sketches = options.get_all("--sketch");
  const std::vector<std::string> landmarks = options.get_all("--landmarks");
  for (const char* name : {"--track", "--sketch", "--landmarks"})
    if (!options.has(name)) (void)options.required(name);
  if (sketches.size() != landmarks.size())
    throw std::invalid_argument("--sketch and --landmarks pair in order: got " +
                                std::to_string(sketches.size()) + " --sketch and " +
                                std::to_string(landmarks.size()) + " --landmarks");
  r.tracks.assign(tracks.begin(), tracks.end());
  for (std::size_t i = 0; i < sketches.size(); ++i) r.sketches.emplace_back(sketches[i], landmarks[i]);
  r.out = options.required("--out");
  const std::string neutral = options.get("--neutral-frame", "auto");
  if (neutral != "auto") r.neutral = frame_number("--neutral-frame (auto or a frame number)", neutral);
  if (options.has("--expression-frames"))
    r.known = parse_known(options.get("--expression-frames", ""));
  r.levels = options.get_choice("--levels", "1,2,3", {"1", "1,2", "1,3", "1,2,3"});
  r.deformation = options.get_choice("--deformation", "offset", {"offset", "tps"});
  const std::string k = options.get("--k", "auto"), lambda = options.get("--lambda", "auto");
  r.settings.reapply_head_motion = options.get_flag("--reapply-head-motion", false);
  r.settings.sketch_regularization = options.get_double(
      "--sketch-smoothing", r.settings.sketch_regularization, 0, eval::ranges::max_lambda);
  r.max_frames = options.get_int("--max-frames", 0, 1, max_frames_limit);
  (void)options.get("--data", "");  // read by data_dir() below when no --database is given
  r.sources = options.get_all("--database");
  if (r.sources.empty()) {
    const fs::path data = options.data_dir();
    r.sources = {(data / "london").string(),
                  (data / "ict/ict_lm68.txt").string() + ",identities=40,seed=1"};
  }
  options.finish();
  check_request(r, options, k, lambda);
  return r;
}

/// The database, aligned like the performance: head motion removed on the stable points.
Database load_database(const std::vector<std::string>& specs) {
  Database db(netsketch::ibug68(), {}, netsketch::ExpressionAlignment::stable_points);
  for (const std::string& spec : specs)
    examples::while_doing("loading --database '" + spec + "'", [&] {
      for (const auto& pair : netsketch::read_database_source<double>(spec))
        db.add(pair.identity, pair.label, pair.neutral, pair.expression);
    });
  if (db.size() == 0) throw std::invalid_argument("--database: no example pair in the sources given");
  std::string labels;
  for (const auto& l : db.examples().labels()) labels += (labels.empty() ? "" : ", ") + l;
  std::printf("database: %lld pairs (%s)\n", static_cast<long long>(db.size()), labels.c_str());
  return db;
}

/// The options that need the database: --expression-frames' labels must be among its labels,
/// and a fixed --k must not exceed its largest label's pairs.
void check_against_database(const Request& r, const Database& db) {
  const std::vector<std::string> labels = db.examples().labels();
  std::string listed;
  for (const auto& l : labels) listed += (listed.empty() ? "" : ", ") + l;
  for (const auto& [label, frame] : r.known)
    if (std::find(labels.begin(), labels.end(), label) == labels.end())
      throw std::invalid_argument("--expression-frames: '" + label +
                                  "' is not a label of the database (it has: " + listed + ")");
  if (!r.fixed_k) return;
  Eigen::Index largest = 0;
  std::string which;
  for (const auto& l : labels)
    if (const Eigen::Index n = db.examples().with_label(l).size(); n > largest) largest = n, which = l;
  if (r.settings.component.k > largest)
    throw std::invalid_argument("--k: expected at most " + std::to_string(largest) +
                                " (the pairs of the database's largest label, '" + which +
                                "'), got " + std::to_string(r.settings.component.k));
}

/// The line of video frame `number` among the frames read; throws naming the option.
long line_of(const netsketch::Track<double>& track, const Performance& p, const std::string& name,
             FrameIndex number) {
  const Eigen::Index line = track.find(number);
  if (line < 0)
    throw std::invalid_argument(name + ": the track has no frame " + std::to_string(number) +
                                " (frames without a face are absent)");
  if (static_cast<std::size_t>(line) >= p.frames.size())
    throw std::invalid_argument(name + ": frame " + std::to_string(number) +
                                " is beyond --max-frames (the first " +
                                std::to_string(p.frames.size()) + " track lines)");
  return static_cast<long>(line);
}

/// "12 (mirrored), 40 (far_pose), ... (7 in all)": the implausible frames, for the report.
std::string implausible_frames(const Performance& p,
                               const netsketch::FramePlausibility<double>& check) {
  std::string list;
  long count = 0;
  for (std::size_t f = 0; f < p.frames.size(); ++f) {
    const netsketch::FrameVerdict v = check.judge(p.frames[f]);
    if (v == netsketch::FrameVerdict::plausible) continue;
    if (++count <= 5)
      list += (list.empty() ? "" : ", ") + std::to_string(p.numbers[f]) + " (" +
              netsketch::to_string(v) + ")";
  }
  if (count > 5) list += ", ...";
  return count == 0 ? "" : list + " (" + std::to_string(count) + " in all)";
}

/// Level 1's source examples: the neutral frame and the known-expression frames, given or chosen
/// (among the plausible frames only).
void choose_frames(Performance& p, const netsketch::Track<double>& track, const Request& r,
                   const netsketch::ExampleSet<double>& examples) {
  const netsketch::FramePlausibility<double> plausibility = [&] {
    try {
      return netsketch::FramePlausibility<double>(p.frames);
    } catch (const netsketch::invalid_argument& e) {
      throw std::invalid_argument("--track: " + p.path.string() + ": " + e.what());
    }
  }();
  const bool auto_neutral = !r.neutral;
  const std::string implausible = implausible_frames(p, plausibility);
  if (!implausible.empty() && (auto_neutral || r.known.empty()))
    p.choice.push_back("implausible frames, never chosen: " + implausible);
  if (auto_neutral) {
    const Eigen::Index line = netsketch::choose_neutral_frame(p.frames, examples, plausibility);
    if (line < 0)
      throw std::invalid_argument("--track: " + p.path.string() +
                                  " has no plausible frame to be the neutral one");
    p.neutral_line = static_cast<long>(line);
  } else {
    p.neutral_line = line_of(track, p, "--neutral-frame", *r.neutral);
  }
  for (const auto& [label, frame] : r.known)
    p.known.emplace_back(label, line_of(track, p, "--expression-frames (" + label + ")", frame));
  const auto number = [&](long line) { return p.numbers[static_cast<std::size_t>(line)]; };
  if (r.known.empty()) {
    const netsketch::SourceAlignment<double> source(p.frames[static_cast<std::size_t>(p.neutral_line)]);
    const std::vector<std::string> labels = examples.labels();
    for (const auto& c :
         netsketch::choose_expression_frames(source, p.frames, examples, labels, plausibility)) {
      if (c.frame >= 0)
        p.known.emplace_back(c.label, static_cast<long>(c.frame));
      else
        p.choice.push_back(formatted("  %-10s no frame matches (best score %.2f): not used",
                                     c.label.c_str(), c.score));
    }
  }
  const char* how = auto_neutral ? " (chosen: nearest the database's mean neutral face)" : "";
  p.choice.push_back(formatted("neutral frame %ld%s", number(p.neutral_line), how));
  for (const auto& [label, line] : p.known)
    p.choice.push_back(formatted("  %-10s frame %ld%s", label.c_str(), number(line),
                                 r.known.empty() ? " (chosen)" : ""));
}

Performance read_performance(const fs::path& path, const Request& r,
                             const netsketch::ExampleSet<double>& examples) {
  const netsketch::Track<double> track = examples::while_doing(
      "reading --track " + path.string(), [&] { return netsketch::read_track(path); });
  if (track.empty()) throw std::invalid_argument("--track: " + path.string() + " has no frame");
  Performance p;
  p.path = path;
  const Eigen::Index count =
      r.max_frames > 0 ? std::min<Eigen::Index>(r.max_frames, track.size()) : track.size();
  for (Eigen::Index i = 0; i < count; ++i) {
    p.frames.push_back(track.shape(i));
    p.numbers.push_back(static_cast<long>(track.frame(i)));
  }
  choose_frames(p, track, r, examples);
  return p;
}

Sketch read_sketch(const fs::path& sketch, const fs::path& landmarks) {
  return sketch.extension() == ".tem" ? netsketch::read_sketch_tem<double>(sketch, landmarks)
                                      : netsketch::read_sketch_svg<double>(sketch, landmarks);
}

Job make_job(const Performance& p, const Sketch& sketch, const Database& db) {
  Job job;
  job.performance = &p;
  job.sketch = sketch;
  job.inputs.database = &db;
  job.inputs.source_neutral = p.frames[static_cast<std::size_t>(p.neutral_line)];
  for (const auto& [label, line] : p.known) {
    job.inputs.expression_labels.push_back(label);
    job.inputs.source_expressions.push_back(p.frames[static_cast<std::size_t>(line)]);
  }
  job.inputs.target_neutral = sketch.landmarks;
  job.inputs.sketch_points = sketch.stroke_points();
  return job;
}

/// Every track x sketch; in a batch each job writes into OUT/<track stem>__<sketch stem>/.
std::vector<Job> make_jobs(const std::vector<Performance>& performances,
                           const std::vector<Sketch>& sketches, const Database& db,
                           const Request& r) {
  const bool batch = performances.size() * sketches.size() > 1;
  std::vector<Job> jobs;
  std::set<std::string> names;
  for (const Performance& p : performances)
    for (std::size_t s = 0; s < sketches.size(); ++s) {
      Job job = make_job(p, sketches[s], db);
      job.sketch_path = r.sketches[s].first;
      const std::string name = p.path.stem().string() + "__" + job.sketch_path.stem().string();
      if (batch && !names.insert(name).second)
        throw std::invalid_argument("--track, --sketch: two jobs would write into " +
                                    (r.out / name).string() + " (the file names' stems must differ)");
      job.name = batch ? name : "";
      job.out = batch ? r.out / name : r.out;
      jobs.push_back(std::move(job));
    }
  return jobs;
}

void write_batch_csv(const std::vector<Job>& jobs, const std::vector<Outcome>& outcomes,
                     const Request& r) {
  netsketch::CsvTable csv({"track", "sketch", "frames", "failed_steps", "mouth_correlation",
                           "drift_ours", "drift_blanz", "folded_frames", "largest_lag", "us_per_step",
                           "prepare_s"});
  csv.add_comment("netsketch-animate", "one row per job (track x sketch), the measures of its report");
  csv.add_comment("levels", r.levels);
  csv.add_comment("deformation", r.deformation);
  csv.add_comment("sketch smoothing", examples::short_number(r.settings.sketch_regularization));
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Outcome& o = outcomes[i];
    csv.add_row({jobs[i].performance->path.string(), jobs[i].sketch_path.string(), o.frames, o.failed,
                 o.correlation, o.drift_ours, o.drift_blanz, o.folded_frames, o.largest_lag,
                 o.us_per_step, o.prepare_s});
  }
  csv.save(r.out / "batch.csv");
}

/// The jobs on all cores, each job's report printed whole when it ends; then batch.csv.
void run_batch(const std::vector<Job>& jobs, const Request& r) {
  std::printf("batch: %zu jobs (%zu track%s x %zu sketch%s) in parallel, into %s/<track>__<sketch>/\n",
              jobs.size(), r.tracks.size(), r.tracks.size() == 1 ? "" : "s", r.sketches.size(),
              r.sketches.size() == 1 ? "" : "es", r.out.string().c_str());
  std::fflush(stdout);
  std::vector<Outcome> outcomes(jobs.size());
  eval::parallel_for(jobs.size(), [&](std::size_t i) {
    Report report(jobs[i].name);
    try {
      outcomes[i] = run_job(jobs[i], r, report);
    } catch (const std::exception& e) {
      report.flush();
      throw std::runtime_error(jobs[i].name + ": " + e.what());
    }
    report.flush();
  });
  write_batch_csv(jobs, outcomes, r);
  std::printf("wrote %s\n", (r.out / "batch.csv").string().c_str());
}

int run(int argc, char** argv) {
  const Request r = parse(argc, argv);
  const Database db = load_database(r.sources);
  check_against_database(r, db);
  std::vector<Performance> performances(r.tracks.size());
  eval::parallel_for(r.tracks.size(), [&](std::size_t i) {
    performances[i] = read_performance(r.tracks[i], r, db.examples());
  });
  std::vector<Sketch> sketches;
  for (const auto& [sketch, landmarks] : r.sketches) sketches.push_back(read_sketch(sketch, landmarks));
  const std::vector<Job> jobs = make_jobs(performances, sketches, db, r);
  if (jobs.size() > 1) {
    run_batch(jobs, r);
    return 0;
  }
  Report report;
  (void)run_job(jobs.front(), r, report);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {  // one not met by a while_doing that says what it was
    std::fprintf(stderr, "netsketch-animate: error: out of memory while animating\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "netsketch-animate: error: %s\n", e.what());
    return 1;
  }
}
