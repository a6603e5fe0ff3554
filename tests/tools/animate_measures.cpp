// Tests for tools/animate/measures.hpp's Timeline (measures.svg's series): memory bounded
// whatever the track's length, the samples evenly spaced, first and last frames kept in reach,
// and each value the change from its own face's rest.
#include <doctest/doctest.h>

#include "../../tools/animate/measures.hpp"

#include <cstddef>

TEST_CASE("tools/animate: Timeline keeps at most its capacity, evenly spaced, whatever the length") {
  netsketch::FaceMeasures rest;
  rest.mouth_opening = 0.1, rest.brow_height = -0.3;
  netsketch::FaceMeasures target_rest = rest;
  target_rest.mouth_opening = 0.2;
  for (long frames : {10L, 2047L, 2048L, 5000L, 100000L}) {
    CAPTURE(frames);
    animate::Timeline t(rest, target_rest);
    for (long f = 0; f < frames; ++f) {
      netsketch::FaceMeasures m = rest;
      m.mouth_opening = 0.1 + 0.001 * double(f);
      m.brow_height = -0.3 - 0.002 * double(f);  // a raise: the brows go up (y down)
      netsketch::FaceMeasures n = m;
      n.mouth_opening += 0.1;
      t.add(double(f), m, n);
    }
    const auto& s = t.samples();
    CHECK(s.size() < animate::Timeline::capacity);
    CHECK(s.size() >= std::min<std::size_t>(std::size_t(frames), animate::Timeline::capacity / 2 - 1));
    CHECK(s.front().frame == 0);
    for (std::size_t i = 1; i < s.size(); ++i) CHECK(s[i].frame - s[i - 1].frame == double(t.stride()));
    CHECK(double(frames - 1) - s.back().frame < double(t.stride()));
    // The change from each face's own rest: the same motion for both, a raise positive.
    for (const auto& x : s) {
      CHECK(x.source_opening == doctest::Approx(0.001 * x.frame));
      CHECK(x.target_opening == doctest::Approx(0.001 * x.frame));
      CHECK(x.source_raise == doctest::Approx(0.002 * x.frame));
      CHECK(x.target_raise == doctest::Approx(0.002 * x.frame));
    }
  }
}
