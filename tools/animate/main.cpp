// netsketch-animate: the main job. A target sketch (a London .tem template or an SVG, with its
// neutral feature points) animated by a real performance track through the three levels of the
// hierarchy (METHOD.md, section 5), written as SVG frames a person can look at. Several tracks
// or sketches make a batch: every track x sketch is a job, and the jobs run on all cores.
#include "common/options.hpp"
#include "common/model_options.hpp"
#include "common/plot.hpp"
#include "frame_choice.hpp"
#include "measures.hpp"
#include "outputs.hpp"
#include "common/rig_options.hpp"

#include <netsketch/io/csv.hpp>
#include <netsketch/io/example_pairs.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/rig_file.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/pipeline/expression_frames.hpp>
#include <netsketch/pipeline/frame_plausibility.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/pipeline/live_transfer.hpp>
#include <netsketch/pipeline/rest_pose.hpp>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>
#include <mutex>
#include <optional>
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
using netsketch::ComponentRefinementLevel;
using netsketch::DisplacementLevel;
using netsketch::HierarchicalTransfer;
using netsketch::RenderLevel;
using netsketch::StructureLevel;

const char* usage =
    "netsketch-animate --track FILE --sketch FILE(.tem|.svg) --landmarks FILE.pts --out DIR\n"
    "    [--database SRC ...] [--method follow|paper] [--neutral-frame auto|database|N]\n"
    "    [--expression-frames LABEL=F,...] [--levels 1,2,3] [--deformation offset|tps]\n"
    "    [--k auto|N] [--lambda auto|L] [--unexplained-motion U,NAME=U,...] [--gain NAME=G,...]\n"
    "    [--head-pose rotation_3d|similarity] [--reapply-head-motion 0|1] [--sketch-smoothing ETA]\n"
    "    [--smoothing 0|1] [--fps F] [--max-frames N] [--data DIR]\n"
    "netsketch-animate --track FILE --rig RIG --out DIR [the performer's options above]\n"
    "  --rig RIG: a rig netsketch-bake wrote (the sketch, the database and every option that\n"
    "  makes the rig: --database, --data, --method, --levels, --deformation, --k, --lambda,\n"
    "  --unexplained-motion, --gain, --head-pose, --reapply-head-motion, --sketch-smoothing, which\n"
    "  are then refused); it animates as the options it was baked with do, with no database files.\n"
    "  SRC: a pair directory or an ICT model file with options (see netsketch-eval; identities 1\n"
    "  to 100000); default the London pairs plus 40 ICT identities x the six basic expressions.\n"
    "  --method: follow (the default: level 1 carries the performer's displacement from the\n"
    "  neutral frame onto the target, level 2 reconstructs each component by NET on the target)\n"
    "  or paper (Yang et al.: level 1 blends known-expression frames, level 2 correspondence maps\n"
    "  then NET; docs/results.md compares them). --unexplained-motion U in [0, 1] (follow, default\n"
    "  0.75): the share of the performer's motion that NET's examples do not explain kept on the\n"
    "  target (0: NET's reconstruction alone, 1: Blanz's transfer); NAME=U sets one component's\n"
    "  (defaults: face_contour=0,nose=0,right_brow=1,left_brow=1; names: right_eye, left_eye,\n"
    "  right_brow, left_brow, nose, mouth, face_contour). --gain\n"
    "  NAME=G (follow, G in [0, 100], default 1): a component's motion from the target's neutral\n"
    "  times G; above 1 it is clamped to how far the target's own examples move that component.\n"
    "  Frame numbers are the track's (video) frame indices (0 to 2^63-1). --neutral-frame auto\n"
    "  (the default) takes, among the frames whose mouth opening is in the track's lowest tenth,\n"
    "  the one nearest the performer's rest face (mouth width and brow height at their medians\n"
    "  over the closed-mouth frames, eye opening at its median over all frames); database the one\n"
    "  nearest the database's mean neutral face (the earlier choice). --expression-frames\n"
    "  smiling=300,surprise=220 (paper only) fixes level 1's known expressions (labels of the\n"
    "  database, each once, on distinct frames); by default every label of the database gets the\n"
    "  frame that best matches its mean expression change. Every automatic choice takes plausible\n"
    "  frames only (no collapsed, mirrored or teleported fit). --levels: 1, 1,2, 1,3 or 1,2,3.\n"
    "  --deformation: level 2's F_i, offset (the\n"
    "  default: a TPS cannot open dlib's coincident closed lips) or tps (the paper's). --k N\n"
    "  --lambda L: level 2's NET, N of each label's nearest pairs (1 to the pairs of the\n"
    "  database's largest label; a label with fewer gives all its pairs), L in [0, 1e6]; give both\n"
    "  or neither. --sketch-smoothing: level 3's eta (TransferSettings::sketch_smoothing) in\n"
    "  [0, 1e6]; 0 follows the feature points exactly but folds strokes where closed lips open.\n"
    "  --head-pose: how the performer's head motion is taken out, rotation_3d (the default of\n"
    "  --method follow: a 3D pose of a mean face's depth, so a head turned out of the image plane\n"
    "  does not skew the sketch; a frame turned beyond about 70 degrees is lost) or similarity\n"
    "  (the paper's 2D alignment, the default of --method paper).\n"
    "  --reapply-head-motion 1 puts the performer's head motion on the sketch; a frame whose head\n"
    "  is scaled beyond [1/4, 4] or moved more than 8 eye distances from the neutral frame's is\n"
    "  then lost. A lost frame's output is the last one held for 0.25 s, then eased to the\n"
    "  target's neutral over 0.5 s; a returning face blends in over 0.2 s. --smoothing 1 (the\n"
    "  default) filters the tracker's landmarks (One Euro, per face region; the report gives the\n"
    "  jitter on still stretches against the unsmoothed output's and the lag); a frame's time is\n"
    "  its frame number / --fps (default 25). --max-frames N (1 to 10^9): the first N track\n"
    "  lines only.\n"
    "  Batch: repeat --track, and --sketch with its --landmarks (paired in order). Every track x\n"
    "  sketch is a job; the jobs run in parallel on all cores, each into\n"
    "  DIR/<track stem>__<sketch stem>/ (the files of a single job), with one row per job in\n"
    "  DIR/batch.csv. Every track gets its own automatic neutral and expression frames\n"
    "  (--neutral-frame and --expression-frames are frame numbers of a single track).\n"
    "  --frame-step N: animate track lines 0, N, 2N, ... and the neutral and known-expression\n"
    "  lines (default 1: every line); the automatic choice still looks at every line.\n"
    "  --frame-svgs all|none|every=N: which animated lines get frames/frame_NNNNN.svg (default\n"
    "  all; every=N: lines 0, N, 2N, ...); animation.html plays those (none: no page). Memory stays\n"
    "  flat in the track's length: the frames are read from the file as they are needed (two or\n"
    "  three times: the track must be a regular file, not a pipe).\n"
    "  Outputs: a run first removes what an earlier run of this tool left in DIR (its own names\n"
    "  only: DONE, landmarks.csv, animation.html, contact_sheet.svg, measures.svg, sketch.svg,\n"
    "  batch.csv, frames/frame_*.svg, and their .partial forms); every file is written as\n"
    "  NAME.partial and renamed when complete; DIR/DONE ('complete: N frames ...') is written last\n"
    "  (in a batch: each job directory's when its job completed, DIR's when every job did).\n"
    "  Without DONE the outputs are not complete. measures.svg plots the performer's and the\n"
    "  sketch's mouth opening and brow raise over the frames. Exit status: 0 complete; 1 on an\n"
    "  error (a write error names the\n"
    "  file), when no frame could be animated (every step failed; failed steps among good ones\n"
    "  are listed and the last good frame repeated), or when a job of a batch failed (the other\n"
    "  jobs still run; batch.csv's status column says which failed and why); 130 after SIGINT,\n"
    "  143 after SIGTERM (the run stops at the next frame; a second signal ends it at once).\n"
    "  A mouth correlation is undefined (batch.csv: empty) when the source's or the target's mouth\n"
    "  opening does not move (standard deviation <= 1e-9 eye distances: rounding noise).";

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
  animate::RigOptions rig;  // the database, --method, --levels, their settings (or the rig file's)
  fs::path rig_file;         // --rig; empty: the rig is prepared from the options
  std::shared_ptr<const netsketch::BakedRig> baked;  // --rig's contents
  std::optional<FrameIndex> neutral;  // --neutral-frame N; none: chosen
  bool database_neutral = false;      // --neutral-frame database (else auto: the rest pose)
  std::vector<std::pair<std::string, FrameIndex>> known;  // --expression-frames LABEL=N
  netsketch::LiveSettings live;  // --smoothing; a lost face is held, then eased to the neutral
  double fps = 25;               // --fps: a frame's time is its number / fps
  long max_frames = 0;   // 0: every track line
  std::string frame_svgs;
  long frame_step = 1;
};

/// The signal that asked the run to stop (SIGINT or SIGTERM), 0 while none did. The passes over
/// a track look at it every frame.
volatile std::sig_atomic_t stop_signal = 0;

/// Notes the signal, and lets a second one end the process at once (its files are then still
/// .partial: none looks complete).
void request_stop(int signal) {
  stop_signal = signal;
  std::signal(signal, SIG_DFL);
}

/// SIGINT and SIGTERM stop the run cleanly, unless the caller made them ignored (as a shell does
/// for a background job). SIGXFSZ is ignored: a write beyond the file size limit then fails
/// with EFBIG, which names the file, instead of killing the process mid-file.
void handle_signals() {
  for (int s : {SIGINT, SIGTERM})
    if (std::signal(s, request_stop) == SIG_IGN) std::signal(s, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
}

/// Thrown where the run stops because a signal asked it to.
struct Interrupted : std::runtime_error {
  explicit Interrupted(int s)
      : std::runtime_error(std::string("interrupted by ") + (s == SIGINT ? "SIGINT" : "SIGTERM")),
        signal(s) {}
  int signal;
};

void stop_if_asked() {
  if (stop_signal != 0) throw Interrupted(stop_signal);
}

/// A track frame level 1 uses as a source example: the neutral or a known expression.
struct SourceFrame {
  std::string label;
  long line = 0, number = 0;  // the track line, the (video) frame number
  Face face;
};

/// One performance: its track, how many of its lines are animated (up to --max-frames), and
/// level 1's source examples, with the report lines that say which they are. The frames stay in
/// the file: each job reads them again as it animates them.
struct Performance {
  fs::path path;
  long frame_count = 0;
  std::optional<netsketch::FramePlausibility<double>> plausibility;  // the track's, for the choice
  SourceFrame neutral;
  std::string neutral_why;  // how the neutral frame was chosen, for the report ("": given)
  std::vector<SourceFrame> known;
  std::vector<std::string> choice;
};

/// One job: a performance animating one sketch into one directory.
struct Job {
  std::string name;  // <track stem>__<sketch stem> in a batch, else empty
  fs::path sketch_path, landmarks_path, out;
  const Performance* performance = nullptr;
  Sketch sketch;
  netsketch::TransferInputs<double> inputs;
  animate::FrameSvgs svgs;
  long frame_step = 1;  // --frame-step
  std::string error;  // why the job cannot run (its track or sketch could not be read), else ""
};

/// How one measure of the face (netsketch::FaceMeasures) follows: the correlation over frames of
/// the performer's (head motion removed) and the target's, and the amplitude (the target's
/// standard deviation over the performer's); nothing when the performer's or the target's does
/// not move.
struct Following {
  std::optional<double> correlation, amplitude;
};

/// What a job measured: its report's numbers and its row of batch.csv.
struct Outcome {
  long frames = 0;
  long failed = 0;
  double us_per_step = 0, prepare_s = 0, identity_ours = 0, identity_blanz = 0;
  Following mouth_opening, mouth_width, brow_height;
  double largest_source_mouth = 0, largest_target_mouth = 0;
  long folded_frames = 0;  // level 3: frames whose sketch warp folds somewhere (-1: no level 3)
  double largest_lag = 0;  // level 3: the warp's largest feature-point lag / eye distance
  std::optional<double> jitter_ratio;  // smoothing: still stretches' jitter over the unsmoothed
  long smoothing_lag = 0;  // smoothing: frames of delay of the mouth opening (0 without)
};

/// The per-frame measures (docs/results.md, "Following the performer"), accumulated as the
/// frames pass: how the target's mouth opening, mouth width and brow height follow the
/// performer's, and the identity distance of ours and of Blanz's displacement transfer.
struct Measures {
  animate::Correlation mouth, width, brow;
  double sum_ours = 0, sum_blanz = 0, largest_source_mouth = 0, largest_target_mouth = 0;
  long count = 0;
  std::optional<Face> first;  // the track's first frame (Blanz's reference)
  animate::Timeline timeline;  // measures.svg

  /// The performer's measures are read after the 2D similarity whatever the transfer's head pose
  /// (--head-pose): the measures are ratios on the tracked frame, so a method that
  /// frontalises the source cannot move the yardstick it is judged by.
  netsketch::SourceAlignment<double> yardstick;

  Measures(const netsketch::SourceAlignment<double>& source, const Face& target_neutral)
      : timeline(netsketch::measure_face(source.neutral_canonical()), netsketch::measure_face(target_neutral)),
        yardstick(source.neutral(), netsketch::ibug68(), netsketch::HeadPoseFit::similarity) {}

  /// One frame; a frame the yardstick's alignment rejects is left out.
  void add(long number, const Face& frame, const Face& target, const Face& target_neutral) {
    if (!first) first = frame;
    Face aligned(2, frame.cols());
    netsketch::Similarity<double, 2> head;
    if (yardstick.align(frame, aligned, head) != netsketch::Status::ok) return;
    const netsketch::FaceMeasures source = netsketch::measure_face(aligned);
    const netsketch::FaceMeasures animated = netsketch::measure_face(target);
    mouth.add(source.mouth_opening, animated.mouth_opening);
    width.add(source.mouth_width, animated.mouth_width);
    brow.add(source.brow_height, animated.brow_height);
    timeline.add(double(number), source, animated);
    largest_source_mouth = std::max(largest_source_mouth, source.mouth_opening);
    largest_target_mouth = std::max(largest_target_mouth, animated.mouth_opening);
    sum_blanz += animate::identity_distance(animate::blanz_transfer(frame, *first, target_neutral),
                                            target_neutral);
    sum_ours += animate::identity_distance(target, target_neutral);
    ++count;
  }

  void summarize(Outcome& o) const {
    if (count > 0)
      o.identity_ours = sum_ours / double(count), o.identity_blanz = sum_blanz / double(count);
    o.mouth_opening = {mouth.value(), mouth.amplitude()};
    o.mouth_width = {width.value(), width.amplitude()};
    o.brow_height = {brow.value(), brow.amplitude()};
    o.largest_source_mouth = largest_source_mouth;
    o.largest_target_mouth = largest_target_mouth;
  }
};

/// measures.svg: the performer's and the sketch's mouth opening and brow raise over the frames,
/// each from its own neutral face: the picture that shows whether the sketch follows.
netsketch::SvgDocument measures_plot(const animate::Timeline& timeline, const Job& job, const Request& r) {
  tools::Series source_open{"performer", "#888888", {}, {}}, target_open{"sketch", "#c0392b", {}, {}};
  tools::Series source_raise{"performer", "#888888", {}, {}}, target_raise{"sketch", "#2471a3", {}, {}};
  for (const animate::Timeline::Sample& s : timeline.samples()) {
    for (tools::Series* series : {&source_open, &target_open, &source_raise, &target_raise})
      series->x.push_back(s.frame);
    source_open.y.push_back(s.source_opening), target_open.y.push_back(s.target_opening);
    source_raise.y.push_back(s.source_raise), target_raise.y.push_back(s.target_raise);
  }
  const std::string every = timeline.stride() > 1 ? formatted(", every %ld frames", timeline.stride()) : "";
  return tools::stacked_plot(
      job.performance->path.filename().string() + " -> " + job.sketch_path.filename().string() + " (--method " + r.rig.method +
          "): change from each face's neutral" + every,
      "track frame",
      {{"mouth opening (eye distances)", {source_open, target_open}},
       {"brow raise (eye distances)", {source_raise, target_raise}}});
}

/// The track file changed between two passes over it (its frames no longer match).
std::runtime_error changed_while_read(const Performance& p, const std::string& what) {
  return std::runtime_error("--track: " + p.path.string() + " changed while it was read (" + what + ")");
}

/// How many failed steps a buffered (batch) report lists one by one: its lines are kept until
/// the job ends, so they must not grow with the track. A single run prints every one.
constexpr long listed_failures = 100;

/// A single run's "\r  frame N / M" line on stderr, ended by a line break however the frame loop
/// ends, so that an error after it starts on its own line.
struct ProgressLine {
  bool shown = false;
  void show(long done, long total) {
    std::fprintf(stderr, "\r  frame %ld / %ld", done, total);
    std::fflush(stderr);
    shown = true;
  }
  ~ProgressLine() {
    if (shown) std::fprintf(stderr, "\n");
  }
};

/// Runs the prepared transfer over every frame of the job, as the track file gives them, writing
/// its files.
template <typename Transfer>
Outcome animate_all(const Job& job, const Request& r, Report& report) {
  const Performance& p = *job.performance;
  const auto start = Clock::now();
  netsketch::LiveTransfer<Transfer> transfer;
  try {
    transfer.prepare(job.inputs, r.rig.settings, r.live);
  } catch (const netsketch::invalid_argument& e) {
    // The target's landmarks are the user's file: name it.
    if (std::string(e.what()).rfind("target neutral:", 0) == 0)
      throw std::invalid_argument((r.baked ? "--rig " : "--landmarks ") + job.landmarks_path.string() + ": " + e.what());
    throw;
  }
  // The same transfer unsmoothed, for the smoothing's measures (not timed).
  std::optional<Transfer> plain;
  if (r.live.smoothing) plain.emplace(transfer.transfer());
  stop_if_asked();
  Outcome outcome;
  outcome.prepare_s = seconds_since(start);
  report.out(formatted("prepared in %.2f s", outcome.prepare_s));
  // What prepare() changed in the user's landmarks, said rather than done silently.
  for (const auto& pair : transfer.transfer().context().target_closed_pairs)
    report.out(formatted("%s %s: points %d and %d crossed by %.4f eye distances (the upper below "
                         "the lower): taken as closed, at their mean height",
                         r.baked ? "--rig" : "--landmarks", job.landmarks_path.string().c_str(), pair.upper, pair.lower, pair.crossing));
  std::vector<std::pair<std::string, long>> known;
  for (const SourceFrame& k : p.known) known.emplace_back(k.label, k.line);
  const auto animated = [&](long line) {
    return line % job.frame_step == 0 || line == p.neutral.line ||
           std::any_of(known.begin(), known.end(), [&](const auto& k) { return k.second == line; });
  };
  animate::Writer writer(job.out, job.sketch, job.inputs.target_neutral, Transfer::renders, job.svgs,
                         animate::key_frames(p.neutral.line, known, p.frame_count, job.frame_step));
  // Before the first good frame the target's neutral face is shown.
  auto out = transfer.make_output();
  auto plain_out = transfer.make_output();
  // The sketch's measures from the neutral the transfer animates (a crossed closing pair closed).
  Measures measures(transfer.transfer().calibration().alignment, transfer.make_output().landmarks);
  animate::SmoothingCheck smoothing(
      (job.inputs.target_neutral.col(45) - job.inputs.target_neutral.col(36)).norm());
  std::optional<animate::WarpCheck> warp;
  if constexpr (Transfer::renders) warp.emplace(transfer.transfer().context());
  else outcome.folded_frames = -1;
  double step_seconds = 0;
  std::string first_failure;
  netsketch::TrackReader<double> track(p.path);
  Face frame(2, p.neutral.face.cols());
  ProgressLine progress;
  for (long line = 0; line < p.frame_count; ++line) {
    stop_if_asked();
    if (!track.next())
      throw changed_while_read(p, "it now ends after " + std::to_string(line) + " frames");
    frame = track.shape();
    if (line == p.neutral.line && frame != p.neutral.face)
      throw changed_while_read(p, "frame " + std::to_string(track.frame()) + " is not the neutral frame read before");
    if (!animated(line)) continue;
    ++outcome.frames;
    const long number = static_cast<long>(track.frame());
    const auto t0 = Clock::now();
    netsketch::Status s = transfer.step(frame, double(number) / r.fps, out);
    step_seconds += seconds_since(t0);
    // Frame numbers increase along a track; one that does not is a time that does not advance.
    if (s == netsketch::Status::invalid_parameter)
      throw std::runtime_error(formatted("--track: %s: frame %ld does not come after the frame before it",
                                         p.path.string().c_str(), number));
    if (s != netsketch::Status::ok) {
      if (outcome.failed == 0) first_failure = formatted("frame %ld: %s", number, netsketch::to_string(s));
      if (!report.buffered() || outcome.failed < listed_failures)
        report.err(formatted("frame %ld: %s (the face is held, then eased to its neutral)", number,
                             netsketch::to_string(s)));
      ++outcome.failed;
    }
    if (plain && plain->step(frame, plain_out) == netsketch::Status::ok && s == netsketch::Status::ok)
      smoothing.add(out.landmarks, plain_out.landmarks);
    writer.frame(line, number, frame, out.landmarks, out.sketch_points);
    measures.add(number, frame, out.landmarks, job.inputs.target_neutral);
    if (warp && s == netsketch::Status::ok) {
      outcome.folded_frames += warp->folded_points(transfer.transfer().frame().face) > 0;
      outcome.largest_lag = std::max(outcome.largest_lag, warp->lag(transfer.transfer().frame().face));
    }
    if (!report.buffered() && ((line + 1) % 50 == 0 || line + 1 == p.frame_count))
      progress.show(line + 1, p.frame_count);
  }
  if (report.buffered() && outcome.failed > listed_failures)
    report.err(formatted("... and %ld more failed steps (not listed)", outcome.failed - listed_failures));
  // Some good frames among failed ones still make an animation (the failures are listed); none
  // would make a still sketch that only looks like a result.
  if (outcome.failed == outcome.frames)
    throw std::runtime_error(formatted("no frame could be animated: all %ld steps failed (the first: %s)",
                                       outcome.failed, first_failure.c_str()));
  writer.finish();
  animate::write_file(job.out / "measures.svg", measures_plot(measures.timeline, job, r).str());
  outcome.us_per_step = 1e6 * step_seconds / double(outcome.frames);
  measures.summarize(outcome);
  if (plain) outcome.jitter_ratio = smoothing.jitter_ratio(), outcome.smoothing_lag = smoothing.lag();
  return outcome;
}

template <typename L1, typename L2>
Outcome animate_levels(const Job& job, const Request& r, Report& report) {
  using L3 = RenderLevel<double>;
  if (r.rig.levels == "1") return animate_all<HierarchicalTransfer<L1>>(job, r, report);
  if (r.rig.levels == "1,2") return animate_all<HierarchicalTransfer<L1, L2>>(job, r, report);
  if (r.rig.levels == "1,3") return animate_all<HierarchicalTransfer<L1, L3>>(job, r, report);
  return animate_all<HierarchicalTransfer<L1, L2, L3>>(job, r, report);
}

/// --method and --deformation: the levels of the transfer.
Outcome animate_method(const Job& job, const Request& r, Report& report) {
  using netsketch::Offset;
  using netsketch::ThinPlateSpline;
  using Follow = DisplacementLevel<double>;
  using Paper = StructureLevel<double>;
  if (r.rig.method == "follow")
    return r.rig.deformation == "tps"
               ? animate_levels<Follow, ComponentRefinementLevel<ThinPlateSpline<double>>>(job, r, report)
               : animate_levels<Follow, ComponentRefinementLevel<Offset<double>>>(job, r, report);
  return r.rig.deformation == "tps"
             ? animate_levels<Paper, ComponentLevel<ThinPlateSpline<double>>>(job, r, report)
             : animate_levels<Paper, ComponentLevel<Offset<double>>>(job, r, report);
}

/// The files a job wrote, for its report's last line.
std::string written_files(const Job& job) {
  const std::string dir = job.out.string();
  if (job.svgs.stride == 0)
    return dir + "/landmarks.csv, contact_sheet.svg, measures.svg, sketch.svg, DONE (no frame SVGs: --frame-svgs none)";
  const std::string which = job.svgs.stride == 1 ? "" : formatted(" (every %ld track lines)", job.svgs.stride);
  return dir + "/frames/*.svg" + which + ", landmarks.csv, animation.html, contact_sheet.svg, measures.svg, sketch.svg, DONE";
}

/// "NAME, target vs source: correlation C, amplitude A", each "undefined (...)" when it is.
void report_following(Report& report, const char* name, const Following& f) {
  const char* still = "undefined (the source's or the target's does not move)";
  report.out(std::string(name) + ", target vs source: correlation " +
             (f.correlation ? formatted("%.3f", *f.correlation) : std::string(still)) +
             ", amplitude " + (f.amplitude ? formatted("%.3f", *f.amplitude) : std::string(still)));
}

/// One job from start to end: the performance's choice, the earlier run's files removed, the
/// animation, the measures, and DONE last.
Outcome run_job(const Job& job, const Request& r, Report& report) {
  for (const std::string& line : job.performance->choice) report.out(line);
  fs::create_directories(job.out);
  if (const long removed = animate::remove_previous_outputs(job.out))
    report.out(formatted("removed %ld files an earlier run left in %s", removed, job.out.string().c_str()));
  const Outcome o = animate_method(job, r, report);
  const std::string of_lines = job.frame_step == 1 ? "" : formatted(" (every %ld of %ld track lines, "
      "and the source frames)", job.frame_step, job.performance->frame_count);
  report.out(formatted("%ld frames%s, %ld failed steps (the face held, then eased to its neutral); %.1f us per step (the "
                       "transfer alone)", o.frames, of_lines.c_str(), o.failed, o.us_per_step));
  report_following(report, "mouth opening (inner lips / eye distance)", o.mouth_opening);
  report_following(report, "mouth width (mouth corners / eye distance)", o.mouth_width);
  report_following(report, "brow height (brows over upper lids / eye distance)", o.brow_height);
  report.out(formatted("largest mouth opening: target %.3f, source %.3f", o.largest_target_mouth,
                       o.largest_source_mouth));
  report.out(formatted("identity distance (rigid points' RMS residual after a similarity / their "
                       "RMS radius): ours %.4f, Blanz %.4f", o.identity_ours, o.identity_blanz));
  if (r.live.smoothing)
    report.out("smoothing (One Euro, per region): jitter on still stretches " +
               (o.jitter_ratio ? formatted("%.2f", *o.jitter_ratio) : std::string("undefined (no still stretch)")) +
               formatted(" of the unsmoothed output's; the mouth opening lags by %ld frames", o.smoothing_lag));
  if (o.folded_frames >= 0)
    report.out(formatted("sketch warp (level 3, eta %g): %ld frames fold somewhere; feature points "
                         "lag by at most %.4f eye distances", r.rig.settings.sketch_smoothing,
                         o.folded_frames, o.largest_lag));
  animate::write_file(job.out / animate::done_marker,
                      formatted("netsketch-animate: complete: %ld frames, %ld failed steps\n",
                                o.frames, o.failed));
  report.out("wrote " + written_files(job));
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

/// What a batch refuses, and --expression-frames with --method follow.
void check_request(const Request& r) {
  if (r.rig.method == "follow" && !r.known.empty())
    throw std::invalid_argument("--expression-frames: level 1's known expressions of --method paper, "
                                "but --method is follow (it needs none)");
  if (r.tracks.size() > 1 && (r.neutral || !r.known.empty()))
    throw std::invalid_argument(
        std::string(r.neutral ? "--neutral-frame" : "--expression-frames") +
        ": frame numbers of one track, but " + std::to_string(r.tracks.size()) +
        " --track files are given (each track chooses its own frames)");
}

/// --rig: the rig file read, its composition and settings taken; every option it fixes refused.
void take_rig(Request& r, examples::Options& options) {
  for (const std::string& name : animate::rig_option_names())
    if (options.has(name))
      throw std::invalid_argument(name + ": the rig file (--rig) fixes it; bake another rig "
                                  "(netsketch-bake) to change it");
  r.rig_file = options.get("--rig", "");
  auto baked = std::make_shared<netsketch::BakedRig>();
  std::string message;
  if (netsketch::read_rig_file(r.rig_file, *baked, message) != netsketch::Status::ok)
    throw std::invalid_argument("--rig: " + message);
  r.rig.method = baked->method, r.rig.levels = baked->levels, r.rig.deformation = baked->deformation;
  r.rig.settings = baked->settings;
  r.baked = std::move(baked);
  r.sketches.emplace_back(r.rig_file, r.rig_file);
}

Request parse(int argc, char** argv) {
  examples::Options options(argc, argv, usage);
  Request r;
  const std::vector<std::string> tracks = options.get_all("--track");
  if (!options.has("--track")) (void)options.required("--track");
  r.tracks.assign(tracks.begin(), tracks.end());
  if (options.has("--rig")) {
    for (const char* name : {"--sketch", "--landmarks"})
      if (options.has(name))
        throw std::invalid_argument(std::string(name) + ": the rig file (--rig) holds the sketch; give one or the other");
    take_rig(r, options);
  } else {
    const std::vector<std::string> sketches = options.get_all("--sketch");
    const std::vector<std::string> landmarks = options.get_all("--landmarks");
    for (const char* name : {"--sketch", "--landmarks"})
      if (!options.has(name)) (void)options.required(name);
    if (sketches.size() != landmarks.size())
      throw std::invalid_argument("--sketch and --landmarks pair in order: got " +
                                  std::to_string(sketches.size()) + " --sketch and " +
                                  std::to_string(landmarks.size()) + " --landmarks");
    for (std::size_t i = 0; i < sketches.size(); ++i) r.sketches.emplace_back(sketches[i], landmarks[i]);
    r.rig = animate::parse_rig_options(options);
  }
  r.out = options.required("--out");
  const std::string neutral = options.get("--neutral-frame", "auto");
  r.database_neutral = neutral == "database";
  if (neutral != "auto" && neutral != "database")
    r.neutral = frame_number("--neutral-frame (auto, database or a frame number)", neutral);
  if (options.has("--expression-frames"))
    r.known = parse_known(options.get("--expression-frames", ""));
  r.live.smoothing = options.get_flag("--smoothing", true);
  r.fps = options.get_double("--fps", 25, 1e-3, 1e6);
  r.max_frames = options.get_int("--max-frames", 0, 1, max_frames_limit);
  r.frame_svgs = options.get("--frame-svgs", "all");  // checked by frame_svgs()
  r.frame_step = options.get_int("--frame-step", 1, 1, max_frames_limit);
  options.finish();
  check_request(r);
  return r;
}

/// --frame-svgs: all, none, or every=N (N >= 1).
animate::FrameSvgs frame_svgs(const std::string& text) {
  if (text == "all") return {1};
  if (text == "none") return {0};
  if (text.rfind("every=", 0) == 0)
    return {examples::parse_value<long>("--frame-svgs every=N", text.substr(6), 1, max_frames_limit)};
  throw std::invalid_argument("--frame-svgs: expected all, none or every=N (N >= 1), got '" + text + "'");
}

/// The track is read more than once (the frame choice, then each job's animation), which a pipe
/// or a terminal cannot be: only a regular file is accepted. A missing file is the reader's
/// error (it names the file).
void require_regular_file(const fs::path& path) {
  if (fs::exists(path) && !fs::is_regular_file(path))
    throw std::invalid_argument("--track: " + path.string() + " is not a regular file (the track "
                                "is read two or three times, which a pipe cannot be: save it to a "
                                "file first)");
}

/// A frame an option names by its number, looked for in the first pass.
struct WantedFrame {
  std::string option;  // the option and, for an expression frame, its label
  long number;
  SourceFrame* into;
  bool found = false;
};

/// The frames --neutral-frame and --expression-frames name (checked as numbers before any read).
std::vector<WantedFrame> wanted_frames(Performance& p, const Request& r) {
  if (r.neutral) p.neutral.number = static_cast<long>(*r.neutral);
  for (const auto& [label, frame] : r.known) {
    SourceFrame k;
    k.label = label;
    k.number = static_cast<long>(frame);
    p.known.push_back(std::move(k));
  }
  std::vector<WantedFrame> wanted;
  if (r.neutral) wanted.push_back({"--neutral-frame", p.neutral.number, &p.neutral});
  for (SourceFrame& k : p.known)
    wanted.push_back({"--expression-frames (" + k.label + ")", k.number, &k});
  return wanted;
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
  animate::check_k_against_database(r.rig, db);
}

/// Frames of the track that FramePlausibility learns its statistics from: the first ones, up
/// to this many (within --max-frames). Bounded, so memory stays flat in the track's length; the
/// shipped tracks (at most 1337 frames) are judged from all their frames.
constexpr long plausibility_sample_frames = 16384;

/// Pass 0: the first frames of the track, which the plausibility check and the rest pose learn
/// the track's statistics from.
std::vector<Face> track_sample(const Performance& p, long limit) {
  std::vector<Face> sample;
  netsketch::TrackReader<double> track(p.path);
  while (static_cast<long>(sample.size()) < std::min(limit, plausibility_sample_frames) &&
         track.next())
    sample.push_back(track.shape());
  if (sample.empty()) throw std::invalid_argument("--track: " + p.path.string() + " has no frame");
  return sample;
}

/// A library constructor's invalid_argument, with the track named.
template <typename Make>
auto of_track(const Performance& p, Make make) {
  try {
    return make();
  } catch (const netsketch::invalid_argument& e) {
    throw std::invalid_argument("--track: " + p.path.string() + ": " + e.what());
  }
}

/// The automatic neutral frame by default: the frame nearest the performer's rest face
/// (netsketch::RestPose), the first of equal ones, as the pass reads the track.
struct RestChoice {
  explicit RestChoice(netsketch::RestPose<double> pose) : rest(std::move(pose)) {}
  netsketch::RestPose<double> rest;
  long line = -1, number = -1;
  double distance = std::numeric_limits<double>::infinity();
  Face face;
  void add(long l, long n, const Face& f) {
    const double d = rest.distance(f);
    if (d < distance) line = l, number = n, distance = d, face = f;
  }
  /// Why this frame: its measures against the rest values.
  std::string why() const {
    const netsketch::FaceMeasures m = rest.measure(face), at = rest.rest();
    return formatted(" (chosen: nearest the performer's rest face: mouth opening %.3f (rest %.3f), "
                     "width %.3f (%.3f), brow height %.3f (%.3f), eye opening %.3f (%.3f); "
                     "distance %.2f spreads^2)", m.mouth_opening, at.mouth_opening, m.mouth_width,
                     at.mouth_width, m.brow_height, at.brow_height, m.eye_opening, at.eye_opening,
                     distance);
  }
};

/// The implausible frames seen in a pass, for the report: "12 (mirrored), 40 (far_pose), ...
/// (7 in all)".
struct ImplausibleFrames {
  std::string list;
  long count = 0;
  void add(long number, netsketch::FrameVerdict v) {
    if (++count <= 5)
      list += (list.empty() ? "" : ", ") + std::to_string(number) + " (" + netsketch::to_string(v) + ")";
    else if (count == 6)
      list += ", ...";
  }
  std::string text() const { return count == 0 ? "" : list + " (" + std::to_string(count) + " in all)"; }
};

/// Pass 1 over the track: how many lines are animated (up to --max-frames), the frames the
/// options name, and the automatic neutral frame. Reads past --max-frames only to tell a named
/// frame beyond it from one the track does not have.
void scan_track(Performance& p, const Request& r, const netsketch::ExampleSet<double>& examples) {
  std::vector<WantedFrame> wanted = wanted_frames(p, r);
  const long limit = r.max_frames > 0 ? r.max_frames : LONG_MAX;
  std::optional<RestChoice> rest;
  {
    const std::vector<Face> sample = track_sample(p, limit);
    p.plausibility.emplace(of_track(p, [&] { return netsketch::FramePlausibility<double>(sample); }));
    if (!r.neutral && !r.database_neutral)
      rest.emplace(of_track(p, [&] { return netsketch::RestPose<double>(sample, *p.plausibility); }));
  }
  std::optional<animate::NeutralChoice> neutral;
  if (!r.neutral && r.database_neutral) neutral.emplace(examples, *p.plausibility);
  ImplausibleFrames implausible;
  std::size_t missing = wanted.size();
  netsketch::TrackReader<double> track(p.path);
  for (long line = 0; (line < limit || missing > 0) && track.next(); ++line) {
    stop_if_asked();
    const long number = static_cast<long>(track.frame());
    for (WantedFrame& w : wanted)
      if (!w.found && w.number == number) {
        if (line >= limit)
          throw std::invalid_argument(w.option + ": frame " + std::to_string(number) +
                                      " is beyond --max-frames (the first " + std::to_string(limit) +
                                      " track lines)");
        w.found = true, --missing;
        w.into->line = line, w.into->face = track.shape();
      }
    if (line >= limit) continue;
    p.frame_count = line + 1;
    if (const auto v = p.plausibility->judge(track.shape()); v != netsketch::FrameVerdict::plausible)
      implausible.add(number, v);
    if (neutral) neutral->add(line, number, track.shape());
    if (rest) rest->add(line, number, track.shape());
  }
  // Said when the tool chooses: a frame the user names is taken as named.
  if (implausible.count > 0 && (!r.neutral || r.known.empty()))
    p.choice.push_back("implausible frames, never chosen: " + implausible.text());
  if (p.frame_count == 0) throw std::invalid_argument("--track: " + p.path.string() + " has no frame");
  for (const WantedFrame& w : wanted)
    if (!w.found)
      throw std::invalid_argument(w.option + ": the track has no frame " +
                                  std::to_string(w.number) + " (frames without a face are absent)");
  if (neutral) {
    animate::ChosenFrame c = neutral->choose();
    if (c.line < 0)
      throw std::invalid_argument("--track: " + p.path.string() + " has no plausible frame to be "
                                  "the neutral one");
    p.neutral.line = c.line, p.neutral.number = c.number, p.neutral.face = std::move(c.face);
    p.neutral_why = " (chosen: nearest the database's mean neutral face)";
  }
  if (rest) {
    if (rest->line < 0)
      throw std::invalid_argument("--track: " + p.path.string() + " has no plausible frame to be "
                                  "the neutral one");
    p.neutral.line = rest->line, p.neutral.number = rest->number, p.neutral.face = rest->face;
    p.neutral_why = rest->why();
  }
}

/// Pass 2: every label of the database gets the frame that best matches its mean expression
/// change (choose_expression_frames, in bounded memory).
void choose_expression_frames(Performance& p, const netsketch::ExampleSet<double>& examples,
                              netsketch::HeadPoseFit head_pose) {
  animate::ExpressionChoice choice(p.neutral.face, examples, examples.labels(), *p.plausibility, head_pose);
  netsketch::TrackReader<double> track(p.path);
  for (long line = 0; line < p.frame_count && track.next(); ++line) {
    stop_if_asked();
    choice.add(line, static_cast<long>(track.frame()), track.shape());
  }
  for (animate::ChosenFrame& c : choice.choose()) {
    if (c.line >= 0)
      p.known.push_back({c.label, c.line, c.number, std::move(c.face)});
    else
      p.choice.push_back(formatted("  %-10s no frame matches (best score %.2f): not used",
                                   c.label.c_str(), c.score));
  }
}

/// Level 1's source examples: the neutral frame and the known-expression frames, given or
/// chosen, and the report lines that say which.
Performance read_performance(const fs::path& path, const Request& r,
                             const netsketch::ExampleSet<double>& examples) {
  require_regular_file(path);
  Performance p;
  p.path = path;
  scan_track(p, r, examples);
  if (r.rig.method == "paper" && r.known.empty()) choose_expression_frames(p, examples, r.rig.settings.head_pose);
  p.choice.push_back(formatted("neutral frame %ld%s", p.neutral.number, p.neutral_why.c_str()));
  for (const SourceFrame& k : p.known)
    p.choice.push_back(formatted("  %-10s frame %ld%s", k.label.c_str(), k.number,
                                 r.known.empty() ? " (chosen)" : ""));
  return p;
}

Job make_job(const Performance& p, const Sketch& sketch, const Database& db) {
  Job job;
  job.performance = &p;
  job.sketch = sketch;
  job.inputs.database = &db;
  job.inputs.source_neutral = p.neutral.face;
  for (const SourceFrame& k : p.known) {
    job.inputs.expression_labels.push_back(k.label);
    job.inputs.source_expressions.push_back(k.face);
  }
  job.inputs.target_neutral = sketch.landmarks;
  job.inputs.sketch_points = sketch.stroke_points();
  return job;
}

/// A track or a sketch of a batch, or why it could not be read: a job that needs it fails, the
/// others still run.
template <typename T>
struct Input {
  std::optional<T> value;
  std::string error;
};

/// Every track x sketch; in a batch each job writes into OUT/<track stem>__<sketch stem>/.
std::vector<Job> make_jobs(const std::vector<Input<Performance>>& performances,
                           const std::vector<Input<Sketch>>& sketches, const Database& db,
                           const Request& r) {
  const bool batch = performances.size() * sketches.size() > 1;
  std::vector<Job> jobs;
  std::set<std::string> names;
  for (std::size_t t = 0; t < performances.size(); ++t)
    for (std::size_t s = 0; s < sketches.size(); ++s) {
      const Input<Performance>& p = performances[t];
      Job job = p.value && sketches[s].value ? make_job(*p.value, *sketches[s].value, db) : Job{};
      job.error = !p.error.empty() ? p.error : sketches[s].error;
      job.sketch_path = r.sketches[s].first;
      job.landmarks_path = r.sketches[s].second;
      const std::string name = r.tracks[t].stem().string() + "__" + job.sketch_path.stem().string();
      if (batch && !names.insert(name).second)
        throw std::invalid_argument("--track, --sketch: two jobs would write into " +
                                    (r.out / name).string() + " (the file names' stems must differ)");
      job.name = batch ? name : "";
      job.out = batch ? r.out / name : r.out;
      job.svgs = frame_svgs(r.frame_svgs);
      job.frame_step = r.frame_step;
      jobs.push_back(std::move(job));
    }
  return jobs;
}

/// What became of a job of a batch: its measures, and "ok" or "failed: " and why.
struct JobResult {
  Outcome outcome;
  std::string status;
};

void write_batch_csv(const std::vector<Job>& jobs, const std::vector<JobResult>& results,
                     const Request& r) {
  netsketch::CsvTable csv({"track", "sketch", "frames", "failed_steps", "mouth_correlation",
                           "identity_ours", "identity_blanz", "folded_frames", "largest_lag",
                           "us_per_step", "prepare_s", "mouth_amplitude", "width_correlation",
                           "width_amplitude", "brow_correlation", "brow_amplitude", "jitter_ratio",
                           "smoothing_lag", "status"});
  csv.add_comment("netsketch-animate", "one row per job (track x sketch), the measures of its report");
  csv.add_comment("status", "ok, or failed: why (the measures of a failed job are empty)");
  csv.add_comment("mouth_correlation", "empty when undefined: the source's or the target's mouth does not move (so for every correlation and amplitude)");
  csv.add_comment("method", r.rig.method);
  csv.add_comment("smoothing", r.live.smoothing ? "on (jitter_ratio: still stretches' jitter over the unsmoothed output's; smoothing_lag: frames)" : "off");
  csv.add_comment("levels", r.rig.levels);
  csv.add_comment("deformation", r.rig.deformation);
  csv.add_comment("sketch smoothing", examples::short_number(r.rig.settings.sketch_smoothing));
  const auto optional_field = [](const std::optional<double>& v) {
    return v ? netsketch::CsvField(*v) : netsketch::CsvField("");
  };
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Outcome& o = results[i].outcome;
    // Jobs run track-major: job i is track i / sketches, sketch i % sketches.
    std::vector<netsketch::CsvField> row{r.tracks[i / r.sketches.size()].string(),
                                         jobs[i].sketch_path.string()};
    if (results[i].status == "ok")
      row.insert(row.end(), {o.frames, o.failed, optional_field(o.mouth_opening.correlation),
                             o.identity_ours, o.identity_blanz, o.folded_frames, o.largest_lag,
                             o.us_per_step, o.prepare_s, optional_field(o.mouth_opening.amplitude),
                             optional_field(o.mouth_width.correlation),
                             optional_field(o.mouth_width.amplitude),
                             optional_field(o.brow_height.correlation),
                             optional_field(o.brow_height.amplitude), optional_field(o.jitter_ratio),
                             o.smoothing_lag});
    else
      row.resize(row.size() + 16, netsketch::CsvField(""));
    row.emplace_back(results[i].status);
    csv.add_row(std::move(row));
  }
  animate::write_file(r.out / "batch.csv", csv.str());
}

/// One job of a batch; whatever stops it is its status, and the other jobs still run.
JobResult run_batch_job(const Job& job, const Request& r) {
  Report report(job.name);
  JobResult result;
  try {
    if (!job.error.empty()) throw std::runtime_error(job.error);
    stop_if_asked();
    result.outcome = run_job(job, r, report);
    result.status = "ok";
  } catch (const std::exception& e) {
    result.status = std::string("failed: ") + e.what();
    report.err(std::string("error: ") + e.what());
  }
  report.flush();
  return result;
}

/// The jobs on all cores, each job's report printed whole when it ends; then batch.csv, and DONE
/// when every job completed. Throws when a job failed or a signal stopped the batch.
void run_batch(const std::vector<Job>& jobs, const Request& r) {
  std::printf("batch: %zu jobs (%zu track%s x %zu sketch%s) in parallel, into %s/<track>__<sketch>/\n",
              jobs.size(), r.tracks.size(), r.tracks.size() == 1 ? "" : "s", r.sketches.size(),
              r.sketches.size() == 1 ? "" : "es", r.out.string().c_str());
  std::fflush(stdout);
  std::vector<JobResult> results(jobs.size());
  eval::parallel_for(jobs.size(), [&](std::size_t i) { results[i] = run_batch_job(jobs[i], r); });
  write_batch_csv(jobs, results, r);
  std::printf("wrote %s\n", (r.out / "batch.csv").string().c_str());
  stop_if_asked();
  std::size_t failed = 0;
  for (const JobResult& result : results) failed += result.status != "ok";
  if (failed > 0)
    throw std::runtime_error(formatted("%zu of %zu jobs failed (batch.csv's status column says why)",
                                       failed, jobs.size()));
  animate::write_file(r.out / animate::done_marker,
                      formatted("netsketch-animate: complete: %zu jobs\n", jobs.size()));
}

/// Reads the batch's inputs; an input that cannot be read fails only the jobs that need it.
template <typename T, typename Read>
std::vector<Input<T>> read_inputs(std::size_t count, bool batch, Read read) {
  std::vector<Input<T>> inputs(count);
  eval::parallel_for(count, [&](std::size_t i) {
    if (!batch) return void(inputs[i].value = read(i));
    try {
      inputs[i].value = read(i);
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      inputs[i].error = e.what();
    }
  });
  return inputs;
}

/// What --rig holds, said before the run.
void report_rig(const netsketch::BakedRig& rig, const fs::path& file) {
  std::string sources;
  for (const std::string& s : rig.sources) sources += (sources.empty() ? "" : ", ") + s;
  std::printf("rig: %s (baked by %s from %s): --method %s --levels %s --deformation %s, %lld pairs\n",
              file.string().c_str(), rig.writer.c_str(), sources.c_str(), rig.method.c_str(),
              rig.levels.c_str(), rig.deformation.c_str(), static_cast<long long>(rig.database.size()));
}

int run(int argc, char** argv) {
  const Request r = parse(argc, argv);
  (void)frame_svgs(r.frame_svgs);  // checked before the run
  if (r.frame_step < 1)
    throw std::invalid_argument("--frame-step: expected an integer >= 1, got " + std::to_string(r.frame_step));
  const bool batch = r.tracks.size() * r.sketches.size() > 1;
  fs::create_directories(r.out);
  if (const long removed = animate::remove_previous_outputs(r.out))
    std::printf("removed %ld files an earlier run left in %s\n", removed, r.out.string().c_str());
  std::optional<Database> loaded;
  if (r.baked) report_rig(*r.baked, r.rig_file);
  else loaded.emplace(animate::load_database(r.rig.sources));
  const Database& db = r.baked ? r.baked->database : *loaded;
  check_against_database(r, db);
  stop_if_asked();
  const auto performances = read_inputs<Performance>(r.tracks.size(), batch, [&](std::size_t i) {
    return read_performance(r.tracks[i], r, db.examples());
  });
  const auto sketches = read_inputs<Sketch>(r.sketches.size(), batch, [&](std::size_t i) {
    if (r.baked) return r.baked->sketch;
    return netsketch::read_sketch<double>(r.sketches[i].first, r.sketches[i].second);
  });
  const std::vector<Job> jobs = make_jobs(performances, sketches, db, r);
  if (batch) {
    run_batch(jobs, r);
    return 0;
  }
  Report report;
  (void)run_job(jobs.front(), r, report);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  handle_signals();
  try {
    return run(argc, argv);
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "\nnetsketch-animate: %s: stopped; the outputs are incomplete (no %s "
                 "written)\n", e.what(), animate::done_marker);
    return 128 + e.signal;
  } catch (const std::bad_alloc&) {  // one not met by a while_doing that says what it was
    std::fprintf(stderr, "netsketch-animate: error: out of memory while animating\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "netsketch-animate: error: %s\n", e.what());
    return 1;
  }
}
