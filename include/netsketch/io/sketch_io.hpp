/// @file
/// Reading sketches (WebMorph .tem templates, a strict subset of SVG) with their neutral feature
/// points, and writing them as SVG.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <istream>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/sketch.hpp>
#include <netsketch/detail/svg_elements.hpp>
#include <netsketch/detail/svg_path.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/detail/utf8.hpp>
#include <netsketch/detail/xml.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/tem.hpp>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

// ---------------------------------------------------------------------------------------------
// WebMorph / Psychomorph templates

/// How a .tem template becomes a sketch. The format stores neither the photo's size nor a line
/// weight; the defaults are the London set's.
struct TemSketchOptions {
  /// The canvas: the photo's pixels (the London photos are 1350 x 1350). 0: the smallest canvas
  /// from the origin holding every point and landmark (each side rounded up to a whole pixel).
  double width = 1350, height = 1350;
  /// Every stroke's width. 3 px at 1350 px is about 1% of the London faces' outer-eye-corner
  /// distance (median 281 px) and a sixth of an iris loop's radius (18 px), so the irises read as
  /// rings; on the 450 px copies of the photos it is a 1 px pen line.
  double stroke_width = 3.0;
};

/// The sketch a template draws, with `landmarks` (the face's neutral points, same frame). Each
/// template line becomes one polyline stroke named "line L" (its index) on layer 0, in template
/// order, whose points are the template's points at the line's indices, except that a line which
/// ends on its first index (the London irises, lines 2 and 3) becomes a closed stroke without the
/// repeated last point; a line flagged closed is closed as it is. A line of a single distinct
/// point (the London pupils, lines 0 and 1, written "0 0" and "1 1") becomes a one-point stroke:
/// a dot, kept so that no part of the drawing is lost, and drawn by write_sketch_svg as a round
/// dot of the stroke width. Throws netsketch::invalid_argument when check_template refuses `t`,
/// for a template without lines, for bad options, and when check_sketch refuses the result (a
/// non-finite landmark). Allocates the result.
template <typename Scalar, typename D>
Sketch<Scalar> sketch_from_template(const Template<Scalar>& t,
                                    const Eigen::MatrixBase<D>& landmarks,
                                    const TemSketchOptions& options = {}) {
  static_assert(D::RowsAtCompileTime == 2 || D::RowsAtCompileTime == Eigen::Dynamic,
                "sketch_from_template: the landmarks must be 2 x N");
  check_template(t);
  if (landmarks.rows() != 2)
    detail::raise_invalid_argument(
        "landmarks: expected 2 rows (x, y), got " + std::to_string(landmarks.rows()),
        Status::size_mismatch);
  if (t.lines.empty())
    detail::raise_invalid_argument(
        "template: expected at least 1 line (the sketch's strokes), got 0",
        Status::degenerate_input);
  const auto bad_option = [](const char* name, double value) {
    std::string text = std::string("TemSketchOptions::") + name + ": expected a finite number ";
    text += std::string(name) == "stroke_width" ? "> 0" : ">= 0 (0: from the points)";
    text += ", got ";
    detail::append_number(text, value);
    detail::raise_invalid_argument(text, Status::invalid_parameter);
  };
  if (!netsketch::is_finite(options.width) || options.width < 0) bad_option("width", options.width);
  if (!netsketch::is_finite(options.height) || options.height < 0) bad_option("height", options.height);
  if (!netsketch::is_finite(options.stroke_width) || options.stroke_width <= 0)
    bad_option("stroke_width", options.stroke_width);

  Sketch<Scalar> sketch;
  sketch.landmarks = landmarks.template cast<Scalar>();
  sketch.strokes.reserve(t.lines.size());
  for (std::size_t l = 0; l < t.lines.size(); ++l) {
    const TemplateLine& line = t.lines[l];
    std::size_t n = line.indices.size();
    bool closed = line.closed;
    if (n >= 2 && line.indices.front() == line.indices.back()) {
      --n;
      closed = true;
    }
    Stroke<Scalar> s;
    s.points.resize(2, static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k)
      s.points.col(static_cast<Eigen::Index>(k)) = t.points.col(line.indices[k]);
    s.closed = closed && n >= 2;
    s.width = options.stroke_width;
    s.name = "line " + std::to_string(l);
    sketch.strokes.push_back(std::move(s));
  }
  sketch.width = options.width;
  sketch.height = options.height;
  if (sketch.width == 0 || sketch.height == 0) {
    double far_x = 0, far_y = 0;
    const auto extend = [&](const auto& m) {
      for (Eigen::Index j = 0; j < m.cols(); ++j) {
        far_x = std::max(far_x, static_cast<double>(m(0, j)));
        far_y = std::max(far_y, static_cast<double>(m(1, j)));
      }
    };
    for (const auto& s : sketch.strokes) extend(s.points);
    extend(sketch.landmarks);
    if (sketch.width == 0) sketch.width = std::max(1.0, std::ceil(far_x));
    if (sketch.height == 0) sketch.height = std::max(1.0, std::ceil(far_y));
  }
  check_sketch(sketch);
  return sketch;
}

namespace detail {

// The sketch's landmarks: a .pts of exactly the layout's count, so that a file with 60 of 68
// points is refused naming that file and line, not later by a model that never saw the file.
template <typename Scalar>
typename Sketch<Scalar>::Points read_sketch_landmarks_(const std::filesystem::path& pts,
                                                      Eigen::Index landmark_count) {
  if (landmark_count <= 0)
    raise_invalid_argument("landmark_count: expected a positive number (the layout's point "
                           "count), got " + std::to_string(landmark_count),
                           Status::invalid_parameter);
  return read_pts_file_<Scalar>(pts, landmark_count, "the layout's landmark count");
}

}  // namespace detail

/// Reads a template (`tem`, see read_tem) and the face's landmarks (`pts`, see read_pts) into a
/// sketch (see sketch_from_template). `landmark_count` is the layout's point count (68: iBUG,
/// the London set's); the .pts must have exactly that many. Throws netsketch::parse_error naming
/// the file that has the problem (the .tem or the .pts) and its line: a malformed file, a
/// directory, one that cannot be opened, a coordinate beyond netsketch::max_coordinate, a .pts
/// with another point count ("face.pts:2: n_points: expected 68 (the layout's landmark count),
/// found 60"), a template without lines (at line 0 of the .tem); netsketch::invalid_argument for
/// bad options or a landmark_count <= 0. Allocates.
template <typename Scalar = double>
Sketch<Scalar> read_sketch_tem(const std::filesystem::path& tem, const std::filesystem::path& pts,
                               const TemSketchOptions& options = {},
                               Eigen::Index landmark_count = 68) {
  const Template<Scalar> t = read_tem<Scalar>(tem);
  if (t.lines.empty())
    detail::raise_parse_error(tem.string(), 0,
                              "expected at least one line (the sketch's strokes), found none");
  const auto landmarks = detail::read_sketch_landmarks_<Scalar>(pts, landmark_count);
  return sketch_from_template(t, landmarks, options);
}

// ---------------------------------------------------------------------------------------------
// SVG

/// What write_sketch_svg adds around the strokes. Both extras are marked
/// data-netsketch="overlay", which read_sketch_svg skips, so they never come back as strokes.
struct SketchSvgOptions {
  std::string background;      ///< a fill behind the strokes ("white"); empty: none (transparent)
  bool landmarks = false;      ///< draw the sketch's landmarks as dots over the strokes
  double landmark_radius = 0;  ///< 0: the larger canvas side / 300 (4.5 px at 1350 px)
  std::string landmark_color = "#d62728";
};

// The reader is strict like the other readers: a sketch is the drawing that gets animated, and
// an element read halfway or a construct skipped without a word would animate a different
// drawing. What it reads and refuses is listed in docs/data.md ("Sketches").

/// Reads an SVG line sketch from `in`; `name` is the file name used in messages. The landmarks
/// are left empty (see the file form). Read: the root <svg> with a viewBox (the canvas is its
/// size and points are shifted so that its corner is the origin) or, without one, width and
/// height in user units or px; <g>; <path d> (M L H V C S Q T Z, absolute and relative; every
/// subpath one stroke; quadratics as their exact cubics; a subpath with a curve is a
/// cubic_bezier, its lines as exact cubics; without, a polyline); <polyline points>; <polygon
/// points> (closed); <line x1 y1 x2 y2>. Each element's transform (matrix, translate, scale,
/// rotate, skewX, skewY, composed through its groups) is applied to the points and scales the
/// stroke width by sqrt|det|. stroke and stroke-width come from attributes or style="..." and
/// are inherited from groups (defaults "#222222" and 1); data-layer="N" sets the layer
/// (default 0); an id names the stroke. Skipped with their content: <title>, <desc>, <metadata>,
/// <defs>, sodipodi:/inkscape: editor elements, and elements marked data-netsketch="overlay"
/// (the writer's background and landmark dots); comments, processing instructions and a DOCTYPE
/// without internal subset. Anything else throws netsketch::parse_error with the file, the line,
/// the element and what was expected (`face.svg:12: <path id="brow">: expected a number after
/// 'C', found 'x'`): other elements (<rect>, <circle>, <text>, <style>, <use>, nested <svg>...),
/// arcs, malformed numbers, points or transforms, stroke="none", a stroke width that is not > 0,
/// a point beyond netsketch::max_coordinate after its transforms, a canvas larger than it, text
/// outside the skipped elements, malformed or truncated XML, bytes that are not UTF-8 or not XML
/// characters anywhere in the file (with the byte offset), a file without strokes, a file larger
/// than netsketch::max_svg_size, a failed read. Allocates the result.
template <typename Scalar = double>
Sketch<Scalar> read_sketch_svg(std::istream& in, const std::string& name) {
  static_assert(std::is_floating_point_v<Scalar>, "read_sketch_svg: Scalar must be floating point");
  const std::string text = detail::read_all(in, name, max_svg_size, "netsketch::max_svg_size");
  using detail::XmlAttribute;
  using detail::XmlEvent;
  detail::XmlTokenizer tokens(text, name);
  XmlEvent e;

  struct Open {
    std::string element;  // the name, for the end tag
    std::string label;    // "<g id=...>", for messages
    long line;
    detail::SvgStyleState_ style;
    int kind;  // 0 container (svg, g), 1 drawing element, 2 skipped
  };
  std::vector<Open> open;
  Sketch<Scalar> sketch;
  // The line where a text's first non-space character is.
  const auto text_line = [](const XmlEvent& ev) {
    const std::size_t first = ev.text.find_first_not_of(" \t\r\n");
    return ev.line +
           static_cast<long>(std::count(
               ev.text.begin(),
               ev.text.begin() + static_cast<std::ptrdiff_t>(std::min(first, ev.text.size())),
               '\n'));
  };

  // Before the root: only whitespace, comments, the XML declaration, a DOCTYPE.
  for (;;) {
    tokens.next(e);
    if (e.kind == XmlEvent::Kind::text) {
      if (!detail::trim_svg_(e.text).empty())
        tokens.fail(text_line(e), "expected the root element <svg>, found text " +
                                      detail::shown(detail::trim_svg_(e.text)));
      continue;
    }
    if (e.kind == XmlEvent::Kind::end_of_input)
      tokens.fail(e.line, "expected the root element <svg>, found end of file" +
                              std::string(text.empty() ? " (empty file)" : ""));
    if (e.kind == XmlEvent::Kind::end_tag)
      tokens.fail(e.line, "expected the root element <svg>, found </" + e.name + ">");
    break;
  }
  if (e.name != "svg")
    tokens.fail(e.line, "expected the root element <svg>, found <" + e.name + ">");
  {
    const std::string label = detail::svg_element_label_(e);
    const auto value_of = [&](const XmlAttribute& a) {
      return detail::SvgValue{name, label, a.value, a.line};
    };
    if (const XmlAttribute* t = e.attribute("transform"))
      value_of(*t).fail(0, "transform on <svg> is not supported (put it on a <g>)");
    detail::SvgStyleState_ root;
    if (const XmlAttribute* vb = e.attribute("viewBox")) {
      const detail::SvgValue v = value_of(*vb);
      std::vector<double> box;
      std::size_t i = 0;
      detail::read_svg_numbers<double>(v, i, box, "viewBox", "the end of the viewBox");
      detail::skip_svg_space(v.text, i);
      if (box.size() != 4 || i != v.text.size())
        v.fail(i,
               "viewBox: expected 4 numbers 'min-x min-y width height', found " +
                   (i != v.text.size() ? v.found(i, "") : std::to_string(box.size()) + " numbers"));
      if (!(box[2] > 0) || !(box[3] > 0))
        v.fail(0, "viewBox: expected a width and height > 0, found " +
                      detail::shown(detail::trim_svg_(v.text)));
      if (!detail::within_coordinate_limit(box[2]) || !detail::within_coordinate_limit(box[3]))
        v.fail(0, "viewBox: the canvas " + detail::shown(detail::trim_svg_(v.text)) + " is " +
                      detail::coordinate_limit_text());
      sketch.width = box[2];
      sketch.height = box[3];
      root.ctm.e = -box[0];
      root.ctm.f = -box[1];
    } else {
      const XmlAttribute* w = e.attribute("width");
      const XmlAttribute* h = e.attribute("height");
      if (!w || !h)
        tokens.fail(e.line, label + ": expected a viewBox, or width and height (the canvas)");
      sketch.width = detail::parse_svg_length(value_of(*w), "width");
      sketch.height = detail::parse_svg_length(value_of(*h), "height");
      if (!(sketch.width > 0)) value_of(*w).fail(0, "width: expected a number > 0");
      if (!(sketch.height > 0)) value_of(*h).fail(0, "height: expected a number > 0");
      if (!detail::within_coordinate_limit(sketch.width))
        value_of(*w).fail(0, "width: " + detail::shown(w->value) + " is " +
                                 detail::coordinate_limit_text());
      if (!detail::within_coordinate_limit(sketch.height))
        value_of(*h).fail(0, "height: " + detail::shown(h->value) + " is " +
                                 detail::coordinate_limit_text());
    }
    detail::read_svg_style_(e, name, label, root);
    if (e.self_closing)
      tokens.fail(e.line,
                  "expected at least one <path>, <polyline>, <polygon> or <line>, found "
                  "an empty <svg/>");
    open.push_back({e.name, label, e.line, root, 0});
  }

  const auto skipped = [](const XmlEvent& ev) {
    if (ev.name == "title" || ev.name == "desc" || ev.name == "metadata" || ev.name == "defs")
      return true;
    if (ev.name.rfind("sodipodi:", 0) == 0 || ev.name.rfind("inkscape:", 0) == 0) return true;
    return false;
  };
  long root_end = 0;
  while (!open.empty()) {
    tokens.next(e);
    Open& top = open.back();
    switch (e.kind) {
      case XmlEvent::Kind::end_of_input:
        tokens.fail(e.line, "expected </" + top.element + "> (closing " + top.label +
                                " from line " + std::to_string(top.line) +
                                "), found end of file (truncated file?)");
      case XmlEvent::Kind::text:
        if (top.kind != 2 && !detail::trim_svg_(e.text).empty())
          tokens.fail(text_line(e), top.label + ": unexpected text " +
                                        detail::shown(detail::trim_svg_(e.text)) +
                                        " (a sketch draws no text; notes belong in <desc>)");
        break;
      case XmlEvent::Kind::end_tag:
        if (e.name != top.element)
          tokens.fail(e.line, "expected </" + top.element + "> (closing " + top.label +
                                  " from line " + std::to_string(top.line) + "), found </" +
                                  e.name + ">");
        root_end = e.line;
        open.pop_back();
        break;
      case XmlEvent::Kind::start_tag: {
        const std::string label = detail::svg_element_label_(e);
        int kind = 2;
        detail::SvgStyleState_ style = top.style;
        if (top.kind == 2) {
          kind = 2;
        } else if (const XmlAttribute* overlay = e.attribute("data-netsketch")) {
          if (overlay->value != "overlay")
            detail::SvgValue{name, label, overlay->value, overlay->line}.fail(
                0, "data-netsketch: expected 'overlay', found " + detail::shown(overlay->value));
          kind = 2;
        } else if (skipped(e)) {
          kind = 2;
        } else if (top.kind == 1) {
          tokens.fail(e.line, top.label + ": unexpected child " + label +
                                  " (a drawing element holds at most <title> or <desc>)");
        } else if (e.name == "g") {
          kind = 0;
          detail::read_svg_style_(e, name, label, style);
        } else if (e.name == "path" || e.name == "polyline" || e.name == "polygon" ||
                   e.name == "line") {
          kind = 1;
          detail::read_svg_style_(e, name, label, style);
          detail::add_svg_strokes_<Scalar>(e, name, label, style, sketch.strokes);
        } else if (e.name == "svg") {
          tokens.fail(e.line, label + ": a nested <svg> is not supported");
        } else {
          tokens.fail(e.line, label +
                                  ": unsupported element (a line sketch is drawn with "
                                  "<path>, <polyline>, <polygon> and <line>, grouped by "
                                  "<g>)");
        }
        if (!e.self_closing) open.push_back({e.name, label, e.line, std::move(style), kind});
        break;
      }
    }
  }
  // After the root: only whitespace, comments and processing instructions.
  for (;;) {
    tokens.next(e);
    if (e.kind == XmlEvent::Kind::end_of_input) break;
    if (e.kind != XmlEvent::Kind::text || !detail::trim_svg_(e.text).empty())
      tokens.fail(
          e.kind == XmlEvent::Kind::text ? text_line(e) : e.line,
          "expected end of file after </svg>, found " +
              (e.kind == XmlEvent::Kind::text ? "text " + detail::shown(detail::trim_svg_(e.text))
               : e.kind == XmlEvent::Kind::start_tag ? "<" + e.name + ">"
                                                     : "</" + e.name + ">"));
  }
  if (sketch.strokes.empty())
    tokens.fail(root_end,
                "expected at least one <path>, <polyline>, <polygon> or <line> (the "
                "sketch's strokes), found none");
  return sketch;
}

/// Reads an SVG sketch (see the stream form) and the face's landmarks (`pts`, see read_pts),
/// exactly `landmark_count` of them (the layout's point count; 68: iBUG, the London set's).
/// Throws netsketch::parse_error naming the file that has the problem (the .svg or the .pts) and
/// its line: see the stream form, and a directory or a file that cannot be opened (line 0), a
/// .pts with another point count ("face.pts:2: n_points: expected 68 (the layout's landmark
/// count), found 60"); netsketch::invalid_argument for a landmark_count <= 0. Allocates.
template <typename Scalar = double>
Sketch<Scalar> read_sketch_svg(const std::filesystem::path& svg, const std::filesystem::path& pts,
                               Eigen::Index landmark_count = 68) {
  std::ifstream in = detail::open_for_reading(svg, std::ios::binary);
  Sketch<Scalar> sketch = read_sketch_svg<Scalar>(in, svg.string());
  sketch.landmarks = detail::read_sketch_landmarks_<Scalar>(pts, landmark_count);
  return sketch;
}

namespace detail {

// A text the writer copies into the SVG as drawing data (a colour) must already be XML text:
// replacing its bytes would change the drawing, so it is refused, naming what and where.
inline void check_svg_text_(const std::string& what, std::string_view text) {
  const TextProblem p = find_text_problem(text, true);
  if (p)
    raise_invalid_argument(what + ": expected XML text (UTF-8 without control characters), " +
                               "found " + describe_text_problem(text, p) + " at byte " +
                               std::to_string(p.offset),
                           Status::invalid_parameter);
}

// What sketch_svg writes as each stroke's id: its name as XML text (see append_xml_escaped),
// or nothing when that is empty or not unique among the strokes. One hash map, so a sketch of
// 10^5 strokes costs 10^5 look-ups (counting the names per stroke took a minute there).
template <typename Scalar>
std::vector<std::string> svg_stroke_ids_(const std::vector<Stroke<Scalar>>& strokes) {
  std::vector<std::string> ids(strokes.size());
  for (std::size_t i = 0; i < strokes.size(); ++i) append_xml_escaped(ids[i], strokes[i].name);
  std::unordered_map<std::string_view, std::size_t> count;
  count.reserve(ids.size());
  for (const std::string& id : ids)
    if (!id.empty()) ++count[id];
  for (std::string& id : ids)
    if (!id.empty() && count[id] != 1) id.clear();
  return ids;
}

template <typename Scalar>
void append_svg_point_(std::string& out, const Eigen::Matrix<Scalar, 2, Eigen::Dynamic>& p,
                       Eigen::Index j, char separator) {
  append_number(out, p(0, j));
  out += separator;
  append_number(out, p(1, j));
}

}  // namespace detail

/// The SVG text of `sketch` (see write_sketch_svg). Throws netsketch::invalid_argument when
/// check_sketch refuses the sketch, for an unknown canvas (width or height 0), for bad options
/// and for a colour (a stroke's, the background, landmark_color) that is not UTF-8 XML text,
/// and for a canvas side or a stroke point beyond max_coordinate (read_sketch_svg would refuse
/// the file).
/// Linear in the strokes. Allocates.
template <typename Scalar>
std::string sketch_svg(const Sketch<Scalar>& sketch, const SketchSvgOptions& options = {}) {
  check_sketch(sketch);
  for (const double side : {static_cast<double>(sketch.width), static_cast<double>(sketch.height)})
    if (!detail::within_coordinate_limit(side))
      detail::raise_invalid_argument("sketch_svg: the canvas (" + std::to_string(sketch.width) + " x " +
                                         std::to_string(sketch.height) + ") is " + detail::coordinate_limit_text() +
                                         ": the readers would refuse the file",
                                     Status::invalid_parameter);
  for (std::size_t i = 0; i < sketch.strokes.size(); ++i)
    detail::check_writable_points("sketch_svg: stroke " + std::to_string(i), sketch.strokes[i].points);
  if (!(sketch.width > 0) || !(sketch.height > 0))
    detail::raise_invalid_argument(
        "sketch: width, height: expected the canvas size (> 0) for the SVG, got " +
            detail::number_text_(sketch.width) + " x " + detail::number_text_(sketch.height),
        Status::invalid_parameter);
  if (!netsketch::is_finite(options.landmark_radius) || options.landmark_radius < 0)
    detail::raise_invalid_argument(
        "SketchSvgOptions::landmark_radius: expected a finite number >= 0 (0: automatic), got " +
            detail::number_text_(options.landmark_radius),
        Status::invalid_parameter);
  detail::check_svg_text_("SketchSvgOptions::background", options.background);
  detail::check_svg_text_("SketchSvgOptions::landmark_color", options.landmark_color);
  for (std::size_t i = 0; i < sketch.strokes.size(); ++i)
    detail::check_svg_text_("sketch: stroke " + std::to_string(i) + ": color",
                            sketch.strokes[i].color);

  std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"";
  detail::append_number(out, sketch.width);
  out += "\" height=\"";
  detail::append_number(out, sketch.height);
  out += "\" viewBox=\"0 0 ";
  detail::append_number(out, sketch.width);
  out += ' ';
  detail::append_number(out, sketch.height);
  out += "\">\n";
  if (!options.background.empty()) {
    out += "<rect data-netsketch=\"overlay\" width=\"100%\" height=\"100%\" fill=\"";
    detail::append_xml_escaped(out, options.background);
    out += "\"/>\n";
  }

  // Stable: equal layers keep their order.
  std::vector<std::size_t> order(sketch.strokes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return sketch.strokes[a].layer < sketch.strokes[b].layer;
  });
  // Names become ids only when unique, so the document stays valid SVG.
  const std::vector<std::string> ids = detail::svg_stroke_ids_(sketch.strokes);

  out += "<g fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const std::size_t i : order) {
    const Stroke<Scalar>& s = sketch.strokes[i];
    const Eigen::Index n = s.points.cols();
    const bool as_path = s.kind == StrokeKind::cubic_bezier || n == 1;
    out += as_path ? "<path" : s.closed ? "<polygon" : "<polyline";
    if (!ids[i].empty()) out += " id=\"" + ids[i] + '"';
    if (s.layer != 0) out += " data-layer=\"" + std::to_string(s.layer) + "\"";
    if (!s.color.empty()) {
      out += " stroke=\"";
      detail::append_xml_escaped(out, s.color);
      out += '"';
    }
    out += " stroke-width=\"";
    detail::append_number(out, s.width);
    out += '"';
    if (!as_path) {
      out += " points=\"";
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j > 0) out += ' ';
        detail::append_svg_point_(out, s.points, j, ',');
      }
    } else if (n == 1) {
      // A dot: a zero-length closed subpath, which SVG draws as the round cap.
      out += " d=\"M ";
      detail::append_svg_point_(out, s.points, 0, ' ');
      out += " Z";
    } else {
      out += " d=\"M ";
      detail::append_svg_point_(out, s.points, 0, ' ');
      for (Eigen::Index j = 1; j + 2 < n; j += 3) {
        out += " C ";
        for (Eigen::Index k = 0; k < 3; ++k) {
          if (k > 0) out += ' ';
          detail::append_svg_point_(out, s.points, j + k, ' ');
        }
      }
      if (s.closed) out += " Z";
    }
    out += "\"/>\n";
  }
  out += "</g>\n";

  if (options.landmarks && sketch.landmarks.cols() > 0) {
    const double r = options.landmark_radius > 0 ? options.landmark_radius
                                                 : std::max(sketch.width, sketch.height) / 300.0;
    out += "<g data-netsketch=\"overlay\" fill=\"";
    detail::append_xml_escaped(out, options.landmark_color);
    out += "\">\n";
    for (Eigen::Index j = 0; j < sketch.landmarks.cols(); ++j) {
      out += "<circle cx=\"";
      detail::append_number(out, sketch.landmarks(0, j));
      out += "\" cy=\"";
      detail::append_number(out, sketch.landmarks(1, j));
      out += "\" r=\"";
      detail::append_number(out, r);
      out += "\"/>\n";
    }
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

/// Writes `sketch` as SVG: the canvas as width, height and viewBox "0 0 width height"; an
/// optional background; the strokes in layer order (stable), each with its stroke colour,
/// stroke-width, data-layer (when not 0) and id (its name, when non-empty and unique; a name
/// is a label, so one that is not UTF-8 XML text is written with U+FFFD in place of each
/// offending sequence, and uniqueness is that of the written ids; the file is XML whatever the
/// names): a polyline as <polyline> (closed: <polygon>), a cubic Bezier as <path d="M .. C ..
/// [Z]">, a one-point stroke as the dot <path d="M x y Z"/>; optional landmark dots. Coordinates
/// are written in the shortest text that reads back exactly, so read_sketch_svg gives back the same
/// points, kinds, closed flags, widths, colours and layers, in layer order. Throws like
/// sketch_svg (nothing is written then) and std::runtime_error when the stream fails.
template <typename Scalar>
void write_sketch_svg(std::ostream& out, const Sketch<Scalar>& sketch,
                      const SketchSvgOptions& options = {}) {
  const std::string text = sketch_svg(sketch, options);
  out << text;
  if (!out) detail::raise_io_error("write_sketch_svg: the stream failed while writing");
}

/// Writes `sketch` to `file` (replacing it). Throws like sketch_svg before the file is touched,
/// and, like SvgDocument::save, std::runtime_error naming the file when it cannot be opened or
/// written.
template <typename Scalar>
void write_sketch_svg(const std::filesystem::path& file, const Sketch<Scalar>& sketch,
                      const SketchSvgOptions& options = {}) {
  const std::string text = sketch_svg(sketch, options);
  std::ofstream out(file, std::ios::binary);
  if (!out) detail::raise_io_error(file.string() + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) detail::raise_io_error(file.string() + ": write failed");
}

/// A sketch by its file's extension: a London template (.tem, read_sketch_tem) or an SVG
/// (anything else, read_sketch_svg), with its neutral feature points (.pts). Throws like those.
template <typename Scalar = double>
Sketch<Scalar> read_sketch(const std::filesystem::path& sketch, const std::filesystem::path& landmarks) {
  return sketch.extension() == ".tem" ? read_sketch_tem<Scalar>(sketch, landmarks)
                                      : read_sketch_svg<Scalar>(sketch, landmarks);
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
