/// @file
/// What the netsketch-eval experiments share: the example database assembled from --database
/// sources, the targets, the deformation policies by name, and a parallel loop over targets.
#pragma once

#include "../../examples/options.hpp"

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
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace eval {

namespace fs = std::filesystem;
using Face = netsketch::Shape<double>;
using Set = netsketch::ExampleSet<double>;

/// Comma-separated numbers ("0,2,4") or integers.
inline std::vector<double> parse_list(const std::string& name, const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v))
      throw std::invalid_argument(name + ": expected comma-separated numbers, got '" + text + "'");
    out.push_back(v);
  }
  if (out.empty()) throw std::invalid_argument(name + ": expected at least one number");
  return out;
}

inline std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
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
  for (const auto& pair : netsketch::read_database_source<double>(spec))
    out.db.add(pair.identity, pair.label, pair.neutral, pair.expression);
  out.sources.push_back(spec);
}

/// --align neutral (the paper: expression faces keep everything relative to their neutral's
/// frame) or stable (head motion between the two photos removed on the stable points).
inline netsketch::ExpressionAlignment parse_alignment(examples::Options& options) {
  const std::string a = options.get("--align", "neutral");
  if (a == "neutral") return netsketch::ExpressionAlignment::neutral_transform;
  if (a == "stable") return netsketch::ExpressionAlignment::stable_points;
  throw std::invalid_argument("--align: expected neutral or stable, got '" + a + "'");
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

/// `count` evenly spaced items of `all` (all of them for count <= 0).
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

inline ParameterChoice parse_parameters(examples::Options& options) {
  ParameterChoice c;
  const std::string k = options.get("--k", "auto"), l = options.get("--lambda", "auto");
  if (k != "auto") {
    c.auto_k = false;
    c.k = static_cast<long>(parse_list("--k", k).at(0));
    if (c.k < 1) throw std::invalid_argument("--k: expected auto or an integer >= 1, got '" + k + "'");
  }
  if (l != "auto") {
    c.auto_lambda = false;
    c.lambda = parse_list("--lambda", l).at(0);
    if (c.lambda < 0) throw std::invalid_argument("--lambda: expected auto or a value >= 0, got '" + l + "'");
  }
  c.cv.variance = options.get_double("--cv-variance", 8.0);
  c.cv.folds = options.get_int("--cv-folds", 20);
  c.cv.trials = options.get_int("--cv-trials", 1);
  c.cv.seed = static_cast<std::uint64_t>(options.get_int("--seed", 1)) + 7919u;
  return c;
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
