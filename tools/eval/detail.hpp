/// @file
/// netsketch-eval detail: a target with a personal detail no example has (raised brows), with a
/// small database, in the spirit of the paper's 6.1.2: does the reconstruction keep it?
#pragma once

#include "common/face_drawing.hpp"
#include "common/model_options.hpp"

#include <netsketch/core/random.hpp>
#include <netsketch/io/csv.hpp>
#include <netsketch/io/svg.hpp>
#include <netsketch/model/active_shape_model.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/morphable_model.hpp>
#include <netsketch/model/net.hpp>

#include <numeric>
#include <random>

namespace eval {

inline const char* detail_usage =
    "netsketch-eval detail [--database SRC ...] [--expression LABEL] [--size 10] [--raise 8]\n"
    "    [--variance 4] [--trials 5] [--k N] [--lambda 1] [--seed S] [--limit N] [--align neutral|stable] [--data DIR]\n"
    "    [--out detail.csv] [--figure detail.svg]\n"
    "  Each target (left out) gets its brows (points 17-26) raised by --raise px in both its\n"
    "  neutral and its expression face; the database is --size random pairs of the others.\n"
    "  detail_kept = <reconstruction - original expression, detail> / |detail|^2: 1 keeps the\n"
    "  raised brows, 0 loses them. brow_mse is the MSE over the brow points.\n"
    "  Ranges: --size 2 to the pairs of a target's database; --k 1 to --size (default --size);\n"
    "  --raise in (0, 100] px; --variance in [0, 10000] px^2; --lambda in [0, 1e6]; --trials 1 to\n"
    "  10000; --limit 0 (all) to 1000000; --seed 0 to 2^64-1.";

inline int detail_command(examples::Options& options) {
  const netsketch::ExpressionAlignment alignment = parse_alignment(options);
  const Database database = load_database(options, "--database", alignment);
  const std::string label = choose_label(database.db.examples(), options.get("--expression", ""));
  const long size = options.get_int("--size", 10, 2, ranges::max_count);
  const double raise = options.get_double("--raise", 8.0, 0, 100);
  if (raise == 0) throw std::invalid_argument("--raise: expected a number in (0, 100], got 0 (no detail to keep)");
  const double variance = options.get_double("--variance", 4.0, 0, ranges::max_variance);
  const int trials = static_cast<int>(options.get_int("--trials", 5, 1, ranges::max_trials));
  const long k = options.get_int("--k", size, 1, size);
  const double lambda = options.get_double("--lambda", 1.0, 0, ranges::max_lambda);
  const std::uint64_t seed = options.get_seed("--seed", 1);
  const long limit = options.get_int("--limit", 0, 0, ranges::max_count);
  const std::string csv_path = options.get("--out", "");
  const std::string figure_path = options.get("--figure", "");
  options.finish();

  const Set examples = database.db.examples().with_label(label);
  std::vector<Target> targets = make_targets(examples, Set{}, limit);
  if (targets.empty()) throw std::invalid_argument("no target shows '" + label + "'");
  Eigen::Index pairs = examples.size();
  for (const Target& t : targets) pairs = std::min(pairs, t.database.size());
  if (size > pairs)
    throw std::invalid_argument("--size: expected at most " + std::to_string(pairs) +
                                " (the pairs of the smallest target's database of '" + label +
                                "'), got " + std::to_string(size));
  Face detail = Face::Zero(2, examples.points());
  for (int p = 17; p <= 26; ++p) detail(1, p) = -raise;  // y points down: raised brows
  const std::vector<std::string> models{"net", "mm", "asm", "input"};
  std::vector<std::array<double, 3>> sum(models.size(), {0.0, 0.0, 0.0});  // kept, brow, whole
  std::vector<Face> shown(models.size());

  for (std::size_t t = 0; t < targets.size(); ++t) {
    const Target& target = targets[t];
    std::mt19937_64 rng(seed * 7777u + t);
    std::vector<Eigen::Index> order(static_cast<std::size_t>(target.database.size()));
    std::iota(order.begin(), order.end(), Eigen::Index(0));
    netsketch::shuffle(order.begin(), order.end(), rng);  // core/random.hpp: the same everywhere
    order.resize(static_cast<std::size_t>(size));  // checked: every target's database has them
    const Set small = target.database.subset(order);
    const Face neutral = target.neutral + detail, truth = target.expression + detail;
    netsketch::NET<netsketch::Offset<double>> net(small, neutral, {k, lambda});
    netsketch::MorphableModel<double> mm(small);
    netsketch::ActiveShapeModel<double> asm_model(small);
    Face noisy(2, truth.cols()), out(2, truth.cols());
    for (int trial = 0; trial < trials; ++trial) {
      noisy = truth;
      netsketch::add_gaussian_noise(noisy, variance, rng);
      for (std::size_t i = 0; i < models.size(); ++i) {
        netsketch::Status status = netsketch::Status::ok;
        if (models[i] == "net") status = net.reconstruct(noisy, out);
        else if (models[i] == "mm") status = mm.reconstruct(noisy, out);
        else if (models[i] == "asm") status = asm_model.reconstruct(noisy, out);
        else out = noisy;
        if (status != netsketch::Status::ok)
          throw std::runtime_error("target '" + target.identity + "': " + netsketch::to_string(status));
        const Face change = out - target.expression;
        sum[i][0] += (change.array() * detail.array()).sum() / detail.squaredNorm();
        sum[i][1] += netsketch::mean_squared_error(out.middleCols(17, 10), truth.middleCols(17, 10));
        sum[i][2] += netsketch::mean_squared_error(out, truth);
        if (t == 0 && trial == 0) shown[i] = out;
      }
    }
  }
  const double n = static_cast<double>(targets.size()) * trials;
  std::printf("netsketch-eval detail: %zu targets, brows raised %g px, database of %ld pairs,\n"
              "  noise variance %g, NET k %ld lambda %g (offset F_i)\n\n",
              targets.size(), raise, size, variance, k, lambda);
  std::printf("%-8s %12s %10s %10s\n", "model", "detail_kept", "brow_mse", "mse");
  for (std::size_t i = 0; i < models.size(); ++i)
    std::printf("%-8s %12.3f %10.3f %10.3f\n", models[i].c_str(), sum[i][0] / n, sum[i][1] / n, sum[i][2] / n);

  if (!csv_path.empty()) {
    netsketch::CsvTable csv({"model", "detail_kept", "brow_mse", "mse"});
    csv.add_comment("netsketch-eval", "detail (paper 6.1.2): raised brows no example has");
    for (const auto& s : database.sources) csv.add_comment("database", s);
    csv.add_comment("expression", label);
    csv.add_comment("alignment", alignment == netsketch::ExpressionAlignment::stable_points
                                     ? "stable (head motion removed on points 27-30, 36, 39, 42, 45)"
                                     : "neutral (each expression face with its neutral's transform)");
    csv.add_comment("setup", "brows raised " + examples::short_number(raise) + " px, " +
                                 std::to_string(size) + " random pairs per target, variance " +
                                 examples::short_number(variance) + ", " + std::to_string(targets.size()) +
                                 " targets x " + std::to_string(trials) + " trials");
    for (std::size_t i = 0; i < models.size(); ++i)
      csv.add_row({models[i], sum[i][0] / n, sum[i][1] / n, sum[i][2] / n});
    csv.save(csv_path);
    std::printf("\nwrote %s\n", csv_path.c_str());
  }
  if (!figure_path.empty()) {
    netsketch::SvgDocument svg(3 * 250 + 20, 300);
    netsketch::SvgStyle paper = netsketch::SvgStyle::line("none", 0);
    paper.fill = "white";
    svg.rect(0, 0, 3 * 250 + 20, 300, paper);
    const Face truth = targets[0].expression + detail;
    svg.text(10, 18, targets[0].identity + ": truth with raised brows (black), reconstruction (colour), database of " +
                         std::to_string(size) + " pairs, noise variance " + examples::short_number(variance), 12);
    for (std::size_t i = 0; i < 3; ++i) {
      svg.begin_group(10 + 250.0 * static_cast<double>(i) - 20, -20, 0.8);
      examples::draw_face(svg, truth, netsketch::SvgStyle::line("#222", 1.2));
      examples::draw_face(svg, shown[i], netsketch::SvgStyle::line(i == 0 ? "#d62728" : i == 1 ? "#1f77b4" : "#2ca02c", 1.4));
      svg.text(150, 350, i == 0 ? "NET" : i == 1 ? "morphable model" : "ASM", 15, "middle");
      svg.end_group();
    }
    svg.save(figure_path);
    std::printf("wrote %s\n", figure_path.c_str());
  }
  return 0;
}

}  // namespace eval
