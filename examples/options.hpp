/// @file
/// Command-line options for the examples and tools: `--name value` pairs, with errors that name
/// the option, what was expected and what was given. Example code, not library API.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace examples {

/// 0.1 -> "0.1", 1 -> "1": numbers as a person writes them.
inline std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

class Options {
 public:
  Options(int argc, char** argv, std::string usage) : usage_(std::move(usage)) {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::printf("usage: %s\n", usage_.c_str());
        std::exit(0);
      }
      if (arg.rfind("--", 0) != 0) fail("unexpected argument '" + arg + "'");
      if (i + 1 >= argc) fail(arg + ": missing value");
      values_[arg].push_back(argv[++i]);
    }
  }

  std::string get(const std::string& name, const std::string& fallback) {
    used_.insert(name);
    const auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    if (it->second.size() > 1) fail(name + ": given " + std::to_string(it->second.size()) + " times, expected once");
    return it->second.front();
  }
  std::string required(const std::string& name) {
    used_.insert(name);
    if (values_.find(name) == values_.end()) fail(name + ": required");
    return get(name, "");
  }
  /// Every value of an option that may repeat (--database A --database B), in order.
  std::vector<std::string> get_all(const std::string& name) {
    used_.insert(name);
    const auto it = values_.find(name);
    return it == values_.end() ? std::vector<std::string>{} : it->second;
  }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  int get_int(const std::string& name, int fallback) {
    const std::string v = get(name, std::to_string(fallback));
    char* end = nullptr;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (end == v.c_str() || *end != '\0') fail(name + ": expected an integer, got '" + v + "'");
    return int(x);
  }
  double get_double(const std::string& name, double fallback) {
    const std::string v = get(name, std::to_string(fallback));
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || !std::isfinite(x))
      fail(name + ": expected a finite number, got '" + v + "'");
    return x;
  }

  /// --data DIR, else $NETSKETCH_DATA, else the directory the build was configured with; it must
  /// hold london/ (the message says what is missing and how to point at it).
  std::filesystem::path data_dir() {
    std::string dir = get("--data", "");
    if (dir.empty()) dir = std::getenv("NETSKETCH_DATA") ? std::getenv("NETSKETCH_DATA") : NETSKETCH_EXAMPLES_DATA_DIR;
    if (!std::filesystem::is_directory(std::filesystem::path(dir) / "london"))
      fail("real data missing: no london/ in '" + dir +
           "' (pass --data DIR or set NETSKETCH_DATA; see docs/data.md)");
    return dir;
  }

  /// Rejects options nobody asked for (a typo must not be silently ignored).
  void finish() {
    for (const auto& kv : values_)
      if (!used_.count(kv.first)) fail("unknown option " + kv.first);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(what + "\nusage: " + usage_);
  }

  std::string usage_;
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> used_;
};

}  // namespace examples
