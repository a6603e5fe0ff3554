/// @file
/// How read_sketch_svg reads one drawing element: its label for messages, the presentation
/// attributes it inherits from its groups (transform, stroke, stroke-width, style, data-layer),
/// and its subpaths or point list as strokes mapped through its transform. io's own helpers (they
/// read through text_io.hpp): not API.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/sketch.hpp>
#include <netsketch/detail/number_text.hpp>
#include <netsketch/detail/svg_path.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/detail/xml.hpp>
#include <netsketch/errors.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

inline std::string svg_element_label_(const XmlEvent& e) {
  std::string label = "<" + e.name;
  if (const XmlAttribute* id = e.attribute("id")) {
    constexpr std::size_t max_len = 40;
    label +=
        " id=\"" + id->value.substr(0, max_len) + (id->value.size() > max_len ? "..." : "") + "\"";
  }
  return label + ">";
}

inline std::string_view trim_svg_(std::string_view s) noexcept {
  std::size_t a = 0, b = s.size();
  while (a < b && svg_space(s[a])) ++a;
  while (b > a && svg_space(s[b - 1])) --b;
  return s.substr(a, b - a);
}

// The style a drawing element sees: its own attributes over what its groups set.
struct SvgStyleState_ {
  SvgAffine ctm;
  std::string color = "#222222";
  double width = 1.0;  // in the element's own user units (before the transform)
  int layer = 0;
};

// Applies one presentation value (from an attribute or a style declaration) to `st`.
inline void apply_svg_property_(std::string_view name, const SvgValue& value, SvgStyleState_& st) {
  const std::string_view text = trim_svg_(value.text);
  if (text == "inherit" || text.empty()) return;
  if (name == "stroke") {
    st.color = std::string(text);
  } else if (name == "stroke-width") {
    st.width = parse_svg_length(value, "stroke-width");
  }
}

// Reads an element's transform, stroke, stroke-width, style and data-layer into `st`.
inline void read_svg_style_(const XmlEvent& e, const std::string& file, const std::string& label,
                            SvgStyleState_& st) {
  const auto value_of = [&](const XmlAttribute& a) {
    return SvgValue{file, label, a.value, a.line};
  };
  if (const XmlAttribute* a = e.attribute("transform"))
    st.ctm = st.ctm * parse_svg_transform(value_of(*a));
  for (const char* key : {"stroke", "stroke-width"})
    if (const XmlAttribute* a = e.attribute(key)) apply_svg_property_(key, value_of(*a), st);
  if (const XmlAttribute* a = e.attribute("style")) {
    // CSS declarations "name: value; ...", which override the attributes.
    const SvgValue style = value_of(*a);
    const std::string_view s = style.text;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find(';', start);
      if (end == std::string_view::npos) end = s.size();
      const std::string_view decl = s.substr(start, end - start);
      if (!trim_svg_(decl).empty()) {
        const std::size_t colon = decl.find(':');
        if (colon == std::string_view::npos)
          style.fail(start, "style: expected 'name: value', found " + shown(trim_svg_(decl)));
        const std::string_view name = trim_svg_(decl.substr(0, colon));
        if (name == "stroke" || name == "stroke-width")
          apply_svg_property_(name, style.sub(start + colon + 1, end - start - colon - 1), st);
      }
      start = end + 1;
    }
  }
  if (const XmlAttribute* a = e.attribute("data-layer")) {
    const std::string_view v = trim_svg_(a->value);
    if (!parse_number(v, st.layer))
      SvgValue{file, label, a->value, a->line}.fail(
          0, "data-layer: expected an integer, found " + shown(a->value));
  }
}

// One drawing element as strokes: its subpaths (path) or its point list, mapped through the
// element's CTM, with its style.
template <typename Scalar>
void add_svg_strokes_(const XmlEvent& e, const std::string& file, const std::string& label,
                      const SvgStyleState_& st, std::vector<Stroke<Scalar>>& strokes) {
  const auto required = [&](const char* key) -> const XmlAttribute& {
    const XmlAttribute* a = e.attribute(key);
    if (!a) raise_parse_error(file, e.line, label + ": expected a '" + key + "' attribute");
    return *a;
  };
  std::vector<SvgSubpath> subpaths;
  if (e.name == "path") {
    const XmlAttribute& d = required("d");
    subpaths = parse_svg_path<Scalar>(SvgValue{file, label, d.value, d.line});
  } else if (e.name == "line") {
    SvgSubpath sp;
    for (const char* key : {"x1", "y1", "x2", "y2"}) {
      const XmlAttribute* a = e.attribute(key);
      // SVG's default for a missing coordinate is 0.
      const double x = a ? parse_svg_length(SvgValue{file, label, a->value, a->line}, key) : 0.0;
      sp.vertices.push_back(static_cast<double>(static_cast<Scalar>(x)));
    }
    subpaths.push_back(std::move(sp));
  } else {  // polyline, polygon
    const XmlAttribute& p = required("points");
    const SvgValue v{file, label, p.value, p.line};
    SvgSubpath sp;
    std::size_t i = 0;
    read_svg_numbers<Scalar>(v, i, sp.vertices, "points", "the end of the points");
    skip_svg_space(v.text, i);
    if (i < v.text.size()) v.fail(i, "points: expected a number, found " + v.found(i, "the end"));
    if (sp.vertices.empty()) v.fail(0, "points: expected at least one point 'x,y', found none");
    if (sp.vertices.size() % 2 != 0)
      v.fail(0, "points: expected pairs of numbers 'x,y', found an odd count (" +
                    std::to_string(sp.vertices.size()) + ")");
    sp.closed = e.name == "polygon" && sp.vertices.size() > 2;
    subpaths.push_back(std::move(sp));
  }

  const double width = st.width * st.ctm.width_scale();
  if (!(st.width > 0))
    raise_parse_error(
        file, e.line, label + ": stroke-width: expected a number > 0, got " + [&] {
          std::string t;
          append_number(t, st.width);
          return t;
        }());
  if (!netsketch::is_finite(width) || width <= 0)
    raise_parse_error(file, e.line,
                      label + ": the transform makes the stroke width " +
                          (netsketch::is_finite(width) ? "0 (a singular matrix)" : "infinite"));
  std::string lower = st.color;
  for (char& c : lower) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  if (lower == "none")
    raise_parse_error(file, e.line,
                      label +
                          ": stroke 'none': a line sketch's elements are "
                          "stroked (expected a colour)");
  const std::string base = e.attribute("id") ? e.attribute("id")->value
                                             : "<" + e.name + "> at line " + std::to_string(e.line);
  const bool identity = st.ctm.is_identity();
  // Checked on the final position, in double and before the cast to Scalar: relative
  // coordinates add up and a transform can scale a small number to 1e308.
  const auto point_outside = [&](Eigen::Index j, double x, double y) {
    raise_parse_error(file, e.line,
                      label + ": point " + std::to_string(j) + " is " + number_pair_text(x, y) +
                          " after relative coordinates and transforms, " +
                          coordinate_limit_text());
  };
  for (std::size_t k = 0; k < subpaths.size(); ++k) {
    const SvgSubpath& sp = subpaths[k];
    const std::vector<double>& xy = sp.curved ? sp.cubic : sp.vertices;
    Stroke<Scalar> s;
    s.kind = sp.curved ? StrokeKind::cubic_bezier : StrokeKind::polyline;
    const auto n = static_cast<Eigen::Index>(xy.size() / 2);
    s.points.resize(2, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double x = xy[std::size_t(2 * j)], y = xy[std::size_t(2 * j + 1)];
      const SvgAffine& m = st.ctm;
      const double tx = identity ? x : m.a * x + m.c * y + m.e;
      const double ty = identity ? y : m.b * x + m.d * y + m.f;
      if (!within_coordinate_limit(tx) || !within_coordinate_limit(ty)) point_outside(j, tx, ty);
      s.points(0, j) = static_cast<Scalar>(tx);
      s.points(1, j) = static_cast<Scalar>(ty);
    }
    s.closed = sp.closed && n >= 2;
    s.width = width;
    s.layer = st.layer;
    s.color = st.color;
    s.name = k == 0 ? base : base + " (subpath " + std::to_string(k + 1) + ")";
    strokes.push_back(std::move(s));
  }
}

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
