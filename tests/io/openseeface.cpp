// Tests for io/openseeface.hpp. Datagrams are built here from the layout facetracker.py sends
// (field by field, little-endian), not by the library: each field decodes to what was written,
// a few fields from literal bytes; faces of both sizes; wrong sizes refused with nothing
// written; the mapping onto iBUG 68 exact, and its inner mouth corner estimate measured on the
// shipped dlib tracks.
#include <doctest/doctest.h>

#include <netsketch/io/openseeface.hpp>
#include <netsketch/io/track.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "test_data.hpp"

namespace {

// Appends little-endian values, as Python's struct.pack does on the x86 machines that run
// OpenSeeFace (its native order, no padding between single values).
struct Datagram {
  std::vector<unsigned char> bytes;
  void u8(unsigned v) { bytes.push_back(static_cast<unsigned char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8((v >> (8 * i)) & 0xffu);
  }
  void f32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    u32(bits);
  }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    u32(std::uint32_t(bits & 0xffffffffu));
    u32(std::uint32_t(bits >> 32));
  }
};

// One face in facetracker.py's order; values derived from `seed` so two faces differ everywhere.
// points: 68 (x, y) pairs in OpenSeeFace's order.
void add_face(Datagram& d, float seed, const std::vector<float>& points, bool features = true) {
  d.f64(1000.5 + seed);           // time
  d.u32(std::uint32_t(7 + seed));  // id
  d.f32(640), d.f32(480);          // width, height
  d.f32(0.9f + seed / 100), d.f32(0.8f + seed / 100);  // right, left eye open
  d.u8(1);                         // success
  d.f32(12.5f + seed);             // PnP error
  for (int i = 0; i < 4; ++i) d.f32(0.1f * float(i) + seed);   // quaternion
  for (int i = 0; i < 3; ++i) d.f32(10.0f * float(i) + seed);  // euler
  for (int i = 0; i < 3; ++i) d.f32(-1.0f * float(i) + seed);  // translation
  for (int i = 0; i < 68; ++i) d.f32(0.5f + float(i) / 200 + seed / 1000);  // confidence
  for (float v : points) d.f32(v);                                           // 68 x (x, y)
  for (int i = 0; i < 3 * 70; ++i) d.f32(float(i) + seed);                   // 70 x (x, -y, -z)
  if (features)
    for (int i = 0; i < 14; ++i) d.f32(float(i) / 14 + seed);
}

// Where OpenSeeFace sends iBUG 68 point i (not 60 or 64), from its own numbering, not from the
// library's table: tracker.py's FeatureExtractor takes the mouth corners as 58 and 62
// (mouth_wide = |p58 - p62|) and the inner lips as 59-61 and 63-65 (mouth_open), and its mean
// face face_3d lists the upper outer lip 48-52 (from the right corner's side to the left's) and
// the lower outer lip 53-57 (from the left corner's side back), as iBUG 49-53 and 55-59 run.
int osf_index_of(int ibug) {
  if (ibug < 48) return ibug;
  if (ibug == 48) return 58;
  if (ibug <= 53) return 48 + (ibug - 49);
  if (ibug == 54) return 62;
  if (ibug <= 59) return 53 + (ibug - 55);
  if (ibug <= 63) return 59 + (ibug - 61);
  return 63 + (ibug - 65);
}

std::vector<float> numbered_points(float seed) {
  std::vector<float> p;
  for (int i = 0; i < 68; ++i) p.push_back(1000 + float(i) + seed), p.push_back(2000 + float(i) + seed);
  return p;
}

// A dlib (iBUG 68) face as OpenSeeFace sends it: its order, no 60 and 64, the pupils (its 66,
// right, and 67, left) at the middles of the lids.
std::vector<float> as_openseeface(const Eigen::Matrix2Xd& face) {
  std::vector<float> points(2 * 68);
  for (int i = 0; i < 68; ++i)
    if (i != 60 && i != 64)
      for (int r = 0; r < 2; ++r) points[std::size_t(2 * osf_index_of(i) + r)] = float(face(r, i));
  for (int k = 0; k < 2; ++k)
    for (int r = 0; r < 2; ++r)
      points[std::size_t(2 * (66 + k) + r)] = float((face(r, k ? 43 : 37) + face(r, k ? 46 : 40)) / 2);
  return points;
}

// Those points through a datagram, decoded and mapped onto iBUG 68.
Eigen::Matrix2Xd through_datagram(const std::vector<float>& points) {
  Datagram d;
  add_face(d, 0, points);
  netsketch::OpenSeeFaceFace f;
  REQUIRE(netsketch::decode_openseeface(d.bytes.data(), d.bytes.size(), &f, 1).status == netsketch::Status::ok);
  Eigen::Matrix2Xd ibug(2, 68);
  REQUIRE(netsketch::openseeface_to_ibug68(f, ibug) == netsketch::Status::ok);
  return ibug;
}

}  // namespace

TEST_CASE("openseeface: two faces of a datagram decode field by field") {
  Datagram d;
  add_face(d, 0, numbered_points(0));
  add_face(d, 3, numbered_points(3));
  REQUIRE(d.bytes.size() == 2 * netsketch::openseeface_face_bytes);
  netsketch::OpenSeeFaceFace faces[3];
  const auto r = netsketch::decode_openseeface(d.bytes.data(), d.bytes.size(), faces, 3);
  REQUIRE(r.status == netsketch::Status::ok);
  CHECK(r.faces == 2);
  CHECK(r.decoded == 2);
  CHECK(r.face_bytes == 1785);
  for (int k = 0; k < 2; ++k) {
    CAPTURE(k);
    const float seed = k == 0 ? 0.0f : 3.0f;
    const netsketch::OpenSeeFaceFace& f = faces[k];
    CHECK(f.time == 1000.5 + seed);
    CHECK(f.id == 7 + int(seed));
    CHECK(f.width == 640);
    CHECK(f.height == 480);
    CHECK(f.right_eye_open == 0.9f + seed / 100);
    CHECK(f.left_eye_open == 0.8f + seed / 100);
    CHECK(f.success);
    CHECK(f.fit_error == 12.5f + seed);
    for (int i = 0; i < 4; ++i) CHECK(f.quaternion[std::size_t(i)] == 0.1f * float(i) + seed);
    for (int i = 0; i < 3; ++i) CHECK(f.euler[std::size_t(i)] == 10.0f * float(i) + seed);
    for (int i = 0; i < 3; ++i) CHECK(f.translation[std::size_t(i)] == -1.0f * float(i) + seed);
    CHECK(f.confidence[0] == 0.5f + seed / 1000);
    CHECK(f.confidence[67] == 0.5f + 67.0f / 200 + seed / 1000);
    CHECK(f.points[0] == 1000 + seed);  // OpenSeeFace's point 0: x (the image column) first
    CHECK(f.points[1] == 2000 + seed);
    CHECK(f.points[2 * 67 + 1] == 2067 + seed);
    CHECK(f.points_3d[0] == seed);
    CHECK(f.points_3d[209] == 209 + seed);
    CHECK(f.has_features);
    CHECK(f.features[13] == 13.0f / 14 + seed);
  }
}

TEST_CASE("openseeface: little-endian fields from literal bytes") {
  Datagram d;
  add_face(d, 0, numbered_points(0));
  // time 1.5 (f64), id 0x01020304, width 640.0f: their little-endian bytes, written by hand.
  const unsigned char time[8] = {0, 0, 0, 0, 0, 0, 0xf8, 0x3f};
  const unsigned char id[4] = {0x04, 0x03, 0x02, 0x01};
  const unsigned char width[4] = {0x00, 0x00, 0x20, 0x44};
  std::memcpy(d.bytes.data(), time, 8);
  std::memcpy(d.bytes.data() + 8, id, 4);
  std::memcpy(d.bytes.data() + 12, width, 4);
  d.bytes[28] = 0;  // success: the byte after time, id, width, height and both eyes (8 + 4 + 16)
  netsketch::OpenSeeFaceFace f;
  REQUIRE(netsketch::decode_openseeface(d.bytes.data(), d.bytes.size(), &f, 1).status == netsketch::Status::ok);
  CHECK(f.time == 1.5);
  CHECK(f.id == 0x01020304);
  CHECK(f.width == 640.0f);
  CHECK_FALSE(f.success);
  CHECK(f.fit_error == 12.5f);  // the field after the byte: the offsets hold
}

TEST_CASE("openseeface: an older tracker's 1729-byte faces; wrong sizes refused, nothing written") {
  Datagram old;
  add_face(old, 0, numbered_points(0), false);
  add_face(old, 1, numbered_points(1), false);
  REQUIRE(old.bytes.size() == 2 * netsketch::openseeface_face_bytes_without_features);
  netsketch::OpenSeeFaceFace faces[2];
  faces[1].features.fill(5);
  const auto r = netsketch::decode_openseeface(old.bytes.data(), old.bytes.size(), faces, 2);
  REQUIRE(r.status == netsketch::Status::ok);
  CHECK(r.face_bytes == 1729);
  CHECK(r.faces == 2);
  CHECK_FALSE(faces[1].has_features);
  CHECK(faces[1].features[0] == 0);
  CHECK(faces[1].points[0] == 1001);

  // Capacity below the faces sent: the first ones, and how many there were.
  netsketch::OpenSeeFaceFace one;
  const auto partial = netsketch::decode_openseeface(old.bytes.data(), old.bytes.size(), &one, 1);
  CHECK(partial.faces == 2);
  CHECK(partial.decoded == 1);
  CHECK(one.points[0] == 1000);

  Datagram d;
  add_face(d, 0, numbered_points(0));
  for (std::size_t size : {std::size_t(0), std::size_t(1), std::size_t(1784), std::size_t(1786),
                           std::size_t(1785 + 1729), std::size_t(1728)}) {
    CAPTURE(size);
    std::vector<unsigned char> bytes(size, 0);
    if (size > 0) std::memcpy(bytes.data(), d.bytes.data(), std::min(size, d.bytes.size()));  // data() of an empty vector may be null
    netsketch::OpenSeeFaceFace f;
    f.id = -99;
    const auto bad = netsketch::decode_openseeface(bytes.data(), bytes.size(), &f, 1);
    CHECK(bad.status == netsketch::Status::size_mismatch);
    CHECK(bad.decoded == 0);
    CHECK(f.id == -99);
  }
}

TEST_CASE("openseeface: onto iBUG 68, the inner mouth corners estimated; a NaN refused") {
  Datagram d;
  add_face(d, 0, numbered_points(0));
  netsketch::OpenSeeFaceFace f;
  REQUIRE(netsketch::decode_openseeface(d.bytes.data(), d.bytes.size(), &f, 1).status == netsketch::Status::ok);
  Eigen::Matrix2Xd ibug(2, 68);
  REQUIRE(netsketch::openseeface_to_ibug68(f, ibug) == netsketch::Status::ok);
  // OpenSeeFace point j sits at (1000 + j, 2000 + j); each iBUG point must come from the
  // OpenSeeFace point of the same place (osf_index_of, from OpenSeeFace's own numbering).
  for (int i = 0; i < 68; ++i) {
    if (i == 60 || i == 64) continue;
    const int j = osf_index_of(i);
    CAPTURE(i);
    CHECK(ibug(0, i) == 1000 + j);
    CHECK(ibug(1, i) == 2000 + j);
  }
  const auto estimate = [&](int corner, int a, int b, int r) {
    return ibug(r, corner) + 0.2 * ((ibug(r, a) + ibug(r, b)) / 2 - ibug(r, corner));
  };
  for (int r = 0; r < 2; ++r) {
    CHECK(ibug(r, 60) == doctest::Approx(estimate(48, 61, 67, r)).epsilon(1e-6));
    CHECK(ibug(r, 64) == doctest::Approx(estimate(54, 63, 65, r)).epsilon(1e-6));
  }
  Eigen::Matrix2Xf wrong(2, 66);
  CHECK(netsketch::openseeface_to_ibug68(f, wrong) == netsketch::Status::size_mismatch);
  Eigen::Matrix2Xd kept = ibug;
  f.points[2 * 20] = 2e6f;  // beyond netsketch::max_coordinate: refused as the file readers refuse it
  CHECK(netsketch::openseeface_to_ibug68(f, ibug) == netsketch::Status::overflow);
  CHECK(ibug == kept);
  f.points[2 * 20] = -1e6f;  // the limit itself is accepted
  CHECK(netsketch::openseeface_to_ibug68(f, ibug) == netsketch::Status::ok);
  kept = ibug;
  f.points[2 * 33 + 1] = std::numeric_limits<float>::quiet_NaN();
  CHECK(netsketch::openseeface_to_ibug68(f, ibug) == netsketch::Status::non_finite_input);
  CHECK(ibug == kept);
}

TEST_CASE("openseeface: the numbering's own invariants, on a face laid out in its order") {
  // Independently of the table: in OpenSeeFace's order 58 and 62 are the mouth's extremes and
  // 48-52 lie above 53-57; mapped, iBUG's 48 and 54 must be the extremes and 49-53 above 55-59.
  const netsketch::Track<double> track =
      netsketch::read_track(netsketch_test::require_data("tracks/pyfeat_man.lm68.txt"));
  const std::vector<float> points = as_openseeface(track.shape(0));
  const auto x = [&](int j) { return points[std::size_t(2 * j)]; };
  const auto y = [&](int j) { return points[std::size_t(2 * j + 1)]; };
  for (int j = 48; j <= 57; ++j) CHECK((x(58) < x(j) && x(j) < x(62)));  // corners 58 (image left), 62
  for (int j = 48; j <= 52; ++j) CHECK(y(j) < y(53 + (52 - j)));        // upper over lower outer lip
  const Eigen::Matrix2Xd ibug = through_datagram(points);
  for (int i = 49; i <= 59; ++i)
    if (i != 54) CHECK((ibug(0, 48) < ibug(0, i) && ibug(0, i) < ibug(0, 54)));
  for (int i = 49; i <= 53; ++i) CHECK(ibug(1, i) < ibug(1, 108 - i));  // 49 over 59, ..., 53 over 55
  CHECK(ibug(1, 62) < ibug(1, 66));
}

TEST_CASE("openseeface: the inner mouth corner estimate on the shipped dlib tracks") {
  // Each dlib frame sent as OpenSeeFace would send it, mapped back: every tracked point exact; the two estimated corners near dlib's own, much nearer than the
  // outer corner they start from.
  double estimate_error = 0, corner_error = 0;
  long frames = 0;
  for (const char* name : {"tracks/pexels_woman.lm68.txt", "tracks/pyfeat_man.lm68.txt"}) {
    const netsketch::Track<double> track = netsketch::read_track(netsketch_test::require_data(name));
    for (Eigen::Index t = 0; t < track.size(); ++t) {
      const Eigen::Matrix2Xd face = track.shape(t);
      const Eigen::Matrix2Xd back = through_datagram(as_openseeface(face));
      const double iod = (face.col(45) - face.col(36)).norm();
      for (int i = 0; i < 68; ++i)
        if (i != 60 && i != 64) REQUIRE((back.col(i) - face.col(i)).norm() < 1e-3);  // float rounding
      for (const auto& e : netsketch::openseeface_inner_corner_estimates) {
        estimate_error += (back.col(e.point) - face.col(e.point)).norm() / iod;
        corner_error += (face.col(e.corner) - face.col(e.point)).norm() / iod;
      }
      ++frames;
    }
  }
  estimate_error /= double(2 * frames), corner_error /= double(2 * frames);
  CAPTURE(estimate_error);
  CAPTURE(corner_error);
  // Measured (docs/data.md): about 0.012 and 0.047 eye distances. The margins fail an estimate
  // pointing the wrong way or a share far from the fitted one.
  CHECK(estimate_error < 0.02);
  CHECK(estimate_error < corner_error / 2.5);
}

TEST_CASE("openseeface: the encoder writes the bytes facetracker.py's layout gives, both sizes") {
  // The datagram built here field by field, decoded, encoded again: the same bytes.
  for (const bool features : {true, false}) {
    CAPTURE(features);
    Datagram d;
    add_face(d, 2, numbered_points(2), features);
    netsketch::OpenSeeFaceFace f;
    REQUIRE(netsketch::decode_openseeface(d.bytes.data(), d.bytes.size(), &f, 1).status == netsketch::Status::ok);
    std::vector<unsigned char> out(d.bytes.size() + 8, 0xab);
    REQUIRE(netsketch::encode_openseeface(f, out.data(), out.size()) == d.bytes.size());
    CHECK(std::equal(d.bytes.begin(), d.bytes.end(), out.begin()));
    CHECK(out.back() == 0xab);  // nothing past the face
    std::vector<unsigned char> small(d.bytes.size() - 1, 0xab);
    CHECK(netsketch::encode_openseeface(f, small.data(), small.size()) == 0);
    CHECK(std::all_of(small.begin(), small.end(), [](unsigned char c) { return c == 0xab; }));
  }
}

TEST_CASE("openseeface: a dlib face as OpenSeeFace's points, and back") {
  const netsketch::Track<double> track =
      netsketch::read_track(netsketch_test::require_data("tracks/pexels_woman.lm68.txt"));
  const Eigen::Matrix2Xd face = track.shape(0);
  netsketch::OpenSeeFaceFace f;
  REQUIRE(netsketch::ibug68_to_openseeface(face, f) == netsketch::Status::ok);
  const std::vector<float> expected = as_openseeface(face);  // the test's own mapping
  for (int j = 0; j < 66; ++j)
    for (int r = 0; r < 2; ++r) CHECK(f.points[std::size_t(2 * j + r)] == expected[std::size_t(2 * j + r)]);
  for (int k = 0; k < 2; ++k)  // the pupils: inside their eye's corners (the test takes lid middles)
    CHECK((f.points[std::size_t(2 * (66 + k))] > float(face(0, k ? 42 : 36)) &&
           f.points[std::size_t(2 * (66 + k))] < float(face(0, k ? 45 : 39))));
  Eigen::Matrix2Xd back(2, 68);
  REQUIRE(netsketch::openseeface_to_ibug68(f, back) == netsketch::Status::ok);
  for (int i = 0; i < 68; ++i)
    if (i != 60 && i != 64) CHECK((back.col(i) - face.col(i)).norm() < 1e-3);
  Eigen::Matrix2Xd bad = face;
  bad(1, 5) = std::numeric_limits<double>::infinity();
  const auto kept = f.points;
  CHECK(netsketch::ibug68_to_openseeface(bad, f) == netsketch::Status::non_finite_input);
  CHECK(netsketch::ibug68_to_openseeface(Eigen::Matrix2Xd(2, 67), f) == netsketch::Status::size_mismatch);
  CHECK(f.points == kept);
}
