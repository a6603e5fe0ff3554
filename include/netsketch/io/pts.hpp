/// @file
/// Reading and writing the iBUG .pts landmark format (`version: 1`, `n_points: N`, `{`, N lines
/// `x y`, `}`).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <istream>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/errors.hpp>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

// The reader is strict on purpose: landmark files are test oracles and training data, and a
// silently half-read file (a truncated copy, a stray token) would poison every result downstream.
// Tolerated: trailing whitespace, Windows line ends, blank lines after the closing brace.

namespace detail {

// The reader behind both read_pts forms and the sketch readers: `expected_count` > 0 is the
// n_points the caller needs, `why` says whose count it is in the message ("the layout's
// landmark count"); -1 accepts any.
template <typename Scalar>
Shape<Scalar> read_pts_(std::istream& in, const std::string& name, Eigen::Index expected_count,
                        const char* why) {
  static_assert(std::is_floating_point_v<Scalar>, "read_pts: Scalar must be floating point");
  detail::LineReader reader(in, name);
  std::string line;
  std::vector<std::string_view> tok;
  const auto fail = [&](long at, const std::string& what) {
    detail::raise_parse_error(name, at, what);
  };
  const auto found = [&](const std::string& l) {
    return l.empty() ? std::string("an empty line") : detail::shown(l);
  };

  if (!reader.next(line)) fail(1, "expected 'version: 1', found end of file (empty file)");
  detail::split_tokens(line, tok);
  if (tok.size() != 2 || tok[0] != "version:" || tok[1] != "1")
    fail(reader.line(), "expected 'version: 1', found " + found(line));

  if (!reader.next(line))
    fail(reader.line() + 1, "expected 'n_points: <count>', found end of file");
  detail::split_tokens(line, tok);
  if (tok.empty() || tok[0] != "n_points:")
    fail(reader.line(), "expected 'n_points: <count>', found " + found(line));
  long count = 0;
  if (tok.size() < 2) fail(reader.line(), "n_points: expected a positive integer, found nothing");
  if (tok.size() > 2)
    fail(reader.line(),
         "n_points: expected a positive integer, found an extra token " + detail::shown(tok[2]));
  if (!detail::parse_number(tok[1], count) || count <= 0)
    fail(reader.line(), "n_points: expected a positive integer, found " + detail::shown(tok[1]));
  if (expected_count > 0 && count != expected_count)
    fail(reader.line(), "n_points: expected " + std::to_string(expected_count) + " (" + why +
                            "), found " + std::to_string(count));

  if (!reader.next(line)) fail(reader.line() + 1, "expected '{', found end of file");
  detail::split_tokens(line, tok);
  if (tok.size() != 1 || tok[0] != "{") fail(reader.line(), "expected '{', found " + found(line));

  // Grown as points arrive rather than sized from the header: a corrupt n_points must not turn
  // into a huge allocation.
  std::vector<Scalar> xy;
  const char* axis[2] = {"x", "y"};
  for (long i = 0; i < count; ++i) {
    if (!reader.next(line))
      fail(reader.line() + 1, "expected point " + std::to_string(i) + " of " +
                                  std::to_string(count) +
                                  " as 'x y', found end of file (truncated file?)");
    detail::split_tokens(line, tok);
    if (tok.size() == 1 && tok[0] == "}")
      fail(reader.line(), "expected " + std::to_string(count) +
                              " points (n_points), found '}' after " + std::to_string(i));
    if (tok.size() < 2)
      fail(reader.line(), "point " + std::to_string(i) + ": expected 'x y', found " +
                              (tok.empty() ? std::string("an empty line") : "only " + found(line)));
    if (tok.size() > 2)
      fail(reader.line(), "point " + std::to_string(i) + ": expected 'x y', found an extra token " +
                              detail::shown(tok[2]));
    for (int k = 0; k < 2; ++k) {
      Scalar v{};
      if (!detail::parse_number(tok[static_cast<std::size_t>(k)], v))
        fail(reader.line(), "point " + std::to_string(i) + ": expected a number for " + axis[k] +
                                ", found " + detail::shown(tok[static_cast<std::size_t>(k)]));
      if (!netsketch::is_finite(v))
        fail(reader.line(), "point " + std::to_string(i) + ": " + axis[k] + " is not finite (" +
                                detail::shown(tok[static_cast<std::size_t>(k)]) + ")");
      if (!detail::within_coordinate_limit(v))
        fail(reader.line(), "point " + std::to_string(i) + ": " + axis[k] + " is " +
                                detail::shown(tok[static_cast<std::size_t>(k)]) + ", " +
                                detail::coordinate_limit_text());
      xy.push_back(v);
    }
  }

  if (!reader.next(line))
    fail(reader.line() + 1,
         "expected '}' after " + std::to_string(count) + " points, found end of file");
  detail::split_tokens(line, tok);
  if (tok.size() != 1 || tok[0] != "}")
    fail(reader.line(), "expected '}' after " + std::to_string(count) +
                            " points (n_points), found " + found(line));
  while (reader.next(line)) {
    detail::split_tokens(line, tok);
    if (!tok.empty()) fail(reader.line(), "expected end of file after '}', found " + found(line));
  }

  const Eigen::Index n = static_cast<Eigen::Index>(count);
  return Eigen::Map<const Shape<Scalar>>(xy.data(), 2, n);
}

// The file form of read_pts_.
template <typename Scalar>
Shape<Scalar> read_pts_file_(const std::filesystem::path& file, Eigen::Index expected_count,
                             const char* why) {
  std::ifstream in = open_for_reading(file);
  return read_pts_<Scalar>(in, file.string(), expected_count, why);
}

}  // namespace detail

/// Reads a .pts text from `in`; `name` is the file name used in messages. With N fixed (e.g. 68)
/// the file's n_points must equal N. Throws netsketch::parse_error (file, line, what was expected
/// and what was found) for: a missing or wrong header, an n_points that is not a positive
/// integer, fewer point lines than n_points (a truncated file), a point line with a missing,
/// non-numeric, NaN/infinite or extra token, a coordinate beyond netsketch::max_coordinate, a
/// missing closing brace, text after it, a line longer than netsketch::max_line_length and a
/// failed read. Allocates the result (and a line buffer).
template <typename Scalar = double, int N = Eigen::Dynamic>
Shape<Scalar, N> read_pts(std::istream& in, const std::string& name) {
  static_assert(std::is_floating_point_v<Scalar>, "read_pts: Scalar must be floating point");
  return detail::read_pts_<Scalar>(in, name, N, "the landmark count asked for");
}

/// Reads a .pts file (see the istream form; messages name `file`). A directory or a file that
/// cannot be opened is a parse_error at line 0. Allocates; throws netsketch::parse_error.
template <typename Scalar = double, int N = Eigen::Dynamic>
Shape<Scalar, N> read_pts(const std::filesystem::path& file) {
  static_assert(std::is_floating_point_v<Scalar>, "read_pts: Scalar must be floating point");
  return detail::read_pts_file_<Scalar>(file, N, "the landmark count asked for");
}

/// Writes `shape` (2 x N) as .pts text, each coordinate in the shortest form that reads back
/// exactly. Throws netsketch::invalid_argument for a non-finite coordinate or one beyond
/// max_coordinate, which read_pts would refuse (nothing is written then), and
/// std::runtime_error when the stream fails. Allocates the text.
template <typename D>
void write_pts(std::ostream& out, const Eigen::MatrixBase<D>& shape) {
  static_assert(D::RowsAtCompileTime == 2, "write_pts: the shape must be 2 x N");
  check_shape("shape", shape);
  detail::check_writable_points("write_pts", shape);
  std::string text = "version: 1\nn_points: " + std::to_string(shape.cols()) + "\n{\n";
  for (Eigen::Index j = 0; j < shape.cols(); ++j) {
    detail::append_number(text, shape(0, j));
    text += ' ';
    detail::append_number(text, shape(1, j));
    text += '\n';
  }
  text += "}\n";
  out << text;
  if (!out) detail::raise_io_error("write_pts: the stream failed while writing");
}

/// Writes `shape` to `file` (replacing it). Throws like the stream form, and std::runtime_error
/// naming the file when it cannot be opened or written.
template <typename D>
void write_pts(const std::filesystem::path& file, const Eigen::MatrixBase<D>& shape) {
  check_shape("shape", shape);  // before the file is touched
  detail::check_writable_points("write_pts " + file.string(), shape);
  std::ofstream out(file);
  if (!out) detail::raise_io_error(file.string() + ": cannot open the file for writing");
  write_pts(out, shape);
  out.close();
  if (!out) detail::raise_io_error(file.string() + ": writing failed");
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
