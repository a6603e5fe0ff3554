/// @file
/// Per-frame landmark tracks (`frame x0 y0 ... x67 y67`, one line per frame with a face): the
/// Track type, a streaming reader (one frame at a time), the whole-track reader and the writer.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <memory>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// A tracked performance: the video frames in which a face was found, strictly increasing, and
/// the landmarks of each.
///
/// Storage is one 2N x F matrix, a column per frame holding x0 y0 x1 y1 ...: the whole track is a
/// single allocation, a frame's column is exactly the flat shape vector the models stack, and
/// shape(i) views it as a 2 x N Shape without a copy (the column-major layout makes the column
/// an interleaved buffer). A vector of shapes would cost an allocation per frame for nothing.
template <typename Scalar = double>
class Track {
  static_assert(std::is_floating_point_v<Scalar>, "Track: Scalar must be floating point");

 public:
  using Coordinates = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using FrameIndex = std::int64_t;

  /// An empty track of `landmark_count` landmarks per frame. Throws netsketch::invalid_argument
  /// for a negative count.
  explicit Track(Eigen::Index landmark_count = 68)
      : coordinates_(2 * checked_count(landmark_count), 0) {}

  /// From frame indices and their coordinates (2N x F, column i = frame frames[i]). Throws
  /// netsketch::invalid_argument when the column count differs from frames.size(), the row count
  /// is odd, a frame index is negative or not greater than the one before, or a coordinate is not
  /// finite. Takes ownership of both (moves, no copy).
  Track(std::vector<FrameIndex> frames, Coordinates coordinates)
      : frames_(std::move(frames)), coordinates_(std::move(coordinates)) {
    const auto raise = [](const std::string& what, Status s) {
      detail::raise_invalid_argument(what, s);
    };
    if (coordinates_.rows() % 2 != 0)
      raise("coordinates: expected 2N rows (x, y per landmark), got " +
                std::to_string(coordinates_.rows()),
            Status::size_mismatch);
    if (coordinates_.cols() != static_cast<Eigen::Index>(frames_.size()))
      raise("coordinates: expected " + std::to_string(frames_.size()) +
                " columns (one per frame), got " + std::to_string(coordinates_.cols()),
            Status::size_mismatch);
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      if (frames_[i] < 0)
        raise("frames: frame index " + std::to_string(frames_[i]) + " is negative",
              Status::invalid_parameter);
      if (i > 0 && frames_[i] <= frames_[i - 1])
        raise("frames: frame " + std::to_string(frames_[i]) + " at position " + std::to_string(i) +
                  " does not come after frame " + std::to_string(frames_[i - 1]),
              Status::invalid_parameter);
    }
    for (Eigen::Index j = 0; j < coordinates_.cols(); ++j)
      if (!all_finite(coordinates_.col(j)))
        raise("coordinates: frame " + std::to_string(frames_[static_cast<std::size_t>(j)]) +
                  " has a non-finite coordinate",
              Status::non_finite_input);
  }

  /// Number of frames with a face. Never allocates, never throws.
  Eigen::Index size() const noexcept { return coordinates_.cols(); }
  bool empty() const noexcept { return coordinates_.cols() == 0; }
  /// Landmarks per frame (N). Never allocates, never throws.
  Eigen::Index landmark_count() const noexcept { return coordinates_.rows() / 2; }
  /// The video frame indices, strictly increasing.
  const std::vector<FrameIndex>& frames() const noexcept { return frames_; }
  /// The video frame index of the i-th stored frame (0 <= i < size()).
  FrameIndex frame(Eigen::Index i) const noexcept { return frames_[static_cast<std::size_t>(i)]; }
  /// All coordinates, 2N x F.
  const Coordinates& coordinates() const noexcept { return coordinates_; }
  /// The i-th stored frame as a 2 x N shape, a view into the track (no copy; valid while the
  /// track lives and is not reassigned). Never allocates, never throws.
  Eigen::Map<const Shape<Scalar>> shape(Eigen::Index i) const noexcept {
    return Eigen::Map<const Shape<Scalar>>(coordinates_.col(i).data(), 2, landmark_count());
  }
  /// The position of video frame `frame_index` in the track, or -1 when it has no face there.
  /// Binary search; never allocates, never throws.
  Eigen::Index find(FrameIndex frame_index) const noexcept {
    const auto it = std::lower_bound(frames_.begin(), frames_.end(), frame_index);
    if (it == frames_.end() || *it != frame_index) return -1;
    return static_cast<Eigen::Index>(it - frames_.begin());
  }

 private:
  // Checked before the member is sized: Eigen asserts on a negative size.
  static Eigen::Index checked_count(Eigen::Index landmark_count) {
    if (landmark_count < 0)
      detail::raise_invalid_argument(
          "landmark_count: expected a non-negative number, got " + std::to_string(landmark_count),
          Status::invalid_parameter);
    return landmark_count;
  }

  std::vector<FrameIndex> frames_;
  Coordinates coordinates_;
};

/// Pass as landmark_count to read_track to take the count from the first frame line (and then
/// enforce it on every other line).
inline constexpr Eigen::Index infer_landmark_count = -1;

/// Reads a track one frame line at a time, in memory that does not grow with the track (one
/// line, one frame): for tracks too long to hold, and for passes that keep only what they need.
/// The format, the checks and the messages are read_track's (read_track is built on it): every
/// line is `frame x0 y0 ... x{N-1} y{N-1}` (N = landmark_count, or inferred from the first frame
/// line); blank lines are skipped. next() throws netsketch::parse_error (file, line, what was
/// expected and what was found) for: a wrong token count ("expected 137 numbers (frame + 68 x,y
/// pairs), got 135"), a frame index that is not a non-negative integer or not greater than the
/// previous one, a non-numeric or NaN/infinite coordinate, a coordinate beyond
/// netsketch::max_coordinate; a failed read or an over-long line (detail::LineReader). The
/// constructors throw
/// netsketch::invalid_argument for a landmark_count that is neither positive nor
/// infer_landmark_count, and the file form a parse_error at line 0 for a file that cannot be
/// opened or is a directory. Allocates while the longest line grows its buffers, then nothing.
template <typename Scalar = double>
class TrackReader {
 public:
  using FrameIndex = typename Track<Scalar>::FrameIndex;

  /// Reads from `in` (which must outlive the reader); `name` is the file name used in messages.
  TrackReader(std::istream& in, std::string name, Eigen::Index landmark_count = 68)
      : reader_(in, name), name_(std::move(name)), landmark_count_(checked_count(landmark_count)) {}

  /// Reads `file` (messages name it); a directory or a file that cannot be opened is a
  /// parse_error at line 0.
  explicit TrackReader(const std::filesystem::path& file, Eigen::Index landmark_count = 68)
      : file_(std::make_unique<std::ifstream>(detail::open_for_reading(file))),
        reader_(*file_, file.string()), name_(file.string()) {
    landmark_count_ = checked_count(landmark_count);
  }

  /// The next frame line into frame() and shape(); false at the end of the input.
  bool next() {
    while (reader_.next(line_)) {
      detail::split_tokens(line_, tokens_);
      if (tokens_.empty()) continue;
      parse_line();
      ++frames_read_;
      return true;
    }
    return false;
  }

  /// The video frame index of the frame last read.
  FrameIndex frame() const noexcept { return frame_; }
  /// The frame last read as a 2 x N shape, a view into the reader (valid until the next next()).
  Eigen::Map<const Shape<Scalar>> shape() const noexcept {
    return Eigen::Map<const Shape<Scalar>>(xy_.data(), 2, landmark_count());
  }
  /// Landmarks per frame (N); 0 while an inferred count has seen no frame line.
  Eigen::Index landmark_count() const noexcept {
    return landmark_count_ == infer_landmark_count ? 0 : landmark_count_;
  }
  /// Frame lines read so far.
  Eigen::Index frames_read() const noexcept { return frames_read_; }
  /// The file name used in messages.
  const std::string& name() const noexcept { return name_; }

 private:
  static Eigen::Index checked_count(Eigen::Index landmark_count) {
    if (landmark_count <= 0 && landmark_count != infer_landmark_count)
      detail::raise_invalid_argument("landmark_count: expected a positive number or "
                                     "infer_landmark_count, got " + std::to_string(landmark_count),
                                     Status::invalid_parameter);
    return landmark_count;
  }

  [[noreturn]] void fail(const std::string& what) const {
    detail::raise_parse_error(name_, reader_.line(), what);
  }

  void parse_line() {
    if (landmark_count_ == infer_landmark_count) {
      if (tokens_.size() < 3 || tokens_.size() % 2 == 0)
        fail("expected an odd number of numbers (frame + x,y pairs) to infer the landmark "
             "count, got " + std::to_string(tokens_.size()));
      landmark_count_ = static_cast<Eigen::Index>((tokens_.size() - 1) / 2);
    }
    const std::size_t expected = 1 + 2 * static_cast<std::size_t>(landmark_count_);
    if (tokens_.size() != expected)
      fail("expected " + std::to_string(expected) + " numbers (frame + " +
           std::to_string(landmark_count_) + " x,y pairs), got " + std::to_string(tokens_.size()));

    FrameIndex frame = 0;
    if (!detail::parse_number(tokens_[0], frame) || frame < 0)
      fail("expected a non-negative integer frame index, found " + detail::shown(tokens_[0]));
    if (frames_read_ > 0 && frame <= frame_)
      fail("frame " + std::to_string(frame) + " does not come after frame " +
           std::to_string(frame_) + " (line " + std::to_string(previous_line_) +
           "): frame indices must be strictly increasing");

    xy_.resize(expected - 1);
    for (std::size_t k = 1; k < tokens_.size(); ++k) {
      const std::size_t landmark = (k - 1) / 2;
      const char* axis = (k % 2 == 1) ? "x" : "y";
      Scalar v{};
      if (!detail::parse_number(tokens_[k], v))
        fail(std::string(axis) + std::to_string(landmark) + ": expected a number, found " +
             detail::shown(tokens_[k]));
      if (!netsketch::is_finite(v))
        fail(std::string(axis) + std::to_string(landmark) + " is not finite (" +
             detail::shown(tokens_[k]) + ")");
      if (!detail::within_coordinate_limit(v))
        fail(std::string(axis) + std::to_string(landmark) + " = " + detail::shown(tokens_[k]) +
             " is " + detail::coordinate_limit_text());
      xy_[k - 1] = v;
    }
    frame_ = frame;
    previous_line_ = reader_.line();
  }

  std::unique_ptr<std::ifstream> file_;  // the file form's own stream, before reader_ uses it
  detail::LineReader reader_;
  std::string name_;
  Eigen::Index landmark_count_ = 68;
  std::string line_;
  std::vector<std::string_view> tokens_;
  std::vector<Scalar> xy_;
  FrameIndex frame_ = 0;
  Eigen::Index frames_read_ = 0;
  long previous_line_ = 0;
};

/// Reads a whole track from `in`; `name` is the file name used in messages. The format, checks
/// and messages are TrackReader's; an input without frame lines gives an empty track. Throws
/// netsketch::parse_error, and netsketch::invalid_argument for a landmark_count that is neither
/// positive nor infer_landmark_count. Allocates the track.
template <typename Scalar = double>
Track<Scalar> read_track(std::istream& in, const std::string& name,
                         Eigen::Index landmark_count = 68) {
  TrackReader<Scalar> reader(in, name, landmark_count);
  std::vector<typename Track<Scalar>::FrameIndex> frames;
  std::vector<Scalar> xy;
  while (reader.next()) {
    frames.push_back(reader.frame());
    const auto shape = reader.shape();
    xy.insert(xy.end(), shape.data(), shape.data() + shape.size());
  }
  const Eigen::Index n = reader.landmark_count();  // 0 for an inferred count without frame lines
  const auto count = static_cast<Eigen::Index>(frames.size());
  if (count == 0) return Track<Scalar>(landmark_count == infer_landmark_count ? 0 : landmark_count);
  typename Track<Scalar>::Coordinates coordinates =
      Eigen::Map<const typename Track<Scalar>::Coordinates>(xy.data(), 2 * n, count);
  return Track<Scalar>(std::move(frames), std::move(coordinates));
}

/// Reads a whole track file (see the istream form; messages name `file`). A file that cannot be
/// opened is a parse_error at line 0. Allocates; throws netsketch::parse_error.
template <typename Scalar = double>
Track<Scalar> read_track(const std::filesystem::path& file, Eigen::Index landmark_count = 68) {
  std::ifstream in = detail::open_for_reading(file);
  return read_track<Scalar>(in, file.string(), landmark_count);
}

/// Raises netsketch::invalid_argument when a coordinate of `track` is beyond max_coordinate,
/// naming the frame ("write_track: frame 12, point 3's y = ...").
template <typename Scalar>
void check_writable_track(const Track<Scalar>& track, const std::string& where = "") {
  for (Eigen::Index i = 0; i < track.size(); ++i)
    detail::check_writable_points([&] { return where + "write_track: frame " + std::to_string(track.frame(i)); },
                                  track.shape(i));
}

/// Writes `track` in the same format, each coordinate in the shortest form that reads back
/// exactly. Throws netsketch::invalid_argument naming the frame when a coordinate is beyond
/// max_coordinate, which read_track would refuse (nothing is written then), and
/// std::runtime_error when the stream fails. Allocates a line buffer.
template <typename Scalar>
void write_track(std::ostream& out, const Track<Scalar>& track) {
  check_writable_track(track);
  std::string text;
  for (Eigen::Index i = 0; i < track.size(); ++i) {
    text.clear();
    text += std::to_string(track.frame(i));
    const auto col = track.coordinates().col(i);
    for (Eigen::Index k = 0; k < col.size(); ++k) {
      text += ' ';
      detail::append_number(text, col(k));
    }
    text += '\n';
    out << text;
  }
  if (!out) detail::raise_io_error("write_track: the stream failed while writing");
}

/// Writes `track` to `file` (replacing it). Throws std::runtime_error naming the file when it
/// cannot be opened or written.
template <typename Scalar>
void write_track(const std::filesystem::path& file, const Track<Scalar>& track) {
  check_writable_track(track, file.string() + ": ");  // before the file is touched
  std::ofstream out(file);
  if (!out) detail::raise_io_error(file.string() + ": cannot open the file for writing");
  write_track(out, track);
  out.close();
  if (!out) detail::raise_io_error(file.string() + ": writing failed");
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
