/// @file
/// OpenSeeFace's UDP packets, the tracker VTube Studio and VSeeFace read: each datagram decoded
/// byte for byte, and its 68 points mapped onto iBUG 68 (docs/data.md, "OpenSeeFace").
///
/// The layout is facetracker.py's (github.com/emilianavt/OpenSeeFace, the loop that fills
/// `packet`), read back as its own Unity reader (Unity/OpenSee.cs) reads it. Per face, every
/// value little-endian, no padding:
///
///   f64 time, i32 id, f32 width, f32 height, f32 right eye open, f32 left eye open,
///   u8 success, f32 PnP fit error, f32 quaternion[4], f32 euler[3], f32 translation[3],
///   f32 confidence[68], 68 x (f32, f32) points, 70 x (f32, f32, f32) 3D points,
///   f32 features[14]                                    = 1785 bytes (1729 without the features,
///                                                         as older trackers send)
///
/// and as many faces as the tracker sees, back to back, in one datagram. A point is written as
/// "y, x" of the tracker's own (row, column) convention, so the pair is the image's horizontal
/// coordinate first: (x, y) in pixels, as everywhere else here. The 68 points are OpenSeeFace's
/// 66-point face, then the right and left pupils. The 66 are iBUG 68 without the inner mouth
/// corners 60 and 64, but the mouth in its own order (tracker.py's mean face `face_3d` and its
/// features: 58 and 62 are the mouth corners, `mouth_wide` = |p58 - p62|; `mouth_open` compares
/// 59-61 with 63-65): 0-47 as iBUG, then the upper outer lip 48-52 (iBUG 49-53), the lower
/// outer lip 53-57 (iBUG 55-59), the right corner 58 (iBUG 48), the upper inner lip 59-61
/// (iBUG 61-63), the left corner 62 (iBUG 54) and the lower inner lip 63-65 (iBUG 65-67).
///
/// Decoding never allocates and never throws (a live receiver calls it per datagram).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// One face of an OpenSeeFace datagram, as sent.
struct OpenSeeFaceFace {
  static constexpr int point_count = 68;     ///< the 66-point face, then the right and left pupils
  static constexpr int point_3d_count = 70;  ///< the 68, then the right and left eyeball centres
  static constexpr int feature_count = 14;   ///< eye_l, eye_r, eyebrow_steepness_l, ... mouth_wide

  double time = 0;      ///< the tracker's clock, seconds
  std::int32_t id = 0;  ///< the face's id (stable while it is tracked)
  float width = 0, height = 0;  ///< the camera image, pixels
  float right_eye_open = 0, left_eye_open = 0;  ///< 0 (closed) to 1
  bool success = false;  ///< false: the tracker lost the face this frame (its points are stale)
  float fit_error = 0;   ///< the 3D fit's (PnP) error
  std::array<float, 4> quaternion{};
  std::array<float, 3> euler{}, translation{};
  std::array<float, point_count> confidence{};
  /// Image pixels, interleaved x (column), y (row), in OpenSeeFace's point order.
  std::array<float, 2 * point_count> points{};
  std::array<float, 3 * point_3d_count> points_3d{};  ///< as sent (x, -y, -z)
  std::array<float, feature_count> features{};
  bool has_features = false;  ///< false for a 1729-byte face (an older tracker)
};

/// The size of one face in a datagram: with the features, and without (older trackers).
inline constexpr std::size_t openseeface_face_bytes = 1785;
inline constexpr std::size_t openseeface_face_bytes_without_features = 1729;

/// What decode_openseeface found in a datagram.
struct OpenSeeFaceDatagram {
  Status status = Status::ok;  ///< size_mismatch: not a whole number of faces of either size
  std::size_t faces = 0;       ///< the faces in the datagram
  std::size_t decoded = 0;     ///< the faces written: min(faces, capacity)
  std::size_t face_bytes = 0;  ///< 1785 or 1729
};

namespace detail {

inline std::uint32_t read_le32(const unsigned char* p) noexcept {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
inline void write_le32(unsigned char*& p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) *p++ = static_cast<unsigned char>((v >> (8 * i)) & 0xffu);
}

/// The face's fields in the order facetracker.py packs them, little-endian, no padding: the one
/// list the decoder and the encoder both follow (`field` is called on each, the features only
/// when `has_features`).
template <typename Face, typename Field>
void openseeface_fields(Face& f, Field&& field) noexcept {
  field(f.time), field(f.id), field(f.width), field(f.height), field(f.right_eye_open), field(f.left_eye_open);
  field(f.success), field(f.fit_error);
  field(f.quaternion), field(f.euler), field(f.translation), field(f.confidence), field(f.points), field(f.points_3d);
  if (f.has_features) field(f.features);
}

/// Reads each field from `p` on: f64, i32, f32 as their bits, a u8 as a flag.
struct OpenSeeFaceFieldReader {
  const unsigned char* p;
  void operator()(double& v) noexcept {
    const std::uint64_t bits = std::uint64_t(read_le32(p)) | std::uint64_t(read_le32(p + 4)) << 32;
    std::memcpy(&v, &bits, sizeof v);
    p += 8;
  }
  void operator()(std::int32_t& v) noexcept {
    v = static_cast<std::int32_t>(read_le32(p));
    p += 4;
  }
  void operator()(float& v) noexcept {
    const std::uint32_t bits = read_le32(p);
    std::memcpy(&v, &bits, sizeof v);
    p += 4;
  }
  void operator()(bool& v) noexcept { v = *p++ != 0; }
  template <std::size_t N>
  void operator()(std::array<float, N>& values) noexcept {
    for (float& v : values) (*this)(v);
  }
};

/// Writes each field at `p` on, as OpenSeeFaceFieldReader reads it (a flag as 1 or 0).
struct OpenSeeFaceFieldWriter {
  unsigned char* p;
  void operator()(const double& v) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    write_le32(p, std::uint32_t(bits & 0xffffffffu));
    write_le32(p, std::uint32_t(bits >> 32));
  }
  void operator()(const std::int32_t& v) noexcept { write_le32(p, static_cast<std::uint32_t>(v)); }
  void operator()(const float& v) noexcept {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    write_le32(p, bits);
  }
  void operator()(const bool& v) noexcept { *p++ = v ? 1 : 0; }
  template <std::size_t N>
  void operator()(const std::array<float, N>& values) noexcept {
    for (const float& v : values) (*this)(v);
  }
};

}  // namespace detail

/// Decodes one datagram (`size` bytes) into `faces` (room for `capacity`). The face size is the
/// one that divides the datagram (1785 and 1729 have no common multiple below 440895 bytes, far
/// over a UDP datagram's 65507). Returns size_mismatch, with nothing written, for an empty
/// datagram or one of neither size. Values are taken as sent (a NaN stays a NaN: the mapping
/// onto iBUG 68 refuses it). Never allocates, never throws.
inline OpenSeeFaceDatagram decode_openseeface(const unsigned char* data, std::size_t size,
                                              OpenSeeFaceFace* faces, std::size_t capacity) noexcept {
  OpenSeeFaceDatagram d;
  if (size > 0 && size % openseeface_face_bytes == 0) d.face_bytes = openseeface_face_bytes;
  else if (size > 0 && size % openseeface_face_bytes_without_features == 0)
    d.face_bytes = openseeface_face_bytes_without_features;
  else {
    d.status = Status::size_mismatch;
    return d;
  }
  d.faces = size / d.face_bytes;
  d.decoded = faces == nullptr ? 0 : (d.faces < capacity ? d.faces : capacity);
  for (std::size_t i = 0; i < d.decoded; ++i) {
    OpenSeeFaceFace& f = faces[i];
    f.has_features = d.face_bytes == openseeface_face_bytes;
    if (!f.has_features) f.features.fill(0);
    detail::openseeface_fields(f, detail::OpenSeeFaceFieldReader{data + i * d.face_bytes});
  }
  return d;
}

/// One face as OpenSeeFace sends it, the inverse of decode_openseeface: 1785 bytes into `out`
/// (1729, without the features, when `face.has_features` is false). Returns the bytes written,
/// 0 (nothing written) when `capacity` is smaller. What netsketch-live --replay sends to stand
/// in for a tracker; the decoder's tests build their datagrams from the layout, not with this.
/// Never allocates, never throws.
inline std::size_t encode_openseeface(const OpenSeeFaceFace& f, unsigned char* out, std::size_t capacity) noexcept {
  const std::size_t size = f.has_features ? openseeface_face_bytes : openseeface_face_bytes_without_features;
  if (out == nullptr || capacity < size) return 0;
  detail::OpenSeeFaceFieldWriter writer{out};
  detail::openseeface_fields(f, writer);
  return static_cast<std::size_t>(writer.p - out);
}

/// OpenSeeFace's 66-point face onto iBUG 68: point i of iBUG 68 is OpenSeeFace's
/// `openseeface_ibug68_source[i]`, or, for the inner mouth corners 60 and 64 that OpenSeeFace
/// does not track (-1), estimated from the outer corner and the inner lips' middle points
/// (openseeface_inner_corner_estimates). The pupils (OpenSeeFace's 66 and 67) have no iBUG 68
/// point and are left out.
inline constexpr std::array<int, 68> openseeface_ibug68_source = [] {
  std::array<int, 68> s{};
  for (int i = 0; i < 48; ++i) s[std::size_t(i)] = i;
  s[48] = 58;                                               // the right mouth corner
  for (int i = 49; i <= 53; ++i) s[std::size_t(i)] = i - 1;  // the upper outer lip: 48-52
  s[54] = 62;                                               // the left mouth corner
  for (int i = 55; i <= 59; ++i) s[std::size_t(i)] = i - 2;  // the lower outer lip: 53-57
  s[60] = -1;                                               // estimated
  for (int i = 61; i <= 63; ++i) s[std::size_t(i)] = i - 2;  // the upper inner lip: 59-61
  s[64] = -1;                                               // estimated
  for (int i = 65; i <= 67; ++i) s[std::size_t(i)] = i - 2;  // the lower inner lip: 63-65
  return s;
}();

/// An inner mouth corner (iBUG 68 index) estimated as `corner + share * (mid(a, b) - corner)`:
/// the outer corner moved towards the middle of the two inner-lip points beside it. The share is
/// fitted on 708 dlib faces (the shipped tracks and the London photos; docs/data.md).
struct InnerCornerEstimate {
  int point, corner, a, b;
  float share;
};
inline constexpr std::array<InnerCornerEstimate, 2> openseeface_inner_corner_estimates{
    {{60, 48, 61, 67, 0.2f}, {64, 54, 63, 65, 0.2f}}};

/// The face's landmarks in iBUG 68 order, pixels (2 x 68, any writable Eigen expression, e.g.
/// map_interleaved over a float buffer). Returns non_finite_input (a NaN or an infinity among
/// the points used) or overflow (a point beyond netsketch::max_coordinate, 10^6 px, which the
/// file readers refuse too) with `out` untouched; a face the tracker lost (`success` false) is for the
/// caller to treat as lost (LiveTransfer::lost), as its points are stale. Never allocates, never
/// throws.
template <typename Derived>
Status openseeface_to_ibug68(const OpenSeeFaceFace& face, const Eigen::MatrixBase<Derived>& out_) noexcept {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  if (out.rows() != 2 || out.cols() != 68) return Status::size_mismatch;
  for (int i = 0; i < 2 * 66; ++i) {
    const float v = face.points[std::size_t(i)];
    if (!netsketch::is_finite(v)) return Status::non_finite_input;
    if (!(std::abs(double(v)) <= max_coordinate)) return Status::overflow;  // the readers' limit
  }
  using T = typename Derived::Scalar;
  for (int i = 0; i < 68; ++i) {
    const int s = openseeface_ibug68_source[std::size_t(i)];
    if (s < 0) continue;
    out(0, i) = T(face.points[std::size_t(2 * s)]);
    out(1, i) = T(face.points[std::size_t(2 * s + 1)]);
  }
  for (const InnerCornerEstimate& e : openseeface_inner_corner_estimates)
    for (int r = 0; r < 2; ++r) {
      const T mid = out(r, e.a) / T(2) + out(r, e.b) / T(2);  // no overflow near the largest float
      out(r, e.point) = out(r, e.corner) + T(e.share) * (mid - out(r, e.corner));
    }
  return Status::ok;
}

/// iBUG 68 landmarks (2 x 68) as OpenSeeFace's 68 points, the inverse of openseeface_to_ibug68
/// where OpenSeeFace tracks a point: its 66 from their iBUG places (iBUG 60 and 64 are dropped,
/// as OpenSeeFace does not track them), the pupils (its 66 and 67) as the right and left eyes'
/// centroids (iBUG 36-41 and 42-47; a dlib track has no pupils). Writes `face.points` only.
/// Returns size_mismatch or non_finite_input with `face` untouched. Never allocates, never throws.
template <typename Derived>
Status ibug68_to_openseeface(const Eigen::MatrixBase<Derived>& ibug, OpenSeeFaceFace& face) noexcept {
  if (ibug.rows() != 2 || ibug.cols() != 68) return Status::size_mismatch;
  for (Eigen::Index j = 0; j < 68; ++j)
    if (!netsketch::is_finite(double(ibug(0, j))) || !netsketch::is_finite(double(ibug(1, j))))
      return Status::non_finite_input;
  for (int i = 0; i < 68; ++i) {
    const int s = openseeface_ibug68_source[std::size_t(i)];
    if (s < 0) continue;
    face.points[std::size_t(2 * s)] = float(ibug(0, i));
    face.points[std::size_t(2 * s + 1)] = float(ibug(1, i));
  }
  for (int eye = 0; eye < 2; ++eye)  // the right eye (iBUG 36-41) is OpenSeeFace's pupil 66
    for (int r = 0; r < 2; ++r) {
      double sum = 0;
      for (int i = 36 + 6 * eye; i < 42 + 6 * eye; ++i) sum += double(ibug(r, i));
      face.points[std::size_t(2 * (66 + eye) + r)] = float(sum / 6);
    }
  return Status::ok;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
