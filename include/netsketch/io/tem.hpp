/// @file
/// Reading and writing WebMorph / Psychomorph `.tem` templates: points and the polylines drawn
/// through them (the London set's hand-made line sketches).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <istream>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/detail/report.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// One polyline of a template: the points it passes through, in order. `closed` asks for a
/// segment from the last point back to the first; the London templates never set it and close a
/// loop by repeating the first index at the end instead, so both forms are kept as written.
struct TemplateLine {
  bool closed = false;
  std::vector<int> indices;

  friend bool operator==(const TemplateLine& a, const TemplateLine& b) {
    return a.closed == b.closed && a.indices == b.indices;
  }
  friend bool operator!=(const TemplateLine& a, const TemplateLine& b) { return !(a == b); }
};

/// A .tem template: points (2 x P, pixel coordinates of the photo, y down) and the lines through
/// them. Every index of every line is in [0, P).
template <typename Scalar = double>
struct Template {
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> points;
  std::vector<TemplateLine> lines;
};

namespace detail {

// Written once for the validator and the throwing check (see report.hpp).
template <typename Scalar, typename Report>
Status check_template_(const Template<Scalar>& t, Report report) {
  const Eigen::Index p = t.points.cols();
  if (p == 0) {
    report(Status::degenerate_input,
           [] { return std::string("template: expected at least 1 point, got 0"); });
    return Status::degenerate_input;
  }
  for (Eigen::Index j = 0; j < p; ++j)
    if (!netsketch::is_finite(t.points(0, j)) ||
        !netsketch::is_finite(t.points(1, j))) {
      report(Status::non_finite_input,
             [&] { return "template: point " + std::to_string(j) + " is not finite"; });
      return Status::non_finite_input;
    }
  for (std::size_t l = 0; l < t.lines.size(); ++l) {
    const auto& indices = t.lines[l].indices;
    if (indices.empty()) {
      report(Status::invalid_parameter, [&] {
        return "template: line " + std::to_string(l) + " has no points (expected at least 1)";
      });
      return Status::invalid_parameter;
    }
    for (int i : indices)
      if (i < 0 || i >= p) {
        report(Status::invalid_parameter, [&] {
          return "template: line " + std::to_string(l) + ": index " + std::to_string(i) +
                 " is outside [0, " + std::to_string(p) + ") (the point count)";
        });
        return Status::invalid_parameter;
      }
  }
  return Status::ok;
}

// Psychomorph writes every coordinate with a decimal point ("565.0"); doing the same keeps a
// read-then-written real file byte-identical, while still writing the shortest text that reads
// back exactly.
template <typename T>
void append_tem_number(std::string& out, T value) {
  const std::size_t start = out.size();
  append_number(out, value);
  if (out.find_first_not_of("-0123456789", start) == std::string::npos) out += ".0";
}

}  // namespace detail

/// Validator: `ok`, `degenerate_input` (no points), `non_finite_input` (a point), or
/// `invalid_parameter` (a line without points, an index outside [0, points)). Never allocates,
/// never throws.
template <typename Scalar>
Status validate_template(const Template<Scalar>& t) noexcept {
  return detail::check_template_(t, detail::IgnoreIssue{});
}

/// Throwing check: the same verdict as validate_template, as a netsketch::invalid_argument naming
/// the point or line ("template: line 3: index 200 is outside [0, 189) (the point count)").
template <typename Scalar>
void check_template(const Template<Scalar>& t) {
  (void)detail::check_template_(t, detail::RaiseIssue{});
}

// The reader is strict like read_pts: a template is the target sketch, and a half-read one (a
// truncated copy, a shifted line) would draw a plausible but wrong face. Tolerated: trailing
// whitespace, Windows line ends, spaces or tabs between numbers, blank lines at the end; nothing
// else is skipped.

/// Reads a .tem text from `in`; `name` is the file name used in messages. Format: the point count
/// P; P lines `x y`; the line count L; for each line three lines: a flag (0 open, 1 closed), its
/// point count n, and n point indices. Throws netsketch::parse_error (file, line, what was expected
/// and what was found) for: a truncated file, a count that is not a positive (line count:
/// non-negative) integer, a point line with a missing, non-numeric, NaN/infinite or extra token, a
/// coordinate beyond netsketch::max_coordinate, a flag other than 0/1, an index that is not an
/// integer in [0, P), a line whose index count differs from its declared count, text after the
/// last line, a line longer than netsketch::max_line_length and a failed read. Allocates the
/// result.
template <typename Scalar = double>
Template<Scalar> read_tem(std::istream& in, const std::string& name) {
  static_assert(std::is_floating_point_v<Scalar>, "read_tem: Scalar must be floating point");
  detail::LineReader reader(in, name);
  std::string line;
  std::vector<std::string_view> tok;
  const auto fail = [&](long at, const std::string& what) {
    detail::raise_parse_error(name, at, what);
  };
  const auto found = [&](const std::string& l) {
    return l.empty() ? std::string("an empty line") : detail::shown(l);
  };
  // The next line, tokenised; at end of input, a parse error saying what was due.
  const auto next = [&](const std::string& expected) {
    if (!reader.next(line))
      fail(reader.line() + 1, "expected " + expected + ", found end of file" +
                                  (reader.line() == 0 ? " (empty file)" : " (truncated file?)"));
    detail::split_tokens(line, tok);
  };
  // A line holding exactly one integer >= minimum; `prefix` starts its messages, `due` says what
  // was expected at end of input.
  const auto count = [&](const std::string& prefix, const std::string& due, const char* kind,
                         int minimum, const std::string& hint) {
    next(due);
    if (tok.size() != 1)
      fail(reader.line(),
           prefix + "expected one number (" + kind + "), found " + found(line) + hint);
    int value = 0;
    if (!detail::parse_number(tok[0], value) || value < minimum)
      fail(reader.line(), prefix + "expected " + kind + ", found " + detail::shown(tok[0]));
    return value;
  };

  const int point_count = count("point count: ", "the point count (a positive integer)",
                                "a positive integer", 1, "");
  const std::string of_points = " of " + std::to_string(point_count);
  // Grown as the points arrive rather than sized from the header: a corrupt count must not turn
  // into a huge allocation.
  std::vector<Scalar> xy;
  const char* axis[2] = {"x", "y"};
  for (int i = 0; i < point_count; ++i) {
    const std::string point = "point " + std::to_string(i);
    next(point + of_points + " as 'x y'");
    if (tok.size() != 2)
      fail(reader.line(), point + ": expected 'x y', found " +
                              (tok.size() > 2 ? "an extra token " + detail::shown(tok[2])
                               : tok.empty()  ? std::string("an empty line")
                                              : "only " + found(line) +
                                                   " (fewer points than the declared " +
                                                   std::to_string(point_count) + "?)"));
    for (std::size_t k = 0; k < 2; ++k) {
      Scalar v{};
      if (!detail::parse_number(tok[k], v))
        fail(reader.line(), point + ": expected a number for " + axis[k] + ", found " +
                                detail::shown(tok[k]));
      if (!netsketch::is_finite(v))
        fail(reader.line(),
             point + ": " + axis[k] + " is not finite (" + detail::shown(tok[k]) + ")");
      if (!detail::within_coordinate_limit(v))
        fail(reader.line(), point + ": " + axis[k] + " is " + detail::shown(tok[k]) + ", " +
                                detail::coordinate_limit_text());
      xy.push_back(v);
    }
  }

  const int line_count =
      count("line count: ", "the line count (a non-negative integer)", "a non-negative integer", 0,
            " (more points than the declared " + std::to_string(point_count) + "?)");
  std::vector<TemplateLine> lines;
  for (int l = 0; l < line_count; ++l) {
    const std::string which = "line " + std::to_string(l) + " of " + std::to_string(line_count);
    TemplateLine tl;
    next("the open/closed flag (0 or 1) of " + which);
    if (tok.size() != 1 || (tok[0] != "0" && tok[0] != "1"))
      fail(reader.line(),
           which + ": expected the open/closed flag (0 or 1), found " + found(line));
    tl.closed = tok[0] == "1";
    const int n = count(which + ": point count: ", "the point count of " + which,
                        "a positive integer", 1, "");
    next("the " + std::to_string(n) + " point indices of " + which);
    if (tok.size() != static_cast<std::size_t>(n))
      fail(reader.line(), which + ": expected " + std::to_string(n) +
                              " point indices (its declared count), found " +
                              std::to_string(tok.size()));
    for (const std::string_view t : tok) {
      int index = 0;
      if (!detail::parse_number(t, index))
        fail(reader.line(),
             which + ": expected an integer point index, found " + detail::shown(t));
      if (index < 0 || index >= point_count)
        fail(reader.line(), which + ": index " + std::to_string(index) + " is outside [0, " +
                                std::to_string(point_count) + ") (the point count)");
      tl.indices.push_back(index);
    }
    lines.push_back(std::move(tl));
  }

  while (reader.next(line)) {
    detail::split_tokens(line, tok);
    if (!tok.empty())
      fail(reader.line(), "expected end of file after " + std::to_string(line_count) +
                              " lines, found " + found(line));
  }

  Template<Scalar> result;
  result.points = Eigen::Map<const Eigen::Matrix<Scalar, 2, Eigen::Dynamic>>(
      xy.data(), 2, static_cast<Eigen::Index>(point_count));
  result.lines = std::move(lines);
  return result;
}

/// Reads a .tem file (see the istream form; messages name `file`). A directory or a file that
/// cannot be opened is a parse_error at line 0. Allocates; throws netsketch::parse_error.
template <typename Scalar = double>
Template<Scalar> read_tem(const std::filesystem::path& file) {
  std::ifstream in = detail::open_for_reading(file);
  return read_tem<Scalar>(in, file.string());
}

/// Writes `t` as .tem text the way Psychomorph does (coordinates tab-separated, always with a
/// decimal point, in the shortest form that reads back exactly), so read_tem gives `t` back and a
/// real file comes out byte for byte. Throws netsketch::invalid_argument when check_template
/// refuses `t` or a coordinate is beyond max_coordinate (nothing is written then) and std::runtime_error when the stream fails. Allocates
/// the text.
template <typename Scalar>
void write_tem(std::ostream& out, const Template<Scalar>& t) {
  check_template(t);
  detail::check_writable_points("write_tem", t.points);
  std::string text = std::to_string(t.points.cols()) + "\n";
  for (Eigen::Index j = 0; j < t.points.cols(); ++j) {
    detail::append_tem_number(text, t.points(0, j));
    text += '\t';
    detail::append_tem_number(text, t.points(1, j));
    text += '\n';
  }
  text += std::to_string(t.lines.size()) + "\n";
  for (const TemplateLine& l : t.lines) {
    text += l.closed ? "1\n" : "0\n";
    text += std::to_string(l.indices.size()) + "\n";
    for (std::size_t k = 0; k < l.indices.size(); ++k) {
      if (k > 0) text += ' ';
      text += std::to_string(l.indices[k]);
    }
    text += '\n';
  }
  out << text;
  if (!out) detail::raise_io_error("write_tem: the stream failed while writing");
}

/// Writes `t` to `file` (replacing it). Throws like the stream form, and std::runtime_error
/// naming the file when it cannot be opened or written.
template <typename Scalar>
void write_tem(const std::filesystem::path& file, const Template<Scalar>& t) {
  check_template(t);  // before the file is touched
  detail::check_writable_points("write_tem " + file.string(), t.points);
  std::ofstream out(file);
  if (!out) detail::raise_io_error(file.string() + ": cannot open the file for writing");
  write_tem(out, t);
  out.close();
  if (!out) detail::raise_io_error(file.string() + ": writing failed");
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
