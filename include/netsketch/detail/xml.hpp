/// @file
/// A minimal XML tokenizer for the SVG sketch reader: start and end tags with their attributes,
/// text, comments, processing instructions, a DOCTYPE without internal subset. Not API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <netsketch/config.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/detail/utf8.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

/// One attribute of a start tag; `value` has its entities decoded.
struct XmlAttribute {
  std::string name;
  std::string value;
  long line = 0;  ///< the line where the value starts
};

/// What XmlTokenizer::next returns.
struct XmlEvent {
  enum class Kind { start_tag, end_tag, text, end_of_input };
  Kind kind = Kind::end_of_input;
  std::string name;                      ///< start_tag, end_tag: the element's name
  std::vector<XmlAttribute> attributes;  ///< start_tag
  bool self_closing = false;             ///< start_tag ending in "/>"
  std::string_view text;                 ///< text: raw character data (CDATA content included)
  long line = 0;                         ///< where the event starts

  /// The attribute called `key`, or nullptr.
  const XmlAttribute* attribute(std::string_view key) const noexcept {
    for (const auto& a : attributes)
      if (a.name == key) return &a;
    return nullptr;
  }
};

// Strict where a lenient reader would guess: an unterminated comment or value, a duplicate
// attribute, '<' inside a value, an unknown entity, a DOCTYPE with entity declarations (which
// could redefine what the drawing means) are errors naming the line. So is any byte that is not
// UTF-8 or not an XML character (a raw control character, &#1;), wherever it is: names, values,
// text, comments; the error names the line, the element and the byte offset, and nothing is
// repaired behind the caller's back. Namespaces are not resolved: "sodipodi:namedview" is just
// a name.
class XmlTokenizer {
 public:
  /// `input` must outlive the tokenizer (events view it); `file` names it in messages.
  XmlTokenizer(std::string_view input, std::string file) : in_(input), file_(std::move(file)) {
    if (in_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // a UTF-8 byte order mark
  }

  /// The next event into `e` (its vectors are reused). Comments, processing instructions (the
  /// XML declaration) and a DOCTYPE before the first element are skipped. Throws
  /// netsketch::parse_error for malformed markup.
  void next(XmlEvent& e) {
    for (;;) {
      e.attributes.clear();
      e.name.clear();
      e.self_closing = false;
      e.text = {};
      e.line = line_at(pos_);
      if (pos_ >= in_.size()) {
        e.kind = XmlEvent::Kind::end_of_input;
        return;
      }
      if (in_[pos_] != '<') {
        const std::size_t end = in_.find('<', pos_);
        const std::size_t stop = end == std::string_view::npos ? in_.size() : end;
        check_text(pos_, stop, [&] { return "text" + context(); });
        e.kind = XmlEvent::Kind::text;
        e.text = in_.substr(pos_, stop - pos_);
        pos_ = stop;
        return;
      }
      if (starts_with("<!--")) {
        skip_past("-->", 4, "unterminated comment: expected '-->'", "a comment");
        continue;
      }
      if (starts_with("<![CDATA[")) {
        const std::size_t start = pos_ + 9;
        const std::size_t end = in_.find("]]>", start);
        if (end == std::string_view::npos)
          fail(e.line, "unterminated CDATA section: expected ']]>', found end of file");
        check_text(start, end, [&] { return "CDATA" + context(); });
        e.kind = XmlEvent::Kind::text;
        e.text = in_.substr(start, end - start);
        pos_ = end + 3;
        return;
      }
      if (starts_with("<?")) {
        skip_past("?>", 2, "unterminated processing instruction: expected '?>'",
                  "a processing instruction");
        continue;
      }
      if (starts_with("<!DOCTYPE")) {
        if (seen_element_) fail(e.line, "a DOCTYPE is only allowed before the first element");
        for (std::size_t i = pos_ + 9;; ++i) {
          if (i >= in_.size())
            fail(e.line, "unterminated DOCTYPE: expected '>', found end of file");
          if (in_[i] == '[')
            fail(line_at(i),
                 "a DOCTYPE with an internal subset (entity declarations) is not supported");
          if (in_[i] == '>') {
            check_text(pos_, i, [] { return "the DOCTYPE"; });
            pos_ = i + 1;
            break;
          }
        }
        continue;
      }
      if (starts_with("<!"))
        fail(e.line, "unsupported markup " + shown(in_.substr(pos_, 12)) +
                         " (expected an element, a comment or CDATA)");
      if (starts_with("</")) {
        pos_ += 2;
        e.kind = XmlEvent::Kind::end_tag;
        e.name = read_name("after '</'");
        if (!open_.empty() && open_.back() == e.name) open_.pop_back();
        skip_space();
        if (pos_ >= in_.size() || in_[pos_] != '>')
          fail(line_at(pos_), "</" + e.name + ">: expected '>', found " + found_here());
        ++pos_;
        return;
      }
      ++pos_;
      e.kind = XmlEvent::Kind::start_tag;
      e.name = read_name("after '<'");
      seen_element_ = true;
      read_attributes(e);
      if (!e.self_closing) open_.push_back(e.name);
      return;
    }
  }

  /// The 1-based line of a byte offset of the input (forward queries are incremental).
  long line_at(std::size_t pos) noexcept {
    if (pos < counted_pos_) {
      counted_pos_ = 0;
      counted_line_ = 1;
    }
    for (; counted_pos_ < pos && counted_pos_ < in_.size(); ++counted_pos_)
      if (in_[counted_pos_] == '\n') ++counted_line_;
    return counted_line_;
  }

  [[noreturn]] void fail(long line, const std::string& what) const {
    raise_parse_error(file_, line, what);
  }

 private:
  bool starts_with(std::string_view s) const noexcept { return in_.substr(pos_, s.size()) == s; }

  void skip_past(std::string_view end, std::size_t open_length, const char* what,
                 const char* where) {
    const std::size_t at = in_.find(end, pos_ + open_length);
    if (at == std::string_view::npos)
      fail(line_at(pos_), std::string(what) + ", found end of file");
    check_text(pos_, at, [&] { return where + context(); });
    pos_ = at + end.size();
  }

  // Where the tokenizer is, for messages: the innermost element open (by name; the reader
  // checks that the end tags match).
  std::string context() const {
    if (!open_.empty()) return " in <" + open_.back() + ">";
    return seen_element_ ? " after the root element" : " before the root element";
  }

  // Refuses the first sequence of in_[begin, end) that is not UTF-8 or not an XML character;
  // `where` makes the start of the message, only then (the check runs on every byte).
  template <typename Where>
  void check_text(std::size_t begin, std::size_t end, Where&& where) {
    const std::string_view s = in_.substr(begin, end - begin);
    const TextProblem p = find_text_problem(s, true);
    if (p)
      fail(line_at(begin + p.offset), std::string(where()) + ": " + describe_text_problem(s, p) +
                                          " at byte offset " + std::to_string(begin + p.offset) +
                                          " of the file");
  }

  void skip_space() noexcept {
    while (pos_ < in_.size() && is_space(in_[pos_])) ++pos_;
  }

  std::string found_here() {
    if (pos_ >= in_.size()) return "end of file";
    return shown(in_.substr(pos_, 1));
  }

  static bool name_start(char c) noexcept {
    const auto u = static_cast<unsigned char>(c);
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' || u >= 0x80;
  }
  static bool name_char(char c) noexcept {
    return name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.';
  }

  std::string read_name(const char* where) {
    if (pos_ >= in_.size() || !name_start(in_[pos_]))
      fail(line_at(pos_),
           std::string("expected an element name ") + where + ", found " + found_here());
    const std::size_t start = pos_;
    while (pos_ < in_.size() && name_char(in_[pos_])) ++pos_;
    check_text(start, pos_, [&] { return std::string("the element name ") + where; });
    return std::string(in_.substr(start, pos_ - start));
  }

  void read_attributes(XmlEvent& e) {
    const std::string tag = "<" + e.name + ">";
    for (;;) {
      const std::size_t before = pos_;
      skip_space();
      if (pos_ >= in_.size())
        fail(line_at(pos_), tag + ": expected '>' or '/>', found end of file (truncated file?)");
      if (in_[pos_] == '>') {
        ++pos_;
        return;
      }
      if (in_[pos_] == '/') {
        if (pos_ + 1 >= in_.size() || in_[pos_ + 1] != '>')
          fail(line_at(pos_), tag + ": expected '/>', found " + found_here());
        pos_ += 2;
        e.self_closing = true;
        return;
      }
      if (!name_start(in_[pos_]))
        fail(line_at(pos_),
             tag + ": expected an attribute name, '>' or '/>', found " + found_here());
      XmlAttribute a;
      const std::size_t name_start_pos = pos_;
      while (pos_ < in_.size() && name_char(in_[pos_])) ++pos_;
      check_text(name_start_pos, pos_, [&] { return tag + ": an attribute name"; });
      a.name = std::string(in_.substr(name_start_pos, pos_ - name_start_pos));
      if (name_start_pos == before)
        fail(line_at(name_start_pos), tag + ": expected a space before attribute '" + a.name + "'");
      skip_space();
      if (pos_ >= in_.size() || in_[pos_] != '=')
        fail(line_at(pos_),
             tag + ": expected '=' after attribute '" + a.name + "', found " + found_here());
      ++pos_;
      skip_space();
      if (pos_ >= in_.size() || (in_[pos_] != '"' && in_[pos_] != '\''))
        fail(line_at(pos_), tag + ": expected a quoted value (\" or ') for attribute '" + a.name +
                                "', found " + found_here());
      const char quote = in_[pos_++];
      a.line = line_at(pos_);
      const std::size_t close = in_.find(quote, pos_);
      if (close == std::string_view::npos)
        fail(a.line, tag + ": unterminated value of attribute '" + a.name +
                         "' (expected a closing " + std::string(1, quote) + ")");
      check_text(pos_, close, [&] { return tag + ": the value of attribute '" + a.name + "'"; });
      decode(in_.substr(pos_, close - pos_), pos_, tag, a);
      pos_ = close + 1;
      for (const auto& other : e.attributes)
        if (other.name == a.name) fail(a.line, tag + ": duplicate attribute '" + a.name + "'");
      e.attributes.push_back(std::move(a));
    }
  }

  // Decodes the five predefined entities and character references into a.value.
  void decode(std::string_view raw, std::size_t offset, const std::string& tag, XmlAttribute& a) {
    a.value.reserve(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const char c = raw[i];
      if (c == '<')
        fail(line_at(offset + i),
             tag + ": '<' in the value of attribute '" + a.name + "' (write &lt;)");
      if (c != '&') {
        a.value += c;
        continue;
      }
      const std::size_t semi = raw.find(';', i);
      const std::string_view ref =
          semi == std::string_view::npos ? raw.substr(i, 12) : raw.substr(i, semi - i + 1);
      const auto bad = [&]() {
        fail(line_at(offset + i), tag + ": unknown entity " + shown(ref) + " in attribute '" +
                                      a.name +
                                      "' (expected &lt; &gt; &amp; &quot; &apos; or "
                                      "a character reference)");
      };
      if (semi == std::string_view::npos) bad();
      const std::string_view body = raw.substr(i + 1, semi - i - 1);
      if (body == "lt")
        a.value += '<';
      else if (body == "gt")
        a.value += '>';
      else if (body == "amp")
        a.value += '&';
      else if (body == "quot")
        a.value += '"';
      else if (body == "apos")
        a.value += '\'';
      else if (body.size() >= 2 && body[0] == '#') {
        const bool hex = body[1] == 'x';
        const std::string_view digits = body.substr(hex ? 2 : 1);
        std::uint32_t code = 0;
        bool ok = !digits.empty() && digits.size() <= 8;
        for (const char d : digits) {
          std::uint32_t v = 0;
          if (d >= '0' && d <= '9')
            v = std::uint32_t(d - '0');
          else if (hex && d >= 'a' && d <= 'f')
            v = std::uint32_t(d - 'a' + 10);
          else if (hex && d >= 'A' && d <= 'F')
            v = std::uint32_t(d - 'A' + 10);
          else
            ok = false;
          code = code * (hex ? 16u : 10u) + v;
        }
        if (!ok || code == 0 || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) bad();
        if (!is_xml_char(code))
          fail(line_at(offset + i), tag + ": the character reference " + shown(ref) +
                                        " in attribute '" + a.name +
                                        "' is not an XML character (XML forbids it even "
                                        "as a reference)");
        append_utf8(a.value, code);
      } else {
        bad();
      }
      i = semi;
    }
  }

  static void append_utf8(std::string& out, std::uint32_t c) {
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }

  std::string_view in_;
  std::string file_;
  std::size_t pos_ = 0;
  bool seen_element_ = false;
  std::vector<std::string> open_;  // names of the open elements, for messages
  std::size_t counted_pos_ = 0;
  long counted_line_ = 1;
};

/// Appends `s` as the text of a double-quoted XML attribute value (or of an element): the
/// markup characters and tab, line feed, carriage return as references (so that an attribute
/// keeps them), every sequence that is not UTF-8 or not an XML character as U+FFFD, one per
/// sequence. Whatever `s` holds, the output is XML.
inline void append_xml_escaped(std::string& out, std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const char c = s[i];
    const char* reference = c == '<'    ? "&lt;"
                            : c == '>'  ? "&gt;"
                            : c == '&'  ? "&amp;"
                            : c == '"'  ? "&quot;"
                            : c == '\n' ? "&#10;"
                            : c == '\r' ? "&#13;"
                            : c == '\t' ? "&#9;"
                                        : nullptr;
    if (reference) {
      out += reference;
      ++i;
      continue;
    }
    const Utf8Sequence q = decode_utf8(s, i);
    if (q.issue == TextIssue::none && is_xml_char(q.code))
      out.append(s.substr(i, q.length));
    else
      out += "\xEF\xBF\xBD";  // U+FFFD, the replacement character
    i += q.length;
  }
}

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
