// netsketch-bake: a rig prepared offline and written to one file (io/rig_file.hpp), from the
// same inputs and options as netsketch-animate. The expensive part of preparing a rig (reading
// the database's files, level 2's cross-validation of K and lambda per component) is done here
// once; netsketch-animate --rig, the C API's netsketch_rig_load and any engine then build the rig
// from the file in milliseconds, with no database files.
#include "common/rig_options.hpp"

#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/io/rig_file.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/pipeline/component_level.hpp>
#include <netsketch/pipeline/component_refinement_level.hpp>
#include <netsketch/pipeline/render_level.hpp>
#include <netsketch/pipeline/structure_level.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Context = netsketch::TransferContext<double>;
using netsketch::NETParameters;

const char* usage =
    "netsketch-bake --sketch FILE(.tem|.svg) --landmarks FILE.pts --out RIG\n"
    "    [--database SRC ...] [--data DIR] [--method follow|paper] [--levels 1,2,3]\n"
    "    [--deformation offset|tps] [--k auto|N] [--lambda auto|L]\n"
    "    [--unexplained-motion U,NAME=U,...] [--gain NAME=G,...] [--head-pose rotation_3d|similarity]\n"
    "    [--reapply-head-motion 0|1] [--sketch-smoothing ETA]\n"
    "  Prepares the rig netsketch-animate would prepare from these options (each means what it\n"
    "  means there; see netsketch-animate --help), level 2's K and lambda chosen per component by\n"
    "  cross-validation unless --k and --lambda fix them, and writes it to RIG: the sketch, the\n"
    "  database's pairs (canonical, exact), the settings with the choice made. netsketch-animate\n"
    "  --rig RIG then animates exactly as netsketch-animate with these options does, with no\n"
    "  database files and no cross-validation. RIG is written as RIG.partial and renamed when\n"
    "  complete. Exit status: 0 written; 1 on an error (it names the file or the option).\n";

// Level 2's choice: each component's K and lambda, after the level's own prepare().
template <typename Level>
std::vector<NETParameters> prepare_level2(const Context& ctx, const animate::Database& db) {
  Level level;
  level.prepare(ctx, db);
  std::vector<NETParameters> chosen;
  for (const auto& c : level.components()) chosen.push_back(c.parameters);
  return chosen;
}

// Prepares each level the options name, as TransferRig would (its checks all run), and gives
// level 2's choice (empty without level 2).
std::vector<NETParameters> prepare_levels(const Context& ctx, const animate::Database& db,
                                          const animate::RigOptions& r) {
  using Offset = netsketch::Offset<double>;
  using Tps = netsketch::ThinPlateSpline<double>;
  if (r.method == "paper") netsketch::StructureLevel<double>().prepare(ctx, db);
  std::vector<NETParameters> chosen;
  if (r.levels.find('2') != std::string::npos) {
    const bool tps = r.deformation == "tps";
    if (r.method == "follow")
      chosen = tps ? prepare_level2<netsketch::ComponentRefinementLevel<Tps>>(ctx, db)
                   : prepare_level2<netsketch::ComponentRefinementLevel<Offset>>(ctx, db);
    else
      chosen = tps ? prepare_level2<netsketch::ComponentLevel<Tps>>(ctx, db)
                   : prepare_level2<netsketch::ComponentLevel<Offset>>(ctx, db);
  }
  if (r.levels.find('3') != std::string::npos) netsketch::RenderLevel<double>().prepare(ctx, db);
  return chosen;
}

int run(int argc, char** argv) {
  examples::Options options(argc, argv, usage);
  const fs::path sketch_path = options.required("--sketch"), landmarks_path = options.required("--landmarks");
  const fs::path out = options.required("--out");
  animate::RigOptions r = animate::parse_rig_options(options);
  options.finish();
  const auto start = std::chrono::steady_clock::now();
  netsketch::BakedRig baked;
  baked.database = animate::load_database(r.sources);
  animate::check_k_against_database(r, baked.database);
  baked.sketch = netsketch::read_sketch<double>(sketch_path, landmarks_path);
  netsketch::RigInputs<double> in = netsketch::rig_inputs(baked);
  // The paper's level 1 needs the performer's known expressions, which the rig does not fix: it
  // is checked here with every label of the database (netsketch-animate's default choice).
  if (r.method == "paper") in.expression_labels = baked.database.examples().labels();
  std::vector<NETParameters> chosen;
  try {
    const Context ctx(in, r.settings);
    chosen = prepare_levels(ctx, baked.database, r);
  } catch (const netsketch::invalid_argument& e) {
    if (std::string(e.what()).rfind("target neutral:", 0) == 0)
      throw std::invalid_argument("--landmarks " + landmarks_path.string() + ": " + e.what());
    throw;
  }
  baked.method = r.method, baked.levels = r.levels, baked.deformation = r.deformation;
  baked.settings = r.settings;
  baked.settings.component_parameters = chosen;
  baked.sources = {"--sketch " + sketch_path.string(), "--landmarks " + landmarks_path.string()};
  for (const std::string& s : r.sources) baked.sources.push_back("--database " + s);
  std::string message;
  if (netsketch::write_rig_file(out, baked, message) != netsketch::Status::ok)
    throw std::runtime_error("--out: " + message);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const netsketch::Layout& layout = baked.database.layout();
  for (std::size_t c = 0; c < chosen.size(); ++c)
    std::printf("level 2: %-12s K %lld, lambda %g%s\n", layout.components[c].name.c_str(),
                static_cast<long long>(chosen[c].k), chosen[c].lambda,
                r.fixed_k ? " (--k, --lambda)" : " (cross-validated)");
  std::printf("wrote %s: %llu bytes, --method %s --levels %s --deformation %s, %lld pairs, "
              "%zu strokes; prepared in %.2f s\n",
              out.string().c_str(), static_cast<unsigned long long>(fs::file_size(out)), r.method.c_str(),
              r.levels.c_str(), r.deformation.c_str(), static_cast<long long>(baked.database.size()),
              baked.sketch.strokes.size(), seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "netsketch-bake: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "netsketch-bake: error: %s\n", e.what());
    return 1;
  }
}
