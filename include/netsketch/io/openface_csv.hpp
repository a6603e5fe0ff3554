/// @file
/// OpenFace 2's FeatureExtraction CSV (github.com/TadasBaltrusaitis/OpenFace, RecorderCSV.cpp)
/// read as a track: its 68 landmarks per row, the rows the tracker was not sure of left out as
/// lost frames (docs/data.md, "OpenFace CSV").
///
/// The format, as RecorderCSV writes it: a header line of column names separated by ", " (so
/// every name after the first has a leading space), then one row per frame and face, values
/// separated by ", ". The columns this reader needs are `frame` (from 1), `confidence` (0..1),
/// `success` (0 or 1) and `x_0` ... `x_67`, `y_0` ... `y_67` (image pixels); `face_id` is used
/// when present (FaceLandmarkVidMulti writes several faces per frame). Every other column (gaze,
/// pose, 3D landmarks, shape parameters, action units) is skipped, wherever it is, so any
/// selection of FeatureExtraction's outputs reads.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/io/track.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <fstream>
#include <filesystem>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Which rows become frames.
struct OpenFaceCsvSettings {
  /// Rows with a lower `confidence` are lost frames (left out of the track, as a tracker that
  /// found no face). OpenFace marks a failed fit with `success` 0 (also left out); its
  /// confidence falls well below this on faces turned away or occluded.
  double min_confidence = 0.8;
  /// The face to read in a file of several (`face_id`); -1: the first face id of the file.
  int face_id = -1;
};

/// What read_openface_csv left out, and why.
struct OpenFaceCsvCounts {
  long rows = 0;            ///< data rows read
  long frames = 0;          ///< rows kept as track frames
  long failed = 0;          ///< `success` 0
  long low_confidence = 0;  ///< `confidence` below min_confidence (and success 1)
  long other_faces = 0;     ///< rows of another face_id
};

namespace detail {

// ", "-separated fields of a line, each trimmed of spaces and tabs (views into `line`).
inline void split_openface_fields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    std::string_view field = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.remove_suffix(1);
    out.push_back(field);
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

}  // namespace detail

/// Reads a FeatureExtraction CSV from `in` (`name` for messages) into a track of 68 landmarks:
/// frame f of the file (OpenFace counts from 1) is video frame f - 1, as netsketch-track numbers
/// them. Throws netsketch::parse_error naming the file, the line and the column for: a header
/// without `frame`, `confidence`, `success` or any of x_0..x_67, y_0..y_67 (or with one twice);
/// a row with another number of fields than the header; a value that is not a number; a face id
/// that is not a whole number; a frame number below 1 or not after the face's row before (kept
/// or not); a `success` other than 0 or 1; a `confidence` outside 0..1; a coordinate beyond
/// netsketch::max_coordinate (in any row: what the threshold leaves out is checked too).
/// A face_id asked for is refused when the header has no `face_id` column or no row has it.
/// `counts`, when given, says what was left out.
template <typename Scalar = double>
Track<Scalar> read_openface_csv(std::istream& in, const std::string& name, const OpenFaceCsvSettings& settings = {},
                                OpenFaceCsvCounts* counts = nullptr) {
  if (!(settings.min_confidence >= 0 && settings.min_confidence <= 1) || settings.face_id < -1)
    detail::raise_invalid_argument("OpenFaceCsvSettings: expected min_confidence in [0, 1] and face_id >= -1, got " +
                                       std::to_string(settings.min_confidence) + " and " + std::to_string(settings.face_id),
                                   Status::invalid_parameter);
  detail::LineReader reader(in, name);
  const auto fail = [&](const std::string& what) { detail::raise_parse_error(name, reader.line(), what); };
  std::string line;
  std::vector<std::string_view> fields;
  if (!reader.next(line)) fail("expected OpenFace's header line (frame, face_id, timestamp, confidence, success, ...), got an empty file");
  detail::split_openface_fields(line, fields);
  const std::vector<std::string> header(fields.begin(), fields.end());
  const auto column = [&](const std::string& wanted, bool required) -> long {
    long found = -1;
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == wanted) {
        if (found >= 0) fail("the header names column '" + wanted + "' twice");
        found = long(i);
      }
    if (found < 0 && required)
      fail("expected OpenFace's column '" + wanted + "' in the header (FeatureExtraction with its 2D landmarks, -2Dfp or the default outputs)");
    return found;
  };
  const long frame_col = column("frame", true), face_col = column("face_id", false);
  const long confidence_col = column("confidence", true), success_col = column("success", true);
  std::vector<long> xy(136);
  for (int i = 0; i < 68; ++i) {
    xy[std::size_t(2 * i)] = column("x_" + std::to_string(i), true);
    xy[std::size_t(2 * i + 1)] = column("y_" + std::to_string(i), true);
  }
  if (settings.face_id >= 0 && face_col < 0)
    fail("face " + std::to_string(settings.face_id) + " asked for (OpenFaceCsvSettings::face_id), but the header has no "
         "'face_id' column");
  if (column("x_68", false) >= 0)
    fail("expected OpenFace's 68 landmarks (x_0..x_67), the header has x_68 too (another landmark model)");

  OpenFaceCsvCounts c;
  std::vector<typename Track<Scalar>::FrameIndex> frames;
  std::vector<Scalar> coordinates, row(136);
  std::int64_t last_index = -1;
  long face = settings.face_id;
  const auto number = [&](long col, const char* what) {
    double v = 0;
    const std::string_view f = fields[std::size_t(col)];
    if (!detail::parse_number(f, v))
      fail(std::string("column '") + header[std::size_t(col)] + "' (" + what + "): expected a number, got " + detail::shown(f));
    return v;
  };
  while (reader.next(line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    detail::split_openface_fields(line, fields);
    if (fields.size() != header.size())
      fail("expected " + std::to_string(header.size()) + " fields as the header has, got " + std::to_string(fields.size()));
    ++c.rows;
    if (face_col >= 0) {
      const double id = number(face_col, "the face's id");
      if (!(id >= 0 && id <= 1e9 && id == double(long(id))))
        fail("column 'face_id': expected a whole number from 0, got " + detail::shown(fields[std::size_t(face_col)]));
      if (face < 0) face = long(id);
      if (id != double(face)) {
        ++c.other_faces;
        continue;
      }
    }
    const double frame = number(frame_col, "the frame, from 1");
    if (!(frame >= 1 && frame <= 1e15 && frame == double(std::int64_t(frame))))
      fail("column 'frame': expected a whole number from 1, got " + detail::shown(fields[std::size_t(frame_col)]));
    const auto index = static_cast<std::int64_t>(frame) - 1;
    // Against the face's previous row, kept or not: the order is the file's, whatever the threshold.
    if (last_index >= 0 && index <= last_index)
      fail("frame " + std::to_string(index + 1) + " does not come after frame " + std::to_string(last_index + 1));
    last_index = index;
    const double success = number(success_col, "0 or 1"), confidence = number(confidence_col, "0 to 1");
    if (success != 0 && success != 1)
      fail("column 'success': expected 0 or 1, got " + detail::shown(fields[std::size_t(success_col)]));
    if (!(confidence >= 0 && confidence <= 1))
      fail("column 'confidence': expected a number from 0 to 1, got " + detail::shown(fields[std::size_t(confidence_col)]));
    // Every row of the face read is checked in full, kept or not: a malformed file is refused
    // whatever the threshold (other faces' rows are skipped above, once their face_id is read).
    for (std::size_t k = 0; k < 136; ++k) {
      const long col = xy[k];
      const double v = number(col, "a landmark coordinate, pixels");
      if (!detail::within_coordinate_limit(v))
        fail("column '" + header[std::size_t(col)] + "': " + detail::shown(fields[std::size_t(col)]) + " is " +
             detail::coordinate_limit_text());
      row[k] = Scalar(v);
    }
    if (success == 0) {
      ++c.failed;
      continue;
    }
    if (!(confidence >= settings.min_confidence)) {
      ++c.low_confidence;
      continue;
    }
    coordinates.insert(coordinates.end(), row.begin(), row.end());
    frames.push_back(index);
    ++c.frames;
  }
  if (settings.face_id >= 0 && c.rows > 0 && c.other_faces == c.rows)
    fail("no row of face " + std::to_string(settings.face_id) + " (OpenFaceCsvSettings::face_id) among the " +
         std::to_string(c.rows) + " rows");
  if (counts) *counts = c;
  typename Track<Scalar>::Coordinates m =
      Eigen::Map<const typename Track<Scalar>::Coordinates>(coordinates.data(), 136, Eigen::Index(frames.size()));
  return Track<Scalar>(std::move(frames), std::move(m));
}

/// The same from a file (a directory or a file that cannot be opened: parse_error at line 0).
template <typename Scalar = double>
Track<Scalar> read_openface_csv(const std::filesystem::path& file, const OpenFaceCsvSettings& settings = {},
                                OpenFaceCsvCounts* counts = nullptr) {
  std::ifstream in = detail::open_for_reading(file);
  return read_openface_csv<Scalar>(in, file.string(), settings, counts);
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
