// Writes the seed corpus of fuzz_sketch_svg from a real London sketch (scripts/fuzz.sh runs it):
//   sketch_svg_seed TEM PTS OUT_PREFIX
// OUT_PREFIX.svg is the sketch as read_sketch_tem reads it, with the landmark dots and a
// background; OUT_PREFIX_curves.svg draws every polyline as the Catmull-Rom cubic through its
// points, on three layers in two colours, so that the fuzzer starts from curves and layers too.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <netsketch/io/sketch_io.hpp>
#include <string>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: sketch_svg_seed TEM PTS OUT_PREFIX\n");
    return 2;
  }
  try {
    netsketch::Sketch<> s = netsketch::read_sketch_tem(argv[1], argv[2]);
    netsketch::SketchSvgOptions o;
    o.landmarks = true;
    o.background = "white";
    netsketch::write_sketch_svg(std::string(argv[3]) + ".svg", s, o);
    for (std::size_t i = 0; i < s.strokes.size(); ++i) {
      auto& st = s.strokes[i];
      st.layer = static_cast<int>(i % 3);
      st.color = i % 2 ? "#1f77b4" : "#222222";
      const Eigen::Index n = st.points.cols();
      if (n < 2) continue;
      const Eigen::Index segments = st.closed ? n : n - 1;
      Eigen::Matrix2Xd c(2, 3 * segments + 1);
      const auto at = [&](Eigen::Index k) -> Eigen::Vector2d {
        if (st.closed) return st.points.col(((k % n) + n) % n);
        return st.points.col(std::min<Eigen::Index>(std::max<Eigen::Index>(k, 0), n - 1));
      };
      c.col(0) = at(0);
      for (Eigen::Index k = 0; k < segments; ++k) {
        c.col(3 * k + 1) = at(k) + (at(k + 1) - at(k - 1)) / 6.0;
        c.col(3 * k + 2) = at(k + 1) - (at(k + 2) - at(k)) / 6.0;
        c.col(3 * k + 3) = at(k + 1);
      }
      st.kind = netsketch::StrokeKind::cubic_bezier;
      st.points = c;
      st.closed = false;
    }
    netsketch::write_sketch_svg(std::string(argv[3]) + "_curves.svg", s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sketch_svg_seed: %s\n", e.what());
    return 1;
  }
  return 0;
}
