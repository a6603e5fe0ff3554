// Tests for io/openface_csv.hpp. The CSVs are written here as OpenFace 2's RecorderCSV writes
// them (its column order and names, ", " separators, its fixed precisions: landmarks to 0.1 px),
// from the shipped dlib tracks: every kept frame reads back within the 0.05 px of that rounding,
// the rows OpenFace was unsure of are lost frames, several faces are told apart, and every
// malformed input is refused naming the line and the column.
#include <doctest/doctest.h>

#include <netsketch/io/openface_csv.hpp>
#include <netsketch/io/track.hpp>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "test_errors.hpp"

namespace {

// FeatureExtraction's default outputs in RecorderCSV's order: the frame columns, gaze (with 56
// eye landmarks in 2D and 3D), pose, the 68 2D landmarks, their 3D, the shape parameters, the
// action units (regression then classification, each sorted by name).
std::vector<std::string> openface_columns(bool everything = true) {
  std::vector<std::string> c{"frame", "face_id", "timestamp", "confidence", "success"};
  const auto numbered = [&](const std::string& prefix, int n) {
    for (int i = 0; i < n; ++i) c.push_back(prefix + std::to_string(i));
  };
  if (everything) {
    for (const char* g : {"gaze_0_x", "gaze_0_y", "gaze_0_z", "gaze_1_x", "gaze_1_y", "gaze_1_z", "gaze_angle_x", "gaze_angle_y"})
      c.push_back(g);
    for (const char* e : {"eye_lmk_x_", "eye_lmk_y_", "eye_lmk_X_", "eye_lmk_Y_", "eye_lmk_Z_"}) numbered(e, 56);
    for (const char* p : {"pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz"}) c.push_back(p);
  }
  numbered("x_", 68);
  numbered("y_", 68);
  if (everything) {
    numbered("X_", 68), numbered("Y_", 68), numbered("Z_", 68);
    for (const char* p : {"p_scale", "p_rx", "p_ry", "p_rz", "p_tx", "p_ty"}) c.push_back(p);
    numbered("p_", 34);
    for (const char* au : {"AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU09", "AU10", "AU12", "AU14", "AU15",
                           "AU17", "AU20", "AU23", "AU25", "AU26", "AU45"})
      c.push_back(std::string(au) + "_r");
    for (const char* au : {"AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU09", "AU10", "AU12", "AU14", "AU15",
                           "AU17", "AU20", "AU23", "AU25", "AU26", "AU28", "AU45"})
      c.push_back(std::string(au) + "_c");
  }
  return c;
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? ", " : "") + fields[i];
  return s + "\n";
}

std::string with_digits(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// One row: the columns' values as RecorderCSV formats them; the landmarks from `face`.
std::string openface_row(const std::vector<std::string>& columns, long frame, int face_id, double confidence,
                         int success, const Eigen::Matrix2Xd& face) {
  std::vector<std::string> v;
  for (const std::string& c : columns) {
    if (c == "frame") v.push_back(std::to_string(frame));
    else if (c == "face_id") v.push_back(std::to_string(face_id));
    else if (c == "timestamp") v.push_back(with_digits(double(frame - 1) / 25, 3));
    else if (c == "confidence") v.push_back(with_digits(confidence, 2));
    else if (c == "success") v.push_back(std::to_string(success));
    else if (c.rfind("x_", 0) == 0) v.push_back(with_digits(face(0, std::stoi(c.substr(2))), 1));
    else if (c.rfind("y_", 0) == 0) v.push_back(with_digits(face(1, std::stoi(c.substr(2))), 1));
    else if (c.rfind("gaze_", 0) == 0) v.push_back(with_digits(0.123456, 6));
    else v.push_back(with_digits(-12.5, 1));  // 3D points, pose, parameters, action units: skipped
  }
  return csv_line(v);
}

netsketch::Track<double> pexels() {
  return netsketch::read_track(netsketch_test::require_data("tracks/pexels_woman.lm68.txt"));
}

}  // namespace

TEST_CASE("openface csv: FeatureExtraction's full output reads as the track, unsure rows lost") {
  const netsketch::Track<double> track = pexels();
  const std::vector<std::string> columns = openface_columns();
  std::string csv = csv_line(columns);
  for (Eigen::Index i = 0; i < 60; ++i) {
    const long frame = long(track.frame(i)) + 1;  // OpenFace counts from 1
    const double confidence = i % 10 == 3 ? 0.45 : 0.98;
    const int success = i % 10 == 7 ? 0 : 1;
    csv += openface_row(columns, frame, 0, confidence, success, track.shape(i));
  }
  std::istringstream in(csv);
  netsketch::OpenFaceCsvCounts counts;
  const netsketch::Track<double> read = netsketch::read_openface_csv(in, "of.csv", {}, &counts);
  CHECK(counts.rows == 60);
  CHECK(counts.low_confidence == 6);
  CHECK(counts.failed == 6);
  CHECK(counts.frames == 48);
  REQUIRE(read.size() == 48);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < 60; ++i) {
    if (i % 10 == 3 || i % 10 == 7) {
      CHECK(read.find(track.frame(i)) == -1);  // a lost frame, as a tracker that found no face
      continue;
    }
    CAPTURE(i);
    CHECK(read.frame(k) == track.frame(i));
    CHECK((read.shape(k) - track.shape(i)).cwiseAbs().maxCoeff() <= 0.05 + 1e-9);
    ++k;
  }
  // A lower threshold keeps the unsure rows; success 0 stays lost whatever the threshold.
  std::istringstream again(csv);
  netsketch::OpenFaceCsvSettings keep_all;
  keep_all.min_confidence = 0;
  CHECK(netsketch::read_openface_csv(again, "of.csv", keep_all).size() == 54);
}

TEST_CASE("openface csv: only the 2D landmarks (-2Dfp), and several faces told apart") {
  const netsketch::Track<double> track = pexels();
  const std::vector<std::string> columns = openface_columns(false);
  std::string csv = csv_line(columns);
  for (Eigen::Index i = 0; i < 20; ++i) {
    Eigen::Matrix2Xd other = track.shape(i);
    other.row(0).array() += 300;  // a second person beside the first
    csv += openface_row(columns, long(i) + 1, 1, 0.9, 1, other);
    csv += openface_row(columns, long(i) + 1, 0, 0.9, 1, track.shape(i));
  }
  for (const int wanted : {-1, 0, 1}) {
    CAPTURE(wanted);
    std::istringstream in(csv);
    netsketch::OpenFaceCsvSettings s;
    s.face_id = wanted;
    netsketch::OpenFaceCsvCounts counts;
    const netsketch::Track<double> read = netsketch::read_openface_csv(in, "multi.csv", s, &counts);
    REQUIRE(read.size() == 20);
    CHECK(counts.other_faces == 20);
    const double shift = wanted == 0 ? 0 : 300;  // -1: the file's first face id, 1
    CHECK(std::abs(read.shape(5)(0, 30) - (track.shape(5)(0, 30) + shift)) <= 0.05 + 1e-9);
  }
}

TEST_CASE("openface csv: malformed files refused, naming the line and the column") {
  const netsketch::Track<double> track = pexels();
  const std::vector<std::string> columns = openface_columns(false);
  const std::string header = csv_line(columns);
  const std::string row = openface_row(columns, 1, 0, 0.9, 1, track.shape(0));
  const auto refused = [](const std::string& text, long line, const std::string& fragment) {
    CAPTURE(fragment);
    netsketch_test::expect_parse_error(
        "bad.csv",
        [&] {
          std::istringstream in(text);
          (void)netsketch::read_openface_csv(in, "bad.csv");
        },
        line, fragment, text.substr(0, 300));
  };
  std::vector<std::string> without = columns;
  without.erase(without.begin() + 5 + 5);  // x_5
  refused(csv_line(without), 1, "'x_5'");
  std::vector<std::string> twice = columns;
  twice.push_back("y_7");
  refused(csv_line(twice), 1, "'y_7' twice");
  refused("", 0, "header");
  const std::string short_row = row.substr(0, row.rfind(',')) + "\n";  // the last field missing
  refused(header + row + short_row, 3, "expected 141 fields");
  std::vector<std::string> fields;
  std::istringstream split(row.substr(0, row.size() - 1));
  for (std::string f; std::getline(split, f, ',');) fields.push_back(f);
  fields[5 + 68 + 3] = " abc";  // y_3
  std::string letters;
  for (std::size_t i = 0; i < fields.size(); ++i) letters += (i ? "," : "") + fields[i];
  refused(header + letters + "\n", 2, "column 'y_3' (a landmark coordinate, pixels): expected a number, got 'abc'");
  refused(header + row + row, 3, "frame 1 does not come after frame 1");
  // The order is checked against every row, also one left out as unsure (found by fuzz_openface_csv).
  refused(header + openface_row(columns, 2, 0, 0.3, 1, track.shape(0)) + openface_row(columns, 2, 0, 0.9, 1, track.shape(0)),
          3, "frame 2 does not come after frame 2");
  refused(header + openface_row(columns, 0, 0, 0.9, 1, track.shape(0)), 2, "column 'frame'");
  refused(header + openface_row(columns, 1, 0, 0.9, 2, track.shape(0)), 2, "column 'success'");
  refused(header + openface_row(columns, 1, 0, -0.5, 1, track.shape(0)), 2,
          "column 'confidence': expected a number from 0 to 1, got '-0.50'");  // found by fuzz_openface_csv
  Eigen::Matrix2Xd far = track.shape(0);
  far(0, 10) = 5e6;
  refused(header + openface_row(columns, 1, 0, 0.9, 1, far), 2, "column 'x_10'");
  refused(header + openface_row(columns, 1, 0, 0.3, 1, far), 2, "column 'x_10'");  // unsure rows are checked too
  {  // A face asked for that the file does not have.
    netsketch::OpenFaceCsvSettings face3;
    face3.face_id = 3;
    const std::string text = header + row;
    netsketch_test::expect_parse_error(
        "bad.csv", [&] { std::istringstream in(text); (void)netsketch::read_openface_csv(in, "bad.csv", face3); }, 2,
        "no row of face 3", text.substr(0, 300));
    std::vector<std::string> no_id = columns;
    no_id.erase(no_id.begin() + 1);  // face_id
    const std::string plain = csv_line(no_id);
    netsketch_test::expect_parse_error(
        "bad.csv", [&] { std::istringstream in(plain); (void)netsketch::read_openface_csv(in, "bad.csv", face3); }, 1,
        "no 'face_id' column", plain.substr(0, 300));
  }
  // A header alone: an empty track, not an error (OpenFace found no frame).
  std::istringstream only(header);
  CHECK(netsketch::read_openface_csv(only, "empty.csv").size() == 0);
}
