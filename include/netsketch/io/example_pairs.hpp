/// @file
/// Example-pair sources: a directory of .pts faces (`neutral/ID.pts` + `<label>/ID.pts`), and the
/// `--database` spec of the tools, which names such a directory or the ICT model with its
/// generation settings.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/io/example_pair.hpp>
#include <netsketch/io/ict_pairs.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/status.hpp>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// What read_pair_directory found: the pairs, and the identities it could not pair.
template <typename Scalar = double>
struct PairDirectory {
  /// Sorted by identity, then label.
  std::vector<ExamplePair<Scalar>> pairs;
  /// Identities with a neutral face but no expression face, sorted. Reported rather than dropped:
  /// a missing expression file is more often a mistake than a wish.
  std::vector<std::string> unpaired;
};

namespace detail {

inline bool is_hidden(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  return !name.empty() && name[0] == '.';
}

// Directory entries sorted by path: directory_iterator's order is the file system's, and the
// pairs must come out the same everywhere.
inline std::vector<std::filesystem::directory_entry> sorted_entries(
    const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::directory_entry> entries;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) entries.push_back(*it);
  if (ec) raise_parse_error(dir.string(), 0, "cannot read the directory: " + ec.message());
  std::sort(entries.begin(), entries.end(),
            [](const fs::directory_entry& a, const fs::directory_entry& b) {
              return a.path() < b.path();
            });
  return entries;
}

inline bool is_pts_file(const std::filesystem::directory_entry& e) {
  std::error_code ec;
  return !is_hidden(e.path()) && e.path().extension() == ".pts" && e.is_regular_file(ec);
}

// A face set directory: ID.pts files only (hidden files ignored), as a sorted map ID -> path.
inline std::map<std::string, std::filesystem::path> face_files(const std::filesystem::path& dir) {
  std::map<std::string, std::filesystem::path> faces;
  for (const auto& e : sorted_entries(dir)) {
    if (is_hidden(e.path())) continue;
    if (!is_pts_file(e)) {
      std::error_code ec;
      raise_parse_error(e.path().string(), 0,
                        std::string("expected only ID.pts files in a face set directory (hidden "
                                    "files are ignored), found ") +
                            (e.is_directory(ec) ? "a directory" : "a file that is not .pts"));
    }
    faces.emplace(e.path().stem().string(), e.path());
  }
  return faces;
}

// The name identities are prefixed with: the directory's own name, also for "." or "dir/".
inline std::string directory_name(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  fs::path p = dir.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.empty() || p.filename() == "." || p.filename() == "..") {
    std::error_code ec;
    p = fs::absolute(dir, ec).lexically_normal();
    if (p.filename().empty()) p = p.parent_path();
  }
  return p.filename().string();
}

}  // namespace detail

/// Reads a directory of example pairs: `DIR/neutral/ID.pts` holds each identity's neutral face
/// and every other subdirectory `DIR/<label>/` holding .pts files holds expression faces
/// `DIR/<label>/ID.pts` (the London set: `smiling/`). Identities are named `<DIR's name>/<ID>`
/// ("london/001"), so two sources cannot collide; labels are the subdirectory names.
///
/// Rules (so that nothing is skipped silently): hidden entries (names starting with '.') are
/// ignored everywhere; files directly in DIR (a licence, a CSV of metadata) and subdirectories
/// without any .pts file (London's sketch/ and photos/) are not face sets and are ignored; inside
/// a face set, anything but ID.pts files is an error naming it.
///
/// Throws netsketch::parse_error (file, line) for: DIR not a directory or without `neutral/`, a
/// non-.pts entry in a face set, an expression file without the neutral file of its identity
/// (naming the expression file and the neutral path expected), a face whose point count differs
/// from the other faces', and any .pts file that read_pts refuses. Allocates.
template <typename Scalar = double>
PairDirectory<Scalar> read_pair_directory(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    detail::raise_parse_error(dir.string(), 0,
                              "expected a directory of example pairs (neutral/ID.pts and "
                              "<label>/ID.pts), found " +
                                  std::string(fs::exists(dir, ec) ? "a file" : "nothing"));
  const fs::path neutral_dir = dir / "neutral";
  if (!fs::is_directory(neutral_dir, ec))
    detail::raise_parse_error(neutral_dir.string(), 0,
                              "expected the directory of neutral faces (neutral/ID.pts), found "
                              "none");
  const std::string prefix = detail::directory_name(dir);

  std::map<std::string, fs::path> label_dirs;
  for (const auto& e : detail::sorted_entries(dir)) {
    if (detail::is_hidden(e.path()) || !e.is_directory(ec) || e.path().filename() == "neutral")
      continue;
    bool holds_faces = false;
    for (const auto& f : detail::sorted_entries(e.path())) holds_faces |= detail::is_pts_file(f);
    if (holds_faces) label_dirs.emplace(e.path().filename().string(), e.path());
  }

  using Face = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;
  Eigen::Index points = -1;
  fs::path first_face;
  const auto read_face = [&](const fs::path& file) {
    Face face = read_pts<Scalar>(file);
    if (points < 0) {
      points = face.cols();
      first_face = file;
    } else if (face.cols() != points) {
      detail::raise_parse_error(file.string(), 0,
                                "expected " + std::to_string(points) + " points like the other "
                                "faces (" + first_face.string() + "), found " +
                                    std::to_string(face.cols()));
    }
    return face;
  };

  std::map<std::string, std::pair<fs::path, Face>> neutral;
  for (const auto& [id, file] : detail::face_files(neutral_dir))
    neutral.emplace(id, std::make_pair(file, read_face(file)));

  // (identity, label) -> pair, so the result is sorted by identity, then label.
  std::map<std::pair<std::string, std::string>, ExamplePair<Scalar>> found;
  for (const auto& [label, label_dir] : label_dirs) {
    for (const auto& [id, file] : detail::face_files(label_dir)) {
      const auto n = neutral.find(id);
      if (n == neutral.end())
        detail::raise_parse_error(file.string(), 0,
                                  "expression face of identity '" + id + "' (label '" + label +
                                      "') without a neutral face: expected " +
                                      (neutral_dir / (id + ".pts")).string());
      ExamplePair<Scalar> pair;
      pair.identity = prefix + "/" + id;
      pair.label = label;
      pair.neutral = n->second.second;
      pair.expression = read_face(file);
      pair.origin = n->second.first.string() + " + " + file.string();
      found.emplace(std::make_pair(pair.identity, label), std::move(pair));
    }
  }

  PairDirectory<Scalar> result;
  for (auto& [key, pair] : found) result.pairs.push_back(std::move(pair));
  for (const auto& [id, face] : neutral) {
    (void)face;
    bool paired = false;
    for (const auto& [label, label_dir] : label_dirs) {
      (void)label_dir;
      paired |= found.count(std::make_pair(prefix + "/" + id, label)) != 0;
    }
    if (!paired) result.unpaired.push_back(prefix + "/" + id);
  }
  return result;
}

// --- the tools' --database spec --------------------------------------------------------------

/// A parsed `--database` spec: `PATH` (a pair directory, or the ICT model file with the default
/// settings) or `PATH,key=value,...` with keys `identities` (an integer in [1,
/// ict_max_identities], default 40), `seed` (an unsigned 64-bit integer, default 1),
/// `identity_scale` (>= 0) and `jitter` (in [0, 1]; IctSettings::recipe_jitter), which ask for
/// the ICT model. PATH ends at the first comma, so it cannot contain one.
struct DatabaseSource {
  std::filesystem::path path;
  /// True when any key was given: PATH must then be an ICT model file.
  bool ict_options = false;
  int identities = 40;
  std::uint64_t seed = 1;
  double identity_scale = IctSettings{}.identity_scale;
  double recipe_jitter = IctSettings{}.recipe_jitter;

  friend bool operator==(const DatabaseSource& a, const DatabaseSource& b) {
    return a.path == b.path && a.ict_options == b.ict_options && a.identities == b.identities &&
           a.seed == b.seed && a.identity_scale == b.identity_scale &&
           a.recipe_jitter == b.recipe_jitter;
  }
  friend bool operator!=(const DatabaseSource& a, const DatabaseSource& b) { return !(a == b); }
};

/// Parses a `--database` spec (see DatabaseSource). Pure text: touches no file. Throws
/// netsketch::invalid_argument naming the spec and what was expected for: an empty spec or path,
/// an option that is not `key=value`, an unknown or repeated key, a value outside its domain.
/// Allocates.
inline DatabaseSource parse_database_source(const std::string& spec) {
  const std::string who = "database '" + spec + "': ";
  const auto bad = [&](const std::string& what) {
    detail::raise_invalid_argument(who + what, Status::invalid_parameter);
  };
  constexpr const char* usage =
      "PATH (a pair directory or the ICT model) or "
      "PATH,identities=N,seed=S,identity_scale=X,jitter=X (the ICT model)";
  if (spec.empty()) bad(std::string("expected ") + usage + ", got an empty spec");

  DatabaseSource source;
  const std::string_view text(spec);
  const std::size_t comma = text.find(',');
  source.path = std::string(text.substr(0, comma));
  if (source.path.empty()) bad(std::string("expected a path before the first ',' (") + usage + ")");

  std::vector<std::string> seen;
  std::size_t start = comma;
  while (start != std::string_view::npos) {
    const std::size_t end = text.find(',', start + 1);
    const std::string_view option =
        text.substr(start + 1, end == std::string_view::npos ? std::string_view::npos
                                                             : end - start - 1);
    start = end;
    const std::size_t eq = option.find('=');
    if (eq == std::string_view::npos)
      bad("expected an option key=value after ',', found " + detail::shown(option));
    const std::string key(option.substr(0, eq));
    const std::string_view value = option.substr(eq + 1);
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      bad("option '" + key + "' given twice");
    seen.push_back(key);
    source.ict_options = true;
    if (key == "identities") {
      // Read wide, so that too many digits are named as too many identities, not as text.
      long long n = 0;
      if (!detail::parse_number(value, n) || n < 1)
        bad("identities: expected a positive integer, found " + detail::shown(value));
      if (n > ict_max_identities)
        bad("identities: expected at most " + std::to_string(ict_max_identities) +
            " (ict_max_identities), found " + detail::shown(value));
      source.identities = static_cast<int>(n);
    } else if (key == "seed") {
      if (!detail::parse_number(value, source.seed))
        bad("seed: expected an unsigned 64-bit integer, found " + detail::shown(value));
    } else if (key == "identity_scale") {
      if (!detail::parse_number(value, source.identity_scale) ||
          !netsketch::is_finite(source.identity_scale) || source.identity_scale < 0.0)
        bad("identity_scale: expected a finite number >= 0, found " + detail::shown(value));
    } else if (key == "jitter") {
      if (!detail::parse_number(value, source.recipe_jitter) ||
          !(source.recipe_jitter >= 0.0 && source.recipe_jitter <= 1.0))
        bad("jitter: expected a number in [0, 1], found " + detail::shown(value));
    } else {
      bad("unknown option " + detail::shown(key) +
          " (expected identities, seed, identity_scale or jitter)");
    }
  }
  return source;
}

/// The spec that parse_database_source reads back as `source` (every option written out when
/// `ict_options` is set; numbers in the shortest exact form). For logs and result files.
inline std::string to_string(const DatabaseSource& source) {
  std::string s = source.path.string();
  if (!source.ict_options) return s;
  s += ",identities=" + std::to_string(source.identities);
  s += ",seed=" + std::to_string(source.seed);
  s += ",identity_scale=";
  detail::append_number(s, source.identity_scale);
  s += ",jitter=";
  detail::append_number(s, source.recipe_jitter);
  return s;
}

/// Reads the example pairs a `--database` spec names: a pair directory's pairs (read_pair_
/// directory), or pairs generated from the ICT model file (generate_ict_pairs with the spec's
/// identities, seed, identity_scale and jitter, the other IctSettings at their defaults).
/// Throws netsketch::invalid_argument naming the spec when: the spec does not parse, PATH does
/// not exist or is neither a directory nor a file, options are given for a directory, the
/// directory yields no pairs, or it has identities without an expression face (a tool's database
/// must not shrink silently; read_pair_directory returns them instead). Throws
/// netsketch::parse_error from the readers. Allocates.
template <typename Scalar = double>
std::vector<ExamplePair<Scalar>> read_database_source(const std::string& spec) {
  namespace fs = std::filesystem;
  const DatabaseSource source = parse_database_source(spec);
  const std::string who = "database '" + spec + "': ";
  const auto bad = [&](const std::string& what) {
    detail::raise_invalid_argument(who + what, Status::invalid_parameter);
  };
  std::error_code ec;
  const fs::file_status status = fs::status(source.path, ec);
  if (!fs::exists(status)) bad("no such file or directory: " + source.path.string());

  if (fs::is_directory(status)) {
    if (source.ict_options)
      bad("options (identities=, seed=, ...) apply to the ICT model file, but " +
          source.path.string() + " is a directory of pairs");
    PairDirectory<Scalar> dir = read_pair_directory<Scalar>(source.path);
    if (!dir.unpaired.empty()) {
      std::string list;
      for (std::size_t i = 0; i < dir.unpaired.size() && i < 5; ++i)
        list += (i ? ", " : "") + dir.unpaired[i];
      if (dir.unpaired.size() > 5) list += ", ...";
      bad(std::to_string(dir.unpaired.size()) +
          (dir.unpaired.size() == 1 ? " identity has" : " identities have") +
          " a neutral face but no expression face (" + list +
          "): add their expression files or remove their neutral files");
    }
    if (dir.pairs.empty())
      bad("no example pairs in " + source.path.string() +
          " (expected neutral/ID.pts and <label>/ID.pts)");
    return std::move(dir.pairs);
  }
  if (!fs::is_regular_file(status))
    bad(source.path.string() + " is neither a directory of pairs nor an ICT model file");

  const IctModel<double> model = read_ict_model<double>(source.path);
  IctSettings settings;
  settings.identity_scale = source.identity_scale;
  settings.recipe_jitter = source.recipe_jitter;
  return generate_ict_pairs<Scalar>(model, source.identities, source.seed, settings);
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
