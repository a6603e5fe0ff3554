// Tests for detail/utf8.hpp, the one UTF-8 validator of the SVG reader and writers: every code
// point decodes back from its encoding, and the standard malformations (overlong encodings,
// surrogates, truncated sequences, code points above U+10FFFF, stray continuation bytes, bytes
// that never occur) are each found at the right offset and named; the XML escaper's output is
// valid XML text whatever bytes it is given.
#include <doctest/doctest.h>

#include <cstdint>
#include <netsketch/detail/utf8.hpp>
#include <netsketch/detail/xml.hpp>
#include <random>
#include <string>
#include <string_view>

namespace {

using netsketch::detail::decode_utf8;
using netsketch::detail::find_text_problem;
using netsketch::detail::TextIssue;

// An encoder written independently of the decoder (the textbook bit layout).
std::string encode(std::uint32_t c) {
  std::string s;
  const auto put = [&](std::uint32_t b) { s += static_cast<char>(static_cast<unsigned char>(b)); };
  if (c < 0x80) {
    put(c);
  } else if (c < 0x800) {
    put(0xC0 | (c >> 6));
    put(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    put(0xE0 | (c >> 12));
    put(0x80 | ((c >> 6) & 0x3F));
    put(0x80 | (c & 0x3F));
  } else {
    put(0xF0 | (c >> 18));
    put(0x80 | ((c >> 12) & 0x3F));
    put(0x80 | ((c >> 6) & 0x3F));
    put(0x80 | (c & 0x3F));
  }
  return s;
}

TextIssue issue_of(std::string_view s) { return decode_utf8(s, 0).issue; }

}  // namespace

TEST_CASE("io/utf8: every code point decodes back from its encoding, surrogates excepted") {
  for (std::uint32_t c = 0; c <= 0x10FFFF; ++c) {
    const std::string s = encode(c);
    const auto q = decode_utf8(s, 0);
    const bool surrogate = c >= 0xD800 && c <= 0xDFFF;
    if (surrogate ? q.issue != TextIssue::surrogate
                  : (q.issue != TextIssue::none || q.code != c || q.length != s.size())) {
      CAPTURE(c);
      FAIL_CHECK("decoded differently");
    }
  }
}

TEST_CASE("io/utf8: the standard malformations, each named") {
  // Boundaries that are valid.
  CHECK(decode_utf8("\xC2\x80", 0).code == 0x80);
  CHECK(decode_utf8("\xDF\xBF", 0).code == 0x7FF);
  CHECK(decode_utf8("\xE0\xA0\x80", 0).code == 0x800);
  CHECK(decode_utf8("\xED\x9F\xBF", 0).code == 0xD7FF);
  CHECK(decode_utf8("\xEE\x80\x80", 0).code == 0xE000);
  CHECK(decode_utf8("\xF0\x90\x80\x80", 0).code == 0x10000);
  CHECK(decode_utf8("\xF4\x8F\xBF\xBF", 0).code == 0x10FFFF);
  // Overlong: a shorter encoding exists (0xC0 0xAF is the classic '/' of path traversal).
  for (const char* s : {"\xC0\x80", "\xC0\xAF", "\xC1\xBF", "\xE0\x80\x80", "\xE0\x9F\xBF",
                        "\xF0\x80\x80\x80", "\xF0\x8F\xBF\xBF"}) {
    CAPTURE(s);
    CHECK(issue_of(s) == TextIssue::overlong);
  }
  // Surrogates, which UTF-8 may not encode (CESU-8 does).
  CHECK(issue_of("\xED\xA0\x80") == TextIssue::surrogate);
  CHECK(issue_of("\xED\xBF\xBF") == TextIssue::surrogate);
  // Above U+10FFFF.
  CHECK(issue_of("\xF4\x90\x80\x80") == TextIssue::above_max);
  CHECK(issue_of("\xF5\x80\x80\x80") == TextIssue::above_max);
  CHECK(issue_of("\xF7\xBF\xBF\xBF") == TextIssue::above_max);
  // Bytes that never occur, and continuation bytes without a lead byte.
  for (const char* s : {"\xF8", "\xFB\x80\x80\x80\x80", "\xFE", "\xFF"}) {
    CAPTURE(s);
    CHECK(issue_of(s) == TextIssue::invalid_byte);
  }
  CHECK(issue_of("\x80") == TextIssue::stray_continuation);
  CHECK(issue_of("\xBF") == TextIssue::stray_continuation);
  // Truncated: at the end, or cut by a byte that is not a continuation; the bad length is what
  // a replacement character stands for.
  CHECK(issue_of("\xC3") == TextIssue::truncated);
  CHECK(issue_of("\xE2\x82") == TextIssue::truncated);
  CHECK(issue_of("\xF0\x9F\x98") == TextIssue::truncated);
  const auto cut = decode_utf8("\xE2\x28\xA1", 0);
  CHECK(cut.issue == TextIssue::truncated);
  CHECK(cut.length == 1);
  CHECK(decode_utf8("\xF0\x9F\x98", 0).length == 3);
  CHECK(decode_utf8("\xED\xA0\x80", 0).length == 3);
}

TEST_CASE("io/utf8: find_text_problem gives the offset; XML mode also refuses non-characters") {
  const auto problem = [](std::string_view s, bool xml) { return find_text_problem(s, xml); };
  CHECK(!problem("plain ASCII, caf\xC3\xA9, \xE2\x82\xAC, \xF0\x9D\x84\x9E", true));
  CHECK(!problem("", true));
  const auto bad = problem("abc\xC3\xA9z\xFF" "def", false);
  CHECK(bad.offset == 6);
  CHECK(bad.issue == TextIssue::invalid_byte);
  // Tab, line feed and carriage return are XML; the other C0 controls, U+FFFE, U+FFFF are not.
  CHECK(!problem("a\tb\nc\rd", true));
  CHECK(!problem("a\x01" "b", false));
  const auto control = problem("a\x01" "b", true);
  CHECK(control.offset == 1);
  CHECK(control.issue == TextIssue::not_xml_char);
  CHECK(control.code == 1);
  CHECK(problem(std::string_view("a\0b", 3), true).issue == TextIssue::not_xml_char);
  CHECK(problem("x\xEF\xBF\xBE", true).issue == TextIssue::not_xml_char);  // U+FFFE
  CHECK(problem("x\xEF\xBF\xBF", true).offset == 1);                       // U+FFFF
  CHECK(!problem("x\xEF\xBF\xBD", true));                                   // U+FFFD is text
  CHECK(!problem("\x7F", true));  // DEL is an XML character (discouraged, not forbidden)
  // The words of the messages.
  const std::string s = "ab\xFF";
  CHECK(netsketch::detail::describe_text_problem(s, find_text_problem(s, true)) ==
        "invalid UTF-8: byte 0xFF never occurs in UTF-8");
  const std::string t = "\x1B[0m";
  CHECK(netsketch::detail::describe_text_problem(t, find_text_problem(t, true)) ==
        "U+001B is not allowed in XML (a control character or a non-character)");
}

TEST_CASE("io/utf8: append_xml_escaped gives XML text whatever the bytes, and keeps valid text") {
  std::string out;
  netsketch::detail::append_xml_escaped(out, "a<b>&\"c\"\t\n\r caf\xC3\xA9");
  CHECK(out == "a&lt;b&gt;&amp;&quot;c&quot;&#9;&#10;&#13; caf\xC3\xA9");
  out.clear();
  netsketch::detail::append_xml_escaped(out, "x\xFF" "y\x01z\xE2\x82");
  CHECK(out == "x\xEF\xBF\xBDy\xEF\xBF\xBDz\xEF\xBF\xBD");
  // Random bytes: always valid XML text, never a raw markup character.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 40);
  for (int k = 0; k < 2000; ++k) {
    std::string in(static_cast<std::size_t>(length(rng)), '\0');
    for (char& c : in) c = static_cast<char>(byte(rng));
    out.clear();
    netsketch::detail::append_xml_escaped(out, in);
    if (find_text_problem(out, true) || out.find_first_of("<>\"") != std::string::npos) {
      CAPTURE(k);
      FAIL_CHECK("not XML text");
    }
    // Valid input without markup characters is copied as it is.
    if (!find_text_problem(in, true) && in.find_first_of("<>&\"\t\n\r") == std::string::npos)
      CHECK(out == in);
  }
}
