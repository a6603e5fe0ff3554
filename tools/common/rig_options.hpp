/// @file
/// The options that make a rig (the database, the method, the levels and their settings), read
/// alike by netsketch-animate and netsketch-bake: a rig baked with some options animates as
/// netsketch-animate does with the same ones.
#pragma once

#include "options.hpp"
#include "model_options.hpp"

#include <netsketch/io/example_pairs.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace animate {

using Database = netsketch::ExampleDatabase<double>;

/// What the rig options ask for.
struct RigOptions {
  std::vector<std::string> sources;  // --database
  std::string method = "follow";     // --method follow|paper
  std::string levels = "1,2,3", deformation = "offset";
  netsketch::TransferSettings settings;
  bool fixed_k = false;  // --k N --lambda L (else level 2 selects them)
};

/// Every option parse_rig_options reads (a baked rig fixes them all: netsketch-animate --rig
/// refuses them).
inline const std::vector<std::string>& rig_option_names() {
  static const std::vector<std::string> names{
      "--database", "--data", "--method", "--levels", "--deformation", "--k", "--lambda",
      "--unexplained-motion", "--gain", "--head-pose", "--reapply-head-motion", "--sketch-smoothing"};
  return names;
}

/// --unexplained-motion U,NAME=V,... and --gain NAME=G,...: merged into the settings'
/// component_motion by component name (the defaults keep their other field); a bare U is the
/// default share. Names are iBUG 68's components.
inline void parse_component_motion(netsketch::TransferSettings& settings, examples::Options& options) {
  const auto component = [](const std::string& option, const std::string& name) {
    std::string known;
    for (const netsketch::Component& c : netsketch::ibug68().components) {
      if (c.name == name) return;
      known += (known.empty() ? "" : ", ") + c.name;
    }
    throw std::invalid_argument(option + ": no component '" + name + "' (expected one of " + known + ")");
  };
  const auto entry = [&](const std::string& name) -> netsketch::ComponentMotion& {
    for (netsketch::ComponentMotion& m : settings.component_motion)
      if (m.component == name) return m;
    return settings.component_motion.emplace_back(netsketch::ComponentMotion{name, std::nullopt, 1});
  };
  for (const std::string option : {"--unexplained-motion", "--gain"}) {
    if (!options.has(option)) continue;
    std::set<std::string> seen;
    bool default_given = false;
    for (const std::string& item : examples::split_items(option, options.get(option, ""))) {
      const auto eq = item.find('=');
      if (eq == std::string::npos && option == "--unexplained-motion") {
        if (default_given) throw std::invalid_argument(option + ": the default share is given twice");
        default_given = true;
        settings.unexplained_motion = examples::parse_value<double>(option, item, 0, 1);
        continue;
      }
      if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument(option + ": expected " +
                                    (option == "--gain" ? "NAME=G" : "U or NAME=U") + ", got '" + item + "'");
      const std::string name = item.substr(0, eq);
      component(option, name);
      if (!seen.insert(name).second)
        throw std::invalid_argument(option + ": component '" + name + "' is given twice");
      const std::string what = option + " (" + name + ")";
      if (option == "--gain")
        entry(name).gain = examples::parse_value<double>(what, item.substr(eq + 1), 0, 100);
      else
        entry(name).unexplained_motion = examples::parse_value<double>(what, item.substr(eq + 1), 0, 1);
    }
  }
}

/// The database, aligned like the performance: head motion removed on the stable points.
inline Database load_database(const std::vector<std::string>& specs) {
  Database db(netsketch::ibug68(), {}, netsketch::ExpressionAlignment::stable_points);
  for (const std::string& spec : specs)
    examples::while_doing("loading --database '" + spec + "'", [&] {
      for (const auto& pair : netsketch::read_database_source<double>(spec))
        db.add(pair.identity, pair.label, pair.neutral, pair.expression);
    });
  if (db.size() == 0) throw std::invalid_argument("--database: no example pair in the sources given");
  std::string labels;
  for (const auto& l : db.examples().labels()) labels += (labels.empty() ? "" : ", ") + l;
  std::printf("database: %lld pairs (%s)\n", static_cast<long long>(db.size()), labels.c_str());
  return db;
}

/// --method, --levels, --deformation, --k, --lambda, --unexplained-motion, --gain, --head-pose,
/// --reapply-head-motion, --sketch-smoothing, --database (default: DATA/london and 40 ICT
/// identities, DATA from --data), each checked against the others.
inline RigOptions parse_rig_options(examples::Options& options) {
  RigOptions r;
  r.method = options.get_choice("--method", "follow", {"follow", "paper"});
  parse_component_motion(r.settings, options);
  r.levels = options.get_choice("--levels", "1,2,3", {"1", "1,2", "1,3", "1,2,3"});
  r.deformation = options.get_choice("--deformation", "offset", {"offset", "tps"});
  const std::string k = options.get("--k", "auto"), lambda = options.get("--lambda", "auto");
  // The paper's hierarchy keeps the paper's 2D alignment unless told otherwise.
  const std::string head_pose =
      options.get_choice("--head-pose", r.method == "paper" ? "similarity" : "rotation_3d", {"rotation_3d", "similarity"});
  r.settings.head_pose = head_pose == "similarity" ? netsketch::HeadPoseFit::similarity : netsketch::HeadPoseFit::rotation_3d;
  r.settings.reapply_head_motion = options.get_flag("--reapply-head-motion", false);
  r.settings.sketch_smoothing = options.get_double(
      "--sketch-smoothing", r.settings.sketch_smoothing, 0, eval::ranges::max_lambda);
  (void)options.get("--data", "");  // read by data_dir() below when no --database is given
  r.sources = options.get_all("--database");
  if (r.sources.empty()) {
    const std::filesystem::path data = options.data_dir();
    r.sources = {(data / "london").string(), (data / "ict/ict_lm68.txt").string() + ",identities=40,seed=1"};
  }
  for (const char* option : {"--unexplained-motion", "--gain"}) {
    if (options.has(option) && r.method != "follow")
      throw std::invalid_argument(std::string(option) + ": level 2 of --method follow, but --method is " +
                                  r.method);
    if (options.has(option) && r.levels.find('2') == std::string::npos)
      throw std::invalid_argument(std::string(option) + ": level 2's, but --levels " + r.levels +
                                  " has no level 2");
  }
  if (options.has("--deformation") && r.levels.find('2') == std::string::npos)
    throw std::invalid_argument("--deformation: level 2's F_i, but --levels " + r.levels +
                                " has no level 2");
  if (options.has("--sketch-smoothing") && r.levels.find('3') == std::string::npos)
    throw std::invalid_argument("--sketch-smoothing: level 3's warp, but --levels " + r.levels +
                                " has no level 3");
  if (k != "auto" || lambda != "auto") {
    if (k == "auto" || lambda == "auto")
      throw std::invalid_argument("--k and --lambda: give both or neither (auto selects both)");
    if (r.levels.find('2') == std::string::npos)
      throw std::invalid_argument("--k and --lambda: level 2's NET, but --levels " + r.levels +
                                  " has no level 2");
    r.fixed_k = true;
    r.settings.select_component_parameters = false;
    r.settings.component.k =
        examples::parse_value<long>("--k (auto or an integer)", k, 1, eval::ranges::max_k);
    r.settings.component.lambda = examples::parse_value<double>("--lambda (auto or a number)",
                                                                lambda, 0, eval::ranges::max_lambda);
  }
  return r;
}

/// A fixed --k must not exceed the pairs of the database's largest label.
inline void check_k_against_database(const RigOptions& r, const Database& db) {
  if (!r.fixed_k) return;
  Eigen::Index largest = 0;
  std::string which;
  for (const auto& l : db.examples().labels())
    if (const Eigen::Index n = db.examples().with_label(l).size(); n > largest) largest = n, which = l;
  if (r.settings.component.k > largest)
    throw std::invalid_argument("--k: expected at most " + std::to_string(largest) +
                                " (the pairs of the database's largest label, '" + which +
                                "'), got " + std::to_string(r.settings.component.k));
}

}  // namespace animate
