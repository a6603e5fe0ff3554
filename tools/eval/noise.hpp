/// @file
/// netsketch-eval noise: MSE of NET, the morphable model and the ASM against landmark noise
/// (the paper's Fig. 5), on targets that are never in their own database.
#pragma once

#include "common/plot.hpp"
#include "common/model_options.hpp"

#include <netsketch/io/csv.hpp>
#include <netsketch/model/active_shape_model.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/morphable_model.hpp>
#include <netsketch/model/net.hpp>

#include <cstdio>
#include <random>

namespace eval {

inline const char* noise_usage =
    "netsketch-eval noise [--database SRC ...] [--targets SRC ...] [--expression LABEL]\n"
    "    [--variances 0,2,4,...,16] [--models net,mm,asm,input] [--k auto|N] [--lambda auto|L]\n"
    "    [--deformation offset|tps|rbf|parabola] [--trials 5] [--seed S] [--limit N]\n"
    "    [--cv-variance 8] [--cv-folds 20] [--cv-trials 1] [--align neutral|stable] [--data DIR]\n"
    "    [--out results.csv] [--plot mse.svg]\n"
    "  SRC: a pair directory (DIR/neutral/ID.pts + DIR/<label>/ID.pts) or an ICT model file\n"
    "  with options (ict_lm68.txt,identities=40,seed=1; identities 1 to 100000). Without --targets\n"
    "  every database identity is a target in turn, left out of its own database. --limit N\n"
    "  evaluates N evenly spaced targets (0: all). The model 'input' is the noisy face itself.\n"
    "  Ranges: --variances and --cv-variance in [0, 10000] (px^2); --k 1 to 10000 and at most the\n"
    "  pairs of a target's database; --lambda in [0, 1e6]; --trials, --cv-trials 1 to 10000;\n"
    "  --limit 0 to 1000000; --cv-folds 0 (every identity) to the identities of a target's\n"
    "  database; --seed 0 to 2^64-1.";

struct NoiseResult {
  std::vector<std::string> models;
  std::vector<double> variances;
  std::vector<std::vector<double>> mse;  // [model][variance], mean over targets and trials
  std::vector<long> chosen_k;
  std::vector<double> chosen_lambda;
};

template <typename Policy, typename Factory>
NoiseResult run_noise(const std::vector<Target>& targets, const std::vector<std::string>& models,
                      const std::vector<double>& variances, int trials, std::uint64_t seed,
                      const ParameterChoice& choice, const Factory& make) {
  NoiseResult out;
  out.models = models;
  out.variances = variances;
  const std::size_t m = models.size(), v = variances.size();
  std::vector<std::vector<std::vector<double>>> per_target(
      targets.size(), std::vector<std::vector<double>>(m, std::vector<double>(v, 0.0)));
  out.chosen_k.assign(targets.size(), 0);
  out.chosen_lambda.assign(targets.size(), 0);
  std::atomic<std::size_t> done{0};

  parallel_for(targets.size(), [&](std::size_t t) {
    const Target& target = targets[t];
    const netsketch::NETParameters p =
        choose_parameters<Policy>(choice, target.database, make);
    out.chosen_k[t] = static_cast<long>(p.k);
    out.chosen_lambda[t] = p.lambda;
    netsketch::NET<Policy> net(target.database, target.neutral, p, make);
    const netsketch::MorphableModel<double> mm(target.database);
    const netsketch::ActiveShapeModel<double> asm_model(target.database);
    netsketch::MorphableModel<double> mm_run = mm;
    netsketch::ActiveShapeModel<double> asm_run = asm_model;
    std::mt19937_64 rng(seed * 1000003u + t);
    Face noisy(2, target.expression.cols()), out_face(2, target.expression.cols());
    for (std::size_t j = 0; j < v; ++j)
      for (int trial = 0; trial < trials; ++trial) {
        noisy = target.expression;
        netsketch::add_gaussian_noise(noisy, variances[j], rng);
        for (std::size_t i = 0; i < m; ++i) {
          netsketch::Status status = netsketch::Status::ok;
          if (models[i] == "net") status = net.reconstruct(noisy, out_face);
          else if (models[i] == "mm") status = mm_run.reconstruct(noisy, out_face);
          else if (models[i] == "asm") status = asm_run.reconstruct(noisy, out_face);
          else out_face = noisy;  // "input"
          if (status != netsketch::Status::ok)
            throw std::runtime_error("target '" + target.identity + "': " + models[i] + ": " +
                                     netsketch::to_string(status));
          per_target[t][i][j] += netsketch::mean_squared_error(out_face, target.expression) / trials;
        }
      }
    const std::size_t finished = ++done;
    if (targets.size() >= 10 && finished % (targets.size() / 10) == 0)
      std::fprintf(stderr, "  %zu / %zu targets\n", finished, targets.size());
  });

  out.mse.assign(m, std::vector<double>(v, 0.0));
  for (const auto& t : per_target)
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < v; ++j) out.mse[i][j] += t[i][j] / static_cast<double>(targets.size());
  return out;
}

inline const char* model_color(const std::string& model) {
  if (model == "net") return "#d62728";
  if (model == "mm") return "#1f77b4";
  if (model == "asm") return "#2ca02c";
  return "#7f7f7f";
}

inline std::string model_title(const std::string& model) {
  if (model == "net") return "NET";
  if (model == "mm") return "morphable model";
  if (model == "asm") return "ASM (PCA 95%)";
  return "noisy input";
}

inline int noise_command(examples::Options& options) {
  const netsketch::ExpressionAlignment alignment = parse_alignment(options);
  const Database database = load_database(options, "--database", alignment);
  Database target_source(alignment);
  for (const std::string& spec : options.get_all("--targets")) add_source(target_source, spec);
  const std::string label = choose_label(database.db.examples(), options.get("--expression", ""));
  const std::vector<double> variances = parse_list(
      "--variances", options.get("--variances", "0,2,4,6,8,10,12,14,16"), 0, ranges::max_variance);
  const std::vector<std::string> models =
      split("--models", options.get("--models", "net,mm,asm"), {"net", "mm", "asm", "input"});
  const std::string deformation =
      options.get_choice("--deformation", "offset", {"offset", "tps", "rbf", "parabola"});
  const ParameterChoice choice = parse_parameters(options);
  if (net_options_given(options) && std::find(models.begin(), models.end(), "net") == models.end())
    throw std::invalid_argument("--k, --lambda, --cv-*: NET's, but --models has no net");
  const int trials = static_cast<int>(options.get_int("--trials", 5, 1, ranges::max_trials));
  const std::uint64_t seed = options.get_seed("--seed", 1);
  const long limit = options.get_int("--limit", 0, 0, ranges::max_count);
  const std::string csv_path = options.get("--out", "");
  const std::string plot_path = options.get("--plot", "");
  options.finish();

  const Set examples = database.db.examples().with_label(label);
  const std::vector<Target> targets =
      make_targets(examples, target_source.db.examples().with_label(label), limit);
  if (targets.empty()) throw std::invalid_argument("no target shows '" + label + "'");
  Eigen::Index pairs = examples.size(), identities = examples.size();
  for (const Target& t : targets)
    pairs = std::min(pairs, t.database.size()),
    identities = std::min(identities, static_cast<Eigen::Index>(t.database.identities().size()));
  check_parameters_fit(choice, pairs, identities, "the smallest target's database of '" + label + "'");
  const bool loo = target_source.sources.empty();
  std::printf("netsketch-eval noise: %zu targets (%s), expression '%s', %lld database pairs,\n"
              "  F_i = %s, %s (cross-validation at variance %g over %lld folds), %d trials\n",
              targets.size(), loo ? "leave-one-out" : "separate target set", label.c_str(),
              static_cast<long long>(examples.size()), deformation.c_str(),
              choice.describe().c_str(), choice.cv.variance,
              static_cast<long long>(choice.cv.folds), trials);
  std::fflush(stdout);

  const NoiseResult result = examples::while_doing("running the noise experiment", [&] {
    return with_deformation(deformation, [&](auto* policy, const auto& make) {
      using Policy = std::remove_pointer_t<decltype(policy)>;
      return run_noise<Policy>(targets, models, variances, trials, seed, choice, make);
    });
  });
  const std::string k_text = tally(result.chosen_k), l_text = tally(result.chosen_lambda);
  std::printf("NET parameters: k = %s; lambda = %s\n\n", k_text.c_str(), l_text.c_str());
  std::printf("%-10s", "variance");
  for (const auto& m : models) std::printf("%12s", m.c_str());
  std::printf("\n");
  for (std::size_t j = 0; j < variances.size(); ++j) {
    std::printf("%-10g", variances[j]);
    for (std::size_t i = 0; i < models.size(); ++i) std::printf("%12.3f", result.mse[i][j]);
    std::printf("\n");
  }

  if (!csv_path.empty()) {
    netsketch::CsvTable csv({"model", "variance", "mse"});
    csv.add_comment("netsketch-eval", "noise; MSE of Eq. 13 in px^2 of the 300 x 300 canonical frame, mean over targets and trials");
    for (const auto& s : database.sources) csv.add_comment("database", s);
    for (const auto& s : target_source.sources) csv.add_comment("targets", s);
    csv.add_comment("expression", label);
    csv.add_comment("alignment", alignment == netsketch::ExpressionAlignment::stable_points
                                     ? "stable (head motion removed on points 27-30, 36, 39, 42, 45)"
                                     : "neutral (each expression face with its neutral's transform)");
    csv.add_comment("target count", std::to_string(targets.size()) + (loo ? " (leave-one-out)" : ""));
    csv.add_comment("deformation", deformation);
    csv.add_comment("net k", std::string(choice.auto_k ? "auto -> " : "") + k_text);
    csv.add_comment("net lambda", std::string(choice.auto_lambda ? "auto -> " : "") + l_text);
    if (choice.automatic())
      csv.add_comment("cross-validation",
                      "leave-one-identity-out inside each target's database, variance " +
                          examples::short_number(choice.cv.variance) + ", " +
                          std::to_string(choice.cv.folds) + " folds");
    csv.add_comment("trials", std::to_string(trials));
    csv.add_comment("seed", std::to_string(seed));
    for (std::size_t i = 0; i < models.size(); ++i)
      for (std::size_t j = 0; j < variances.size(); ++j)
        csv.add_row({models[i], variances[j], result.mse[i][j]});
    csv.save(csv_path);
    std::printf("\nwrote %s\n", csv_path.c_str());
  }
  if (!plot_path.empty()) {
    std::vector<tools::Series> series;
    for (std::size_t i = 0; i < models.size(); ++i)
      series.push_back({model_title(models[i]), model_color(models[i]), variances, result.mse[i],
                        models[i] == "input"});
    tools::save_line_plot(plot_path,
                          "Reconstruction error against noise ('" + label + "', " +
                              std::to_string(targets.size()) + " targets)",
                          "noise variance (px^2)", "MSE (px^2)", series);
    std::printf("wrote %s\n", plot_path.c_str());
  }
  return 0;
}

}  // namespace eval
