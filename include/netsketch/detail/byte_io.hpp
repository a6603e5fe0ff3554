/// @file
/// Little-endian bytes written and read back, whatever the machine's byte order: the binary
/// files' building blocks (io/rig_file.hpp). The reader is bounded and keeps its first failure
/// (what it was reading, at which byte) instead of throwing, so a damaged file is a message.
#pragma once

#include <netsketch/config.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

/// FNV-1a, 64 bits. Each step is a bijection of the state for a given byte, so any change of
/// one byte changes the hash; enough to tell a damaged file from a good one (not a defence
/// against a forger: nothing here is).
inline std::uint64_t fnv1a64(const unsigned char* data, std::size_t size) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// Appends values, least significant byte first.
class ByteWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) { little_endian(v, 4); }
  void u64(std::uint64_t v) { little_endian(v, 8); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  /// IEEE 754 binary64, bit for bit (a NaN's payload and a -0 included).
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  /// A u32 byte count, then the bytes.
  void text(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes_ += s;
  }
  const std::string& bytes() const noexcept { return bytes_; }
  std::string& bytes() noexcept { return bytes_; }

 private:
  void little_endian(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  std::string bytes_;
};

/// Reads what ByteWriter wrote, never past `size`. The first failure is kept, with the name of
/// the value and its offset (from `origin`, the position of data[0] in the file); every read
/// after it fails too and leaves its output as it was.
class ByteReader {
 public:
  ByteReader(const unsigned char* data, std::size_t size, std::size_t origin = 0) noexcept
      : data_(data), size_(size), origin_(origin) {}

  bool u8(std::uint8_t& out, const char* what) {
    if (!take(1, what)) return false;
    out = data_[at_ - 1];
    return true;
  }
  bool u32(std::uint32_t& out, const char* what) {
    std::uint64_t v;
    if (!little_endian(v, 4, what)) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
  }
  bool u64(std::uint64_t& out, const char* what) { return little_endian(out, 8, what); }
  bool i32(std::int32_t& out, const char* what) {
    std::uint32_t v;
    if (!u32(v, what)) return false;
    out = static_cast<std::int32_t>(v);
    return true;
  }
  bool i64(std::int64_t& out, const char* what) {
    std::uint64_t v;
    if (!u64(v, what)) return false;
    out = static_cast<std::int64_t>(v);
    return true;
  }
  bool f64(double& out, const char* what) {
    std::uint64_t bits;
    if (!u64(bits, what)) return false;
    std::memcpy(&out, &bits, sizeof out);
    return true;
  }
  /// A 0 or a 1; any other byte is a failure.
  bool flag(bool& out, const char* what) {
    const std::size_t start = at_;
    std::uint8_t v = 0;
    if (!u8(v, what)) return false;
    if (v > 1) return fail_at(start, std::string(what) + ": expected 0 or 1, got " + std::to_string(v));
    out = v == 1;
    return true;
  }
  /// A u32 count of items, each at least `min_bytes_each` long, at most `max`: a damaged count
  /// fails here, before anything is allocated for it.
  bool count(std::size_t& out, const char* what, std::size_t max, std::size_t min_bytes_each) {
    const std::size_t start = at_;
    std::uint32_t n = 0;
    if (!u32(n, what)) return false;
    if (n > max)
      return fail_at(start, std::string(what) + ": expected at most " + std::to_string(max) + ", got " +
                                std::to_string(n));
    if (min_bytes_each > 0 && n > remaining() / min_bytes_each)
      return fail_at(start, std::string(what) + ": " + std::to_string(n) + " items of at least " +
                                std::to_string(min_bytes_each) + " bytes each, but only " +
                                std::to_string(remaining()) + " bytes are left");
    out = n;
    return true;
  }
  /// A u32 byte count (at most `max_length`), then the bytes.
  bool text(std::string& out, const char* what, std::size_t max_length) {
    std::size_t n = 0;
    if (!count(n, what, max_length, 1)) return false;
    if (!take(n, what)) return false;
    out.assign(reinterpret_cast<const char*>(data_ + at_ - n), n);
    return true;
  }
  /// Marks the reader failed at the value that starts at `start` (an offset into data).
  bool fail_at(std::size_t start, const std::string& message) {
    if (!failed_) {
      failed_ = true;
      error_ = "at byte " + std::to_string(origin_ + start) + ": " + message;
    }
    return false;
  }
  bool fail(const std::string& message) { return fail_at(at_, message); }

  bool ok() const noexcept { return !failed_; }
  const std::string& error() const noexcept { return error_; }
  std::size_t offset() const noexcept { return at_; }
  std::size_t remaining() const noexcept { return size_ - at_; }

 private:
  bool take(std::size_t n, const char* what) {
    if (failed_) return false;
    if (n > remaining())
      return fail(std::string(what) + ": expected " + std::to_string(n) + " bytes, only " +
                  std::to_string(remaining()) + " left (a truncated file?)");
    at_ += n;
    return true;
  }
  bool little_endian(std::uint64_t& out, int n, const char* what) {
    if (!take(static_cast<std::size_t>(n), what)) return false;
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t(data_[at_ - std::size_t(n) + std::size_t(i)]) << (8 * i);
    out = v;
    return true;
  }

  const unsigned char* data_;
  std::size_t size_, origin_, at_ = 0;
  bool failed_ = false;
  std::string error_;
};

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
