/// @file
/// netsketch-live --record DIR: every frame the tool put out, as it went.
///   landmarks.csv   the animated target's feature points (netsketch-animate's format)
///   parameters.csv  frame, then the Live2D and ARKit parameters by name
///   sketch.csv      frame, then x, y of every sketch point (what the page drew)
///   packets.csv     frame, tracker time, receive time, state, animation and packet-to-frame us
/// Each is FILE.partial until the run ends; then page.json (the page's last report), summary.txt
/// and DONE are written, so a run that died never looks complete.
#pragma once

#include "common/atomic_file.hpp"
#include "frame_slot.hpp"

#include <netsketch/io/csv.hpp>
#include <netsketch/pipeline/face_parameters.hpp>

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace live {

namespace fs = std::filesystem;

class Records {
 public:
  /// The names the tool writes in DIR (a previous run's are removed first, with their .partial).
  static const std::vector<std::string>& file_names() {
    // DONE first: removed before anything else, so a removal that fails never leaves an old
    // DONE beside missing files.
    static const std::vector<std::string> names{"DONE", "landmarks.csv", "parameters.csv", "sketch.csv",
                                                "packets.csv", "page.json", "summary.txt"};
    return names;
  }

  Records(const fs::path& dir, std::size_t sketch_points)
      : dir_(prepared(dir)), landmarks_(dir_ / "landmarks.csv"), parameters_(dir_ / "parameters.csv"),
        sketch_(dir_ / "sketch.csv"), packets_(dir_ / "packets.csv") {
    landmarks_.write(header("netsketch-live", "the animated target's feature points, target pixels, one row per frame out",
                            "x", "y", 68));
    std::vector<std::string> names{"frame"};
    for (std::string_view n : netsketch::face_parameter_names) names.emplace_back(n);
    netsketch::CsvTable p(names);
    p.add_comment("netsketch-live", "the animated target's Live2D and ARKit parameters, one row per frame out");
    parameters_.write(p.str());
    sketch_.write(header("netsketch-live", "the animated sketch's points, target pixels, one row per frame out", "x",
                         "y", sketch_points));
    netsketch::CsvTable k({"frame", "tracker_time", "received_s", "state", "animate_us", "packet_to_frame_us"});
    k.add_comment("netsketch-live",
                  "per frame out: the packet's tracker time (s), when it came (s since start), the state, "
                  "the rig's step and packet in to frame out (us)");
    packets_.write(k.str());
  }

  /// One frame out, with its tracker time and receive time (NaN for a lost frame's tick).
  void frame(const LiveFrame& f, const float* landmarks, double tracker_time, double received_s) {
    row_.clear();
    row_ += std::to_string(f.number);
    for (int i = 0; i < 136; ++i) add(landmarks[i]);
    row_ += '\n';
    landmarks_.write(row_);
    row_.clear();
    row_ += std::to_string(f.number);
    for (float v : f.parameters) add(v);
    row_ += '\n';
    parameters_.write(row_);
    row_.clear();
    row_ += std::to_string(f.number);
    for (float v : f.sketch) add(v);
    row_ += '\n';
    sketch_.write(row_);
    row_.clear();
    row_ += std::to_string(f.number);
    add(tracker_time);
    add(received_s);
    row_ += ',';
    row_ += f.state;
    add(f.animate_us);
    add(f.in_out_us);
    row_ += '\n';
    packets_.write(row_);
  }

  /// The run's end: the CSVs complete, then the page's report, the summary and DONE.
  void finish(const std::string& page_report, const std::string& summary) {
    for (tools::AtomicFile* f : {&landmarks_, &parameters_, &sketch_, &packets_}) f->commit();
    tools::write_file(dir_ / "page.json", page_report.empty() ? "{}\n" : page_report + "\n");
    tools::write_file(dir_ / "summary.txt", summary);
    tools::write_file(dir_ / "DONE", "netsketch-live: every file in this directory is complete\n");
  }

 private:
  static fs::path prepared(const fs::path& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw std::runtime_error("--record " + dir.string() + ": cannot create the directory" +
                               (ec ? ": " + ec.message() : ""));
    for (const std::string& name : file_names())
      for (const fs::path& f : {dir / name, tools::AtomicFile::partial_name(dir / name)})
        if (fs::remove(f, ec); ec)
          throw std::runtime_error(f.string() + ": cannot remove the previous run's file: " + ec.message());
    return dir;
  }
  static std::string header(const char* tool, const char* what, const char* x, const char* y, std::size_t points) {
    std::vector<std::string> columns{"frame"};
    for (std::size_t j = 0; j < points; ++j) {
      columns.push_back(x + std::to_string(j));
      columns.push_back(y + std::to_string(j));
    }
    netsketch::CsvTable csv(columns);
    csv.add_comment(tool, what);
    return csv.str();
  }
  template <typename T>
  void add(T v) {  // float or double: the shortest text that reads back as that type
    row_ += ',';
    netsketch::detail::append_number(row_, v);
  }

  fs::path dir_;
  tools::AtomicFile landmarks_, parameters_, sketch_, packets_;
  std::string row_;
};

}  // namespace live
