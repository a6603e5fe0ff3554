/// @file
/// The value grammars of the SVG sketch reader: numbers, lengths, point lists, transform lists
/// and path data (every command but arcs). Not API.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/detail/text_io.hpp>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

/// An affine map x' = a x + c y + e, y' = b x + d y + f (SVG's matrix(a b c d e f)).
struct SvgAffine {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;

  /// This map after `o` (o first): SVG's "this o" in a transform list.
  SvgAffine operator*(const SvgAffine& o) const noexcept {
    return {a * o.a + c * o.b, b * o.a + d * o.b,     a * o.c + c * o.d,
            b * o.c + d * o.d, a * o.e + c * o.f + e, b * o.e + d * o.f + f};
  }
  bool is_identity() const noexcept {
    return a == 1 && b == 0 && c == 0 && d == 1 && e == 0 && f == 0;
  }
  /// The factor a stroke width is scaled by: sqrt(|det|), exact for similarities, the geometric
  /// mean of the principal stretches otherwise.
  double width_scale() const noexcept { return std::sqrt(std::abs(a * d - b * c)); }
};

/// An attribute value being parsed and where it came from, so that every error names the file,
/// the line of the offending character, the element and what was expected.
struct SvgValue {
  const std::string& file;
  const std::string& element;  ///< "<path id=\"brow\">"
  std::string_view text;       ///< the (decoded) value, or the part of it being parsed
  long line;                   ///< the line where `text` starts

  [[noreturn]] void fail(std::size_t pos, const std::string& what) const {
    const std::size_t end = std::min(pos, text.size());
    const long at =
        line + static_cast<long>(
                   std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
    raise_parse_error(file, at, element + ": " + what);
  }
  /// What sits at `pos`, for "found ...".
  std::string found(std::size_t pos, const char* at_end) const {
    if (pos >= text.size()) return at_end;
    return shown(text.substr(pos, 1));
  }
  /// The part [pos, pos + n) as its own value (for a style declaration).
  SvgValue sub(std::size_t pos, std::size_t n) const {
    const std::size_t end = std::min(pos, text.size());
    return {file, element, text.substr(end, n),
            line + static_cast<long>(std::count(
                       text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n'))};
  }
};

inline bool svg_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
inline bool svg_digit(char c) noexcept { return c >= '0' && c <= '9'; }

inline void skip_svg_space(std::string_view s, std::size_t& i) noexcept {
  while (i < s.size() && svg_space(s[i])) ++i;
}

enum class SvgNumber { none, ok, out_of_range };

/// Scans an SVG number (sign, digits, fraction, exponent: "-1.5e3", ".5", "1." ; no "inf" or
/// "nan") at s[i] and converts it as a T with std::from_chars (locale-free, correctly rounded:
/// a float file reads as the very floats it was written from), widened to double. On `ok` and
/// `out_of_range`, i is past the number.
template <typename T>
SvgNumber scan_svg_number(std::string_view s, std::size_t& i, double& value) noexcept {
  std::size_t j = i;
  if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
  const std::size_t mantissa = j;
  while (j < s.size() && svg_digit(s[j])) ++j;
  bool digits = j > mantissa;
  if (j < s.size() && s[j] == '.') {
    const std::size_t fraction = ++j;
    while (j < s.size() && svg_digit(s[j])) ++j;
    digits = digits || j > fraction;
  }
  if (!digits) return SvgNumber::none;
  if (j < s.size() && (s[j] == 'e' || s[j] == 'E')) {
    std::size_t k = j + 1;
    if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
    if (k < s.size() && svg_digit(s[k])) {
      while (k < s.size() && svg_digit(s[k])) ++k;
      j = k;
    }
  }
  // from_chars takes no leading '+'.
  const std::size_t first = s[i] == '+' ? i + 1 : i;
  T v{};
  const std::from_chars_result r =
      std::from_chars(s.data() + first, s.data() + j, v, std::chars_format::general);
  i = j;
  if (r.ec != std::errc() || r.ptr != s.data() + j || !netsketch::is_finite(v))
    return SvgNumber::out_of_range;
  value = static_cast<double>(v);
  return SvgNumber::ok;
}

/// A number list with comma-wsp separators (points="1,2 3,4", viewBox, transform arguments):
/// reads numbers at s[i] until something else; `what` starts the messages. The list may not end
/// in a comma.
template <typename T>
void read_svg_numbers(const SvgValue& v, std::size_t& i, std::vector<double>& out,
                      const std::string& what, const char* at_end) {
  const std::string_view s = v.text;
  bool after_comma = false;
  for (;;) {
    skip_svg_space(s, i);
    double x = 0;
    const std::size_t start = i;
    const SvgNumber r = scan_svg_number<T>(s, i, x);
    if (r == SvgNumber::out_of_range)
      v.fail(start,
             what + ": the number " + shown(s.substr(start, i - start)) + " is out of range");
    if (r == SvgNumber::none) {
      if (after_comma)
        v.fail(start, what + ": expected a number after ',', found " + v.found(start, at_end));
      return;
    }
    out.push_back(x);
    skip_svg_space(s, i);
    after_comma = i < s.size() && s[i] == ',';
    if (after_comma) ++i;
  }
}

/// A length: a number with an optional "px" (user units), surrounded by spaces. Other units
/// and percentages are refused: the reader does not know the viewport they would need.
inline double parse_svg_length(const SvgValue& v, const std::string& what) {
  const std::string_view s = v.text;
  std::size_t i = 0;
  skip_svg_space(s, i);
  double x = 0;
  const std::size_t start = i;
  const SvgNumber r = scan_svg_number<double>(s, i, x);
  if (r == SvgNumber::ok && s.substr(i, 2) == "px") i += 2;
  std::size_t end = i;
  skip_svg_space(s, end);
  if (r == SvgNumber::none || end != s.size()) {
    std::size_t stop = s.size();
    while (stop > start && svg_space(s[stop - 1])) --stop;
    v.fail(start,
           what + ": expected a number (user units, optionally 'px'), found " +
               (stop == start ? std::string("nothing") : shown(s.substr(start, stop - start))));
  }
  if (r == SvgNumber::out_of_range)
    v.fail(start, what + ": the number " + shown(s.substr(start, i - start)) + " is out of range");
  return x;
}

/// A transform list: matrix, translate, scale, rotate, skewX, skewY (SVG 1.1), composed left
/// to right as SVG does (the rightmost applies first).
inline SvgAffine parse_svg_transform(const SvgValue& v) {
  const std::string_view s = v.text;
  SvgAffine m;
  std::size_t i = 0;
  std::vector<double> args;
  bool after_comma = false;
  constexpr double pi = 3.14159265358979323846;
  for (;;) {
    skip_svg_space(s, i);
    if (i >= s.size()) {
      if (after_comma) v.fail(i, "transform: expected a transform after ',', found nothing");
      return m;
    }
    const std::size_t name_at = i;
    while (i < s.size() && ((s[i] >= 'a' && s[i] <= 'z') || (s[i] >= 'A' && s[i] <= 'Z'))) ++i;
    const std::string_view name = s.substr(name_at, i - name_at);
    int min_args = 0, max_args = 0;
    if (name == "matrix")
      min_args = max_args = 6;
    else if (name == "translate" || name == "scale")
      min_args = 1, max_args = 2;
    else if (name == "rotate")
      min_args = 1, max_args = 3;
    else if (name == "skewX" || name == "skewY")
      min_args = max_args = 1;
    else
      v.fail(name_at, "transform: unsupported " +
                          (name.empty() ? v.found(name_at, "end") : shown(name)) +
                          " (expected matrix, translate, scale, rotate, skewX or skewY)");
    skip_svg_space(s, i);
    if (i >= s.size() || s[i] != '(')
      v.fail(i, "transform: expected '(' after '" + std::string(name) + "', found " +
                    v.found(i, "end of the transform"));
    ++i;
    args.clear();
    const std::string what = "transform: " + std::string(name) + "(...)";
    read_svg_numbers<double>(v, i, args, what, "the end of the transform");
    skip_svg_space(s, i);
    if (i >= s.size() || s[i] != ')')
      v.fail(i, what + ": expected a number or ')', found " + v.found(i, "end of the transform"));
    ++i;
    const auto count = static_cast<int>(args.size());
    if (count < min_args || count > max_args || (name == "rotate" && count == 2))
      v.fail(name_at, what + ": expected " +
                          (name == "rotate"       ? std::string("1 or 3 numbers")
                           : max_args == 1        ? std::string("1 number")
                           : min_args == max_args ? std::to_string(min_args) + " numbers"
                                                  : std::to_string(min_args) + " or " +
                                                        std::to_string(max_args) + " numbers") +
                          ", found " + std::to_string(count));
    SvgAffine t;
    if (name == "matrix") {
      t = {args[0], args[1], args[2], args[3], args[4], args[5]};
    } else if (name == "translate") {
      t.e = args[0];
      t.f = count > 1 ? args[1] : 0.0;
    } else if (name == "scale") {
      t.a = args[0];
      t.d = count > 1 ? args[1] : args[0];
    } else if (name == "rotate") {
      const double r = args[0] * pi / 180.0;
      const double cs = std::cos(r), sn = std::sin(r);
      t = {cs, sn, -sn, cs, 0, 0};
      if (count == 3) {
        const SvgAffine to{1, 0, 0, 1, args[1], args[2]}, back{1, 0, 0, 1, -args[1], -args[2]};
        t = to * t * back;
      }
    } else if (name == "skewX") {
      t.c = std::tan(args[0] * pi / 180.0);
    } else {
      t.b = std::tan(args[0] * pi / 180.0);
    }
    m = m * t;
    skip_svg_space(s, i);
    after_comma = i < s.size() && s[i] == ',';
    if (after_comma) ++i;
  }
}

/// One subpath of a path, in user units before any transform. `cubic` holds the subpath as
/// cubic Bezier control points (lines converted exactly: thirds of the chord); `vertices` the
/// end points only, which is the whole subpath when `curved` is false.
struct SvgSubpath {
  bool curved = false;
  bool closed = false;
  std::vector<double> vertices;  ///< x0 y0 x1 y1 ...
  std::vector<double> cubic;     ///< P0 C C P1 ... as x y pairs
};

/// Parses SVG path data: M m L l H h V v C c S s Q q T t Z z (arcs are refused: convert them to
/// curves), implicit repeated commands, a drawing command after Z starting a new subpath at the
/// last start point. Quadratic segments become the exact cubic (control points P0 + 2/3 (Q - P0)
/// and P1 + 2/3 (Q - P1)). T is the number type the coordinates are read as.
template <typename T>
std::vector<SvgSubpath> parse_svg_path(const SvgValue& v) {
  const std::string_view s = v.text;
  const char* at_end = "end of the path data";
  std::vector<SvgSubpath> out;
  SvgSubpath sp;
  bool open = false;
  double cx = 0, cy = 0, sx = 0, sy = 0;  // current point, subpath start
  double rx = 0, ry = 0;                  // last control point, for S and T
  char last = 0;                          // last command, upper case
  char cmd = 0;
  std::size_t i = 0;
  bool after_comma = false;

  const auto finish = [&] {
    if (!open) return;
    if (sp.vertices.size() == 2) sp.closed = false;  // a dot is never closed
    out.push_back(std::move(sp));
    sp = SvgSubpath{};
    open = false;
  };
  const auto begin = [&](double x, double y) {
    finish();
    sp.vertices = {x, y};
    sp.cubic = {x, y};
    open = true;
    sx = x;
    sy = y;
  };
  const auto ensure_open = [&] {
    if (!open) begin(cx, cy);
  };
  const auto line_to = [&](double x, double y) {
    ensure_open();
    sp.vertices.insert(sp.vertices.end(), {x, y});
    sp.cubic.insert(sp.cubic.end(), {cx + (x - cx) / 3, cy + (y - cy) / 3, cx + 2 * (x - cx) / 3,
                                     cy + 2 * (y - cy) / 3, x, y});
    cx = x;
    cy = y;
  };
  const auto cubic_to = [&](double x1, double y1, double x2, double y2, double x, double y) {
    ensure_open();
    sp.curved = true;
    sp.vertices.insert(sp.vertices.end(), {x, y});
    sp.cubic.insert(sp.cubic.end(), {x1, y1, x2, y2, x, y});
    cx = x;
    cy = y;
  };
  const auto number = [&]() {
    skip_svg_space(s, i);
    double x = 0;
    const std::size_t start = i;
    const SvgNumber r = scan_svg_number<T>(s, i, x);
    if (r == SvgNumber::none)
      v.fail(start,
             std::string("expected a number after '") + cmd + "', found " + v.found(start, at_end));
    if (r == SvgNumber::out_of_range)
      v.fail(start, "the number " + shown(s.substr(start, i - start)) + " after '" +
                        std::string(1, cmd) + "' is out of range");
    skip_svg_space(s, i);
    after_comma = i < s.size() && s[i] == ',';
    if (after_comma) ++i;
    return x;
  };

  for (;;) {
    skip_svg_space(s, i);
    if (i >= s.size()) {
      if (after_comma) v.fail(i, "expected a number after ',', found end of the path data");
      if (cmd == 0) v.fail(i, "expected path data ('M' or 'm' first), found nothing");
      break;
    }
    const char c = s[i];
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) {
      if (after_comma) v.fail(i, "expected a number after ',', found " + v.found(i, at_end));
      if (c == 'A' || c == 'a')
        v.fail(i, std::string("the arc command '") + c +
                      "' is not supported (convert arcs to cubic curves)");
      if (std::string_view("MmLlHhVvCcSsQqTtZz").find(c) == std::string_view::npos)
        v.fail(i, "unknown path command " + v.found(i, at_end));
      if (cmd == 0 && c != 'M' && c != 'm')
        v.fail(i, std::string("expected 'M' or 'm' first, found '") + c + "'");
      cmd = c;
      ++i;
    } else if (cmd == 0) {
      v.fail(i, "expected 'M' or 'm' first, found " + v.found(i, at_end));
    } else if (cmd == 'Z' || cmd == 'z') {
      v.fail(i, std::string("expected a command after '") + cmd + "', found " + v.found(i, at_end));
    } else if (cmd == 'M') {
      cmd = 'L';  // further pairs after a moveto are linetos
    } else if (cmd == 'm') {
      cmd = 'l';
    }
    const bool rel = cmd >= 'a' && cmd <= 'z';
    const double ox = rel ? cx : 0, oy = rel ? cy : 0;
    const char upper = static_cast<char>(rel ? cmd - 'a' + 'A' : cmd);
    switch (upper) {
      case 'M': {
        const double x = number() + ox;
        const double y = number() + oy;
        begin(x, y);
        cx = x;
        cy = y;
        break;
      }
      case 'Z':
        if (open) {
          sp.closed = true;
          finish();
        }
        cx = sx;
        cy = sy;
        break;
      case 'L': {
        const double x = number() + ox;
        const double y = number() + oy;
        line_to(x, y);
        break;
      }
      case 'H':
        line_to(number() + ox, cy);
        break;
      case 'V': {
        const double y = number() + oy;
        line_to(cx, y);
        break;
      }
      case 'C': {
        double p[6];
        for (int k = 0; k < 6; ++k) p[k] = number() + (k % 2 == 0 ? ox : oy);
        cubic_to(p[0], p[1], p[2], p[3], p[4], p[5]);
        rx = p[2];
        ry = p[3];
        break;
      }
      case 'S': {
        double p[4];
        for (int k = 0; k < 4; ++k) p[k] = number() + (k % 2 == 0 ? ox : oy);
        const bool reflect = last == 'C' || last == 'S';
        const double x1 = reflect ? 2 * cx - rx : cx, y1 = reflect ? 2 * cy - ry : cy;
        cubic_to(x1, y1, p[0], p[1], p[2], p[3]);
        rx = p[0];
        ry = p[1];
        break;
      }
      case 'Q':
      case 'T': {
        double qx = 0, qy = 0, x = 0, y = 0;
        if (upper == 'Q') {
          qx = number() + ox;
          qy = number() + oy;
        } else {
          const bool reflect = last == 'Q' || last == 'T';
          qx = reflect ? 2 * cx - rx : cx;
          qy = reflect ? 2 * cy - ry : cy;
        }
        x = number() + ox;
        y = number() + oy;
        const double x0 = cx, y0 = cy;
        cubic_to(x0 + 2.0 / 3.0 * (qx - x0), y0 + 2.0 / 3.0 * (qy - y0), x + 2.0 / 3.0 * (qx - x),
                 y + 2.0 / 3.0 * (qy - y), x, y);
        rx = qx;
        ry = qy;
        break;
      }
      default:
        break;
    }
    last = upper;
  }
  finish();
  return out;
}

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
