/// @file
/// The one UTF-8 validator: decoding a sequence, finding the first byte that is not UTF-8 or not
/// an XML character, and saying why in words. The SVG reader refuses such text and the SVG
/// writers replace it (xml.hpp's append_xml_escaped), so both sides agree on what is text.
/// Not API.
#pragma once

#include <netsketch/config.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

/// Why a byte sequence is not acceptable text.
enum class TextIssue {
  none,
  stray_continuation,  ///< a continuation byte (0x80-0xBF) without a lead byte
  invalid_byte,        ///< 0xF8-0xFF: never in UTF-8
  truncated,           ///< a lead byte not followed by enough continuation bytes
  overlong,            ///< a longer encoding than needed (0xC0 0x80 for U+0000...)
  surrogate,           ///< U+D800-U+DFFF, which UTF-8 may not encode
  above_max,           ///< above U+10FFFF
  not_xml_char,        ///< valid UTF-8 of a character XML 1.0 forbids (U+0001, U+FFFE...)
};

/// One decoded sequence: the code point (when `issue` is none), and how many bytes it spans,
/// also when it is invalid (the bytes a replacement character stands for; at least 1).
struct Utf8Sequence {
  char32_t code = 0;
  std::size_t length = 1;
  TextIssue issue = TextIssue::none;
};

/// Decodes the sequence starting at s[i] (i < s.size()). Never allocates, never throws.
inline Utf8Sequence decode_utf8(std::string_view s, std::size_t i) noexcept {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(s[k]); };
  const std::uint8_t lead = byte(i);
  if (lead < 0x80) return {lead, 1, TextIssue::none};
  if (lead < 0xC0) return {0, 1, TextIssue::stray_continuation};
  if (lead >= 0xF8) return {0, 1, TextIssue::invalid_byte};
  // 0xC0-0xDF: 1 continuation byte; 0xE0-0xEF: 2; 0xF0-0xF7: 3.
  const std::size_t extra = lead < 0xE0 ? 1 : lead < 0xF0 ? 2 : 3;
  const char32_t smallest = extra == 1 ? 0x80 : extra == 2 ? 0x800 : 0x10000;
  char32_t code = lead & (0x3F >> extra);
  for (std::size_t k = 1; k <= extra; ++k) {
    if (i + k >= s.size() || (byte(i + k) & 0xC0) != 0x80) return {0, k, TextIssue::truncated};
    code = (code << 6) | (byte(i + k) & 0x3F);
  }
  const std::size_t length = extra + 1;
  if (code < smallest) return {0, length, TextIssue::overlong};
  if (code >= 0xD800 && code <= 0xDFFF) return {0, length, TextIssue::surrogate};
  if (code > 0x10FFFF) return {0, length, TextIssue::above_max};
  return {code, length, TextIssue::none};
}

/// XML 1.0's Char production: tab, line feed, carriage return, U+0020-U+D7FF, U+E000-U+FFFD,
/// U+10000-U+10FFFF. Everything else (the other C0 controls, U+FFFE, U+FFFF) cannot appear in an
/// XML document at all, not even as a character reference.
inline bool is_xml_char(char32_t c) noexcept {
  return c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0xD7FF) ||
         (c >= 0xE000 && c <= 0xFFFD) || (c >= 0x10000 && c <= 0x10FFFF);
}

/// Where a text first goes wrong: `offset` is std::string_view::npos when it does not.
struct TextProblem {
  std::size_t offset = std::string_view::npos;
  TextIssue issue = TextIssue::none;
  char32_t code = 0;  ///< for not_xml_char: the character
  explicit operator bool() const noexcept { return issue != TextIssue::none; }
};

/// The first sequence of `s` that is not UTF-8, or (with `xml`) not an XML character. Linear,
/// never allocates, never throws.
inline TextProblem find_text_problem(std::string_view s, bool xml) noexcept {
  for (std::size_t i = 0; i < s.size();) {
    if (static_cast<std::uint8_t>(s[i]) >= 0x20 && static_cast<std::uint8_t>(s[i]) < 0x80) {
      ++i;  // printable ASCII, nearly every byte of a real file
      continue;
    }
    const Utf8Sequence q = decode_utf8(s, i);
    if (q.issue != TextIssue::none) return {i, q.issue, 0};
    if (xml && !is_xml_char(q.code)) return {i, TextIssue::not_xml_char, q.code};
    i += q.length;
  }
  return {};
}

inline std::string hex_code_(std::uint32_t v, int digits, const char* prefix) {
  static const char* const hex = "0123456789ABCDEF";
  std::string text = prefix;
  for (int d = digits - 1; d >= 0; --d) text += hex[(v >> (4 * d)) & 0xF];
  return text;
}

/// The problem at p.offset of `s` in words, with the offending byte or character:
/// "invalid UTF-8: byte 0xFF never occurs in UTF-8", "U+0001 is not allowed in XML".
inline std::string describe_text_problem(std::string_view s, const TextProblem& p) {
  const std::string at = p.offset < s.size()
                             ? hex_code_(static_cast<std::uint8_t>(s[p.offset]), 2, "byte 0x")
                             : std::string("the end");
  switch (p.issue) {
    case TextIssue::stray_continuation:
      return "invalid UTF-8: " + at + " is a continuation byte without a lead byte";
    case TextIssue::invalid_byte:
      return "invalid UTF-8: " + at + " never occurs in UTF-8";
    case TextIssue::truncated:
      return "invalid UTF-8: the sequence starting with " + at +
             " is truncated (too few continuation bytes)";
    case TextIssue::overlong:
      return "invalid UTF-8: the sequence starting with " + at + " is an overlong encoding";
    case TextIssue::surrogate:
      return "invalid UTF-8: the sequence starting with " + at +
             " encodes a surrogate (U+D800-U+DFFF)";
    case TextIssue::above_max:
      return "invalid UTF-8: the sequence starting with " + at + " encodes a code point above "
             "U+10FFFF";
    case TextIssue::not_xml_char:
      return hex_code_(static_cast<std::uint32_t>(p.code), p.code > 0xFFFF ? 6 : 4, "U+") +
             " is not allowed in XML (a control character or a non-character)";
    case TextIssue::none:
      break;
  }
  return "valid text";
}

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
