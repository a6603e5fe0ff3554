/// @file
/// The ICT-FaceKit 68-landmark model (`ict_lm68.txt`: identity modes and ARKit expression shapes)
/// and its reader. The example pairs generated from it are io/ict_pairs.hpp's.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Landmarks per ICT model shape (the iBUG 68 layout).
inline constexpr int ict_landmark_count = 68;

/// The ICT-FaceKit landmark model, in model units (y up, the face looking along +z, the subject's
/// right at -x). Every shape is 3 x 68. Identity modes and expression deltas are stored relative
/// to the neutral face, so a face is `neutral + sum w_j identity_modes[j] + sum c_k delta_k`.
template <typename Scalar = double>
struct IctModel {
  using Shape3 = Eigen::Matrix<Scalar, 3, Eigen::Dynamic>;

  /// The `generic_neutral_mesh` row.
  Shape3 neutral;
  /// `identityNNN` rows minus the neutral, in index order (identity000 first). Their weights are
  /// N(0, 1) distributed.
  std::vector<Shape3> identity_modes;
  /// Every other row minus the neutral, by its ARKit name ("jawOpen", "browDown_L", ...).
  std::map<std::string, Shape3> expressions;
  /// The file the model was read from (messages and pair origins name it).
  std::string source;

  bool has_expression(const std::string& name) const { return expressions.count(name) != 0; }
  /// The delta of expression `name`. Throws netsketch::invalid_argument naming the shape and the
  /// model's source when it is absent.
  const Shape3& expression(const std::string& name) const {
    const auto it = expressions.find(name);
    if (it == expressions.end())
      detail::raise_invalid_argument(
          "ict model " + source + ": no expression shape '" + name + "'",
          Status::invalid_parameter);
    return it->second;
  }
};

namespace detail {

inline bool is_ict_name(std::string_view s) noexcept {
  if (s.empty() || (s[0] >= '0' && s[0] <= '9')) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
      return false;
  return true;
}

}  // namespace detail

/// Reads the ICT landmark model from `in`; `name` is the file name used in messages. One row per
/// shape: a name and 204 numbers (x y z of each of the 68 landmarks); blank lines are skipped.
/// Rows are `generic_neutral_mesh` (exactly one), `identityNNN` (at least one; the indices must
/// be 0, 1, ... without gaps, in any order) and expression shapes under any other name. Throws
/// netsketch::parse_error naming the file and line for: a name that is not an identifier
/// (letters, digits, '_'), a row with another number of values ("row 'jawOpen': expected 204
/// values ..., found 203"), a non-numeric or NaN/infinite value, a duplicate name or identity
/// index, a row whose difference from the neutral overflows, a line longer than
/// netsketch::max_line_length, a failed read; and at line 0 (a whole-file problem)
/// for a missing neutral row, no identity rows, or a gap in the identity indices. Values are in
/// model units (~10 across a face), not pixels, so netsketch::max_coordinate does not apply here:
/// generate_ict_pairs applies it to the faces it projects to pixels. Allocates.
template <typename Scalar = double>
IctModel<Scalar> read_ict_model(std::istream& in, const std::string& name) {
  static_assert(std::is_floating_point_v<Scalar>, "read_ict_model: Scalar must be floating point");
  using Shape3 = typename IctModel<Scalar>::Shape3;
  constexpr std::size_t values = 3 * ict_landmark_count;
  constexpr std::string_view neutral_name = "generic_neutral_mesh";
  constexpr std::string_view identity_prefix = "identity";

  detail::LineReader reader(in, name);
  std::string line;
  std::vector<std::string_view> tok;
  const auto fail = [&](long at, const std::string& what) {
    detail::raise_parse_error(name, at, what);
  };

  struct Row {
    std::string name;
    long line;
    Shape3 shape;
  };
  std::vector<Row> rows;                      // expressions, in file order
  std::map<std::string, long> seen;           // name -> line, for duplicates
  std::map<int, std::size_t> identity_rows;   // identity index -> position in `identities`
  std::vector<Row> identities;
  Shape3 neutral;
  long neutral_line = 0;

  while (reader.next(line)) {
    detail::split_tokens(line, tok);
    if (tok.empty()) continue;
    const std::string row_name(tok[0]);
    if (!detail::is_ict_name(tok[0]))
      fail(reader.line(), "expected a shape name (letters, digits, '_') at the start of the row, "
                          "found " + detail::shown(tok[0]));
    const std::string row = "row " + detail::shown(tok[0]);
    if (tok.size() != values + 1)
      fail(reader.line(), row + ": expected " + std::to_string(values) + " values (" +
                              std::to_string(ict_landmark_count) +
                              " landmarks x, y, z) after the name, found " +
                              std::to_string(tok.size() - 1));
    const auto [it, inserted] = seen.emplace(row_name, reader.line());
    if (!inserted)
      fail(reader.line(), row + ": duplicate name (first on line " + std::to_string(it->second) +
                              ")");

    Shape3 shape(3, ict_landmark_count);
    const char* axis[3] = {"x", "y", "z"};
    for (std::size_t k = 0; k < values; ++k) {
      Scalar v{};
      const std::string what = std::string(axis[k % 3]) + std::to_string(k / 3);
      if (!detail::parse_number(tok[k + 1], v))
        fail(reader.line(),
             row + ": " + what + ": expected a number, found " + detail::shown(tok[k + 1]));
      if (!netsketch::is_finite(v))
        fail(reader.line(), row + ": " + what + " is not finite (" + detail::shown(tok[k + 1]) +
                                ")");
      shape(static_cast<Eigen::Index>(k % 3), static_cast<Eigen::Index>(k / 3)) = v;
    }

    if (tok[0] == neutral_name) {
      neutral = std::move(shape);
      neutral_line = reader.line();
    } else if (tok[0].substr(0, identity_prefix.size()) == identity_prefix) {
      const std::string_view digits = tok[0].substr(identity_prefix.size());
      int index = 0;
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos)
        fail(reader.line(), row + ": expected an identity mode name 'identity<number>'");
      if (!detail::parse_number(digits, index))
        fail(reader.line(), row + ": identity index out of range");
      const auto [at, fresh] = identity_rows.emplace(index, identities.size());
      if (!fresh)
        fail(reader.line(), row + ": identity mode " + std::to_string(index) + " again (first " +
                                detail::shown(identities[at->second].name) + " on line " +
                                std::to_string(identities[at->second].line) + ")");
      identities.push_back(Row{row_name, reader.line(), std::move(shape)});
    } else {
      rows.push_back(Row{row_name, reader.line(), std::move(shape)});
    }
  }

  if (neutral_line == 0)
    fail(0, "no '" + std::string(neutral_name) + "' row (the neutral face) in the model");
  if (identities.empty()) fail(0, "no identity rows ('identity000', ...) in the model");
  // The map is sorted, so the first key that differs from its position is the first gap.
  int expected_index = 0;
  for (const auto& [index, position] : identity_rows) {
    (void)position;
    if (index != expected_index)
      fail(0, "identity modes: index " + std::to_string(expected_index) + " is missing (" +
                  std::to_string(identity_rows.size()) + " identity rows must be numbered 0 to " +
                  std::to_string(identity_rows.size() - 1) + " without gaps)");
    ++expected_index;
  }

  IctModel<Scalar> model;
  model.source = name;
  // A delta that overflows (finite values near the largest double) would poison every face made
  // from it; it is reported at its row.
  const auto delta = [&](Row& r) -> Shape3 {
    Shape3 d = r.shape - neutral;
    for (Eigen::Index j = 0; j < d.cols(); ++j)
      for (Eigen::Index i = 0; i < 3; ++i)
        if (!netsketch::is_finite(d(i, j)))
          fail(r.line, "row " + detail::shown(r.name) + ": its difference from " +
                           std::string(neutral_name) + " (line " + std::to_string(neutral_line) +
                           ") is not finite: the values are too large");
    return d;
  };
  for (const auto& [index, position] : identity_rows) {
    (void)index;
    model.identity_modes.push_back(delta(identities[position]));
  }
  for (Row& r : rows) model.expressions.emplace(r.name, delta(r));
  model.neutral = std::move(neutral);
  return model;
}

/// Reads the ICT landmark model file (see the istream form; messages name `file`). A directory
/// or a file that cannot be opened is a parse_error at line 0. Allocates; throws
/// netsketch::parse_error.
template <typename Scalar = double>
IctModel<Scalar> read_ict_model(const std::filesystem::path& file) {
  std::ifstream in = detail::open_for_reading(file);
  return read_ict_model<Scalar>(in, file.string());
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
