/// @file
/// A small SVG writer for what the tools draw: faces, sketches, panels and plots.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/detail/xml.hpp>
#include <netsketch/errors.hpp>

#include <Eigen/Core>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Stroke style of one SVG element.
struct SvgStyle {
  std::string stroke = "#222";
  double width = 1.0;
  std::string fill = "none";
  double opacity = 1.0;
  std::string dash;  ///< stroke-dasharray, empty for solid

  /// An unfilled line style.
  static SvgStyle line(std::string color, double line_width, double line_opacity = 1.0,
                       std::string dashes = "") {
    SvgStyle s;
    s.stroke = std::move(color);
    s.width = line_width;
    s.opacity = line_opacity;
    s.dash = std::move(dashes);
    return s;
  }
};

/// Builds an SVG document in memory and writes it in one go. Offline code: allocates, and save()
/// throws std::runtime_error naming the file when it cannot be written.
class SvgDocument {
 public:
  SvgDocument(double width, double height) : width_(width), height_(height) {}

  /// A polyline through the columns of a 2 x M matrix (closed: a polygon).
  template <typename D>
  void polyline(const Eigen::MatrixBase<D>& points, bool closed, const SvgStyle& style = {}) {
    std::ostringstream s;
    s << (closed ? "<polygon" : "<polyline") << " points=\"";
    for (Eigen::Index j = 0; j < points.cols(); ++j)
      s << (j ? " " : "") << number(double(points(0, j))) << ',' << number(double(points(1, j)));
    s << '"' << attributes(style) << "/>";
    body_.push_back(s.str());
  }

  /// A dot per column of a 2 x M matrix.
  template <typename D>
  void dots(const Eigen::MatrixBase<D>& points, double radius, const std::string& fill) {
    for (Eigen::Index j = 0; j < points.cols(); ++j)
      circle(double(points(0, j)), double(points(1, j)), radius, fill);
  }

  void circle(double x, double y, double radius, const std::string& fill) {
    body_.push_back("<circle cx=\"" + number(x) + "\" cy=\"" + number(y) + "\" r=\"" +
                    number(radius) + "\" fill=\"" + fill + "\"/>");
  }

  void line(double x0, double y0, double x1, double y1, const SvgStyle& style = {}) {
    body_.push_back("<line x1=\"" + number(x0) + "\" y1=\"" + number(y0) + "\" x2=\"" +
                    number(x1) + "\" y2=\"" + number(y1) + "\"" + attributes(style) + "/>");
  }

  void rect(double x, double y, double w, double h, const SvgStyle& style = {}) {
    body_.push_back("<rect x=\"" + number(x) + "\" y=\"" + number(y) + "\" width=\"" + number(w) +
                    "\" height=\"" + number(h) + "\"" + attributes(style) + "/>");
  }

  /// Text at (x, y); anchor is start, middle or end. The text is escaped.
  void text(double x, double y, const std::string& content, double size = 12,
            const std::string& anchor = "start", const std::string& fill = "#222") {
    body_.push_back("<text x=\"" + number(x) + "\" y=\"" + number(y) + "\" font-size=\"" +
                    number(size) + "\" text-anchor=\"" + anchor + "\" fill=\"" + fill +
                    "\" font-family=\"sans-serif\">" + escape(content) + "</text>");
  }

  /// Everything added until end_group() is drawn translated by (dx, dy) and scaled by `scale`.
  void begin_group(double dx, double dy, double scale = 1.0) {
    body_.push_back("<g transform=\"translate(" + number(dx) + "," + number(dy) + ") scale(" +
                    number(scale) + ")\">");
  }
  void end_group() { body_.push_back("</g>"); }

  std::string str() const {
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << number(width_) << "\" height=\""
      << number(height_) << "\" viewBox=\"0 0 " << number(width_) << ' ' << number(height_)
      << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    for (const auto& e : body_) s << e << '\n';
    s << "</svg>\n";
    return s.str();
  }

  /// Writes str() to `file` (replacing it). The close is checked too: a small document sits in
  /// the stream's buffer until then, so a full disk shows only there.
  void save(const std::filesystem::path& file) const {
    std::ofstream out(file);
    if (!out) detail::raise_io_error(file.string() + ": cannot open for writing");
    out << str();
    out.close();
    if (!out) detail::raise_io_error(file.string() + ": write failed");
  }

 private:
  static std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
  }
  // The shared XML escaper: a label that is not UTF-8 (a directory name, say) still gives XML.
  static std::string escape(const std::string& in) {
    std::string out;
    detail::append_xml_escaped(out, in);
    return out;
  }
  static std::string attributes(const SvgStyle& s) {
    std::string a = " stroke=\"" + s.stroke + "\" stroke-width=\"" + number(s.width) +
                    "\" fill=\"" + s.fill + "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
    if (s.opacity < 1.0) a += " opacity=\"" + number(s.opacity) + "\"";
    if (!s.dash.empty()) a += " stroke-dasharray=\"" + s.dash + "\"";
    return a;
  }

  double width_, height_;
  std::vector<std::string> body_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
