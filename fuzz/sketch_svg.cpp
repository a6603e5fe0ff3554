// libFuzzer target for read_sketch_svg. Only netsketch::parse_error is an expected outcome.
// On success: at least one stroke, every point finite, cubic strokes of 3m + 1 points, widths
// finite and > 0, a positive canvas (validate_sketch agrees); stroke_points has point_count()
// columns and assign_points puts them back unchanged; sketch_svg then read_sketch_svg gives the
// same strokes in layer order (the bits of every point, kinds, closed flags, widths, colours,
// layers) and the same canvas, and writing that again, with the same names, gives the same
// text. When the float reader succeeds, the double reader did too, with the same strokes' kinds
// and sizes.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <netsketch/core/sketch.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_check.hpp"

namespace {

bool same_bits(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  return a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = netsketch_fuzz::text(data, size);
  netsketch::Sketch<> s;
  bool read = true;
  try {
    std::istringstream in(text);
    s = netsketch::read_sketch_svg(in, "fuzz.svg");
  } catch (const netsketch::parse_error&) {
    read = false;
  }
  try {
    std::istringstream in(text);
    const netsketch::Sketch<float> f = netsketch::read_sketch_svg<float>(in, "fuzz.svg");
    NETSKETCH_FUZZ_CHECK(read);
    NETSKETCH_FUZZ_CHECK(f.strokes.size() == s.strokes.size());
    for (std::size_t i = 0; i < f.strokes.size(); ++i) {
      NETSKETCH_FUZZ_CHECK(f.strokes[i].kind == s.strokes[i].kind);
      NETSKETCH_FUZZ_CHECK(f.strokes[i].points.cols() == s.strokes[i].points.cols());
    }
  } catch (const netsketch::parse_error&) {
  }
  if (!read) return 0;

  NETSKETCH_FUZZ_CHECK(!s.strokes.empty());
  NETSKETCH_FUZZ_CHECK(s.width > 0 && std::isfinite(s.width));
  NETSKETCH_FUZZ_CHECK(s.height > 0 && std::isfinite(s.height));
  NETSKETCH_FUZZ_CHECK(s.landmarks.cols() == 0);
  for (const auto& st : s.strokes) {
    NETSKETCH_FUZZ_CHECK(st.points.cols() > 0);
    NETSKETCH_FUZZ_CHECK(netsketch::all_finite(st.points));
    if (st.kind == netsketch::StrokeKind::cubic_bezier)
      NETSKETCH_FUZZ_CHECK(st.points.cols() >= 4 && (st.points.cols() - 1) % 3 == 0);
    NETSKETCH_FUZZ_CHECK(std::isfinite(st.width) && st.width > 0);
    NETSKETCH_FUZZ_CHECK(!(st.closed && st.points.cols() == 1));
  }
  NETSKETCH_FUZZ_CHECK(netsketch::validate_sketch(s) == netsketch::Status::ok);
  const Eigen::Matrix2Xd all = s.stroke_points();
  NETSKETCH_FUZZ_CHECK(all.cols() == s.point_count());
  const netsketch::Sketch<> before = s;
  NETSKETCH_FUZZ_CHECK(s.assign_points(all) == netsketch::Status::ok);
  for (std::size_t i = 0; i < s.strokes.size(); ++i)
    NETSKETCH_FUZZ_CHECK(same_bits(s.strokes[i].points, before.strokes[i].points));

  const std::string first = netsketch::sketch_svg(s);
  std::istringstream written(first);
  const netsketch::Sketch<> back = netsketch::read_sketch_svg(written, "rewritten.svg");
  NETSKETCH_FUZZ_CHECK(back.width == s.width && back.height == s.height);
  NETSKETCH_FUZZ_CHECK(back.strokes.size() == s.strokes.size());
  std::vector<std::size_t> order(s.strokes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return s.strokes[a].layer < s.strokes[b].layer;
  });
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto& a = back.strokes[i];
    const auto& b = s.strokes[order[i]];
    NETSKETCH_FUZZ_CHECK(a.kind == b.kind);
    NETSKETCH_FUZZ_CHECK(same_bits(a.points, b.points));
    NETSKETCH_FUZZ_CHECK(a.closed == b.closed);
    NETSKETCH_FUZZ_CHECK(a.width == b.width);
    NETSKETCH_FUZZ_CHECK(a.layer == b.layer);
    NETSKETCH_FUZZ_CHECK(a.color == b.color);
  }
  // Names are for messages: an element without id is named by its line, which moves when the
  // file is rewritten, so the texts are compared with the first names.
  netsketch::Sketch<> renamed = back;
  for (std::size_t i = 0; i < order.size(); ++i) renamed.strokes[i].name = s.strokes[order[i]].name;
  NETSKETCH_FUZZ_CHECK(netsketch::sketch_svg(renamed) == first);
  return 0;
}
