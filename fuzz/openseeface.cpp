// libFuzzer target for decode_openseeface and openseeface_to_ibug68: any datagram a UDP port can
// receive. The decoder returns a Status, never throws, and only reads whole faces.
// On success: the faces fill the datagram exactly; each decoded face encodes back to its own
// bytes (the success byte read as a flag: any non-zero comes back as 1); the iBUG 68 mapping
// succeeds exactly when the 132 coordinates it uses are finite and within max_coordinate, and
// then every output is finite.
#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <netsketch/io/openseeface.hpp>
#include <vector>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  netsketch::OpenSeeFaceFace faces[4];
  const netsketch::OpenSeeFaceDatagram d = netsketch::decode_openseeface(data, size, faces, 4);
  if (d.status != netsketch::Status::ok) {
    NETSKETCH_FUZZ_CHECK(d.status == netsketch::Status::size_mismatch && d.decoded == 0);
    return 0;
  }
  NETSKETCH_FUZZ_CHECK(d.face_bytes == 1785 || d.face_bytes == 1729);
  NETSKETCH_FUZZ_CHECK(d.faces * d.face_bytes == size);
  NETSKETCH_FUZZ_CHECK(d.decoded == (d.faces < 4 ? d.faces : 4));
  std::vector<unsigned char> again(d.face_bytes);
  for (std::size_t i = 0; i < d.decoded; ++i) {
    NETSKETCH_FUZZ_CHECK(netsketch::encode_openseeface(faces[i], again.data(), again.size()) == d.face_bytes);
    const std::uint8_t* original = data + i * d.face_bytes;
    for (std::size_t b = 0; b < d.face_bytes; ++b)
      NETSKETCH_FUZZ_CHECK(again[b] == (b == 28 ? (original[b] != 0 ? 1 : 0) : original[b]));  // 28: success
    bool usable = true;
    for (int k = 0; k < 2 * 66; ++k) {
      const float v = faces[i].points[std::size_t(k)];
      usable = usable && std::isfinite(v) && std::abs(double(v)) <= netsketch::max_coordinate;
    }
    Eigen::Matrix<float, 2, 68> ibug = Eigen::Matrix<float, 2, 68>::Constant(-3);
    const netsketch::Status s = netsketch::openseeface_to_ibug68(faces[i], ibug);
    NETSKETCH_FUZZ_CHECK((s == netsketch::Status::ok) == usable);
    if (s == netsketch::Status::ok) NETSKETCH_FUZZ_CHECK(ibug.allFinite());
    else NETSKETCH_FUZZ_CHECK((ibug.array() == -3).all());
  }
  return 0;
}
