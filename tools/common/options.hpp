/// @file
/// Command-line options for the examples and tools: `--name value` pairs, with errors that name
/// the option, what was expected and what was given. Every value is read whole (no trailing
/// characters, no overflow, no empty string) and range-checked: nothing the user typed is
/// truncated, wrapped or ignored. Example code, not library API.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <new>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

namespace examples {

/// 0.1 -> "0.1", 1 -> "1": numbers as a person writes them.
inline std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// "[1, 1000]": a range as the errors and the usage texts show it.
template <typename T>
std::string range_text(T min, T max) {
  if constexpr (std::is_floating_point_v<T>)
    return "[" + short_number(min) + ", " + short_number(max) + "]";
  else
    return "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
}

/// `text` read whole as a T in [min, max] (std::from_chars: no sign for an unsigned T, no
/// leading space, no trailing character, no overflow, finite); throws std::invalid_argument
/// naming `name`, the range and the text.
template <typename T>
T parse_value(const std::string& name, const std::string& text, T min, T max) {
  T value{};
  const char* first = text.data();
  const char* last = first + text.size();
  std::from_chars_result r{};
  if constexpr (std::is_floating_point_v<T>)
    r = std::from_chars(first, last, value, std::chars_format::general);
  else
    r = std::from_chars(first, last, value);
  const bool whole = !text.empty() && r.ec == std::errc() && r.ptr == last;
  if (!whole || !(value >= min && value <= max)) {  // NaN fails the range too
    const char* kind = std::is_floating_point_v<T> ? "a number" : "an integer";
    throw std::invalid_argument(name + ": expected " + kind + " in " + range_text(min, max) +
                                ", got '" + text + "'");
  }
  return value;
}

/// Comma-separated items ("0,2,4"), none empty: "1,,2" and "1," are refused, naming `name`.
inline std::vector<std::string> split_items(const std::string& name, const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (out.back().empty())
      throw std::invalid_argument(name + ": expected comma-separated items, none empty, got '" +
                                  text + "'");
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

/// Comma-separated values, each read whole and in [min, max].
template <typename T>
std::vector<T> parse_values(const std::string& name, const std::string& text, T min, T max) {
  std::vector<T> out;
  for (const std::string& item : split_items(name, text)) out.push_back(parse_value<T>(name, item, min, max));
  return out;
}

/// Runs `work`; an allocation failure becomes an error saying what was being done ("out of
/// memory while reading --track big.txt"), not a bare std::bad_alloc.
template <typename Work>
auto while_doing(const std::string& what, Work&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const std::bad_alloc&) {
    throw std::runtime_error("out of memory while " + what);
  }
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
      // An empty value means nothing any option could use ("--out ''" is not the current
      // directory), so it is refused rather than read as a default.
      if (argv[i + 1][0] == '\0') fail(arg + ": expected a value, got an empty string");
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

  /// An integer in [min, max], or `fallback` when the option is absent.
  long get_int(const std::string& name, long fallback, long min, long max) {
    return get_value<long>(name, fallback, min, max);
  }
  /// A finite number in [min, max], or `fallback` when the option is absent.
  double get_double(const std::string& name, double fallback, double min, double max) {
    return get_value<double>(name, fallback, min, max);
  }
  /// A random seed: any unsigned 64-bit integer (no sign, no wrap-around of "-1").
  std::uint64_t get_seed(const std::string& name, std::uint64_t fallback) {
    return get_value<std::uint64_t>(name, fallback, 0, std::numeric_limits<std::uint64_t>::max());
  }
  /// 0 or 1, nothing else ("2" and "yes" are refused).
  bool get_flag(const std::string& name, bool fallback) {
    const std::string v = get(name, fallback ? "1" : "0");
    if (v != "0" && v != "1") fail(name + ": expected 0 or 1, got '" + v + "'");
    return v == "1";
  }
  /// One of `choices`, or `fallback` when absent.
  std::string get_choice(const std::string& name, const std::string& fallback,
                         const std::vector<std::string>& choices) {
    const std::string v = get(name, fallback);
    for (const std::string& c : choices)
      if (v == c) return v;
    std::string listed;
    for (std::size_t i = 0; i < choices.size(); ++i)
      listed += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
    throw std::invalid_argument(name + ": expected " + listed + ", got '" + v + "'");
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
  template <typename T>
  T get_value(const std::string& name, T fallback, T min, T max) {
    used_.insert(name);
    return has(name) ? parse_value<T>(name, get(name, ""), min, max) : fallback;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(what + "\nusage: " + usage_);
  }

  std::string usage_;
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> used_;
};

}  // namespace examples
