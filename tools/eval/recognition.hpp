/// @file
/// netsketch-eval recognition: rank-1 identification of the animated targets against the gallery
/// of neutral faces by an expression-invariant matcher (Procrustes distance on the landmarks that
/// move least with expression), per method and expression (the paper's Table 1).
#pragma once

#include "sdr.hpp"

namespace eval {

inline std::string recognition_usage_text() {
  return std::string("netsketch-eval recognition [--variances 0,4]\n") + transfer_usage_common +
         "\n  Prints the rank-1 rate (%) per expression and variance, and the MSE to the target's\n"
         "  real expression. The gallery of an expression is the neutral faces of everyone with a pair of\n"
         "  it (with --limit too: the targets are a subset of the gallery).";
}
inline const std::string recognition_usage = recognition_usage_text();

inline int recognition_command(examples::Options& options) {
  const TransferRun run = parse_transfer(options, "0,4", false);
  const TransferResult r = run_transfer(run.database.db, run.labels, run.limit, run.match_points, run.options);
  print_transfer_header("recognition", run, r);
  for (std::size_t v = 0; v < run.options.variances.size(); ++v) {
    std::printf("\nrank-1 identification (%%), noise variance %g:\n", run.options.variances[v]);
    print_label_table(run, r, &CaseScores::rank1, v, 100);
  }
  for (std::size_t v = 0; v < run.options.variances.size(); ++v) {
    std::printf("\nMSE to the target's real expression (px^2), noise variance %g:\n", run.options.variances[v]);
    print_label_table(run, r, &CaseScores::mse, v, 1);
  }
  if (!run.csv_path.empty()) save_transfer_csv(run.csv_path, "recognition", run, r);
  if (!run.figure_path.empty())
    save_transfer_figure(run.figure_path, run.database.db, r, run.options, run.sketch_dir);
  return 0;
}

}  // namespace eval
