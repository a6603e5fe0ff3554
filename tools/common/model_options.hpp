/// @file
/// What the netsketch-eval experiments share: the example database assembled from --database
/// sources, the targets, the deformation policies by name, and a parallel loop over targets.
#pragma once

#include "options.hpp"

#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/parabola_offset.hpp>
#include <netsketch/deformation/radial_basis.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/io/example_pairs.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/model/parameter_selection.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace eval {

namespace fs = std::filesystem;
using Face = netsketch::Shape<double>;
using Set = netsketch::ExampleSet<double>;

/// The options' ranges, shown in the usage texts. Each is far beyond an honest use and far below
/// where the value would overflow, exhaust memory or run for days.
namespace ranges {
/// NET's K: more than any database here has pairs (it is checked against the database too).
inline constexpr long max_k = 10000;
/// NET's lambda: far past the point where the regulariser outweighs every data term.
inline constexpr double max_lambda = 1e6;
/// Noise variance, px^2 of the 300 x 300 canonical frame: 10^4 is noise of 100 px, a third of it.
inline constexpr double max_variance = 1e4;
inline constexpr long max_trials = 10000;
/// --limit, --cv-folds: counts of targets or identities (checked against the database too).
inline constexpr long max_count = 1000000;
}  // namespace ranges

/// Comma-separated numbers ("0,2,4") in [min, max], each read whole.
inline std::vector<double> parse_list(const std::string& name, const std::string& text, double min,
                                      double max) {
  return examples::parse_values<double>(name, text, min, max);
}

/// Comma-separated names, none empty; `allowed` (when given) lists the names that may appear.
inline std::vector<std::string> split(const std::string& name, const std::string& text,
                                      const std::vector<std::string>& allowed = {}) {
  std::vector<std::string> out = examples::split_items(name, text);
  for (const std::string& item : out) {
    if (allowed.empty() || std::find(allowed.begin(), allowed.end(), item) != allowed.end()) continue;
    std::string listed;
    for (std::size_t i = 0; i < allowed.size(); ++i)
      listed += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + allowed[i];
    throw std::invalid_argument(name + ": expected " + listed + ", got '" + item + "'");
  }
  return out;
}

/// The fewest pairs any identity leaves when it is left out of `set` (each target's database).
inline Eigen::Index smallest_left_out(const netsketch::ExampleSet<double>& set) {
  Eigen::Index smallest = set.size();
  for (const std::string& id : set.identities())
    smallest = std::min(smallest, set.size() - set.of_identity(id).size());
  return smallest;
}

/// The pairs of every --database source (pair directories, ICT model files), aligned. With no
/// --database, the London pairs of the data directory.
struct Database {
  explicit Database(netsketch::ExpressionAlignment alignment)
      : db(netsketch::ibug68(), netsketch::CanonicalFrame{}, alignment) {}
  netsketch::ExampleDatabase<double> db;
  std::vector<std::string> sources;  // as given, for the result files
};

inline void add_source(Database& out, const std::string& spec) {
  examples::while_doing("loading the database '" + spec + "'", [&] {
    for (const auto& pair : netsketch::read_database_source<double>(spec))
      out.db.add(pair.identity, pair.label, pair.neutral, pair.expression);
  });
  out.sources.push_back(spec);
}

/// --align neutral (the paper: expression faces keep everything relative to their neutral's
/// frame) or stable (head motion between the two photos removed on the stable points).
inline netsketch::ExpressionAlignment parse_alignment(examples::Options& options) {
  return options.get_choice("--align", "neutral", {"neutral", "stable"}) == "neutral"
             ? netsketch::ExpressionAlignment::neutral_transform
             : netsketch::ExpressionAlignment::stable_points;
}

inline Database load_database(examples::Options& options, const std::string& name,
                              netsketch::ExpressionAlignment alignment) {
  Database out(alignment);
  std::vector<std::string> specs = options.get_all(name);
  if (specs.empty() && name == "--database") specs.push_back((options.data_dir() / "london").string());
  for (const std::string& spec : specs) add_source(out, spec);
  return out;
}

/// The one expression label the experiment uses: --expression, else the database's only label.
inline std::string choose_label(const Set& set, const std::string& requested) {
  const std::vector<std::string> labels = set.labels();
  std::string known;
  for (const auto& l : labels) known += (known.empty() ? "" : ", ") + l;
  if (!requested.empty()) {
    if (std::find(labels.begin(), labels.end(), requested) == labels.end())
      throw std::invalid_argument("--expression: '" + requested +
                                  "' is not in the database (it has: " + known + ")");
    return requested;
  }
  if (labels.size() != 1)
    throw std::invalid_argument("--expression: the database has several expressions (" + known +
                                "); name one");
  return labels.front();
}

/// `count` evenly spaced items of `all` (all of them for count 0 or count >= all.size()).
template <typename T>
std::vector<T> evenly_spaced(const std::vector<T>& all, long count) {
  if (count <= 0 || count >= static_cast<long>(all.size())) return all;
  std::vector<T> out;
  for (long i = 0; i < count; ++i)
    out.push_back(all[static_cast<std::size_t>(i * static_cast<long>(all.size()) / count)]);
  return out;
}

/// One target: its pair in the canonical frame and the examples it may use (never its own).
struct Target {
  std::string identity;
  Face neutral, expression;
  Set database;
};

/// Leave-one-out over the database when `targets` is empty, else the targets' pairs against the
/// whole database (minus any pair of the same identity). Only pairs showing `label`.
inline std::vector<Target> make_targets(const Set& database, const Set& targets, long limit) {
  const bool loo = targets.empty();
  const Set& from = loo ? database : targets;
  std::vector<Target> out;
  for (const std::string& id : evenly_spaced(from.identities(), limit)) {
    const Set own = from.of_identity(id);
    for (Eigen::Index p = 0; p < own.size(); ++p)
      out.push_back({id, own.neutral(p), own.expression(p), database.without_identity(id)});
  }
  return out;
}

/// Runs body(i) for i in [0, count) on all cores; rethrows the first exception.
template <typename Body>
void parallel_for(std::size_t count, Body body) {
  const unsigned threads = std::max(1u, std::min<unsigned>(std::thread::hardware_concurrency(),
                                                           static_cast<unsigned>(count)));
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex mutex;
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < count;) {
        try {
          body(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = std::current_exception();
          next = count;
        }
      }
    });
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

/// Calls f.template operator()<Policy>(make) for the policy named by --deformation.
template <typename F>
auto with_deformation(const std::string& name, F&& f) {
  if (name == "offset") return f(static_cast<netsketch::Offset<double>*>(nullptr),
             netsketch::ConstructFrom<netsketch::Offset<double>>{});
  if (name == "tps")
    return f(static_cast<netsketch::ThinPlateSpline<double>*>(nullptr),
             netsketch::ConstructFrom<netsketch::ThinPlateSpline<double>>{});
  if (name == "rbf") {
    using Rbf = netsketch::RadialBasis<netsketch::kernels::Gaussian, double>;
    return f(static_cast<Rbf*>(nullptr), [](const Face& source) { return Rbf(source); });
  }
  if (name == "parabola")
    return f(static_cast<netsketch::ParabolaOffset<double>*>(nullptr),
             netsketch::ConstructFrom<netsketch::ParabolaOffset<double>>{});
  throw std::invalid_argument("--deformation: expected offset, tps, rbf or parabola, got '" + name + "'");
}

/// NET's K and lambda: fixed (--k N --lambda L) or chosen per target by cross-validation inside
/// that target's database.
struct ParameterChoice {
  bool auto_k = true, auto_lambda = true;
  bool folds_given = false;  // the default 20 folds shrink to a smaller database's identities
  long k = 0;
  double lambda = 0;
  netsketch::SelectionSettings cv;

  netsketch::SelectionSettings grid() const {
    netsketch::SelectionSettings s = cv;
    if (!auto_k) s.k = {k};
    if (!auto_lambda) s.lambda = {lambda};
    return s;
  }
  bool automatic() const { return auto_k || auto_lambda; }
  std::string describe() const {
    std::string k_text = auto_k ? "auto" : std::to_string(k);
    std::string l_text = auto_lambda ? "auto" : examples::short_number(lambda);
    return "k " + k_text + ", lambda " + l_text;
  }
};

/// --k auto|N, --lambda auto|L and the cross-validation options, each in its range.
inline ParameterChoice parse_parameters(examples::Options& options) {
  ParameterChoice c;
  const std::string k = options.get("--k", "auto"), l = options.get("--lambda", "auto");
  if (k != "auto") {
    c.auto_k = false;
    c.k = examples::parse_value<long>("--k (auto or an integer)", k, 1, ranges::max_k);
  }
  if (l != "auto") {
    c.auto_lambda = false;
    c.lambda = examples::parse_value<double>("--lambda (auto or a number)", l, 0, ranges::max_lambda);
  }
  c.cv.variance = options.get_double("--cv-variance", 8.0, 0, ranges::max_variance);
  c.folds_given = options.has("--cv-folds");
  c.cv.folds = options.get_int("--cv-folds", 20, 0, ranges::max_count);
  c.cv.trials = static_cast<int>(options.get_int("--cv-trials", 1, 1, ranges::max_trials));
  c.cv.seed = options.get_seed("--seed", 1) + 7919u;  // another stream than the noise's
  if (!c.automatic())
    for (const char* name : {"--cv-variance", "--cv-folds", "--cv-trials"})
      if (options.has(name))
        throw std::invalid_argument(std::string(name) +
                                    ": the cross-validation of K and lambda, but --k and --lambda "
                                    "are both given");
  return c;
}

/// Whether any NET option (--k, --lambda, --cv-*) was given: a command whose NET is not run must
/// refuse them rather than ignore them.
inline bool net_options_given(const examples::Options& options) {
  for (const char* name : {"--k", "--lambda", "--cv-variance", "--cv-folds", "--cv-trials"})
    if (options.has(name)) return true;
  return false;
}

/// A fixed K must fit the smallest database NET picks its neighbours from (`pairs`, described by
/// `what`), and the cross-validation folds given the identities it can hold out.
inline void check_parameters_fit(const ParameterChoice& c, Eigen::Index pairs, Eigen::Index identities,
                                 const std::string& what) {
  if (!c.auto_k && c.k > pairs)
    throw std::invalid_argument("--k: expected at most " + std::to_string(pairs) + " (the pairs of " +
                                what + "), got " + std::to_string(c.k));
  if (c.automatic() && c.folds_given && c.cv.folds > identities)
    throw std::invalid_argument("--cv-folds: expected 0 (every identity) to " +
                                std::to_string(identities) + " (the identities of " + what +
                                "), got " + std::to_string(c.cv.folds));
}

/// The K and lambda for one target: the fixed ones, or select_parameters on its database.
template <typename Policy, typename Factory>
netsketch::NETParameters choose_parameters(const ParameterChoice& choice, const Set& database,
                                           const Factory& make) {
  if (!choice.automatic()) return {choice.k, choice.lambda};
  const netsketch::Selection s = netsketch::select_parameters<Policy>(database, choice.grid(), make);
  return {s.k, s.lambda};
}

/// "40 (x78), 20 (x4)": how often each value was chosen.
template <typename T>
std::string tally(const std::vector<T>& values) {
  std::vector<std::pair<T, int>> counts;
  for (const T& v : values) {
    auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == v; });
    if (it == counts.end()) counts.emplace_back(v, 1);
    else ++it->second;
  }
  std::sort(counts.begin(), counts.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (const auto& [v, n] : counts)
    out += (out.empty() ? "" : ", ") + examples::short_number(static_cast<double>(v)) + " (x" +
           std::to_string(n) + ")";
  return out;
}

}  // namespace eval
