// denoise_expression: the NET model end to end on real faces, with the library's own pieces.
//
// One London target is left out of the example database. Its real smile, in the canonical
// frame, gets tracker-like Gaussian noise, and NET (Eq. 3-4, offset F_i) reconstructs it from the
// other people's smiles transferred onto the target's neutral face. K and lambda are chosen by
// leave-one-out cross-validation inside the database (select_parameters), and the paper's
// K = 10, lambda = 1 run beside them. Prints the MSE (Eq. 13) per noise level and draws the faces.
//
//   denoise_expression [--data DIR] [--target ID] [--k auto|N] [--lambda auto|L] [--seed S] --out DIR
//
// --k N: 1 to the pairs of the database (the target left out); --lambda L in [0, 1e6] (both
// auto: cross-validated); --seed 0 to 2^64-1.
#include "common/face_drawing.hpp"
#include "common/options.hpp"

#include <netsketch/deformation/offset.hpp>
#include <netsketch/io/example_pairs.hpp>
#include <netsketch/io/svg.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/model/net.hpp>
#include <netsketch/model/parameter_selection.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <new>
#include <random>
#include <string>

namespace fs = std::filesystem;
using Face = netsketch::Shape<double>;
using Policy = netsketch::Offset<double>;

int main(int argc, char** argv) try {
  examples::Options opt(argc, argv,
                        "denoise_expression [--data DIR] [--target ID] [--k auto|N] "
                        "[--lambda auto|L] [--seed S] --out DIR\n"
                        "  --k: 1 to the database's pairs; --lambda in [0, 1e6]; --seed 0 to 2^64-1");
  const fs::path data = opt.data_dir();
  const fs::path out = opt.required("--out");
  const std::string target_id = opt.get("--target", "london/001");
  const std::string k_text = opt.get("--k", "auto"), lambda_text = opt.get("--lambda", "auto");
  const std::uint64_t seed = opt.get_seed("--seed", 1);
  opt.finish();
  // The ranges that do not need the database; --k's upper end does.
  const long k = k_text == "auto" ? 0 : examples::parse_value<long>("--k (auto or an integer)", k_text, 1, 10000);
  const double lambda =
      lambda_text == "auto" ? 0 : examples::parse_value<double>("--lambda (auto or a number)", lambda_text, 0, 1e6);

  // Every London pair, aligned into the canonical frame with its neutral's transform.
  netsketch::ExampleDatabase<double> database;
  for (const auto& pair : netsketch::read_pair_directory<double>(data / "london").pairs)
    database.add(pair.identity, pair.label, pair.neutral, pair.expression);
  const netsketch::ExampleSet<double> target = database.examples().of_identity(target_id);
  if (target.empty())
    throw std::runtime_error("--target: no identity '" + target_id + "' (they are named london/NNN)");
  const netsketch::ExampleSet<double> examples = database.examples().without_identity(target_id);

  // K and lambda: cross-validated inside the database (the target never takes part).
  if (k > examples.size())
    throw std::invalid_argument("--k: expected at most " + std::to_string(examples.size()) +
                                " (the database's pairs, the target left out), got " + k_text);
  netsketch::SelectionSettings grid;
  if (k_text != "auto") grid.k = {k};
  if (lambda_text != "auto") grid.lambda = {lambda};
  netsketch::NETParameters chosen{grid.k.front(), grid.lambda.front()};
  if (grid.k.size() > 1 || grid.lambda.size() > 1) {
    const netsketch::Selection s = netsketch::select_parameters<Policy>(examples, grid);
    chosen = {s.k, s.lambda};
    std::printf("cross-validation over %lld identities at variance %g: K = %lld, lambda = %g\n",
                static_cast<long long>(s.folds), s.variance, static_cast<long long>(s.k), s.lambda);
  }
  netsketch::NET<Policy> paper(examples, target.neutral(0), {10, 1.0});
  netsketch::NET<Policy> net(examples, target.neutral(0), chosen);

  const Face& smile = target.expression(0);
  std::mt19937_64 rng(seed);
  std::printf("target %s, database %lld pairs (target left out)\n", target_id.c_str(),
              static_cast<long long>(examples.size()));
  const std::string label = "mse_net(K=" + std::to_string(chosen.k) + ",l=" +
                            examples::short_number(chosen.lambda) + ")";
  std::printf("%10s %12s %22s %22s\n", "variance", "mse_noisy", "mse_net(K=10,l=1)", label.c_str());
  Face noisy(2, smile.cols()), by_paper(2, smile.cols()), by_net(2, smile.cols());
  Face shown_noisy, shown_net;
  for (const double variance : {0.0, 4.0, 9.0, 16.0}) {
    noisy = smile;
    netsketch::add_gaussian_noise(noisy, variance, rng);
    if (paper.reconstruct(noisy, by_paper) != netsketch::Status::ok ||
        net.reconstruct(noisy, by_net) != netsketch::Status::ok)
      throw std::runtime_error("reconstruct failed");
    std::printf("%10.1f %12.3f %22.3f %22.3f\n", variance, netsketch::mean_squared_error(noisy, smile),
                netsketch::mean_squared_error(by_paper, smile),
                netsketch::mean_squared_error(by_net, smile));
    if (variance == 9.0) shown_noisy = noisy, shown_net = by_net;
  }

  // Four panels of the canonical 300 x 300 frame: neutral, real smile, noisy input, NET.
  netsketch::SvgDocument svg(4 * 300, 330);
  const Face* panels[] = {&target.neutral(0), &smile, &shown_noisy, &shown_net};
  const std::string titles[] = {"target neutral", "real smile (truth)", "noisy input (variance 9)",
                                "NET, K=" + std::to_string(chosen.k) + ", lambda=" +
                                    examples::short_number(chosen.lambda)};
  for (int p = 0; p < 4; ++p) {
    svg.begin_group(300.0 * p, 0);
    svg.rect(2, 2, 296, 296, netsketch::SvgStyle::line("#ccc", 1));
    if (p >= 2) examples::draw_face(svg, smile, netsketch::SvgStyle::line("#9ab", 1.0, 0.8, "3,2"));
    examples::draw_face(svg, *panels[p], netsketch::SvgStyle::line(p == 3 ? "#c33" : "#222", 1.4));
    svg.text(150, 320, titles[p], 14, "middle");
    svg.end_group();
  }
  fs::create_directories(out);
  std::string stem = target_id;
  for (char& c : stem)
    if (c == '/') c = '_';
  const fs::path figure = out / ("denoise_" + stem + ".svg");
  svg.save(figure);
  std::printf("wrote %s (dashed: the real smile)\n", figure.string().c_str());
  return 0;
} catch (const std::bad_alloc&) {
  std::fprintf(stderr, "denoise_expression: out of memory while denoising\n");
  return 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "denoise_expression: %s\n", e.what());
  return 1;
}
