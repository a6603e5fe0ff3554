/// @file
/// Line reading, tokenising and locale-independent number conversion shared by the io readers.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <netsketch/config.hpp>
#include <netsketch/detail/number_text.hpp>
#include <netsketch/errors.hpp>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

// The readers' limits: one place, documented in docs/data.md ("Formats read"), so that every
// reader refuses the same things with the same words.

/// The largest coordinate magnitude the readers accept, in pixels: a point of a .pts, .tem or
/// SVG sketch (after its transforms) with |x| or |y| above it is refused where it is read (the
/// track reader is to apply it too; the ICT model is in model units, so generate_ict_pairs
/// applies it to the pixel faces it makes).
/// A finite 1e308 would pass a finiteness check and then overflow the first squared distance
/// downstream; a million pixels is far beyond any photo or video frame (the London photos are
/// 1350 px) and still leaves the squares of coordinates and their sums exact to ~1e-4 px.
inline constexpr double max_coordinate = 1e6;

/// The longest line the line-based readers (.pts, .tem, tracks, the ICT model) accept, in bytes
/// before the line end: 1 MiB. A real line is far shorter (a 68-point track line is ~1 KB, an
/// ICT row ~4 KB); a longer one is a binary or corrupt file, refused before it fills memory.
inline constexpr std::size_t max_line_length = std::size_t(1) << 20;

/// The largest SVG file read_sketch_svg accepts, in bytes: 256 MiB. SVG has no line structure
/// (an editor may write a whole drawing on one line), so the SVG reader reads the file whole and
/// bounds its size instead; a sketch of 10^5 strokes is ~10 MB.
inline constexpr std::size_t max_svg_size = std::size_t(1) << 28;

}  // namespace NETSKETCH_ABI
}  // namespace netsketch

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

/// Out of line and cold, like raise_invalid_argument.
[[noreturn]] NETSKETCH_COLD inline void raise_parse_error(const std::string& file, long line,
                                                          const std::string& what) {
  const std::string message = file + ":" + std::to_string(line) + ": " + what;  // parse_error's what()
  ::netsketch::error_hook::report(SetupErrorKind::parse_error, -1, message);
#if NETSKETCH_HAS_EXCEPTIONS
  throw netsketch::parse_error(file, line, what);
#else
  abort_with_message(message);
#endif
}

/// Writers' failures (a file that cannot be created, a full disk) are not parse errors: they throw
/// std::runtime_error, which parse_error also derives from.
[[noreturn]] NETSKETCH_COLD inline void raise_io_error(const std::string& what) {
  ::netsketch::error_hook::report(SetupErrorKind::io_error, -1, what);
#if NETSKETCH_HAS_EXCEPTIONS
  throw std::runtime_error(what);
#else
  abort_with_message(what);
#endif
}

/// Opens `file` for a reader, or raises the parse_error every reader gives at line 0: "is a
/// directory, expected a file" (an ifstream opens a directory on Linux and then reads nothing,
/// which a reader would take for an empty file) or "cannot open the file for reading".
inline std::ifstream open_for_reading(const std::filesystem::path& file,
                                      std::ios::openmode mode = std::ios::in) {
  std::error_code ec;  // a path that cannot be examined is left to the open below
  if (std::filesystem::is_directory(file, ec))
    raise_parse_error(file.string(), 0, "is a directory, expected a file");
  std::ifstream in(file, mode | std::ios::in);
  if (!in) raise_parse_error(file.string(), 0, "cannot open the file for reading");
  return in;
}

/// Reads lines and counts them (1-based), so that every error can say where it is. A trailing
/// '\r' is dropped: files written on Windows read the same.
///
/// End of input and a failed read are told apart: a read error (the stream's badbit, e.g. an
/// I/O error of the disk or a stream buffer that throws) is a parse_error "read failed after
/// line N", never a silent end of file. Lines are read in bounded chunks and one longer than
/// netsketch::max_line_length is refused as soon as it is seen, so a multi-GB line (a binary file,
/// /dev/zero) never enters memory.
class LineReader {
 public:
  /// `file` names the input in messages.
  LineReader(std::istream& in, std::string file) : in_(in), file_(std::move(file)) {}

  /// The next line into `line`; false at end of input. Throws netsketch::parse_error for a read
  /// failure and for a line longer than max_line_length.
  bool next(std::string& line) {
    line.clear();
    if (in_.bad()) fail_read("an I/O error");
    if (in_.eof()) return false;
    if (in_.fail()) fail_read("the stream was already in a failed state");
    bool found = false;
    for (;;) {
      char chunk[chunk_size];
      // Stops before a '\n', at end of input, or with the chunk full (chunk_size - 1 bytes).
      in_.get(chunk, chunk_size, '\n');
      if (in_.bad()) fail_read("an I/O error");
      const auto got = static_cast<std::size_t>(in_.gcount());
      found = found || got > 0;
      line.append(chunk, got);
      if (line.size() > max_line_length) fail_too_long(line.size());
      if (in_.eof()) break;  // a last line without '\n', or no line at all
      if (got + 1 < chunk_size) {
        // Stopped at the '\n' (get sets failbit when that leaves nothing extracted).
        in_.clear();
        in_.ignore();
        if (in_.bad()) fail_read("an I/O error");
        found = true;
        break;
      }
    }
    if (!found) return false;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  /// Number of the line last read (0 before the first).
  long line() const noexcept { return line_; }
  const std::string& file() const noexcept { return file_; }

 private:
  static constexpr std::streamsize chunk_size = 4096;

  [[noreturn]] void fail_read(const char* why) const {
    raise_parse_error(file_, line_ + 1,
                      "read failed after line " + std::to_string(line_) + " (" + why + ")");
  }
  [[noreturn]] void fail_too_long(std::size_t read) const {
    raise_parse_error(file_, line_ + 1,
                      "expected a line of at most " + std::to_string(max_line_length) +
                          " bytes (netsketch::max_line_length), found a longer one (stopped "
                          "after " + std::to_string(read) + " bytes without a line end)");
  }

  std::istream& in_;
  std::string file_;
  long line_ = 0;
};

/// Reads all of `in` for a reader that needs the whole text (the SVG reader), in chunks, up to
/// `max_bytes`. Throws netsketch::parse_error naming `file` when the stream fails (at the line
/// after the last complete one read) or the input is longer than `max_bytes`.
inline std::string read_all(std::istream& in, const std::string& file, std::size_t max_bytes,
                            const char* limit_name) {
  std::string text;
  const auto line_after = [&] {
    return 1 + static_cast<long>(std::count(text.begin(), text.end(), '\n'));
  };
  if (!in.good() && !in.eof())
    raise_parse_error(file, 1, "read failed at byte 0 (the stream was already in a failed state)");
  char chunk[65536];
  while (in.good()) {
    in.read(chunk, sizeof chunk);
    if (in.bad())
      raise_parse_error(file, line_after(),
                        "read failed after byte " + std::to_string(text.size()) +
                            " (an I/O error)");
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      raise_parse_error(file, line_after(),
                        "expected a file of at most " + std::to_string(max_bytes) + " bytes (" +
                            limit_name + "), found a larger one (stopped after " +
                            std::to_string(text.size()) + " bytes)");
  }
  return text;
}

inline bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r' || c == '\n';
}

/// Splits `line` at whitespace into views of it; `tokens` is cleared first and reused, so a
/// reader allocates only while the longest line grows it.
inline void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// Parses the whole token as a T (integer or floating point) with std::from_chars: no locale (a
/// German locale's decimal comma must not change what a file means), no leading '+', no trailing
/// characters. NaN and infinities parse; the caller rejects them with a clearer message.
template <typename T>
bool parse_number(std::string_view token, T& value) noexcept {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  std::from_chars_result r{};
  if constexpr (std::is_floating_point_v<T>)
    r = std::from_chars(first, last, value, std::chars_format::general);
  else
    r = std::from_chars(first, last, value);
  return r.ec == std::errc() && r.ptr == last;
}

/// A token as shown in a message: quoted, and cut at 40 characters so that a binary file does not
/// flood the terminal.
inline std::string shown(std::string_view token) {
  constexpr std::size_t max_len = 40;
  if (token.size() > max_len) return "'" + std::string(token.substr(0, max_len)) + "...'";
  return "'" + std::string(token) + "'";
}

/// "(x, y)" in the shortest text of each number, for messages.
inline std::string number_pair_text(double x, double y) {
  std::string text = "(";
  append_number(text, x);
  text += ", ";
  append_number(text, y);
  return text + ")";
}

/// Whether `v` is a coordinate the readers accept: |v| <= netsketch::max_coordinate (so also
/// finite). Never allocates, never throws.
template <typename T>
bool within_coordinate_limit(T v) noexcept {
  return std::abs(static_cast<double>(v)) <= max_coordinate;
}

/// The end of every message about a coordinate beyond the limit: "outside [-1e+06, 1e+06] px
/// (netsketch::max_coordinate)".
inline std::string coordinate_limit_text() {
  std::string text = "outside [-";
  append_number(text, max_coordinate);
  text += ", ";
  append_number(text, max_coordinate);
  return text + "] px (netsketch::max_coordinate)";
}

/// For the writers, before anything is written: raises netsketch::invalid_argument when a
/// coordinate of `points` (2 x N: x, y per column) is not within_coordinate_limit, naming
/// `what`, the point and the value ("write_pts: point 12's x = 2e+06 is outside [-1e+06, 1e+06]
/// px (netsketch::max_coordinate): the readers would refuse the file"), so no file is written
/// that netsketch cannot read back. `what` is a string, or a callable returning one (built only
/// for the message).
template <typename What, typename Points>
void check_writable_points(const What& what, const Points& points) {
  for (decltype(points.cols()) j = 0; j < points.cols(); ++j)
    for (int r = 0; r < 2; ++r)
      if (!within_coordinate_limit(points(r, j))) {
        std::string text;
        if constexpr (std::is_invocable_v<const What&>) text = what();
        else text = what;
        text += ": point " + std::to_string(j) + "'s " + (r == 0 ? "x" : "y") + " = ";
        append_number(text, points(r, j));
        raise_invalid_argument(text + " is " + coordinate_limit_text() + ": the readers would refuse the file",
                               Status::invalid_parameter);
      }
}

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
