// Tests for io/osc.hpp against the OSC 1.0 specification's own examples (its
// "Examples Supporting the OpenSoundControl 1.0 Spec", byte for byte), bundles laid out by hand
// from the specification's grammar, and every refusal leaving the bytes written before intact.
#include "io/osc_bytes.hpp"

#include <doctest/doctest.h>

#include <netsketch/io/osc.hpp>

#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

TEST_CASE("osc: the specification's OSC-string and message examples, byte for byte") {
  unsigned char buffer[128];
  netsketch::OscWriter w(buffer, sizeof buffer);
  w.message("/oscillator/4/frequency", 440.0f);
  const std::vector<unsigned char> frequency{
      0x2f, 0x6f, 0x73, 0x63, 0x69, 0x6c, 0x6c, 0x61, 0x74, 0x6f, 0x72, 0x2f, 0x34, 0x2f, 0x66, 0x72,
      0x65, 0x71, 0x75, 0x65, 0x6e, 0x63, 0x79, 0x00, 0x2c, 0x66, 0x00, 0x00, 0x43, 0xdc, 0x00, 0x00};
  CHECK(w.complete());
  CHECK(netsketch_test::osc_bytes(w) == frequency);

  w.clear();
  w.message("/foo", std::int32_t(1000), std::int32_t(-1), "hello", 1.234f, 5.678f);
  const std::vector<unsigned char> foo{
      0x2f, 0x66, 0x6f, 0x6f, 0x00, 0x00, 0x00, 0x00, 0x2c, 0x69, 0x69, 0x73, 0x66, 0x66, 0x00, 0x00,
      0x00, 0x00, 0x03, 0xe8, 0xff, 0xff, 0xff, 0xff, 0x68, 0x65, 0x6c, 0x6c, 0x6f, 0x00, 0x00, 0x00,
      0x3f, 0x9d, 0xf3, 0xb6, 0x40, 0xb5, 0xb2, 0x2d};
  CHECK(netsketch_test::osc_bytes(w) == foo);

  // "OSC" takes 4 bytes, "data" 8 (a NUL always follows).
  w.clear();
  w.message("/OSC");
  CHECK(w.size() == 8 + 4);  // "/OSC" + NUL + 3 pad, "," + 3 pad
  w.clear();
  w.message("/s", "data");
  CHECK(netsketch_test::osc_bytes(w) == std::vector<unsigned char>{'/', 's', 0, 0, ',', 's', 0, 0, 'd', 'a', 't', 'a', 0, 0, 0, 0});
}

TEST_CASE("osc: bundles: #bundle, the time tag, size-prefixed elements, nesting") {
  unsigned char buffer[256];
  netsketch::OscWriter w(buffer, sizeof buffer);
  w.begin_bundle(0x0102030405060708ull);
  w.message("/a", 1.0f);
  w.begin_bundle();
  w.message("/b");
  w.end_bundle();
  w.end_bundle();
  REQUIRE(w.complete());
  const std::vector<unsigned char> expected{
      '#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 1, 2, 3, 4, 5, 6, 7, 8,  // header, time tag
      0, 0, 0, 12, '/', 'a', 0, 0, ',', 'f', 0, 0, 0x3f, 0x80, 0, 0,  // element 1: 12 bytes
      0, 0, 0, 28,                                                  // element 2: a bundle
      '#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1,  // "immediately"
      0, 0, 0, 8, '/', 'b', 0, 0, ',', 0, 0, 0};
  CHECK(netsketch_test::osc_bytes(w) == expected);
  w.clear();
  w.begin_bundle();
  CHECK_FALSE(w.complete());  // open
}

TEST_CASE("osc: refusals leave what was written before") {
  unsigned char buffer[40];
  netsketch::OscWriter w(buffer, sizeof buffer);
  w.message("/x", 2.0f);  // 12 bytes
  REQUIRE(w.size() == 12);
  w.message("/oscillator/4/frequency", 440.0f);  // 32 more: does not fit in 40
  CHECK(w.status() == netsketch::Status::overflow);
  CHECK(w.size() == 12);
  w.message("/y");  // a failed writer writes nothing more
  CHECK(w.size() == 12);

  netsketch::OscWriter bad(buffer, sizeof buffer);
  bad.message("no_slash", 1.0f);
  CHECK(bad.status() == netsketch::Status::invalid_parameter);
  CHECK(bad.size() == 0);
  netsketch::OscWriter nul(buffer, sizeof buffer);
  nul.message("/s", std::string_view("a\0b", 3));
  CHECK(nul.status() == netsketch::Status::invalid_parameter);
  CHECK(nul.size() == 0);
  netsketch::OscWriter unopened(buffer, sizeof buffer);
  unopened.end_bundle();
  CHECK(unopened.status() == netsketch::Status::invalid_parameter);
  netsketch::OscWriter tiny(buffer, 3);
  tiny.begin_bundle();
  CHECK(tiny.status() == netsketch::Status::overflow);
  CHECK(tiny.size() == 0);
}
