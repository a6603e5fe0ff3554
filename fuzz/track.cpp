// libFuzzer target for read_track. Only netsketch::parse_error is an expected outcome.
// On success: frames strictly increasing and non-negative, coordinates finite, 2N rows; the
// fixed 68-landmark reader succeeds exactly when the inferred count is 68 (or there are no
// frames) and then gives the same track; write_track then read_track gives the same bits.
#include <cstring>
#include <netsketch/io/track.hpp>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"

namespace {

bool same(const netsketch::Track<>& a, const netsketch::Track<>& b) {
  return a.frames() == b.frames() && a.coordinates().rows() == b.coordinates().rows() &&
         a.coordinates().cols() == b.coordinates().cols() &&
         std::memcmp(a.coordinates().data(), b.coordinates().data(),
                     sizeof(double) * std::size_t(a.coordinates().size())) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = netsketch_fuzz::text(data, size);
  bool inferred_ok = true;
  netsketch::Track<> track(0);
  try {
    std::istringstream in(text);
    track = netsketch::read_track(in, "fuzz.lm68.txt", netsketch::infer_landmark_count);
  } catch (const netsketch::parse_error&) {
    inferred_ok = false;
  }

  bool fixed_ok = true;
  netsketch::Track<> fixed;
  try {
    std::istringstream in(text);
    fixed = netsketch::read_track(in, "fuzz.lm68.txt", 68);
  } catch (const netsketch::parse_error&) {
    fixed_ok = false;
  }
  NETSKETCH_FUZZ_CHECK(fixed_ok ==
                       (inferred_ok && (track.empty() || track.landmark_count() == 68)));
  if (!inferred_ok) return 0;
  if (fixed_ok && !track.empty()) NETSKETCH_FUZZ_CHECK(same(fixed, track));

  NETSKETCH_FUZZ_CHECK(track.coordinates().rows() == 2 * track.landmark_count());
  NETSKETCH_FUZZ_CHECK(track.coordinates().cols() == track.size());
  for (Eigen::Index i = 0; i < track.size(); ++i) {
    NETSKETCH_FUZZ_CHECK(track.frame(i) >= 0);
    if (i > 0) NETSKETCH_FUZZ_CHECK(track.frame(i) > track.frame(i - 1));
    NETSKETCH_FUZZ_CHECK(netsketch::all_finite(track.shape(i)));
    NETSKETCH_FUZZ_CHECK(track.find(track.frame(i)) == i);
  }
  if (track.empty()) return 0;

  std::stringstream written;
  netsketch::write_track(written, track);
  const netsketch::Track<> back =
      netsketch::read_track(written, "rewritten.lm68.txt", track.landmark_count());
  NETSKETCH_FUZZ_CHECK(same(back, track));
  return 0;
}
