// An engine's runtime, built as the strictest engines build (tests/engine_builds/CMakeLists.txt:
// -fno-exceptions -fno-rtti -ffast-math): a rig netsketch-bake wrote is loaded with no database
// files and no exception (read_rig_file: a Status and a message), a performer is made on it from
// the track's first frame, and every frame of the track is stepped with smoothing on, each at
// its number / 25 s, as netsketch-animate does. Checked here: malloc is not called once by the
// steps (counted at glibc's entry points, counting_malloc.c, with a positive control), a NaN
// frame is refused and the last output kept, and every frame's landmarks equal netsketch-animate
// --rig's landmarks.csv for the same rig, track and neutral frame (to 1e-6 px: -ffast-math may
// reorder the double arithmetic). With DATA, the same rig is also built from the data files, as
// netsketch-bake read them (the London pairs, 40 ICT identities, sketch 001), in this unit,
// without exceptions, with the baked rig's settings (its K and lambda, so no cross-validation):
// a second performer on it must step every frame with the baked rig's status and to its output,
// to 1e-6 px (the pairs are aligned here under -ffast-math, the baked ones were not, so the last
// bits differ). Prints what it found; exits 1 naming the first failure.
//   netsketch_baked_rig RIG TRACK LANDMARKS_CSV [DATA]
#include <netsketch/io/example_database_sources.hpp>
#include <netsketch/io/rig_file.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/pipeline/live_transfer.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "tests/engine_builds/baked_rig.cpp must be compiled with -fno-exceptions"
#endif
#if defined(__GXX_RTTI) || defined(__cpp_rtti)
#error "tests/engine_builds/baked_rig.cpp must be compiled with -fno-rtti"
#endif
#if !defined(__FAST_MATH__)
#error "tests/engine_builds/baked_rig.cpp must be compiled with -ffast-math"
#endif

extern "C" {
extern std::size_t netsketch_test_allocations;  // counting_malloc.c
extern const int netsketch_test_counting;
}

namespace {

using Transfer = netsketch::HierarchicalTransfer<netsketch::DisplacementLevel<double>,
                                                 netsketch::ComponentRefinementLevel<netsketch::Offset<double>>,
                                                 netsketch::RenderLevel<double>>;

int failures = 0;
void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "baked_rig: FAILED: %s\n", what);
    ++failures;
  }
}

// netsketch-animate's landmarks.csv: frame number -> x0, y0, ..., x67, y67.
std::map<long, std::vector<double>> read_landmarks_csv(const char* path) {
  std::map<long, std::vector<double>> rows;
  std::FILE* f = std::fopen(path, "r");
  if (!f) return rows;
  static char line[1 << 16];
  bool header = true;
  while (std::fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    char* at = line;
    const long number = std::strtol(at, &at, 10);
    std::vector<double> xy;
    while (*at == ',') xy.push_back(std::strtod(at + 1, &at));
    rows[number] = xy;
  }
  std::fclose(f);
  return rows;
}

std::string from_files_text(long frames, double worst) {
  char text[160];
  std::snprintf(text, sizeof text, "built from the data files: %ld frames stepped as on the baked rig, largest "
                "difference %.2e px", frames, worst);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: netsketch_baked_rig RIG TRACK LANDMARKS_CSV [DATA]\n");
    return 2;
  }
  netsketch::BakedRig baked;
  std::string message;
  if (netsketch::read_rig_file(argv[1], baked, message) != netsketch::Status::ok) {
    std::fprintf(stderr, "baked_rig: %s\n", message.c_str());
    return 1;
  }
  // A damaged copy is a Status too, under -fno-exceptions (the header's size field).
  {
    netsketch::BakedRig damaged;
    std::string bytes = netsketch::encode_rig(baked), why;
    bytes.pop_back();
    check(netsketch::decode_rig(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), damaged, why) ==
              netsketch::Status::degenerate_input && why.find("truncated") != std::string::npos,
          "a truncated rig is refused with a message");
  }
  const auto rig = std::make_shared<const Transfer::Rig>(netsketch::rig_inputs(baked), baked.settings);
  std::vector<netsketch::Shape<double>> frames;
  std::vector<long> numbers;
  netsketch::TrackReader<double> track{std::filesystem::path(argv[2])};
  while (track.next()) frames.push_back(track.shape()), numbers.push_back(long(track.frame()));
  const std::map<long, std::vector<double>> expected = read_landmarks_csv(argv[3]);
  check(!frames.empty() && expected.size() == frames.size(), "the track and landmarks.csv have the same frames");

  netsketch::LiveTransfer<Transfer> live;
  const std::size_t before_prepare = netsketch_test_allocations;
  live.prepare(rig, frames.front(), {}, netsketch::LiveSettings{});
  check(!netsketch_test_counting || netsketch_test_allocations > before_prepare, "malloc is counted (a performer allocates)");
  auto out = live.make_output();

  auto held = out.sketch_points;  // sized here: the copy below then allocates nothing
  netsketch::Shape<double> nan_frame = frames.back();
  nan_frame(0, 30) = std::strtod("nan", nullptr);
  double worst = 0;
  long compared = 0;
  const std::size_t before_steps = netsketch_test_allocations;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const netsketch::Status s = live.step(frames[f], double(numbers[f]) / 25.0, out);
    if (s != netsketch::Status::ok) continue;
    const auto row = expected.find(numbers[f]);
    if (row == expected.end() || row->second.size() != 2 * std::size_t(out.landmarks.cols())) continue;
    for (Eigen::Index j = 0; j < out.landmarks.cols(); ++j)
      for (int c = 0; c < 2; ++c)
        worst = std::fmax(worst, std::fabs(out.landmarks(c, j) - row->second[std::size_t(2 * j + c)]));
    ++compared;
  }
  // A NaN frame (a tracker's lost face): refused, the last output kept.
  held = out.sketch_points;
  const netsketch::Status nan_status = live.step(nan_frame, double(numbers.back() + 1) / 25.0, out);
  const std::size_t step_allocations = netsketch_test_allocations - before_steps;
  check(nan_status == netsketch::Status::non_finite_input, "a NaN frame is refused");
  check(out.sketch_points == held, "... and the last output kept");
  check(compared == long(frames.size()), "every frame stepped and compared");
  check(worst <= 1e-6, "every frame's landmarks equal netsketch-animate's (1e-6 px)");
  check(!netsketch_test_counting || step_allocations == 0, "no allocation in the steps");

  // The same rig from the data files, in this unit without exceptions: the path an engine takes
  // when it ships the data rather than a rig file (a bad file would reach a set-up error handler,
  // then abort: tests/engine_builds/no_exceptions.cpp).
  long same_from_files = -1;
  double worst_from_files = 0;
  if (argc == 5) {
    const std::string data = argv[4];
    netsketch::BakedRig from_files;
    from_files.database = netsketch::read_example_database<double>(
        {data + "/london", data + "/ict/ict_lm68.txt,identities=40,seed=1"});
    from_files.sketch = netsketch::read_sketch<double>(data + "/london/sketch/001.tem", data + "/london/neutral/001.pts");
    from_files.settings = baked.settings;  // K and lambda as baked: no cross-validation
    const auto files_rig = std::make_shared<const Transfer::Rig>(netsketch::rig_inputs(from_files), baked.settings);
    netsketch::LiveTransfer<Transfer> again, baked_again;
    again.prepare(files_rig, frames.front(), {}, netsketch::LiveSettings{});
    baked_again.prepare(rig, frames.front(), {}, netsketch::LiveSettings{});
    auto a = again.make_output(), b = baked_again.make_output();
    same_from_files = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const double t = double(numbers[f]) / 25.0;
      const netsketch::Status sa = again.step(frames[f], t, a), sb = baked_again.step(frames[f], t, b);
      if (sa != sb) continue;
      ++same_from_files;
      worst_from_files = std::fmax(worst_from_files, (a.landmarks - b.landmarks).cwiseAbs().maxCoeff());
      worst_from_files = std::fmax(worst_from_files, (a.sketch_points - b.sketch_points).cwiseAbs().maxCoeff());
    }
    check(same_from_files == long(frames.size()), "the rig built from the data files gives the baked one's status on every frame");
    check(worst_from_files <= 1e-6, "... and its output (1e-6 px)");
  }
  std::printf("baked_rig: %s: %ld of %zu frames, largest difference from netsketch-animate --rig %.2e px; "
              "allocations over the steps: %s; %s\n",
              argv[1], compared, frames.size(), worst,
              netsketch_test_counting ? std::to_string(step_allocations).c_str() : "not counted here (a sanitizer owns malloc)",
              same_from_files < 0 ? "not built from the data files (no DATA)"
                                  : from_files_text(same_from_files, worst_from_files).c_str());
  return failures == 0 ? 0 : 1;
}
