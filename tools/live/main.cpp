// netsketch-live: a tracker in (OpenSeeFace's UDP packets on a loopback port, or a track file
// replayed as such packets), a sketch animated per packet, and out: a page that draws it as it
// happens (server-sent events, for OBS's browser source or any browser), the Live2D and ARKit
// parameters over VMC, and a record of every frame. Everything on 127.0.0.1.
//
// Built on the C interface (netsketch.h, libnetsketch_c): what a plugin uses is what this runs,
// and the animation is compiled once, in the library.
#include "common/options.hpp"
#include "frame_slot.hpp"
#include "page.hpp"
#include "records.hpp"
#include "replay.hpp"
#include "common/stop_signal.hpp"
#include "common/udp.hpp"

#include <netsketch.h>
#include <netsketch/io/openface_csv.hpp>
#include <netsketch/io/openseeface.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/io/vmc.hpp>
#include <netsketch/pipeline/face_parameters.hpp>
#include <netsketch/pipeline/frame_plausibility.hpp>
#include <netsketch/pipeline/rest_pose.hpp>

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char* const usage =
    "netsketch-live (--rig RIG | --sketch SKETCH --landmarks PTS [--database SOURCE]... [--k K --lambda L])\n"
    "    [--osf-port PORT] [--replay TRACK [--fps F] [--replay-delay S|page]] [--http-port PORT]\n"
    "    [--vmc 127.0.0.1:PORT] [--record DIR] [--idle-exit SECONDS] [--calibration-frames N]\n"
    "    [--smoothing 0|1] [--max-streams N] [--data DIR]\n"
    "  Listens for OpenSeeFace's UDP packets on 127.0.0.1:PORT (--osf-port, default 11573, its\n"
    "  own default). --replay sends a track file (netsketch-animate's --track format, or OpenFace's\n"
    "  FeatureExtraction CSV: a .csv) to that port as OpenSeeFace would, frame number / --fps\n"
    "  (default 25) seconds apart, after --replay-delay seconds (default 1; 'page': when the first\n"
    "  page opens its stream, as for an OBS scene). The first --calibration-frames faces (default\n"
    "  30) choose the performer's rest pose; the page's 'rest pose now' button takes the current\n"
    "  face instead. The page is served on http://127.0.0.1:PORT/ (--http-port, default 8765; 0:\n"
    "  none), to --max-streams pages at once (default 4, at most 16). --vmc sends the ARKit\n"
    "  parameters as VMC blendshapes per frame. --record DIR writes landmarks.csv, parameters.csv,\n"
    "  sketch.csv, packets.csv, page.json, summary.txt and, last, DONE. --idle-exit stops after\n"
    "  that many seconds without a packet (with --replay, counted from its last frame); SIGINT and\n"
    "  SIGTERM stop too (a second one at once); every file is completed.\n"
    "  The rig: a baked --rig (netsketch-bake), or built from --sketch, --landmarks and --database\n"
    "  (default DATA/london and 40 ICT identities) with level 2's --k and --lambda (default: both\n"
    "  cross-validated, seconds more).";


struct Request {
  std::string rig_file, sketch, landmarks;
  std::vector<std::string> database;
  int k = 0;
  double lambda = 0;
  int osf_port = 11573, http_port = 8765, vmc_port = 0;
  std::string replay, record;
  double fps = 25, replay_delay = 1, idle_exit = 0;
  bool replay_on_page = false;  // --replay-delay page: the replay starts when a page opens
  long calibration_frames = 30, max_streams = 4;
  bool smoothing = true;
};

Request parse(int argc, char** argv) {
  examples::Options options(argc, argv, usage);
  Request r;
  if (options.has("--rig")) {
    for (const char* name : {"--sketch", "--landmarks", "--database", "--k", "--lambda"})
      if (options.has(name))
        throw std::invalid_argument(std::string(name) + ": the rig file (--rig) fixes the rig; give one or the other");
    r.rig_file = options.get("--rig", "");
  } else {
    if (!options.has("--sketch") && !options.has("--landmarks"))
      throw std::invalid_argument("expected --rig RIG, or --sketch SKETCH --landmarks PTS\nusage: " + std::string(usage));
    r.sketch = options.required("--sketch");
    r.landmarks = options.required("--landmarks");
    r.database = options.get_all("--database");
    if (r.database.empty()) {
      const fs::path data = options.data_dir();
      r.database = {(data / "london").string(), (data / "ict/ict_lm68.txt").string() + ",identities=40,seed=1"};
    }
    if (options.has("--k") != options.has("--lambda"))
      throw std::invalid_argument("--k and --lambda: give both (level 2's neighbours and weight) or neither");
    r.k = int(options.get_int("--k", 0, 1, 100000));
    r.lambda = options.get_double("--lambda", 0, 0, 1e6);
  }
  r.osf_port = int(options.get_int("--osf-port", 11573, 1, 65535));
  r.http_port = int(options.get_int("--http-port", 8765, 0, 65535));
  if (options.has("--vmc")) r.vmc_port = tools::loopback_port("--vmc", options.get("--vmc", ""));
  r.replay = options.get("--replay", "");
  r.fps = options.get_double("--fps", 25, 1e-3, 1e4);
  if (options.get("--replay-delay", "") == "page") {
    r.replay_on_page = true;
  } else {
    r.replay_delay = options.get_double("--replay-delay", 1, 0, 3600);
  }
  if (r.replay.empty())
    for (const char* name : {"--fps", "--replay-delay"})
      if (options.has(name)) throw std::invalid_argument(std::string(name) + ": only with --replay TRACK");
  r.record = options.get("--record", "");
  r.idle_exit = options.get_double("--idle-exit", 0, 1e-3, 1e6);
  r.calibration_frames = options.get_int("--calibration-frames", 30, 1, 100000);
  r.smoothing = options.get_flag("--smoothing", true);
  r.max_streams = options.get_int("--max-streams", 4, 1, 16);
  options.finish();
  if (r.replay_on_page && r.http_port == 0)
    throw std::invalid_argument("--replay-delay page: starts the replay when a page opens, but --http-port 0 serves none");
  return r;
}

/// --replay's file: an OpenFace FeatureExtraction CSV (.csv; its unsure rows are lost frames), or
/// a track file (netsketch-animate's --track format).
netsketch::Track<double> replay_track(const std::string& file) {
  if (fs::path(file).extension() != ".csv") return netsketch::read_track<double>(fs::path(file));
  netsketch::OpenFaceCsvCounts c;
  netsketch::Track<double> track = netsketch::read_openface_csv<double>(fs::path(file), {}, &c);
  std::printf("netsketch-live: %s: OpenFace CSV, %ld rows: %ld frames, %ld failed (success 0), %ld below confidence "
              "0.8, %ld of other faces\n",
              file.c_str(), c.rows, c.frames, c.failed, c.low_confidence, c.other_faces);
  return track;
}

/// The C interface's handles, released with the object.
struct RigHandle {
  netsketch_rig* rig = nullptr;
  ~RigHandle() { netsketch_rig_release(rig); }
};
struct PerformerHandle {
  netsketch_performer* performer = nullptr;
  ~PerformerHandle() { netsketch_performer_release(performer); }
};

void check(netsketch_status s, const std::string& what, const char* message) {
  if (s != NETSKETCH_OK) throw std::runtime_error(what + ": " + netsketch_status_string(s) + ": " + message);
}

void load_rig(const Request& r, RigHandle& h) {
  char message[1024] = "";
  if (!r.rig_file.empty()) {
    check(netsketch_rig_load(r.rig_file.c_str(), &h.rig, message, sizeof message), "--rig " + r.rig_file, message);
    return;
  }
  std::vector<const char*> database;
  for (const std::string& s : r.database) database.push_back(s.c_str());
  netsketch_rig_sources sources = netsketch_rig_sources_default();
  sources.database = database.data();
  sources.database_count = database.size();
  sources.sketch = r.sketch.c_str();
  sources.landmarks = r.landmarks.c_str();
  sources.k = r.k;
  sources.lambda = r.lambda;
  check(netsketch_rig_build(&sources, &h.rig, message, sizeof message), "the rig (--sketch " + r.sketch + ")", message);
}

double wall_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::system_clock::now().time_since_epoch()).count();
}
double microseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

/// The rig's static description for the page: strokes, the neutral sketch, the parameter names.
std::string rig_json(const std::vector<netsketch_stroke_range>& strokes, const std::vector<float>& neutral_sketch) {
  std::string j = "{\"strokes\":[";
  std::vector<netsketch_stroke_range> ordered = strokes;  // drawn by layer, lower first
  std::stable_sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.layer < b.layer; });
  for (std::size_t i = 0; i < ordered.size(); ++i) {
    const netsketch_stroke_range& s = ordered[i];
    j += (i ? "," : "") + std::string("{\"first\":") + std::to_string(s.first) + ",\"count\":" +
         std::to_string(s.count) + ",\"cubic\":" + (s.cubic_bezier ? "true" : "false") +
         ",\"closed\":" + (s.closed ? "true" : "false") + ",\"width\":";
    netsketch::detail::append_number(j, s.width);
    j += ",\"layer\":" + std::to_string(s.layer) + "}";
  }
  j += "],\"neutral_sketch\":[";
  for (std::size_t i = 0; i < neutral_sketch.size(); ++i) {
    if (i) j += ',';
    netsketch::detail::append_number(j, neutral_sketch[i]);
  }
  j += "],\"parameter_names\":[";
  for (std::size_t i = 0; i < netsketch::face_parameter_names.size(); ++i)
    j += (i ? ",\"" : "\"") + std::string(netsketch::face_parameter_names[i]) + "\"";
  return j + "]}";
}

/// One frame as an event of the page's stream.
std::string frame_event(const live::LiveFrame& f) {
  char head[256];
  std::snprintf(head, sizeof head,
                "data: {\"frame\":%ld,\"state\":\"%s\",\"received_ms\":%.3f,\"animate_us\":%.1f,\"in_out_us\":%.1f,"
                "\"parameters\":[",
                f.number, f.state, f.received_ms, f.animate_us, f.in_out_us);
  std::string e = head;
  for (std::size_t i = 0; i < f.parameters.size(); ++i) {
    if (i) e += ',';
    if (std::isfinite(f.parameters[i])) netsketch::detail::append_number(e, f.parameters[i]);
    else e += "null";  // JSON has no NaN
  }
  e += "],\"sketch\":[";
  char number[32];
  for (std::size_t i = 0; i < f.sketch.size(); ++i) {
    std::snprintf(number, sizeof number, i ? ",%.2f" : "%.2f", double(f.sketch[i]));
    e += number;
  }
  return e + "]}\n\n";
}

/// The page's server on 127.0.0.1: /, /rig.json, /events (the frames), /report (the page's
/// latencies, kept for the summary), /calibrate (the "rest pose now" button).
///
/// Each open stream holds one of the server's threads: the pool has max_streams of them for
/// streams and `other_requests` more, so the page, /report and /calibrate are answered while
/// every stream is open, and a stream beyond max_streams gets 503. Requests must name this
/// server as their Host (127.0.0.1:PORT or localhost:PORT) and, when they carry an Origin, come
/// from its own page: another web page the user has open cannot reach /events or press
/// "rest pose now" (nor can a DNS-rebinding name).
class PageServer {
 public:
  static constexpr long other_requests = 4;

  PageServer(int port, long max_streams, std::string rig, live::FrameSlot& slot)
      : rig_(std::move(rig)), slot_(slot), max_streams_(max_streams), port_(port) {
    const auto threads = std::size_t(max_streams + other_requests);
    server_.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
    server_.set_payload_max_length(4096);  // /report's body; refused before it is read whole
    // One request per connection: a client that keeps its connection open (after a 503, say)
    // must not hold a thread (httplib 0.11 ignores a handler's "Connection: close").
    server_.set_keep_alive_max_count(1);
    server_.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (from_own_page(req)) return httplib::Server::HandlerResponse::Unhandled;
      res.status = 403;
      res.set_content("netsketch-live: only its own page on 127.0.0.1:" + std::to_string(port_) + " is served\n",
                      "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    });
    server_.Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(live::page_html, "text/html; charset=utf-8");
    });
    server_.Get("/rig.json", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(rig_, "application/json");
    });
    server_.Get("/events", [this](const httplib::Request&, httplib::Response& res) { stream(res); });
    server_.Post("/report", [this](const httplib::Request& req, httplib::Response& res) {
      std::lock_guard<std::mutex> lock(mutex_);
      report_ = req.body;
      res.status = 204;
    });
    server_.Post("/calibrate", [this](const httplib::Request&, httplib::Response& res) {
      calibrate_ = true;
      res.status = 204;
    });
    if (!server_.bind_to_port("127.0.0.1", port))
      throw std::runtime_error("--http-port " + std::to_string(port) + ": cannot listen on 127.0.0.1:" +
                               std::to_string(port) + " (in use?)");
  }

  /// Serves from now on (bound already, so every error came before anything was written).
  void start() {
    thread_ = std::thread([this] {
      server_.listen_after_bind();
      listen_returned_ = true;
    });
  }
  PageServer(const PageServer&) = delete;
  PageServer& operator=(const PageServer&) = delete;
  ~PageServer() { stop(); }

  void stop() {
    slot_.close();
    // httplib's stop() does nothing before its thread has started listening: wait for that
    // (or for the thread to have returned), else join() would wait forever.
    if (!thread_.joinable()) return;  // never started
    while (!server_.is_running() && !listen_returned_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    server_.stop();
    thread_.join();
  }
  /// The page's last report (JSON as it sent it), and whether "rest pose now" was pressed since
  /// the last call.
  std::string report() {
    std::lock_guard<std::mutex> lock(mutex_);
    return report_;
  }
  bool take_calibrate_request() { return calibrate_.exchange(false); }
  /// Whether a page has opened its stream (--replay-delay page starts the replay then).
  bool page_connected() const { return connected_; }
  long streams_refused() const { return refused_; }

 private:
  bool from_own_page(const httplib::Request& req) const {
    const std::string host = req.get_header_value("Host");
    const std::string port = ":" + std::to_string(port_);
    if (host != "127.0.0.1" + port && host != "localhost" + port) return false;
    const std::string origin = req.get_header_value("Origin");
    if (!origin.empty() && origin != "http://127.0.0.1" + port && origin != "http://localhost" + port) return false;
    // A browser sends no Origin on another site's <img src=".../events">, but says where the
    // request comes from: only our own page, or the user typing the address, are served.
    const std::string site = req.get_header_value("Sec-Fetch-Site");
    return site.empty() || site == "same-origin" || site == "none";
  }

  void stream(httplib::Response& res) {
    if (streams_.fetch_add(1) >= max_streams_) {
      --streams_;
      ++refused_;
      res.status = 503;
      res.set_content("netsketch-live: too many open pages (--max-streams)\n", "text/plain");
      return;
    }
    connected_ = true;
    res.set_header("Cache-Control", "no-cache");
    auto seen = std::make_shared<std::uint64_t>(0);
    auto frame = std::make_shared<live::LiveFrame>();
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, seen, frame](std::size_t, httplib::DataSink& sink) {
          if (slot_.closed()) return false;
          if (!slot_.wait_newer(*seen, *frame, std::chrono::milliseconds(1000))) {
            if (slot_.closed()) return false;
            const std::string_view idle = ": idle\n\n";  // a comment: keeps the connection (and its check) alive
            return sink.write(idle.data(), idle.size());
          }
          const std::string e = frame_event(*frame);
          return sink.write(e.data(), e.size());
        },
        [this](bool) { --streams_; });
  }

  httplib::Server server_;
  std::string rig_;
  live::FrameSlot& slot_;
  long max_streams_;
  int port_;
  std::atomic<long> streams_{0}, refused_{0};
  std::atomic<bool> calibrate_{false}, connected_{false}, listen_returned_{false};
  std::mutex mutex_;
  std::string report_;
  std::thread thread_;
};

/// A run's per-frame times for the summary: the last `capacity` of them, in a ring sized once (a
/// session of hours neither grows memory nor allocates in the frame loop).
class TimeLog {
 public:
  explicit TimeLog(std::size_t capacity = 1 << 17) : values_(capacity) {}
  void add(double v) noexcept {
    values_[count_ % values_.size()] = v;
    ++count_;
  }
  /// "median 41.0 us, p95 60.2 us, max 230.1 us over 442 frames" (of the last `capacity`).
  std::string quantiles(const char* unit) const {
    std::vector<double> v(values_.begin(), values_.begin() + std::ptrdiff_t(std::min(count_, values_.size())));
    if (v.empty()) return "none";
    std::sort(v.begin(), v.end());
    const auto q = [&](double p) { return v[std::size_t(p * double(v.size() - 1))]; };
    char text[200];
    std::snprintf(text, sizeof text, "median %.1f %s, p95 %.1f %s, max %.1f %s over %zu frames%s", q(0.5), unit, q(0.95),
                  unit, v.back(), unit, v.size(), count_ > values_.size() ? " (the last ones)" : "");
    return text;
  }

 private:
  std::vector<double> values_;
  std::size_t count_ = 0;
};

/// The animation loop and its state.
class Live {
 public:
  explicit Live(const Request& r) : r_(r) {
    load_rig(r, rig_);
    landmarks_ = netsketch_rig_landmark_count(rig_.rig);
    points_ = netsketch_rig_sketch_point_count(rig_.rig);
    if (landmarks_ != 68)
      throw std::runtime_error("the rig has " + std::to_string(landmarks_) + " landmarks; netsketch-live drives iBUG 68 rigs");
    strokes_.resize(netsketch_rig_stroke_count(rig_.rig));
    netsketch_rig_stroke_ranges(rig_.rig, strokes_.data(), strokes_.size());
    neutral_landmarks_.resize(2 * landmarks_);
    neutral_sketch_.resize(2 * points_);
    check(netsketch_rig_neutral(rig_.rig, neutral_landmarks_.data(), landmarks_, neutral_sketch_.data(), points_),
          "the rig's neutral", "");
    parameterizer_.emplace(Eigen::Map<const Eigen::Matrix2Xf>(neutral_landmarks_.data(), 2, 68).cast<double>());
    out_landmarks_ = neutral_landmarks_;
    frame_.sketch = neutral_sketch_;
    settings_ = netsketch_performer_settings_default();
    settings_.smoothing = r.smoothing ? 1 : 0;
  }

  int run() {
    // Everything that can fail comes before the page server starts (whose threads a failure
    // would otherwise have to stop), and the record directory is touched last.
    tools::UdpSocket socket;
    socket.bind_loopback(r_.osf_port, "--osf-port");
    std::optional<tools::UdpSocket> vmc;
    if (r_.vmc_port) vmc.emplace();
    std::unique_ptr<live::Replay> replay;
    if (!r_.replay.empty())
      replay = std::make_unique<live::Replay>(replay_track(r_.replay), r_.fps, r_.replay_on_page ? 0 : r_.replay_delay,
                                              r_.osf_port);
    live::FrameSlot slot(frame_.sketch.size());
    std::optional<PageServer> page;  // bound here, serving only once the record is ready
    if (r_.http_port != 0) page.emplace(r_.http_port, r_.max_streams, rig_json(strokes_, neutral_sketch_), slot);
    std::optional<live::Records> records;  // last: a previous run's record is cleared only now
    if (!r_.record.empty()) records.emplace(r_.record, points_);
    if (page) page->start();
    if (replay && !r_.replay_on_page) replay->start();
    std::printf("netsketch-live: ready: OpenSeeFace packets on 127.0.0.1:%d", r_.osf_port);
    if (page) std::printf(", the page on http://127.0.0.1:%d/", r_.http_port);
    if (vmc) std::printf(", VMC to 127.0.0.1:%d", r_.vmc_port);
    if (replay) std::printf(r_.replay_on_page ? ", the replay when a page opens" : ", the replay started");
    std::printf("\n");
    std::fflush(stdout);

    std::vector<unsigned char> buffer(65536);
    netsketch::OpenSeeFaceFace faces[8];
    Eigen::Matrix<float, 2, 68> face;
    unsigned char vmc_buffer[2048];
    start_ = Clock::now();
    // --idle-exit counts from the last packet, or from when the first one is due.
    last_packet_ = start_ + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(replay && !r_.replay_on_page ? r_.replay_delay : 0));
    const Outputs out{slot, records, vmc, vmc_buffer};
    while (!tools::stop_requested()) {
      if (replay && r_.replay_on_page && !replay_started_ && page && page->page_connected()) {
        replay->start();
        replay_started_ = true;
        last_packet_ = Clock::now();
      }
      const long size = socket.receive(buffer.data(), buffer.size(), 20);
      const Clock::time_point now = Clock::now();
      // A flood: every datagram waiting is read, the newest face animated (an older one would
      // only be shown late), the others counted.
      const netsketch::OpenSeeFaceFace* chosen = nullptr;
      // At most max_drain datagrams a pass: a flood faster than decoding must not starve the
      // timers or a signal; the rest waits for the next pass.
      long drained = 0;
      for (long n = size; n >= 0 && drained < max_drain; n = socket.receive_now(buffer.data(), buffer.size()), ++drained) {
        ++datagrams_;
        const auto d = n <= long(buffer.size()) ? netsketch::decode_openseeface(buffer.data(), std::size_t(n), faces, 8)
                                                : netsketch::OpenSeeFaceDatagram{netsketch::Status::size_mismatch};
        if (d.status != netsketch::Status::ok || d.decoded == 0) {
          ++garbage_;
          continue;
        }
        if (chosen) ++superseded_;
        chosen_copy_ = *pick(faces, d.decoded);
        chosen = &chosen_copy_;
      }
      if (chosen) {
        last_packet_ = now;
        if (chosen->success && netsketch::openseeface_to_ibug68(*chosen, face) == netsketch::Status::ok) {
          last_face_ = now;
          lost_since_.reset();
          animate(face, now, wall_ms(), page ? page->take_calibrate_request() : false);
          emit(out, chosen->time, seconds(now));
        } else {
          ++lost_packets_;
        }
      }
      // The timers, on every pass (a stream of faceless packets must not freeze them).
      const bool replaying = replay && (!replay->finished() || (r_.replay_on_page && !replay_started_));
      if (!replaying && r_.idle_exit > 0 && std::chrono::duration<double>(now - last_packet_).count() >= r_.idle_exit)
        break;
      if (state_ == State::live && !lost_since_ && std::chrono::duration<double>(now - last_face_).count() > lost_after)
        lost_since_ = seconds(now);
      if (lost_since_ && seconds(now) - *lost_since_ <= ease_end() && now - last_lost_emit_ >= lost_tick)
        emit_lost(now, out);
      // "Rest pose now" without a face has nothing to take: said, and dropped (not applied to
      // whatever face comes back later).
      if (lost_since_ && page && page->take_calibrate_request()) {
        std::printf("netsketch-live: rest pose now: no face at the moment, ignored\n");
        std::fflush(stdout);
      }
    }
    if (replay) replay->stop();
    const std::string report = page ? page->report() : "";
    if (page) page->stop();
    const std::string s = summary(report, page ? page->streams_refused() : 0, replay.get());
    if (records) records->finish(report, s);
    std::fputs(s.c_str(), stdout);
    return 0;
  }

 private:
  enum class State { calibrating, live, lost };
  static constexpr double lost_after = 0.1;  // s without a face: the face is lost
  static constexpr std::chrono::milliseconds lost_tick{20};  // the lost face's frames, 50 a second
  static constexpr long max_drain = 1000;                     // datagrams read in one pass

  // Where a frame goes.
  struct Outputs {
    live::FrameSlot& slot;
    std::optional<live::Records>& records;
    std::optional<tools::UdpSocket>& vmc;
    unsigned char* vmc_buffer;
  };

  double seconds(Clock::time_point t) const { return std::chrono::duration<double>(t - start_).count(); }
  double ease_end() const { return settings_.hold_seconds + settings_.ease_seconds + 0.05; }
  // The performer's clock: seconds since start, strictly increasing as the rig requires.
  double performer_time(Clock::time_point t) {
    last_time_ = std::max(seconds(t), last_time_ + 1e-6);
    return last_time_;
  }

  // The face this tool follows: the one it followed before, else the first the tracker found.
  const netsketch::OpenSeeFaceFace* pick(const netsketch::OpenSeeFaceFace* faces, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i)
      if (followed_id_ && faces[i].id == *followed_id_) return &faces[i];
    for (std::size_t i = 0; i < count; ++i)
      if (faces[i].success) return followed_id_ = faces[i].id, &faces[i];
    return count ? &faces[0] : nullptr;
  }

  void animate(const Eigen::Matrix<float, 2, 68>& face, Clock::time_point received, double received_ms,
               bool rest_pose_now) {
    frame_.received_ms = received_ms;
    const double t = performer_time(received);
    if (!performer_.performer) {
      calibrate(face, rest_pose_now);
      frame_.state = "calibrating";
      frame_.animate_us = 0;
    } else {
      if (rest_pose_now) {
        const netsketch_status s = netsketch_performer_recalibrate(performer_.performer, face.data(), 68);
        if (s == NETSKETCH_OK) rest_frame_ = frame_count_, rest_how_ = "marked with 'rest pose now'";
        std::printf("netsketch-live: rest pose now (frame %ld): %s\n", frame_count_, netsketch_status_string(s));
        std::fflush(stdout);
      }
      const Clock::time_point t0 = Clock::now();
      const netsketch_status s = netsketch_performer_step(performer_.performer, face.data(), 68, t, out_landmarks_.data(),
                                                          68, frame_.sketch.data(), points_);
      frame_.animate_us = microseconds(t0, Clock::now());
      if (s != NETSKETCH_OK) ++refused_frames_;
      frame_.state = s == NETSKETCH_OK ? "live" : "held";
      state_ = State::live;
      animate_us_.add(frame_.animate_us);
    }
    measure_parameters();
    frame_.in_out_us = microseconds(received, Clock::now());
    if (performer_.performer) in_out_us_.add(frame_.in_out_us);
  }

  // The first faces choose the rest pose (RestPose over them; "rest pose now" takes the current
  // face instead); the output is the rig's neutral meanwhile. Runs once (about 15 ms, the
  // statistics and the performer's set-up), on the frame that ends calibration.
  void calibrate(const Eigen::Matrix<float, 2, 68>& face, bool rest_pose_now) {
    calibration_.emplace_back(face);
    const long first = frame_count_ - long(calibration_.size()) + 1;
    Eigen::Index rest = -1;
    if (rest_pose_now) {
      rest = Eigen::Index(calibration_.size()) - 1;
      rest_how_ = "marked with 'rest pose now'";
    } else if (long(calibration_.size()) < r_.calibration_frames) {
      return;
    } else {
      try {
        const netsketch::FramePlausibility<float> plausibility(calibration_);
        const netsketch::RestPose<float> pose(calibration_, plausibility);
        rest = netsketch::choose_rest_frame(calibration_, pose);
        rest_how_ = "the most rest-like of frames " + std::to_string(first) + "-" + std::to_string(frame_count_);
      } catch (const std::exception& e) {
        std::printf("netsketch-live: calibration: %s; trying the next %ld faces\n", e.what(), r_.calibration_frames);
      }
    }
    if (rest >= 0) {
      char message[512] = "";
      check(netsketch_performer_create(rig_.rig, calibration_[std::size_t(rest)].data(), 68, &settings_,
                                       &performer_.performer, message, sizeof message),
            "the performer", message);
      rest_frame_ = first + long(rest);
      std::printf("netsketch-live: rest pose: frame %ld (%s)\n", rest_frame_, rest_how_.c_str());
      std::fflush(stdout);
    }
    calibration_.clear();
  }

  void measure_parameters() {
    netsketch::FaceParameters p;
    if (parameterizer_->measure(Eigen::Map<const Eigen::Matrix2Xf>(out_landmarks_.data(), 2, 68), p) == netsketch::Status::ok)
      frame_.parameters = netsketch::to_values(p);
  }

  // No face (lost, or a tracker that stopped): the held, then easing output, until it rests.
  void emit_lost(Clock::time_point now, const Outputs& out) {
    last_lost_emit_ = now;
    if (!performer_.performer) return;
    state_ = State::lost;
    frame_.received_ms = wall_ms();
    const Clock::time_point t0 = Clock::now();
    netsketch_performer_lost(performer_.performer, performer_time(now), out_landmarks_.data(), 68, frame_.sketch.data(),
                             points_);
    frame_.animate_us = microseconds(t0, Clock::now());
    frame_.state = "lost";
    measure_parameters();
    frame_.in_out_us = microseconds(t0, Clock::now());
    emit(out, std::numeric_limits<double>::quiet_NaN(), seconds(now));
  }

  void emit(const Outputs& out, double tracker_time, double received_s) {
    frame_.number = frame_count_++;
    out.slot.publish(frame_);
    if (out.vmc) {
      netsketch::OscWriter osc(out.vmc_buffer, 2048);
      const std::size_t first = netsketch::first_arkit_parameter;
      if (netsketch::write_vmc_blendshapes(osc, netsketch::face_parameter_names.data() + first,
                                           frame_.parameters.data() + first, frame_.parameters.size() - first) ==
          netsketch::Status::ok)
        vmc_sent_ += out.vmc->send_to(out.vmc_buffer, osc.size(), r_.vmc_port) ? 1 : 0;
    }
    if (out.records) out.records->frame(frame_, out_landmarks_.data(), tracker_time, received_s);
  }

  std::string summary(const std::string& page_report, long refused_streams, const live::Replay* replay) const {
    std::string s = "netsketch-live: " + std::to_string(frame_count_) + " frames out from " + std::to_string(datagrams_) +
                    " datagrams (" + std::to_string(garbage_) + " not OpenSeeFace packets, " +
                    std::to_string(superseded_) + " superseded by a newer one, " + std::to_string(lost_packets_) +
                    " without a face, " + std::to_string(refused_frames_) + " frames refused and held)\n";
    if (replay)
      s += "  replay: " + std::to_string(replay->sent()) + " of " + std::to_string(replay->frames()) + " frames sent" +
           (replay->sent() < replay->frames() ? " (stopped before its end)" : "") + "\n";
    s += "  rest pose: " + (rest_frame_ >= 0 ? "frame " + std::to_string(rest_frame_) + " (" + rest_how_ + ")"
                                             : std::string("never chosen")) + "\n";
    s += "  packet in to frame out: " + in_out_us_.quantiles("us") + "\n";
    s += "  the rig's step: " + animate_us_.quantiles("us") + "\n";
    if (vmc_sent_) s += "  VMC bundles sent: " + std::to_string(vmc_sent_) + "\n";
    if (refused_streams) s += "  page streams refused (--max-streams): " + std::to_string(refused_streams) + "\n";
    s += "  the page's last report (packet in to page event): " + (page_report.empty() ? "none" : page_report) + "\n";
    return s;
  }

  const Request& r_;
  RigHandle rig_;
  PerformerHandle performer_;
  netsketch_performer_settings settings_{};
  std::size_t landmarks_ = 0, points_ = 0;
  std::vector<netsketch_stroke_range> strokes_;
  std::vector<float> neutral_landmarks_, neutral_sketch_, out_landmarks_;
  std::optional<netsketch::FaceParameterizer> parameterizer_;
  std::vector<netsketch::Shape<float, Eigen::Dynamic, 2>> calibration_;
  live::LiveFrame frame_;
  netsketch::OpenSeeFaceFace chosen_copy_;
  std::optional<std::int32_t> followed_id_;
  State state_ = State::calibrating;
  std::optional<double> lost_since_;
  Clock::time_point start_, last_packet_, last_face_, last_lost_emit_;
  double last_time_ = -1;
  bool replay_started_ = false;
  std::string rest_how_;
  long frame_count_ = 0, rest_frame_ = -1, datagrams_ = 0, garbage_ = 0, superseded_ = 0, lost_packets_ = 0,
       refused_frames_ = 0, vmc_sent_ = 0;
  TimeLog in_out_us_, animate_us_;
};

}  // namespace

int main(int argc, char** argv) {
  tools::install_stop_signals();  // a first SIGINT/SIGTERM completes every file, a second ends at once
  std::signal(SIGPIPE, SIG_IGN);  // a browser that closed its page is a failed write, not a death
  // A record beyond the file size limit (ulimit -f, as a full disk) is then a failed write that
  // names the file and ends the run with nothing complete-looking left, not a kill mid-file.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    const Request r = parse(argc, argv);
    Live live(r);
    if (tools::stop_requested()) {  // during the rig's set-up: nothing was animated, nothing is written
      std::fprintf(stderr, "netsketch-live: interrupted while preparing the rig; nothing written\n");
      return 130;
    }
    return live.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "netsketch-live: %s\n", e.what());
    return 1;
  }
}
