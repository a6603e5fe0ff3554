/// @file
/// A small CSV writer for result tables: `# key: value` comment lines, a header row, rows of text
/// and numbers.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// One CSV field: text as given, or a number in the shortest form that reads back exactly
/// (std::to_chars: locale-free, 0.1 stays "0.1", a double keeps all 17 significant digits it
/// needs; NaN and infinities as "nan", "inf", "-inf"), or a bool as "true"/"false".
class CsvField {
 public:
  // Implicit on purpose: `table.add_row({"london/001", 3, 0.25})` reads like the row it writes.
  CsvField(std::string text) : text_(std::move(text)) {}
  CsvField(const char* text) : text_(text) {}
  CsvField(std::string_view text) : text_(text) {}
  CsvField(bool value) : text_(value ? "true" : "false") {}
  // char is left out: a char is text or a small number, and the writer cannot tell which.
  template <typename T, std::enable_if_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool> &&
                                             !std::is_same_v<T, char>,
                                         int> = 0>
  CsvField(T number) {
    detail::append_number(text_, number);
  }
  const std::string& text() const noexcept { return text_; }

 private:
  std::string text_;
};

/// A table built in memory and written in one go:
///
///     # key: value          (comment lines, in the order added)
///     column,column,...     (the header row)
///     field,field,...       (one line per row)
///
/// Fields that contain a comma, a quote, a line break or leading/trailing spaces are quoted
/// (RFC 4180: "a ""b""", quotes doubled), and so is a first field starting with '#' (it would
/// read as a comment) and the only field of a one-column row when it is empty (it would read as
/// a blank line). Lines end with '\n'. Offline code: allocates; the checks throw.
class CsvTable {
 public:
  /// Throws netsketch::invalid_argument for an empty column list.
  explicit CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
    if (columns_.empty())
      detail::raise_invalid_argument("columns: expected at least one column, got none",
                                     Status::size_mismatch);
  }

  /// Adds a `# key: value` line above the header. Throws netsketch::invalid_argument for an empty
  /// key, a key containing ':', or a line break in either (the line must stay one line).
  void add_comment(const std::string& key, const std::string& value) {
    const auto bad = [&](const std::string& what) {
      detail::raise_invalid_argument("comment " + detail::shown(key) + ": " + what,
                                     Status::invalid_parameter);
    };
    if (key.empty()) bad("expected a non-empty key");
    if (key.find(':') != std::string::npos) bad("the key must not contain ':'");
    if (key.find_first_of("\r\n") != std::string::npos ||
        value.find_first_of("\r\n") != std::string::npos)
      bad("the key and value must be one line (no line break)");
    comments_.emplace_back(key, value);
  }

  /// Adds a row. Throws netsketch::invalid_argument when it has another number of fields than
  /// the header.
  void add_row(std::vector<CsvField> fields) {
    if (fields.size() != columns_.size())
      detail::raise_invalid_argument(
          "row " + std::to_string(rows_.size()) + ": expected " +
              std::to_string(columns_.size()) + " fields (the header's), got " +
              std::to_string(fields.size()),
          Status::size_mismatch);
    rows_.push_back(std::move(fields));
  }

  std::size_t columns() const noexcept { return columns_.size(); }
  std::size_t rows() const noexcept { return rows_.size(); }

  /// The whole table as text.
  std::string str() const {
    std::string out;
    for (const auto& [key, value] : comments_) out += "# " + key + ": " + value + "\n";
    append_line(out, columns_, [](const std::string& s) -> const std::string& { return s; });
    for (const auto& row : rows_)
      append_line(out, row, [](const CsvField& f) -> const std::string& { return f.text(); });
    return out;
  }

  /// Writes str() to `out`. Throws std::runtime_error when the stream fails.
  void write(std::ostream& out) const {
    out << str();
    if (!out) detail::raise_io_error("CsvTable::write: the stream failed while writing");
  }

  /// Writes the table to `file` (replacing it). Throws std::runtime_error naming the file when it
  /// cannot be opened or written.
  void save(const std::filesystem::path& file) const {
    std::ofstream out(file, std::ios::binary);  // '\n' line ends on every platform
    if (!out) detail::raise_io_error(file.string() + ": cannot open the file for writing");
    out << str();
    out.close();
    if (!out) detail::raise_io_error(file.string() + ": writing failed");
  }

 private:
  template <typename Items, typename Text>
  static void append_line(std::string& out, const Items& items, Text text) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (i > 0) out += ',';
      const std::string& s = text(items[i]);
      const bool edge_space =
          !s.empty() && (detail::is_space(s.front()) || detail::is_space(s.back()));
      const bool quote = s.find_first_of(",\"\r\n") != std::string::npos || edge_space ||
                         (i == 0 && !s.empty() && s.front() == '#') ||
                         (items.size() == 1 && s.empty());
      if (!quote) {
        out += s;
        continue;
      }
      out += '"';
      for (char c : s) {
        if (c == '"') out += '"';
        out += c;
      }
      out += '"';
    }
    out += '\n';
  }

  std::vector<std::string> columns_;
  std::vector<std::pair<std::string, std::string>> comments_;
  std::vector<std::vector<CsvField>> rows_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
