/// @file
/// AtomicFile: a tool's output file that never looks complete when it is not (written under a
/// temporary name, renamed when complete). netsketch-animate's and netsketch-live's outputs.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace tools {

namespace fs = std::filesystem;

/// A file written as NAME.partial and renamed to NAME by commit(), so NAME never holds an
/// incomplete file; without commit() (an error, an interruption) the destructor removes the
/// partial file. Every write and the close are checked: a failure (a full disk, a file size
/// limit) throws naming NAME and the system's reason.
class AtomicFile {
 public:
  explicit AtomicFile(fs::path file) : file_(std::move(file)), partial_(partial_name(file_)) {
    out_ = std::fopen(partial_.c_str(), "wb");
    if (!out_) fail("cannot open " + partial_.string() + " for writing");
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (out_) std::fclose(out_);
    if (!committed_) {
      std::error_code ignored;  // the error being handled already says what went wrong
      fs::remove(partial_, ignored);
    }
  }

  void write(std::string_view text) {
    errno = 0;
    if (std::fwrite(text.data(), 1, text.size(), out_) != text.size()) fail("writing failed");
  }

  /// Closes the file (the close flushes, so it can fail too) and gives it its name.
  void commit() {
    std::FILE* out = std::exchange(out_, nullptr);
    errno = 0;
    if (std::fclose(out) != 0) fail("writing failed");
    std::error_code ec;
    fs::rename(partial_, file_, ec);
    if (ec) fail("cannot rename " + partial_.string() + " to it: " + ec.message(), false);
    committed_ = true;
  }

  static fs::path partial_name(const fs::path& file) { return fs::path(file.string() + ".partial"); }

 private:
  [[noreturn]] void fail(const std::string& what, bool with_errno = true) const {
    const std::string reason = with_errno && errno != 0 ? std::string(" (") + std::strerror(errno) + ")" : "";
    throw std::runtime_error(file_.string() + ": " + what + reason);
  }

  fs::path file_, partial_;
  std::FILE* out_ = nullptr;
  bool committed_ = false;
};

/// `text` into `file`, complete or not at all.
inline void write_file(const fs::path& file, std::string_view text) {
  AtomicFile out(file);
  out.write(text);
  out.commit();
}

}  // namespace tools
