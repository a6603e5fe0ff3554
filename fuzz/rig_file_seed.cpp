// Writes fuzz_rig_file's seeds (scripts/fuzz.sh runs it): the payloads (the fuzz target puts
// the header on) of small real rigs, about 4 KB each (libFuzzer takes the largest seed as its
// input size bound):
//   rig_file_seed NEUTRAL.pts SMILING.pts OUT_DIR
// one London pair as the database, the pair's neutral face as the target with a two-stroke
// sketch, once with the defaults and once with every optional part used.
#include <netsketch/io/pts.hpp>
#include <netsketch/io/rig_file.hpp>

#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

namespace {

void write_payload(const std::string& path, const netsketch::BakedRig& rig) {
  const std::string file = netsketch::encode_rig(rig);
  std::ofstream out(path, std::ios::binary);
  out << file.substr(netsketch::rig_file_header_bytes);
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: rig_file_seed NEUTRAL.pts SMILING.pts OUT_DIR\n");
    return 2;
  }
  try {
    netsketch::BakedRig rig;
    rig.database = netsketch::ExampleDatabase<double>(netsketch::ibug68(), {}, netsketch::ExpressionAlignment::stable_points);
    const Eigen::Matrix2Xd neutral = netsketch::read_pts(argv[1]), smiling = netsketch::read_pts(argv[2]);
    rig.database.add("001", "smiling", neutral, smiling);
    rig.sketch.landmarks = neutral;
    rig.sketch.width = rig.sketch.height = 1350;
    netsketch::Stroke<double> line;
    line.points = neutral.leftCols(5);
    netsketch::Stroke<double> curve;
    curve.kind = netsketch::StrokeKind::cubic_bezier;
    curve.points = neutral.middleCols(48, 7);
    curve.closed = true, curve.layer = 2, curve.name = "mouth";
    rig.sketch.strokes = {line, curve};
    rig.sources = {"--sketch s.tem"};
    write_payload(std::string(argv[3]) + "/defaults.bin", rig);
    rig.method = "paper", rig.levels = "1,2", rig.deformation = "tps";
    rig.settings.component_parameters.assign(7, netsketch::NETParameters{3, 0.1});
    rig.settings.component_motion.push_back({"mouth", std::nullopt, 2});
    write_payload(std::string(argv[3]) + "/every_part.bin", rig);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rig_file_seed: %s\n", e.what());
    return 1;
  }
  return 0;
}
