// Tests for io/mediapipe.hpp, on MediaPipe's own canonical face model (tests/data/mediapipe, its
// 468 vertices, Apache 2.0) made into a 478-point landmarker result: the table's iBUG 68 points
// lie where the 82 London dlib faces put them on average (similarity-aligned, in eye distances),
// a shifted table does not; every left-right pair of iBUG 68 maps to mirrored vertices of the
// symmetric mesh; the features keep their order (lids, lips, brows, jaw); bad input is refused
// with the output untouched.
#include <doctest/doctest.h>

#include <netsketch/io/mediapipe.hpp>
#include <netsketch/io/pts.hpp>

#include <array>
#include <complex>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "test_data.hpp"

namespace {

using Point = std::complex<double>;

// The canonical model's vertices (x, y, z, y up).
std::vector<std::array<double, 3>> canonical_vertices() {
  std::ifstream in(std::string(NETSKETCH_TEST_OWN_DATA_DIR) + "/mediapipe/canonical_face_model_vertices.txt");
  REQUIRE(in);
  std::vector<std::array<double, 3>> v;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::array<double, 3> p{};
    s >> p[0] >> p[1] >> p[2];
    REQUIRE(s);
    v.push_back(p);
  }
  REQUIRE(v.size() == 468);
  return v;
}

// The model seen from the front as a landmarker result: 478 points (the 10 iris points copies of
// vertices 467 down to 458: the mapping never reads them), x and y normalised to a 640 x 480
// image, y down, z as given.
std::vector<float> landmarker_result(const std::vector<std::array<double, 3>>& v) {
  std::vector<float> r;
  for (std::size_t i = 0; i < 478; ++i) {
    const auto& p = v[i < 468 ? i : 468 - 1 - (i - 468)];
    r.push_back(float(0.5 + p[0] / 40));   // about 0.3 .. 0.7 of the width
    r.push_back(float(0.5 - p[1] / 30));   // y down
    r.push_back(float(p[2] / 40));
  }
  return r;
}

Eigen::Matrix2Xd mapped(const std::vector<float>& result, const std::array<int, 68>& table) {
  Eigen::Matrix2Xd out(2, 68);
  for (int i = 0; i < 68; ++i) {
    const float* p = result.data() + 3 * std::size_t(table[std::size_t(i)]);
    out(0, i) = double(p[0]) * 640, out(1, i) = double(p[1]) * 480;
  }
  return out;
}

// The London neutrals' mean dlib face.
Eigen::Matrix2Xd london_mean() {
  Eigen::Matrix2Xd mean = Eigen::Matrix2Xd::Zero(2, 68);
  const std::vector<std::string> ids = netsketch_test::london_ids();
  for (const std::string& id : ids) mean += netsketch_test::london("neutral", id);
  return mean / double(ids.size());
}

// Each point of `a` against `b` after the least-squares similarity taking a onto b (closed
// form in complex numbers), in b's eye distances (|p36 - p45|).
std::vector<double> residuals(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  const auto at = [](const Eigen::Matrix2Xd& m, int i) { return Point(m(0, i), m(1, i)); };
  Point ma, mb;
  for (int i = 0; i < 68; ++i) ma += at(a, i) / 68.0, mb += at(b, i) / 68.0;
  Point num;
  double den = 0;
  for (int i = 0; i < 68; ++i) num += (at(b, i) - mb) * std::conj(at(a, i) - ma), den += std::norm(at(a, i) - ma);
  const Point s = num / den;
  const double iod = std::abs(at(b, 45) - at(b, 36));
  std::vector<double> r;
  for (int i = 0; i < 68; ++i) r.push_back(std::abs(s * (at(a, i) - ma) + mb - at(b, i)) / iod);
  return r;
}

}  // namespace

TEST_CASE("mediapipe: the table's points where dlib puts them, on MediaPipe's canonical face") {
  const std::vector<float> result = landmarker_result(canonical_vertices());
  Eigen::Matrix2Xd ibug(2, 68);
  REQUIRE(netsketch::mediapipe_to_ibug68(result.data(), 478, 3, 640, 480, ibug) == netsketch::Status::ok);
  // The function is the table read at its stride and scaled to pixels.
  CHECK((ibug - mapped(result, netsketch::mediapipe_ibug68_source)).cwiseAbs().maxCoeff() < 1e-3);
  const std::vector<double> r = residuals(ibug, london_mean());
  double mean = 0, largest = 0;
  for (double v : r) mean += v / 68, largest = std::max(largest, v);
  CAPTURE(mean);
  CAPTURE(largest);
  CHECK(mean < 0.04);
  CHECK(largest < 0.12);
  // The control: the jaw shifted by one point along the mesh's own contour is far off.
  std::array<int, 68> shifted = netsketch::mediapipe_ibug68_source;
  for (int i = 0; i < 16; ++i) shifted[std::size_t(i)] = netsketch::mediapipe_ibug68_source[std::size_t(i + 1)];
  const std::vector<double> off = residuals(mapped(result, shifted), london_mean());
  CHECK(*std::max_element(off.begin(), off.begin() + 16) > 0.2);
}

TEST_CASE("mediapipe: left and right map to mirrored vertices of the symmetric mesh") {
  const std::vector<std::array<double, 3>> v = canonical_vertices();
  const auto& t = netsketch::mediapipe_ibug68_source;
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < 8; ++i) pairs.emplace_back(i, 16 - i);                      // jaw
  for (int i = 0; i < 5; ++i) pairs.emplace_back(17 + i, 26 - i);                 // brows
  for (auto p : {std::pair{31, 35}, {32, 34}, {36, 45}, {37, 44}, {38, 43}, {39, 42}, {40, 47}, {41, 46},
                 {48, 54}, {49, 53}, {50, 52}, {59, 55}, {58, 56}, {60, 64}, {61, 63}, {67, 65}})
    pairs.push_back(p);
  for (const auto& pair : pairs) {
    const int i = pair.first, k = pair.second;  // not a structured binding: CAPTURE's lambda takes them
    CAPTURE(i);
    CAPTURE(k);
    const auto& a = v[std::size_t(t[std::size_t(i)])];
    const auto& b = v[std::size_t(t[std::size_t(k)])];
    CHECK(a[0] < 0);  // the first of each pair on the image's left (the subject's right)
    CHECK(std::abs(a[0] + b[0]) < 1e-3);
    CHECK(std::abs(a[1] - b[1]) < 1e-3);
    CHECK(std::abs(a[2] - b[2]) < 1e-3);
  }
  for (int i : {8, 27, 28, 29, 30, 33, 51, 57, 62, 66}) CHECK(v[std::size_t(t[std::size_t(i)])][0] == 0);  // the midline
}

TEST_CASE("mediapipe: the features keep iBUG 68's order on the canonical face") {
  const std::vector<float> result = landmarker_result(canonical_vertices());
  Eigen::Matrix2Xd f(2, 68);
  REQUIRE(netsketch::mediapipe_to_ibug68(result.data(), 468, 3, 640, 480, f) == netsketch::Status::ok);
  for (int i = 0; i < 8; ++i) CHECK((f(0, i) < f(0, i + 1) && f(0, 16 - i) > f(0, 15 - i)));  // the jaw, left to right
  for (int i = 0; i < 8; ++i) CHECK(f(1, i) < f(1, i + 1));                                   // down to the chin
  for (int i = 17; i < 26; ++i)
    if (i != 21) CHECK(f(0, i) < f(0, i + 1));  // each brow left to right
  for (int i = 17; i < 27; ++i) CHECK(f(1, i) < std::min(f(1, 37), f(1, 44)));  // the brows over the eyes
  CHECK((f(1, 37) < f(1, 41) && f(1, 38) < f(1, 40) && f(1, 43) < f(1, 47) && f(1, 44) < f(1, 46)));  // lids
  for (int i = 49; i <= 53; ++i) CHECK(f(1, i) < f(1, 108 - i));  // the outer upper lip over the lower
  for (int i = 61; i <= 63; ++i) CHECK(f(1, i) <= f(1, 128 - i) + 1e-9);  // a closed mouth: the inner lips touch
  for (int i = 27; i < 30; ++i) CHECK(f(1, i) < f(1, i + 1));              // the bridge, down to the tip
  CHECK((f(1, 30) < f(1, 33) && f(1, 33) < f(1, 51)));                     // tip, base, upper lip
}

TEST_CASE("mediapipe: bad input refused, the output untouched") {
  std::vector<float> result = landmarker_result(canonical_vertices());
  Eigen::Matrix2Xf out = Eigen::Matrix2Xf::Constant(2, 68, -7);
  const Eigen::Matrix2Xf kept = out;
  using netsketch::Status;
  CHECK(netsketch::mediapipe_to_ibug68(result.data(), 477, 3, 640, 480, out) == Status::size_mismatch);
  CHECK(netsketch::mediapipe_to_ibug68(result.data(), 478, 1, 640, 480, out) == Status::size_mismatch);
  CHECK(netsketch::mediapipe_to_ibug68(nullptr, 478, 3, 640, 480, out) == Status::size_mismatch);
  Eigen::Matrix2Xf small(2, 67);
  CHECK(netsketch::mediapipe_to_ibug68(result.data(), 478, 3, 640, 480, small) == Status::size_mismatch);
  CHECK(netsketch::mediapipe_to_ibug68(result.data(), 478, 3, 0, 480, out) == Status::invalid_parameter);
  CHECK(netsketch::mediapipe_to_ibug68(result.data(), 478, 3, 640, std::numeric_limits<float>::infinity(), out) ==
        Status::invalid_parameter);
  result[3 * 152 + 1] = std::numeric_limits<float>::quiet_NaN();  // the chin, iBUG 8
  CHECK(netsketch::mediapipe_to_ibug68(result.data(), 478, 3, 640, 480, out) == Status::non_finite_input);
  CHECK(out == kept);
  result[3 * 152 + 1] = 5000.0f;  // 2.4e6 px: beyond netsketch::max_coordinate
  CHECK(netsketch::mediapipe_to_ibug68(result.data(), 478, 3, 640, 480, out) == Status::overflow);
  CHECK(out == kept);
  result[3 * 152 + 1] = 0.5f;
  result[3 * 470] = std::numeric_limits<float>::quiet_NaN();  // an iris point: not used
  CHECK(netsketch::mediapipe_to_ibug68(result.data(), 478, 3, 640, 480, out) == Status::ok);
  // x and y only (a stride of 2) read the same face.
  std::vector<float> xy;
  for (std::size_t i = 0; i < 478; ++i) xy.push_back(result[3 * i]), xy.push_back(result[3 * i + 1]);
  Eigen::Matrix2Xf from_xy(2, 68);
  REQUIRE(netsketch::mediapipe_to_ibug68(xy.data(), 478, 2, 640, 480, from_xy) == Status::ok);
  CHECK(from_xy == out);
}
