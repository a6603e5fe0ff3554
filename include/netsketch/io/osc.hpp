/// @file
/// OscWriter: Open Sound Control 1.0 messages and bundles (opensoundcontrol.org, "OSC 1.0
/// Specification"), written into the caller's buffer, one UDP datagram each. What the VMC
/// protocol's receivers read (io/vmc.hpp).
///
/// The encoding, as the specification gives it: every item a multiple of 4 bytes; an OSC-string
/// is its bytes, a NUL, then NULs to the next multiple of 4; int32 and float32 are big-endian; a
/// message is its address (an OSC-string starting with '/'), its type tags (an OSC-string: ','
/// then one letter per argument: i, f, s), then the arguments; a bundle is the OSC-string
/// "#bundle", a 64-bit big-endian time tag (1: "immediately"), then elements, each an int32 size
/// followed by a message or a bundle of that many bytes.
///
/// Never allocates, never throws: a message that does not fit, an address without its leading
/// '/', or a string holding a NUL leaves the writer failed (status() says why) and what it
/// wrote before unchanged, so a sender can check once per datagram.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/status.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace netsketch {
inline namespace NETSKETCH_ABI {

class OscWriter {
 public:
  /// Writes into `buffer` (`capacity` bytes, the caller's; a UDP datagram holds at most 65507).
  OscWriter(unsigned char* buffer, std::size_t capacity) noexcept : data_(buffer), capacity_(capacity) {}

  /// Starts a bundle: its elements are the messages written until end_bundle(). Bundles nest up
  /// to 8 deep. `time_tag` 1 means "immediately" (the specification's special value).
  void begin_bundle(std::uint64_t time_tag = 1) noexcept {
    if (failed()) return;
    if (depth_ == max_depth) return fail(Status::invalid_parameter);
    const std::size_t start = size_;
    if (depth_ > 0 && !reserve_size_()) return;
    if (!string_("#bundle") || !u64_(time_tag)) return rewind_(start);
    open_[depth_++] = start;
  }

  /// Closes the innermost bundle (its size written into the element that holds it).
  void end_bundle() noexcept {
    if (failed()) return;
    if (depth_ == 0) return fail(Status::invalid_parameter);
    --depth_;
    if (depth_ > 0) patch_size_(open_[depth_]);
  }

  /// A message: `address` (must start with '/'), then each argument: std::int32_t (tag i), float
  /// (tag f), or a string (std::string_view or const char*, tag s). No argument: tags ",".
  template <typename... Args>
  void message(std::string_view address, const Args&... args) noexcept {
    if (failed()) return;
    if (address.empty() || address[0] != '/') return fail(Status::invalid_parameter);
    const std::size_t start = size_;
    if (depth_ > 0 && !reserve_size_()) return;
    char tags[1 + sizeof...(Args) + 1] = {',', tag_of(args)..., '\0'};
    if (!string_(address) || !string_(std::string_view(tags, sizeof...(Args) + 1)) || !(argument_(args) && ...))
      return rewind_(start);
    if (depth_ > 0) patch_size_(start);
  }

  /// The bytes written (what to send). Meaningful when status() is ok and no bundle is open.
  const unsigned char* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  /// ok; overflow (the buffer is full); invalid_parameter (an address without '/', a string with
  /// a NUL, end_bundle() without begin_bundle(), nesting beyond 8).
  Status status() const noexcept { return status_; }
  bool complete() const noexcept { return status_ == Status::ok && depth_ == 0; }
  /// The bytes left in the buffer, and the bundles open (an element in one takes 4 more bytes).
  std::size_t remaining() const noexcept { return capacity_ - size_; }
  std::size_t open_bundles() const noexcept { return depth_; }
  /// Empties the buffer for the next datagram.
  void clear() noexcept { size_ = 0, depth_ = 0, status_ = Status::ok; }

 private:
  static constexpr std::size_t max_depth = 8;

  static constexpr char tag_of(std::int32_t) noexcept { return 'i'; }
  static constexpr char tag_of(float) noexcept { return 'f'; }
  static constexpr char tag_of(std::string_view) noexcept { return 's'; }
  static constexpr char tag_of(const char*) noexcept { return 's'; }

  bool failed() const noexcept { return status_ != Status::ok; }
  void fail(Status s) noexcept { status_ = s; }
  void rewind_(std::size_t start) noexcept { size_ = start; }

  bool room_(std::size_t n) noexcept {
    if (capacity_ - size_ >= n) return true;
    fail(Status::overflow);
    return false;
  }
  bool u32_(std::uint32_t v) noexcept {
    if (!room_(4)) return false;
    for (int i = 0; i < 4; ++i) data_[size_++] = static_cast<unsigned char>(v >> (24 - 8 * i));
    return true;
  }
  bool u64_(std::uint64_t v) noexcept { return u32_(std::uint32_t(v >> 32)) && u32_(std::uint32_t(v & 0xffffffffu)); }
  bool string_(std::string_view s) noexcept {
    if (s.find('\0') != std::string_view::npos) {
      fail(Status::invalid_parameter);
      return false;
    }
    const std::size_t padded = (s.size() / 4 + 1) * 4;  // at least one NUL
    if (!room_(padded)) return false;
    if (!s.empty()) std::memcpy(data_ + size_, s.data(), s.size());  // an empty view's data() may be null
    std::memset(data_ + size_ + s.size(), 0, padded - s.size());
    size_ += padded;
    return true;
  }
  bool argument_(std::int32_t v) noexcept { return u32_(static_cast<std::uint32_t>(v)); }
  bool argument_(float v) noexcept {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return u32_(bits);
  }
  bool argument_(std::string_view s) noexcept { return string_(s); }
  bool argument_(const char* s) noexcept { return string_(std::string_view(s)); }

  // An element of a bundle: its int32 size first, patched once the element is written.
  bool reserve_size_() noexcept { return u32_(0); }
  void patch_size_(std::size_t element_start) noexcept {
    const std::uint32_t n = static_cast<std::uint32_t>(size_ - element_start - 4);
    for (int i = 0; i < 4; ++i) data_[element_start + std::size_t(i)] = static_cast<unsigned char>(n >> (24 - 8 * i));
  }

  unsigned char* data_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  std::size_t open_[max_depth] = {};
  std::size_t depth_ = 0;
  Status status_ = Status::ok;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
