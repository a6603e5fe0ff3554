// netsketch-track: the video front end. Reads a video with OpenCV, finds the face in each frame
// with dlib's frontal face detector (HOG), fits dlib's 68-point shape predictor and writes a
// netsketch track (io/track.hpp): one line `frame x0 y0 ... x67 y67` per frame with a face,
// frame the 0-based index in the video, frames without a face absent. The same format as
// ../shared/data/tracks/*.lm68.txt, which this reproduces exactly with the default settings
// (face_tracker.cpp says how; tools/track/check_track.cmake checks it). Errors exit with 1.
// Live: --camera N reads a webcam instead (--camera-replay VIDEO plays a video as one), and
// --osf 127.0.0.1:PORT sends each face as an OpenSeeFace packet as it is tracked (what
// netsketch-live reads), a video at its own frame rate (--pace). --out is written as
// FILE.partial and renamed when complete.
//
//   netsketch-track (VIDEO | --camera N | --camera-replay VIDEO) (--out FILE | --osf 127.0.0.1:PORT)...
//                   [--predictor PATH]
//                   [--every N] [--max-frames N] [--upsample N]
#include <netsketch/io/openseeface.hpp>
#include <netsketch/io/track.hpp>

#include "common/atomic_file.hpp"
#include "common/stop_signal.hpp"
#include "common/udp.hpp"
#include "face_tracker.hpp"

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <optional>
#include <thread>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#ifndef NETSKETCH_DLIB_PREDICTOR
#define NETSKETCH_DLIB_PREDICTOR "/usr/share/dlib/shape_predictor_68_face_landmarks.dat"
#endif

namespace {

const char* const usage =
    "netsketch-track (VIDEO | --camera N | --camera-replay VIDEO)\n"
    "                (--out FILE | --osf 127.0.0.1:PORT [--pace video|none])...\n"
    "                [--predictor PATH] [--every N] [--max-frames N] [--upsample N]\n"
    "  VIDEO            any video OpenCV can read (FFmpeg backend)\n"
    "  --camera N       a camera instead (OpenCV's V4L2 device /dev/videoN), until SIGINT or\n"
    "                   --max-frames\n"
    "  --camera-replay VIDEO  a video read as a camera delivers frames: in real time at its\n"
    "                   frame rate, the tracker taking the newest and missing the rest, numbered\n"
    "                   by the time read, until its end, SIGINT or --max-frames (to rehearse a\n"
    "                   live set-up, or to try the camera path without a camera)\n"
    "  --out FILE       the track to write: one line 'frame x0 y0 ... x67 y67' per frame with a\n"
    "                   face (0-based frame index; frames without a face are absent); written\n"
    "                   at the end, also after SIGINT with a camera (a video interrupted writes\n"
    "                   nothing)\n"
    "  --osf HOST:PORT  send each face as an OpenSeeFace packet to 127.0.0.1:PORT as it is\n"
    "                   tracked (netsketch-live --osf-port PORT reads it)\n"
    "  --pace video|none  with --osf and a VIDEO: video (the default) sends at the video's own\n"
    "                   frame rate, skipping a frame the tracker has no time for, as a live\n"
    "                   tracker would; none tracks every frame as fast as it can\n"
    "  --predictor PATH dlib's 68-point shape predictor (default " NETSKETCH_DLIB_PREDICTOR
    ",\n"
    "                   installed by the Debian package libdlib-data)\n"
    "  --every N        track every N-th frame only (frames 0, N, 2N, ...; default 1)\n"
    "  --max-frames N   read at most the first N frames of the video (default: all)\n"
    "  --upsample N     enlarge each frame 2^N times before detecting, to find smaller faces\n"
    "                   (0 to 3; default 1, which reproduces the shipped tracks; 0 is ~3x faster\n"
    "                   and finds only faces larger than about 80 x 80 pixels)";

constexpr long progress_every = 50;  // frames read between two progress lines

struct Settings {
  std::filesystem::path video;
  std::optional<int> camera;  // --camera N
  std::filesystem::path camera_replay;  // --camera-replay VIDEO
  int osf_port = 0;           // --osf 127.0.0.1:PORT
  bool pace = true;           // --pace video|none
  std::filesystem::path out;
  std::filesystem::path predictor = NETSKETCH_DLIB_PREDICTOR;
  long every = 1;
  long max_frames = std::numeric_limits<long>::max();
  unsigned upsample = 1;
};

/// A bad command line: the message, then the usage.
struct usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

long parse_count(const std::string& option, const std::string& text, long min) {
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || v < min)
    throw usage_error(option + ": expected an integer >= " + std::to_string(min) + ", got '" +
                      text + "'");
  return v;
}

Settings parse_arguments(int argc, char** argv) {
  Settings s;
  bool have_out = false, have_video = false;
  std::vector<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::printf("usage: %s\n", usage);
      std::exit(0);
    }
    if (arg.rfind("--", 0) != 0) {
      if (have_video)
        throw usage_error("unexpected argument '" + arg + "' (the video is '" + s.video.string() +
                          "')");
      s.video = arg;
      have_video = true;
      continue;
    }
    if (arg != "--out" && arg != "--predictor" && arg != "--every" && arg != "--max-frames" &&
        arg != "--upsample" && arg != "--camera" && arg != "--camera-replay" && arg != "--osf" &&
        arg != "--pace")
      throw usage_error("unknown option " + arg);
    for (const auto& o : seen)
      if (o == arg) throw usage_error(arg + ": given twice, expected once");
    seen.push_back(arg);
    if (i + 1 >= argc) throw usage_error(arg + ": missing value");
    const std::string value = argv[++i];
    if (arg == "--out") {
      if (value.empty()) throw usage_error("--out: expected a file name, got ''");
      s.out = value;
      have_out = true;
    } else if (arg == "--camera") {
      const long n = parse_count(arg, value, 0);
      if (n > 99) throw usage_error("--camera: expected a device number in [0, 99], got '" + value + "'");
      s.camera = int(n);
    } else if (arg == "--camera-replay") {
      if (value.empty()) throw usage_error("--camera-replay: expected a video file, got ''");
      s.camera_replay = value;
    } else if (arg == "--pace") {
      if (value != "video" && value != "none") throw usage_error("--pace: expected video or none, got '" + value + "'");
      s.pace = value == "video";
    } else if (arg == "--osf") {
      try {
        s.osf_port = tools::loopback_port("--osf", value);
      } catch (const std::invalid_argument& e) {
        throw usage_error(e.what());
      }
    } else if (arg == "--predictor") {
      s.predictor = value;
    } else if (arg == "--every") {
      s.every = parse_count(arg, value, 1);
    } else if (arg == "--max-frames") {
      s.max_frames = parse_count(arg, value, 1);
    } else {  // --upsample: each level doubles both sides; 3 (64x the pixels) is plenty
      const long n = parse_count(arg, value, 0);
      if (n > 3)
        throw usage_error("--upsample: expected an integer in [0, 3], got '" + value + "'");
      s.upsample = static_cast<unsigned>(n);
    }
  }
  const int sources = int(have_video) + int(s.camera.has_value()) + int(!s.camera_replay.empty());
  if (sources != 1)
    throw usage_error(sources == 0 ? "missing the VIDEO argument (or --camera N, or --camera-replay VIDEO)"
                                   : "a VIDEO, --camera and --camera-replay: give one of them");
  if (!have_out && s.osf_port == 0) throw usage_error("--out FILE or --osf 127.0.0.1:PORT: required (or both)");
  for (const auto& o : seen)
    if (o == "--pace" && (s.osf_port == 0 || s.camera || !s.camera_replay.empty()))
      throw usage_error("--pace: only for a VIDEO sent with --osf (a camera has its own pace)");
  return s;
}

int run(const Settings& s) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();

  // The cheap checks first, then the 100 MB predictor.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(s.predictor, ec))
    throw std::runtime_error(
        "shape predictor not found: " + s.predictor.string() +
        (s.predictor == NETSKETCH_DLIB_PREDICTOR
             ? std::string(" (the Debian package libdlib-data installs it: apt-get install "
                           "libdlib-data; or pass --predictor PATH)")
             : std::string(" (given with --predictor; the default, " NETSKETCH_DLIB_PREDICTOR
                           ", is installed by the Debian package libdlib-data)")));
  // A camera, or a file: the VIDEO, or one replayed as a camera (which then has a camera's
  // pace, frame numbers and end).
  const bool replay = !s.camera_replay.empty();
  const bool live = s.camera || replay;
  const std::filesystem::path file = replay ? s.camera_replay : s.video;
  const char* const file_option = replay ? "--camera-replay: " : "";
  if (!s.camera && !std::filesystem::is_regular_file(file, ec))
    throw std::runtime_error(file_option + ("cannot open the video " + file.string()) + ": no such file");
  const std::string source = s.camera ? "camera " + std::to_string(*s.camera) : file.string();
  // OpenCV and FFmpeg log their own lines for an unreadable file ("moov atom not found"); our
  // message says it once. OPENCV_FFMPEG_LOGLEVEL set by the user still wins (debugging).
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
#ifdef _WIN32
  if (!std::getenv("OPENCV_FFMPEG_LOGLEVEL")) _putenv_s("OPENCV_FFMPEG_LOGLEVEL", "-8");
#else
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // AV_LOG_QUIET
#endif
  // A file through FFmpeg only, never the other backends: the shipped tracks were decoded by
  // it, and a GStreamer fallback would decode differently (or fill stderr with its own errors).
  // A camera through V4L2, Linux's own interface.
  cv::VideoCapture video;
  if (s.camera) video.open(*s.camera, cv::CAP_V4L2);
  else video.open(file.string(), cv::CAP_FFMPEG);
  // A camera's newest frame, not its oldest buffered one: tracking (about 10 frames/s at
  // --upsample 1, 28 at 0) is slower than most cameras, and a queue would only add latency.
  if (s.camera && video.isOpened() && !video.set(cv::CAP_PROP_BUFFERSIZE, 1))
    std::fprintf(stderr, "netsketch-track: camera %d: its driver keeps its own frame queue (CAP_PROP_BUFFERSIZE "
                         "refused): expect a few frames of latency\n", *s.camera);
  if (!video.isOpened())
    throw std::runtime_error(s.camera ? "--camera " + std::to_string(*s.camera) + ": cannot open /dev/video" +
                                            std::to_string(*s.camera) + " (no such camera, or it is in use)"
                                      : file_option + ("cannot open the video " + file.string()) +
                                            " (OpenCV's FFmpeg backend cannot read it)");
  const double fps = video.get(cv::CAP_PROP_FPS);
  const auto reported = s.camera ? 0L : static_cast<long>(video.get(cv::CAP_PROP_FRAME_COUNT));  // an estimate
  // A replayed camera, like a camera, delivers an unknown share of the video's frames.
  const long expected = reported > 0 && !replay ? std::min(reported, s.max_frames) : 0;
  const int width = static_cast<int>(video.get(cv::CAP_PROP_FRAME_WIDTH));
  const int height = static_cast<int>(video.get(cv::CAP_PROP_FRAME_HEIGHT));

  // Opened now as FILE.partial, renamed when complete: a bad --out fails before minutes of
  // tracking, and a run that fails or is interrupted leaves no track that looks complete (a
  // track already there stays as it was).
  std::optional<tools::AtomicFile> out;
  if (!s.out.empty()) out.emplace(s.out);
  std::optional<tools::UdpSocket> osf;
  if (s.osf_port) osf.emplace();

  track::FaceTracker tracker(s.predictor, s.upsample);

  std::fprintf(stderr, "netsketch-track: %s: %dx%d, %.6g fps, %s frames; upsample %u%s%s\n", source.c_str(), width,
               height, fps, reported > 0 ? std::to_string(reported).c_str() : "an unknown number of", s.upsample,
               s.every > 1 ? (", one frame in " + std::to_string(s.every)).c_str() : "",
               s.osf_port ? (", OpenSeeFace packets to 127.0.0.1:" + std::to_string(s.osf_port)).c_str() : "");
  // A video sent live is paced (--pace video, the default with --osf), and so is a replayed
  // camera: frame i is due at i / fps, and one whose successor is already due when the tracker
  // is free again is skipped (decoded, not tracked), as a camera that keeps only its newest frame
  // drops them, so the packets never fall behind the video. --pace none tracks every frame as
  // fast as it can.
  const double frame_rate = fps > 0 ? fps : 30;
  const bool paced = (s.osf_port && !s.camera && fps > 0 && s.pace) || replay;
  const auto at = [](double seconds) {
    return std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(seconds));
  };
  netsketch::OpenSeeFaceFace packet_face;
  packet_face.success = true;
  packet_face.has_features = true;
  packet_face.right_eye_open = packet_face.left_eye_open = 1;  // not measured here
  packet_face.confidence.fill(1);
  unsigned char packet[netsketch::openseeface_face_bytes];
  long sent = 0;

  std::vector<netsketch::Track<double>::FrameIndex> frames;
  std::vector<double> xy;
  cv::Mat frame;
  track::Landmarks landmarks{};
  long read = 0, tracked = 0, with_face = 0, several = 0, late = 0;
  // The video's frame index. A file's frames are each read in turn (position == read); a replayed
  // camera passes over the frames it missed, which a camera never delivers: they count in
  // neither `read` nor --max-frames, and --every counts the delivered ones, as with --camera.
  long position = 0;
  std::int64_t last_number = -1;
  const auto seconds_since = [](clock::time_point t) {
    return std::chrono::duration<double>(clock::now() - t).count();
  };
  const auto per_second = [](long n, double seconds) {
    return seconds > 0 ? static_cast<double>(n) / seconds : 0.0;
  };
  const auto track_start = clock::now();
  while (read < s.max_frames && !tools::stop_requested()) {
    const long index = position;
    bool wanted = (replay ? read : index) % s.every == 0;
    bool missed = false;  // a replayed camera's frame whose successor is already due
    bool skipped = false;  // a paced video's wanted frame, too late to track
    if (paced) {
      const auto due = track_start + at(double(index) / frame_rate);
      if (clock::now() < due) std::this_thread::sleep_until(due);
      else if (clock::now() - due > at(1 / frame_rate)) {
        if (replay) missed = true;
        else if (wanted) wanted = false, skipped = true;
      }
    }
    // A skipped frame is demuxed and decoded (the next one needs it) but not converted to BGR.
    if (!(wanted && !missed ? video.read(frame) && !frame.empty() : video.grab())) break;
    ++position;
    late += missed || skipped;  // counted once the frame is known to exist
    if (missed) continue;
    const double read_at = seconds_since(track_start);
    ++read;
    if (!wanted) continue;
    ++tracked;
    if (frame.type() != CV_8UC3)
      throw std::runtime_error(source + ": frame " + std::to_string(index) + " is not 8-bit BGR (OpenCV type " +
                               std::to_string(frame.type()) + ")");
    const std::size_t faces = tracker.track(frame, landmarks);
    if (faces > 0) {
      ++with_face;
      if (faces > 1) ++several;
      // A camera's frames are numbered by the time they were read (x its frame rate), so the
      // track it writes replays at the pace it was taken, gaps where frames were not tracked.
      const std::int64_t number =
          live ? std::max<std::int64_t>(last_number + 1, std::llround(read_at * frame_rate)) : index;
      last_number = number;
      if (out) {
        frames.push_back(number);
        for (const long v : landmarks) xy.push_back(static_cast<double>(v));
      }
      if (osf) {
        Eigen::Matrix<double, 2, 68> face;
        for (int i = 0; i < 68; ++i) face(0, i) = double(landmarks[std::size_t(2 * i)]), face(1, i) = double(landmarks[std::size_t(2 * i + 1)]);
        packet_face.time = live ? read_at : double(index) / frame_rate;  // when the frame was taken
        packet_face.width = float(frame.cols), packet_face.height = float(frame.rows);
        if (netsketch::ibug68_to_openseeface(face, packet_face) == netsketch::Status::ok &&
            osf->send_to(packet, netsketch::encode_openseeface(packet_face, packet, sizeof packet), s.osf_port))
          ++sent;
      }
    }
    if (read % progress_every == 0)
      std::fprintf(stderr,
                   "netsketch-track: frame %ld%s%s, %ld with a face, %.1f tracked frames/s\n", read,
                   expected > 0 ? " of " : "", expected > 0 ? std::to_string(expected).c_str() : "",
                   with_face, per_second(tracked, seconds_since(track_start)));
  }
  if (tools::stop_requested() && (!live || read == 0)) {
    // A video has an end: a track cut short by SIGINT is not the video's, so none is written
    // (FILE.partial goes with `out`).
    std::fprintf(stderr, "netsketch-track: interrupted after %ld frames%s\n", read,
                 out ? "; no track written" : "");
    return 130;
  }
  if (read == 0)
    throw std::runtime_error("cannot read " + source + ": it opened but no frame could be decoded");

  const auto count = static_cast<Eigen::Index>(frames.size());
  netsketch::Track<double>::Coordinates coordinates =
      Eigen::Map<const netsketch::Track<double>::Coordinates>(xy.data(), 2 * track::landmark_count,
                                                              count);
  const netsketch::Track<double> result(std::move(frames), std::move(coordinates));
  if (out) {
    std::ostringstream text;
    netsketch::write_track(text, result);
    out->write(text.str());
    out->commit();
  }

  const double t = seconds_since(start);
  const double t_track = seconds_since(track_start);
  std::fprintf(
      stderr,
      "netsketch-track: read %ld frames, tracked %ld, a face in %ld (%.0f%%)%s; "
      "%.2f s (%.1f tracked frames/s)%s%s%s\n",
      read, tracked, with_face, tracked > 0 ? 100.0 * static_cast<double>(with_face) / static_cast<double>(tracked) : 0.0,
      several > 0
          ? (", several faces in " + std::to_string(several) + " (kept the largest)").c_str()
          : "",
      t, per_second(tracked, t_track), out ? ("; wrote " + s.out.string()).c_str() : "",
      osf ? ("; sent " + std::to_string(sent) + " OpenSeeFace packets" +
             (late && !replay ? ", " + std::to_string(late) + " frames skipped to keep the video's pace" : std::string()))
                .c_str()
          : "",
      replay ? ("; " + std::to_string(late) + " of the video's frames missed while the tracker was busy (a camera drops them)").c_str()
             : "");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // SIGINT and SIGTERM end the loop (a camera's track is then written); a second one ends the
  // tool at once.
  tools::install_stop_signals();
  try {
    return run(parse_arguments(argc, argv));
  } catch (const usage_error& e) {
    std::fprintf(stderr, "netsketch-track: error: %s\nusage: %s\n", e.what(), usage);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "netsketch-track: error: %s\n", e.what());
    return 1;
  }
}
