// denoise_expression: the foundation end to end on real faces.
//
// For one London target (left out of its own database) it takes the target's real smile in the
// canonical frame, adds tracker-like Gaussian noise, and reconstructs it as a convex combination
// of the K nearest neighbours' smiles transferred onto the target's neutral face (Eq. 3-4 with
// the displacement offset as F_i), solved by SimplexLeastSquares. It prints the MSE (Eq. 13)
// of the noisy input and of the reconstruction for several noise levels and draws the faces.
//
//   denoise_expression [--data DIR] [--target ID] [--k 40] [--lambda 0.1] [--seed 1] --out DIR
#include "face_drawing.hpp"
#include "options.hpp"

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/simplex_least_squares.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/svg.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using Face = netsketch::Shape<double>;

namespace {

struct Pair {
  std::string id;
  Face neutral, smile;  // canonical frame, both with the neutral's transform
};

// Every identity of DIR/neutral must have DIR/smiling: a missing half is an error naming it.
std::vector<Pair> read_london(const fs::path& dir, const netsketch::Layout& layout) {
  for (const char* sub : {"neutral", "smiling"})
    if (!fs::is_directory(dir / sub))
      throw std::runtime_error("data: missing directory " + (dir / sub).string() +
                               " (pass --data DIR holding london/)");
  std::vector<std::string> ids;
  for (const auto& e : fs::directory_iterator(dir / "neutral"))
    if (e.path().extension() == ".pts") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  std::vector<Pair> pairs;
  for (const auto& id : ids) {
    const fs::path smile = dir / "smiling" / (id + ".pts");
    if (!fs::exists(smile))
      throw std::runtime_error("data: identity " + id + " has a neutral face but no " +
                               smile.string());
    const auto normalized =
        netsketch::normalize_pair(netsketch::read_pts(dir / "neutral" / (id + ".pts")),
                                  netsketch::read_pts(smile), layout);
    pairs.push_back({id, normalized.neutral, normalized.expression});
  }
  if (pairs.size() < 2) throw std::runtime_error("data: need at least 2 identities in " + dir.string());
  return pairs;
}

// Eq. 13: mean squared distance over the feature points.
double mse(const Face& a, const Face& b) { return (a - b).colwise().squaredNorm().mean(); }

// NET with offset F_i over the k nearest neighbours (database sorted by neutral distance).
struct Model {
  netsketch::SimplexLeastSquares<double> solver;
  Face reconstruct(const Face& noisy) {
    Eigen::VectorXd a(solver.examples()), rebuilt(solver.dimension());
    if (solver.solve(netsketch::as_flat(noisy), a) != netsketch::Status::ok ||
        solver.combine(a, rebuilt) != netsketch::Status::ok)
      throw std::runtime_error("solve failed");
    return netsketch::map_interleaved(rebuilt.data(), noisy.cols());
  }
};

Model make_model(const Pair& target, const std::vector<const Pair*>& database, int k,
                 double lambda) {
  k = std::min<int>(k, int(database.size()));
  const Eigen::Index d = 2 * target.neutral.cols();
  Eigen::MatrixXd E(d, k), N(d, k);
  for (int i = 0; i < k; ++i) {
    const Pair& nb = *database[std::size_t(i)];
    N.col(i) = netsketch::as_flat(nb.neutral);
    // F_i(S_tar^neu): the neighbour's smile displacement applied to the target's neutral face.
    const Face synthesized = target.neutral + (nb.smile - nb.neutral);
    E.col(i) = netsketch::as_flat(synthesized);
  }
  Model m{netsketch::SimplexLeastSquares<double>(k, d)};
  if (const auto s = m.solver.set_examples(E, N, netsketch::as_flat(target.neutral), lambda);
      s != netsketch::Status::ok)
    throw std::runtime_error(std::string("set_examples: ") + netsketch::to_string(s));
  return m;
}

}  // namespace

int main(int argc, char** argv) try {
  examples::Options opt(argc, argv,
                        "denoise_expression [--data DIR] [--target ID] [--k N] [--lambda L] "
                        "[--seed S] --out DIR");
  const fs::path data = opt.data_dir();
  const fs::path out = opt.required("--out");
  const std::string target_id = opt.get("--target", "");
  // Defaults from a sweep on this data (docs/results.md); automatic choice by cross-validation
  // inside the database comes with the NET model.
  const int k_wanted = opt.get_int("--k", 40);
  const double lambda = opt.get_double("--lambda", 0.1);
  const unsigned seed = unsigned(opt.get_int("--seed", 1));
  opt.finish();

  const netsketch::Layout layout = netsketch::ibug68();
  const std::vector<Pair> pairs = read_london(data / "london", layout);
  const auto target_it = target_id.empty()
                             ? pairs.begin()
                             : std::find_if(pairs.begin(), pairs.end(),
                                            [&](const Pair& p) { return p.id == target_id; });
  if (target_it == pairs.end())
    throw std::runtime_error("--target: no identity " + target_id + " in " + (data / "london").string());
  const Pair& target = *target_it;

  // The database is everyone else, sorted by neutral-face distance to the target.
  std::vector<const Pair*> database;
  for (const auto& p : pairs)
    if (&p != &target) database.push_back(&p);
  std::sort(database.begin(), database.end(), [&](const Pair* a, const Pair* b) {
    return mse(a->neutral, target.neutral) < mse(b->neutral, target.neutral);
  });
  if (k_wanted < 1) throw std::runtime_error("--k: expected >= 1, got " + std::to_string(k_wanted));
  if (lambda < 0) throw std::runtime_error("--lambda: expected >= 0, got " + std::to_string(lambda));
  const int k = std::min<int>(k_wanted, int(database.size()));

  // The paper's parameters (K = 10, lambda = 1) beside the chosen ones.
  Model paper = make_model(target, database, 10, 1.0);
  Model chosen = make_model(target, database, k, lambda);

  fs::create_directories(out);
  std::mt19937 rng(seed);
  std::printf("target %s, database %zu identities (target left out)\n", target.id.c_str(),
              database.size());
  std::printf("%10s %12s %22s %22s\n", "variance", "mse_noisy", "mse_net(K=10,l=1)",
              ("mse_net(K=" + std::to_string(k) + ",l=" + examples::short_number(lambda) + ")").c_str());
  Face shown_noisy, shown_net;
  for (const double variance : {0.0, 4.0, 9.0, 16.0}) {
    std::normal_distribution<double> noise(0.0, std::sqrt(variance));
    const Face noisy = target.smile + Face::NullaryExpr(2, target.smile.cols(), [&] { return noise(rng); });
    const Face by_paper = paper.reconstruct(noisy), by_chosen = chosen.reconstruct(noisy);
    std::printf("%10.1f %12.3f %22.3f %22.3f\n", variance, mse(noisy, target.smile),
                mse(by_paper, target.smile), mse(by_chosen, target.smile));
    if (variance == 9.0) {
      shown_noisy = noisy;
      shown_net = by_chosen;
    }
  }

  // Four panels of the canonical 300 x 300 frame: neutral, real smile, noisy input, NET.
  netsketch::SvgDocument svg(4 * 300, 330);
  const Face* panels[] = {&target.neutral, &target.smile, &shown_noisy, &shown_net};
  const std::string titles[] = {"target neutral", "real smile (truth)", "noisy input (variance 9)",
                          "NET, K=" + std::to_string(k) + ", lambda=" + examples::short_number(lambda)};
  for (int p = 0; p < 4; ++p) {
    svg.begin_group(300.0 * p, 0);
    svg.rect(2, 2, 296, 296, netsketch::SvgStyle::line("#ccc", 1));
    if (p >= 2) examples::draw_face(svg, target.smile, netsketch::SvgStyle::line("#9ab", 1.0, 0.8, "3,2"));
    examples::draw_face(svg, *panels[p], netsketch::SvgStyle::line(p == 3 ? "#c33" : "#222", 1.4));
    svg.text(150, 320, titles[p], 14, "middle");
    svg.end_group();
  }
  const fs::path figure = out / ("denoise_" + target.id + ".svg");
  svg.save(figure);
  std::printf("wrote %s (dashed: the real smile)\n", figure.string().c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "denoise_expression: %s\n", e.what());
  return 1;
}
