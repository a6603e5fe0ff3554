// libFuzzer target for read_openface_csv. Only netsketch::parse_error is an expected outcome; any
// other exception, a sanitizer report or a failed invariant crashes and is reported.
// On success: the counts add up (every data row is a frame, a failed fit, an unsure row or
// another face's), the track has 68 points a frame, its frames strictly increase, every
// coordinate is within max_coordinate, and the same text read with the threshold at 0 keeps the
// unsure rows as frames too.
#include <Eigen/Core>
#include <cmath>
#include <netsketch/io/openface_csv.hpp>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = netsketch_fuzz::text(data, size);
  netsketch::OpenFaceCsvCounts c;
  netsketch::Track<double> track;
  try {
    std::istringstream in(text);
    track = netsketch::read_openface_csv(in, "fuzz.csv", {}, &c);
  } catch (const netsketch::parse_error&) {
    return 0;
  }
  NETSKETCH_FUZZ_CHECK(c.rows == c.frames + c.failed + c.low_confidence + c.other_faces);
  NETSKETCH_FUZZ_CHECK(track.size() == c.frames);
  NETSKETCH_FUZZ_CHECK(track.landmark_count() == 68);
  for (Eigen::Index i = 0; i < track.size(); ++i) {
    NETSKETCH_FUZZ_CHECK(track.frame(i) >= 0 && (i == 0 || track.frame(i) > track.frame(i - 1)));
    NETSKETCH_FUZZ_CHECK((track.shape(i).array().abs() <= netsketch::max_coordinate).all());
  }
  netsketch::OpenFaceCsvSettings all;
  all.min_confidence = 0;
  netsketch::OpenFaceCsvCounts c0;
  std::istringstream again(text);
  const netsketch::Track<double> every = netsketch::read_openface_csv(again, "fuzz.csv", all, &c0);
  NETSKETCH_FUZZ_CHECK(c0.low_confidence == 0 && c0.frames == c.frames + c.low_confidence);
  NETSKETCH_FUZZ_CHECK(every.size() == c0.frames);
  return 0;
}
