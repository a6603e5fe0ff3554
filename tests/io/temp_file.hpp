/// @file
/// Temporary files for the reader tests: written on construction, removed on destruction.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

namespace netsketch_test {

// A tag unique to this run, so that parallel ctest processes do not share temp files.
inline const std::string& run_tag() {
  static const std::string tag = std::to_string(std::random_device{}());
  return tag;
}

// A file under the system temp directory, removed when the test ends.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& content)
      : path_(std::filesystem::temp_directory_path() /
              ("netsketch_test_" + run_tag() + "_" + name)) {
    std::ofstream out(path_, std::ios::binary);
    out << content;
  }
  /// A path only: no file is left there (for tests of writers).
  explicit TempFile(const std::string& name) : TempFile(name, "") {
    std::filesystem::remove(path_);
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace netsketch_test
