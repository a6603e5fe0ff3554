/// @file
/// The paper's animation experiments (section 6.2), shared by netsketch-eval sdr and recognition:
/// every target is left out of the database and given one other person's pair of the same
/// expression as the source; each method animates the target from the (noisy) source expression,
/// and each result is scored by the brow square difference rate (Eq. 14), rank-1 identification
/// against the neutral gallery, and the MSE to the target's real expression.
#pragma once

#include "common/model_options.hpp"

#include <netsketch/core/random.hpp>
#include <netsketch/io/csv.hpp>
#include <netsketch/model/active_shape_model.hpp>
#include <netsketch/model/displacement_transfer.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/face_matching.hpp>
#include <netsketch/model/net.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>

#include <cstdio>
#include <map>
#include <random>

namespace eval {

/// The methods compared: the hierarchy (levels 1-2, the library's main job), Blanz's displacement
/// transfer, Blanz refined by the ASM (the paper's third row) and by NET, and the target's real
/// expression and its neutral face as references ("truth" and "neutral": no method, no noise;
/// "neutral" is what doing nothing scores).
struct TransferMethod {
  const char* name;
  const char* title;
  const char* color;
  bool reference;  // not a method: drawn dashed
};
inline constexpr TransferMethod transfer_methods[] = {
    {"proposed", "proposed", "#d62728", false},        {"blanz", "Blanz", "#1f77b4", false},
    {"blanz_asm", "Blanz + ASM", "#2ca02c", false},    {"blanz_net", "Blanz + NET", "#ff7f0e", false},
    {"truth", "real expression", "#7f7f7f", true},     {"neutral", "neutral face", "#bcbd22", true}};

/// The method called `name`, or nullptr.
inline const TransferMethod* find_transfer_method(const std::string& name) {
  for (const TransferMethod& m : transfer_methods)
    if (name == m.name) return &m;
  return nullptr;
}

/// One animation: `target` (pair index in the database) animated by `source`'s pair, both
/// showing `label`. Pairs are canonical, head motion removed (stable alignment).
struct TransferCase {
  std::string label;
  Eigen::Index target = 0, source = 0;
  Eigen::Index gallery_index = 0;  // the target's neutral face in its label's gallery
};

/// Per label: the targets (every identity with a pair of that label, or `limit` evenly spaced
/// ones), each with one random pair of another identity as the source. Throws when a label has
/// fewer than 2 people or one person twice (the gallery needs one neutral face per person).
inline std::vector<TransferCase> make_transfer_cases(const Set& all,
                                                     const std::vector<std::string>& labels,
                                                     long limit, std::uint64_t seed) {
  std::vector<TransferCase> out;
  std::mt19937_64 rng(seed);
  for (const std::string& label : labels) {
    std::vector<Eigen::Index> pairs;
    for (Eigen::Index i = 0; i < all.size(); ++i)
      if (all.label(i) == label) pairs.push_back(i);
    for (std::size_t a = 0; a < pairs.size(); ++a)
      for (std::size_t b = a + 1; b < pairs.size(); ++b)
        if (all.identity(pairs[a]) == all.identity(pairs[b]))
          throw std::invalid_argument("expression '" + label + "': '" + all.identity(pairs[a]) +
                                      "' has several pairs (was a --database given twice?); the "
                                      "experiments need one pair per person");
    if (pairs.size() < 2)
      throw std::invalid_argument("expression '" + label + "': expected pairs of at least 2 people, got " +
                                  std::to_string(pairs.size()));
    const std::size_t n = pairs.size();
    const std::size_t count = limit > 0 && static_cast<std::size_t>(limit) < n ? static_cast<std::size_t>(limit) : n;
    for (std::size_t t = 0; t < count; ++t) {  // evenly spaced, as evenly_spaced() picks them
      const std::size_t at = t * n / count;
      // Any other pair of the label: identities are distinct, so that is another person.
      auto other = static_cast<std::size_t>(netsketch::uniform_below(rng, n - 1));
      if (other >= at) ++other;
      out.push_back({label, pairs[at], pairs[other], static_cast<Eigen::Index>(at)});
    }
  }
  return out;
}

using ProposedTransfer = netsketch::HierarchicalTransfer<netsketch::StructureLevel<double>,
                                                         netsketch::ComponentLevel<netsketch::Offset<double>>>;

struct TransferOptions {
  std::vector<std::string> methods;
  std::vector<double> variances;
  int trials = 3;
  std::uint64_t seed = 1;
  ParameterChoice net;  // blanz_net's K and lambda
  /// The paper's experiments take the database's own faces as targets, exactly as recorded
  /// (London 070's failed fit included, as the other methods see it): no closing pair closed.
  netsketch::TransferSettings pipeline = [] {
    netsketch::TransferSettings s;
    s.close_crossed_pairs = false;
    s.head_pose = netsketch::HeadPoseFit::similarity;  // the paper's own alignment
    return s;
  }();
};

/// One case's scores, [method][variance], each the mean over trials, and each method's face at
/// the first variance and trial (for the figure).
struct CaseScores {
  std::vector<std::vector<double>> sdr, rank1, mse;
  std::vector<Face> shown;
};

/// The scorer: brow SDR (both brows, mean of |rate|), rank-1 identification, MSE to the truth.
/// The matcher compares the points that move least in the target's own database (the target
/// left out), against the label's gallery of neutral faces.
struct TransferScorer {
  std::optional<netsketch::ProcrustesMatcher<double>> matcher;
  std::vector<int> right_brow, left_brow;

  void score(const Face& neutral, const Face& animated, const Face& truth, Eigen::Index own,
             double weight, CaseScores& s, std::size_t m, std::size_t v) const {
    const double sdr = 0.5 * (std::abs(netsketch::square_difference_rate(neutral, animated, right_brow)) +
                              std::abs(netsketch::square_difference_rate(neutral, animated, left_brow)));
    s.sdr[m][v] += weight * sdr;
    s.rank1[m][v] += weight * (matcher->rank(animated, own) == 1 ? 1.0 : 0.0);
    s.mse[m][v] += weight * netsketch::mean_squared_error(animated, truth);
  }
};

/// Every method of one case, over the variances and trials. Throws on a failed step (a method
/// that cannot animate a real face is a result to report, not to skip).
inline CaseScores run_case(const netsketch::ExampleDatabase<double>& full, const TransferCase& c,
                           const TransferOptions& o, const std::vector<Face>& gallery,
                           Eigen::Index match_points, std::size_t index) {
  const Set& all = full.examples();
  const std::string who = "target '" + all.identity(c.target) + "' (" + c.label + ")";
  const netsketch::ExampleDatabase<double> db = full.without_identity(all.identity(c.target));
  TransferScorer scorer;
  scorer.matcher.emplace(gallery, netsketch::least_moving_points(db.examples(), match_points));
  const auto component = [&](const char* name) {
    return db.layout().components.at(static_cast<std::size_t>(db.component_index(name))).points;
  };
  scorer.right_brow = component("right_brow");
  scorer.left_brow = component("left_brow");
  const Face& target_neutral = all.neutral(c.target);
  const Face& truth = all.expression(c.target);
  const Face& source_neutral = all.neutral(c.source);
  const Face& source_expression = all.expression(c.source);

  // The proposed method's known expression is the source pair's expression with noise of its own
  // (another frame of the same noisy tracker), drawn afresh for every trial: a clean known frame
  // would hand level 1 the answer. Level 2's K and lambda are selected once (they do not depend
  // on the known frames) and fed back to the later prepares.
  const auto uses = [&](const char* m) { return std::find(o.methods.begin(), o.methods.end(), m) != o.methods.end(); };
  netsketch::TransferInputs<double> in;
  in.database = &db;
  in.source_neutral = source_neutral;
  in.expression_labels = {c.label};
  in.source_expressions = {source_expression};
  in.target_neutral = target_neutral;
  netsketch::TransferSettings settings = o.pipeline;
  ProposedTransfer proposed;
  netsketch::TransferOutput<double> proposed_out;
  if (uses("proposed")) {
    proposed.prepare(in, settings);
    proposed_out = proposed.make_output();
    settings.component_parameters.clear();
    for (const auto& comp : proposed.level<2>().components()) settings.component_parameters.push_back(comp.parameters);
  }
  const Set label_set = db.examples().with_label(c.label);
  const netsketch::DisplacementTransfer<double> blanz(target_neutral, source_neutral);
  std::optional<netsketch::ActiveShapeModel<double>> asm_model;
  if (uses("blanz_asm")) asm_model.emplace(label_set);
  std::optional<netsketch::NET<netsketch::Offset<double>>> net;
  if (uses("blanz_net"))
    net.emplace(label_set, target_neutral,
                choose_parameters<netsketch::Offset<double>>(o.net, label_set,
                                                             netsketch::ConstructFrom<netsketch::Offset<double>>{}));

  CaseScores s;
  const std::size_t m_count = o.methods.size(), v_count = o.variances.size();
  for (auto* table : {&s.sdr, &s.rank1, &s.mse}) table->assign(m_count, std::vector<double>(v_count, 0.0));
  std::mt19937_64 rng(o.seed * 1000003u + index);
  Face noisy(2, truth.cols()), blanz_face(2, truth.cols()), out(2, truth.cols());
  const double weight = 1.0 / o.trials;
  bool known_is_noisy = false;
  for (std::size_t v = 0; v < v_count; ++v)
    for (int trial = 0; trial < o.trials; ++trial) {
      noisy = source_expression;
      netsketch::add_gaussian_noise(noisy, o.variances[v], rng);
      // A fresh noisy known frame per trial; back to the clean one (prepared first) at variance 0,
      // whatever the order of --variances.
      if (uses("proposed") && (o.variances[v] > 0 || known_is_noisy)) {
        in.source_expressions[0] = source_expression;
        netsketch::add_gaussian_noise(in.source_expressions[0], o.variances[v], rng);
        proposed.prepare(in, settings);
        known_is_noisy = o.variances[v] > 0;
      }
      netsketch::Status st = blanz.reconstruct(noisy, blanz_face);
      for (std::size_t m = 0; m < m_count && st == netsketch::Status::ok; ++m) {
        const std::string& method = o.methods[m];
        if (method == "proposed") {
          st = proposed.step(noisy, proposed_out);
          out = proposed_out.landmarks;
        } else if (method == "blanz") {
          out = blanz_face;
        } else if (method == "blanz_asm") {
          st = asm_model->reconstruct(blanz_face, out);
        } else if (method == "blanz_net") {
          st = net->reconstruct(blanz_face, out);
        } else if (method == "truth") {
          out = truth;
        } else {
          out = target_neutral;
        }
        if (st != netsketch::Status::ok)
          throw std::runtime_error(who + ": " + method + ": " + netsketch::to_string(st));
        scorer.score(target_neutral, out, truth, c.gallery_index, weight, s, m, v);
        if (v == 0 && trial == 0) s.shown.push_back(out);
      }
      if (st != netsketch::Status::ok)
        throw std::runtime_error(who + ": Blanz: " + netsketch::to_string(st));
    }
  return s;
}

/// Means over the cases of each label: [label][method][variance].
struct TransferResult {
  std::vector<TransferCase> cases;
  std::vector<CaseScores> per_case;
  std::vector<std::string> labels;
  std::map<std::string, std::size_t> case_count;
  std::map<std::string, CaseScores> mean;
  std::vector<int> match_points;
};

/// Runs every case on all cores. The gallery of each label is its targets' neutral faces; each
/// case's matcher compares the `match_points` landmarks that move least in that case's database
/// (the target left out). `match_points` of the result is the choice on the whole database.
inline TransferResult run_transfer(const netsketch::ExampleDatabase<double>& db,
                                   const std::vector<std::string>& labels, long limit,
                                   Eigen::Index match_points, const TransferOptions& o) {
  const Set& all = db.examples();
  const std::vector<TransferCase> cases = make_transfer_cases(all, labels, limit, o.seed);
  TransferResult r;
  r.labels = labels;
  r.match_points = netsketch::least_moving_points(all, match_points);
  std::map<std::string, std::vector<Face>> galleries;
  for (const std::string& label : labels)
    for (Eigen::Index i = 0; i < all.size(); ++i)
      if (all.label(i) == label) galleries[label].push_back(all.neutral(i));
  std::vector<CaseScores> scores(cases.size());
  std::atomic<std::size_t> done{0};
  parallel_for(cases.size(), [&](std::size_t i) {
    scores[i] = run_case(db, cases[i], o, galleries.at(cases[i].label), match_points, i);
    const std::size_t finished = ++done;
    if (cases.size() >= 10 && finished % (cases.size() / 10) == 0)
      std::fprintf(stderr, "  %zu / %zu targets\n", finished, cases.size());
  });
  for (const std::string& label : labels) {
    CaseScores mean;
    for (auto* table : {&mean.sdr, &mean.rank1, &mean.mse})
      table->assign(o.methods.size(), std::vector<double>(o.variances.size(), 0.0));
    std::size_t n = 0;
    for (std::size_t i = 0; i < cases.size(); ++i)
      if (cases[i].label == label) ++n;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      if (cases[i].label != label) continue;
      for (std::size_t m = 0; m < o.methods.size(); ++m)
        for (std::size_t v = 0; v < o.variances.size(); ++v) {
          mean.sdr[m][v] += scores[i].sdr[m][v] / double(n);
          mean.rank1[m][v] += scores[i].rank1[m][v] / double(n);
          mean.mse[m][v] += scores[i].mse[m][v] / double(n);
        }
    }
    r.case_count[label] = n;
    r.mean[label] = mean;
  }
  r.cases = cases;
  r.per_case = std::move(scores);
  return r;
}

/// The options both commands share, parsed; the rest (defaults differ) by the caller.
struct TransferRun {
  Database database{netsketch::ExpressionAlignment::stable_points};
  std::vector<std::string> labels;
  long limit = 0;
  Eigen::Index match_points = 20;
  TransferOptions options;
  std::string csv_path, plot_path, figure_path;
  fs::path sketch_dir;
};

inline const char* transfer_usage_common =
    "    [--database SRC ...] [--expressions LABEL,...] [--methods proposed,blanz,blanz_asm,blanz_net,truth,neutral]\n"
    "    [--trials 3] [--seed S] [--limit N] [--match-points 20] [--k auto|N] [--lambda auto|L]\n"
    "    [--data DIR] [--out results.csv] [--plot FILE.svg] [--figure FILE.svg] [--sketches DIR]\n"
    "  SRC: a pair directory or an ICT model file with options; default the London pairs plus 40\n"
    "  ICT identities x the six basic expressions. Pairs are aligned with the head motion removed\n"
    "  (--align stable). Every target of each expression is left out of the database and animated\n"
    "  by one random other person's pair of that expression (the source), whose expression gets the\n"
    "  noise. --limit N: N evenly spaced targets per expression. --k/--lambda: blanz_net's NET.\n"
    "  --figure: four targets' sketches as each method animates them (sketches from --sketches,\n"
    "  default DATA/london/sketch: ID.tem with ../neutral/ID.pts).\n"
    "  Ranges: --variances in [0, 10000] (px^2); --trials 1 to 10000; --seed 0 to 2^64-1; --limit\n"
    "  0 (all) to 1000000; --match-points 2 to the layout's points; --k 1 to the pairs of a target's\n"
    "  label, --lambda in [0, 1e6].";

/// The --expressions to run: all the database's labels, or the named ones (each once).
inline std::vector<std::string> parse_expressions(const Set& examples, const std::string& wanted) {
  const std::vector<std::string> known = examples.labels();
  if (wanted.empty()) return known;
  std::string listed;
  for (const auto& l : known) listed += (listed.empty() ? "" : ", ") + l;
  std::vector<std::string> out;
  for (const std::string& l : split("--expressions", wanted)) {
    if (std::find(known.begin(), known.end(), l) == known.end())
      throw std::invalid_argument("--expressions: '" + l + "' is not in the database (it has: " + listed + ")");
    if (std::find(out.begin(), out.end(), l) != out.end())
      throw std::invalid_argument("--expressions: '" + l + "' is named twice");
    out.push_back(l);
  }
  return out;
}

/// blanz_net's fixed K must fit the smallest database it meets: a label's pairs without the
/// target's own.
inline void check_net_fits(const TransferRun& run) {
  const Set& all = run.database.db.examples();
  Eigen::Index pairs = all.size(), identities = all.size();
  std::string smallest;
  for (const std::string& label : run.labels) {
    const Set of_label = all.with_label(label);
    const Eigen::Index left = smallest_left_out(of_label);
    if (left < pairs) pairs = left, smallest = label;
    identities = std::min(identities, static_cast<Eigen::Index>(of_label.identities().size()) - 1);
  }
  check_parameters_fit(run.options.net, pairs, identities,
                       "'" + smallest + "' without the target's own, blanz_net's database");
}

/// Parses the options both commands share; `plots` says whether --plot is accepted. Everything
/// is checked here, before the experiment runs for minutes.
inline TransferRun parse_transfer(examples::Options& options, const std::string& default_variances,
                                  bool plots) {
  TransferRun run;
  std::vector<std::string> specs = options.get_all("--database");
  if (specs.empty())
    specs = {(options.data_dir() / "london").string(),
             (options.data_dir() / "ict/ict_lm68.txt").string() + ",identities=40,seed=1"};
  for (const std::string& spec : specs) add_source(run.database, spec);
  run.labels = parse_expressions(run.database.db.examples(), options.get("--expressions", ""));
  std::vector<std::string> method_names;
  for (const TransferMethod& m : transfer_methods) method_names.push_back(m.name);
  run.options.methods =
      split("--methods", options.get("--methods", "proposed,blanz,blanz_asm,blanz_net,truth,neutral"),
            method_names);
  run.options.variances = parse_list("--variances", options.get("--variances", default_variances), 0,
                                     ranges::max_variance);
  run.options.trials = static_cast<int>(options.get_int("--trials", 3, 1, ranges::max_trials));
  run.options.seed = options.get_seed("--seed", 1);
  run.options.net = parse_parameters(options);
  const auto& methods = run.options.methods;
  if (net_options_given(options) && std::find(methods.begin(), methods.end(), "blanz_net") == methods.end())
    throw std::invalid_argument("--k, --lambda, --cv-*: blanz_net's NET, but --methods has no blanz_net");
  check_net_fits(run);
  run.limit = options.get_int("--limit", 0, 0, ranges::max_count);
  const Eigen::Index n = run.database.db.layout().point_count;
  run.match_points = options.get_int("--match-points", 20, 2, static_cast<long>(n));
  run.csv_path = options.get("--out", "");
  run.plot_path = options.get("--plot", "");
  if (!plots && !run.plot_path.empty())
    throw std::invalid_argument("--plot: this command writes no plot (netsketch-eval sdr does)");
  run.figure_path = options.get("--figure", "");
  const std::string sketches = options.get("--sketches", "");
  if (!sketches.empty() && run.figure_path.empty())
    throw std::invalid_argument("--sketches: the sketches --figure draws, but no --figure is given");
  if (!run.figure_path.empty()) {
    run.sketch_dir = sketches.empty() ? options.data_dir() / "london" / "sketch" : fs::path(sketches);
    if (!fs::is_directory(run.sketch_dir))
      throw std::invalid_argument("--sketches: no directory " + run.sketch_dir.string());
  }
  (void)options.get("--data", "");  // read by data_dir() when needed
  options.finish();
  return run;
}

inline void print_transfer_header(const char* command, const TransferRun& run, const TransferResult& r) {
  std::printf("netsketch-eval %s: %lld pairs; per expression, targets left out:", command,
              static_cast<long long>(run.database.db.size()));
  for (const std::string& l : r.labels) std::printf(" %s %zu", l.c_str(), r.case_count.at(l));
  std::printf("\n  %d trials per variance, seed %llu; identification on the %zu least-moving points:",
              run.options.trials, static_cast<unsigned long long>(run.options.seed), r.match_points.size());
  for (int p : r.match_points) std::printf(" %d", p);
  std::printf("\n");
}

/// The CSV of both commands: every label, method and variance with all three scores.
inline void save_transfer_csv(const std::string& path, const char* command, const TransferRun& run,
                              const TransferResult& r) {
  netsketch::CsvTable csv({"expression", "method", "variance", "sdr_percent", "rank1_percent", "mse"});
  csv.add_comment("netsketch-eval", std::string(command) +
                                        "; sdr: mean |Eq. 14| over both brows; rank1: identification "
                                        "against the label's neutral gallery; mse: to the target's real "
                                        "expression (px^2, 300 x 300 canonical frame)");
  for (const auto& s : run.database.sources) csv.add_comment("database", s);
  csv.add_comment("alignment", "stable (head motion removed on points 27-30, 36, 39, 42, 45)");
  std::string pts;
  for (int p : r.match_points) pts += (pts.empty() ? "" : " ") + std::to_string(p);
  csv.add_comment("match points", pts);
  csv.add_comment("trials", std::to_string(run.options.trials));
  csv.add_comment("seed", std::to_string(run.options.seed));
  csv.add_comment("blanz_net", run.options.net.describe());
  for (const std::string& l : r.labels) {
    csv.add_comment("targets " + l, std::to_string(r.case_count.at(l)));
    const CaseScores& s = r.mean.at(l);
    for (std::size_t m = 0; m < run.options.methods.size(); ++m)
      for (std::size_t v = 0; v < run.options.variances.size(); ++v)
        csv.add_row({l, run.options.methods[m], run.options.variances[v], 100 * s.sdr[m][v],
                     100 * s.rank1[m][v], s.mse[m][v]});
  }
  csv.save(path);
  std::printf("\nwrote %s\n", path.c_str());
}

}  // namespace eval
