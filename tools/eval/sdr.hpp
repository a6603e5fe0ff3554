/// @file
/// netsketch-eval sdr: the eyebrow square difference rate (Eq. 14) of the animated targets against
/// the source's noise, for the proposed hierarchy, Blanz, Blanz + ASM and Blanz + NET (the paper's
/// Table 2 and Fig. 12).
#pragma once

#include "common/plot.hpp"
#include "transfer_figure.hpp"

namespace eval {

inline std::string sdr_usage_text() {
  return std::string("netsketch-eval sdr [--variances 0,2,...,16]\n") + transfer_usage_common +
         "\n  Prints SDR (%) per expression at the first variance (Table 2) and the mean over\n"
         "  expressions against the variance (Fig. 12); --plot draws that curve.";
}
inline const std::string sdr_usage = sdr_usage_text();

/// The mean over labels of table[label][method][variance].
inline double label_mean(const TransferResult& r, std::vector<std::vector<double>> CaseScores::*table,
                         std::size_t m, std::size_t v) {
  double sum = 0;
  for (const std::string& l : r.labels) sum += (r.mean.at(l).*table)[m][v];
  return sum / double(r.labels.size());
}

/// Rows: methods; columns: the labels, then their mean; one score at variance index v.
inline void print_label_table(const TransferRun& run, const TransferResult& r,
                              std::vector<std::vector<double>> CaseScores::*table, std::size_t v,
                              double scale) {
  std::printf("%-12s", "method");
  for (const std::string& l : r.labels) std::printf("%11s", l.c_str());
  std::printf("%11s\n", "mean");
  for (std::size_t m = 0; m < run.options.methods.size(); ++m) {
    std::printf("%-12s", run.options.methods[m].c_str());
    for (const std::string& l : r.labels) std::printf("%11.2f", scale * (r.mean.at(l).*table)[m][v]);
    std::printf("%11.2f\n", scale * label_mean(r, table, m, v));
  }
}

/// How far each method's brow SDR is from the real expressions' (a small SDR is only right where
/// the real one is small): the mean over expressions of |SDR(method) - SDR(truth)|, each the
/// expression's mean, against the variance. Needs the "truth" method.
inline void print_truth_distance(const TransferRun& run, const TransferResult& r) {
  const auto& methods = run.options.methods;
  const auto truth = std::find(methods.begin(), methods.end(), "truth");
  if (truth == methods.end()) return;
  const std::size_t t = static_cast<std::size_t>(truth - methods.begin());
  std::printf("\n|SDR - SDR of the real expression| (points), mean over the expressions:\n%-12s", "method");
  for (double v : run.options.variances) std::printf("%8g", v);
  std::printf("\n");
  for (std::size_t m = 0; m < methods.size(); ++m) {
    if (m == t) continue;
    std::printf("%-12s", methods[m].c_str());
    for (std::size_t v = 0; v < run.options.variances.size(); ++v) {
      double sum = 0;
      for (const std::string& l : r.labels)
        sum += std::abs(r.mean.at(l).sdr[m][v] - r.mean.at(l).sdr[t][v]);
      std::printf("%8.2f", 100 * sum / double(r.labels.size()));
    }
    std::printf("\n");
  }
}

inline int sdr_command(examples::Options& options) {
  const TransferRun run = parse_transfer(options, "0,2,4,6,8,10,12,14,16", true);
  const TransferResult r = run_transfer(run.database.db, run.labels, run.limit, run.match_points, run.options);
  print_transfer_header("sdr", run, r);
  const auto& variances = run.options.variances;
  std::printf("\nSDR (%%), mean |Eq. 14| over both brows, noise variance %g:\n", variances.front());
  print_label_table(run, r, &CaseScores::sdr, 0, 100);
  std::printf("\nSDR (%%), mean over the expressions, against the noise variance:\n%-12s", "method");
  for (double v : variances) std::printf("%8g", v);
  std::printf("\n");
  for (std::size_t m = 0; m < run.options.methods.size(); ++m) {
    std::printf("%-12s", run.options.methods[m].c_str());
    for (std::size_t v = 0; v < variances.size(); ++v)
      std::printf("%8.2f", 100 * label_mean(r, &CaseScores::sdr, m, v));
    std::printf("\n");
  }
  print_truth_distance(run, r);
  if (!run.csv_path.empty()) save_transfer_csv(run.csv_path, "sdr", run, r);
  if (!run.plot_path.empty()) {
    std::vector<tools::Series> series;
    for (std::size_t m = 0; m < run.options.methods.size(); ++m) {
      std::vector<double> y;
      for (std::size_t v = 0; v < variances.size(); ++v) y.push_back(100 * label_mean(r, &CaseScores::sdr, m, v));
      const std::string& method = run.options.methods[m];
      const TransferMethod& t = *find_transfer_method(method);
      series.push_back({t.title, t.color, variances, y, t.reference});
    }
    tools::save_line_plot(run.plot_path, "Eyebrow square difference rate against source noise",
                          "noise variance on the source (px^2)", "SDR (%)", series);
    std::printf("wrote %s\n", run.plot_path.c_str());
  }
  if (!run.figure_path.empty())
    save_transfer_figure(run.figure_path, run.database.db, r, run.options, run.sketch_dir);
  return 0;
}

}  // namespace eval
