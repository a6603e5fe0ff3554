/// @file
/// netsketch-eval synthesis: special case 2 (Eq. 8), a known expression synthesised for each
/// target from its neutral face alone, against the target's real expression (the paper's Fig. 9).
#pragma once

#include "common/face_drawing.hpp"
#include "common/plot.hpp"
#include "common/model_options.hpp"

#include <netsketch/io/csv.hpp>
#include <netsketch/io/svg.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/net.hpp>

namespace eval {

inline const char* synthesis_usage =
    "netsketch-eval synthesis [--database SRC ...] [--targets SRC ...] [--expression LABEL]\n"
    "    [--ks 1,10] [--deformation offset|tps|rbf|parabola] [--limit N] [--align neutral|stable] [--data DIR]\n"
    "    [--out synthesis.csv] [--figure synthesis.svg]\n"
    "  For every target (left out of its database) the expression is synthesised from the\n"
    "  target's neutral face alone with K neighbours, and compared with its real expression.\n"
    "  'neutral' is the MSE of doing nothing (the neutral face itself).\n"
    "  Ranges: --ks integers from 1 to the pairs of a target's database; --limit 0 (all) to 1000000.";

inline int synthesis_command(examples::Options& options) {
  const netsketch::ExpressionAlignment alignment = parse_alignment(options);
  const Database database = load_database(options, "--database", alignment);
  Database target_source(alignment);
  for (const std::string& spec : options.get_all("--targets")) add_source(target_source, spec);
  const std::string label = choose_label(database.db.examples(), options.get("--expression", ""));
  const std::vector<long> ks =
      examples::parse_values<long>("--ks", options.get("--ks", "1,10"), 1, ranges::max_k);
  const std::string deformation =
      options.get_choice("--deformation", "offset", {"offset", "tps", "rbf", "parabola"});
  const long limit = options.get_int("--limit", 0, 0, ranges::max_count);
  const std::string csv_path = options.get("--out", "");
  const std::string figure_path = options.get("--figure", "");
  options.finish();

  const Set examples = database.db.examples().with_label(label);
  const std::vector<Target> targets =
      make_targets(examples, target_source.db.examples().with_label(label), limit);
  if (targets.empty()) throw std::invalid_argument("no target shows '" + label + "'");
  Eigen::Index pairs = examples.size();
  for (const Target& t : targets) pairs = std::min(pairs, t.database.size());
  for (long k : ks)
    if (k > pairs)
      throw std::invalid_argument("--ks: expected at most " + std::to_string(pairs) +
                                  " (the pairs of the smallest target's database of '" + label +
                                  "'), got " + std::to_string(k));
  // [target][k] synthesised faces and errors.
  std::vector<std::vector<Face>> faces(targets.size(), std::vector<Face>(ks.size()));
  std::vector<std::vector<double>> mse(targets.size(), std::vector<double>(ks.size()));
  examples::while_doing("running the synthesis experiment", [&] {
    return with_deformation(deformation, [&](auto* policy, const auto& make) {
      using Policy = std::remove_pointer_t<decltype(policy)>;
      parallel_for(targets.size(), [&](std::size_t t) {
        for (std::size_t j = 0; j < ks.size(); ++j) {
          const netsketch::NET<Policy> net(targets[t].database, targets[t].neutral, {ks[j], 0.0}, make);
          faces[t][j] = net.synthesize();
          mse[t][j] = netsketch::mean_squared_error(faces[t][j], targets[t].expression);
        }
      });
      return 0;
    });
  });

  double neutral_mse = 0;
  std::vector<double> mean(ks.size(), 0.0);
  std::vector<int> best(ks.size(), 0);
  for (std::size_t t = 0; t < targets.size(); ++t) {
    neutral_mse += netsketch::mean_squared_error(targets[t].neutral, targets[t].expression);
    std::size_t argmin = 0;
    for (std::size_t j = 0; j < ks.size(); ++j) {
      mean[j] += mse[t][j];
      if (mse[t][j] < mse[t][argmin]) argmin = j;
    }
    ++best[argmin];
  }
  const double n = static_cast<double>(targets.size());
  neutral_mse /= n;
  std::printf("netsketch-eval synthesis: %zu targets, expression '%s', F_i = %s\n\n", targets.size(),
              label.c_str(), deformation.c_str());
  std::printf("%-12s %10s %14s\n", "model", "mse", "best for");
  std::printf("%-12s %10.3f %14s\n", "neutral", neutral_mse, "-");
  for (std::size_t j = 0; j < ks.size(); ++j)
    std::printf("%-12s %10.3f %9d/%zu\n", ("K=" + std::to_string(ks[j])).c_str(), mean[j] / n,
                best[j], targets.size());

  if (!csv_path.empty()) {
    netsketch::CsvTable csv({"model", "k", "mse"});
    csv.add_comment("netsketch-eval", "synthesis (special case 2, Eq. 8); MSE of Eq. 13 in px^2, mean over targets");
    for (const auto& s : database.sources) csv.add_comment("database", s);
    csv.add_comment("expression", label);
    csv.add_comment("alignment", alignment == netsketch::ExpressionAlignment::stable_points
                                     ? "stable (head motion removed on points 27-30, 36, 39, 42, 45)"
                                     : "neutral (each expression face with its neutral's transform)");
    csv.add_comment("target count", std::to_string(targets.size()));
    csv.add_comment("deformation", deformation);
    csv.add_row({"neutral", 0, neutral_mse});
    for (std::size_t j = 0; j < ks.size(); ++j) csv.add_row({"net", ks[j], mean[j] / n});
    csv.save(csv_path);
    std::printf("\nwrote %s\n", csv_path.c_str());
  }
  if (!figure_path.empty()) {
    // Four targets: the real expression (black) under each synthesis, one column per K.
    const std::size_t shown = std::min<std::size_t>(4, targets.size());
    const double cell = 230;
    netsketch::SvgDocument svg(cell * static_cast<double>(ks.size() + 1) + 20, cell * static_cast<double>(shown) + 40);
    netsketch::SvgStyle paper = netsketch::SvgStyle::line("none", 0);
    paper.fill = "white";
    svg.rect(0, 0, cell * static_cast<double>(ks.size() + 1) + 20, cell * static_cast<double>(shown) + 40, paper);
    svg.text(10, 20, "Special case 2: '" + label + "' synthesised from the neutral face (colour) over the real one (black)", 12);
    const char* colors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
    for (std::size_t t = 0; t < shown; ++t) {
      const std::size_t index = t * targets.size() / shown;
      for (std::size_t j = 0; j <= ks.size(); ++j) {
        // Canonical faces span about x 30..270, y 60..310 of the 300 x 300 frame.
        svg.begin_group(10 + cell * static_cast<double>(j) - 21, 30 + cell * static_cast<double>(t) - 42, 0.7);
        examples::draw_face(svg, targets[index].expression, netsketch::SvgStyle::line("#222", 1.2));
        if (j == 0) {
          examples::draw_face(svg, targets[index].neutral, netsketch::SvgStyle::line("#999", 1.2, 1.0, "3 2"));
          svg.text(150, 318, targets[index].identity + ": neutral (grey)", 14, "middle");
        } else {
          examples::draw_face(svg, faces[index][j - 1], netsketch::SvgStyle::line(colors[(j - 1) % 4], 1.4));
          svg.text(150, 318, "K = " + std::to_string(ks[j - 1]) + ", MSE " +
                                 examples::short_number(mse[index][j - 1]), 14, "middle");
        }
        svg.end_group();
      }
    }
    svg.save(figure_path);
    std::printf("wrote %s\n", figure_path.c_str());
  }
  return 0;
}

}  // namespace eval
