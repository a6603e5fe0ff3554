/// @file
/// Streams for the reader tests that a string cannot give: one whose device fails after some
/// bytes, and one that never ends.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <utility>

namespace netsketch_test {

// Serves `text`, then fails like a disk read error: the next underflow throws, which std::istream
// turns into badbit (a streambuf cannot report an error any other way: returning eof() is the
// end of the file).
class FailingBuf : public std::streambuf {
 public:
  explicit FailingBuf(std::string text) : text_(std::move(text)) {}

 protected:
  int_type underflow() override {
    if (served_) throw std::runtime_error("simulated I/O error");
    served_ = true;
    if (text_.empty()) throw std::runtime_error("simulated I/O error");
    char* data = &text_[0];
    setg(data, data, data + text_.size());
    return traits_type::to_int_type(*gptr());
  }

 private:
  std::string text_;
  bool served_ = false;
};

// `prefix`, then the byte `fill` for ever (like /dev/zero), in 64 KiB chunks; counts what it
// served so that a test can tell how much a reader pulled in. Ends after `limit` bytes, so that a
// reader that reads a whole line does not run out of memory (it fails the test instead).
class EndlessBuf : public std::streambuf {
 public:
  EndlessBuf(std::string prefix, char fill, std::size_t limit)
      : prefix_(std::move(prefix)), chunk_(65536, fill), limit_(limit) {}
  std::size_t served() const noexcept { return served_; }

 protected:
  int_type underflow() override {
    if (served_ >= limit_) return traits_type::eof();
    std::string& source = first_ ? prefix_ : chunk_;
    first_ = false;
    if (source.empty()) return underflow();
    char* data = &source[0];
    setg(data, data, data + source.size());
    served_ += source.size();
    return traits_type::to_int_type(*gptr());
  }

 private:
  std::string prefix_, chunk_;
  std::size_t limit_;
  std::size_t served_ = 0;
  bool first_ = true;
};

}  // namespace netsketch_test
