/// @file
/// The automatic neutral and expression frames of a track too long to hold: the library's
/// choose_neutral_frame and choose_expression_frames, unchanged, fed a chunk of frames at a time
/// with only the candidates that can still win carried from chunk to chunk. Both pick exactly the
/// frames they would pick from the whole track, in memory of one chunk. Both judge frames with
/// one FramePlausibility made for the whole track (never from a chunk: a chunk's statistics are
/// not the track's), so an implausible frame is never chosen.
#pragma once

#include <netsketch/model/example_set.hpp>
#include <netsketch/pipeline/expression_frames.hpp>
#include <netsketch/pipeline/frame_plausibility.hpp>
#include <netsketch/pipeline/source_alignment.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace animate {

using Face = netsketch::Shape<double>;

/// Frames per call of the library's choice functions: large enough that the carried candidates
/// are a small overhead, small enough (18 MB of frames) to keep memory flat.
inline constexpr std::size_t choice_chunk_frames = 16384;

/// Frames kept with their track lines and (video) frame numbers, in track order.
struct LinedFrames {
  std::vector<Face> faces;
  std::vector<long> lines, numbers;
  void add(long line, long number, Face face) {
    lines.push_back(line);
    numbers.push_back(number);
    faces.push_back(std::move(face));
  }
  void add(const LinedFrames& from, std::size_t i) { add(from.lines[i], from.numbers[i], from.faces[i]); }
  std::size_t size() const { return faces.size(); }
};

/// A frame the choice picked (line -1: none matches; score as choose_expression_frames gives it).
struct ChosenFrame {
  std::string label;
  long line = -1, number = -1;
  double score = 0;
  Face face;
};

/// choose_neutral_frame over a track in chunks. It takes the least distance, the first of equal
/// ones; the best frame so far leads each next chunk, so it is compared with every later frame
/// and wins the ties it would win in the whole track.
class NeutralChoice {
 public:
  NeutralChoice(const netsketch::ExampleSet<double>& examples,
                const netsketch::FramePlausibility<double>& plausibility,
                std::size_t chunk_frames = choice_chunk_frames)
      : examples_(examples), plausibility_(plausibility), chunk_frames_(chunk_frames) {}

  void add(long line, long number, Face face) {
    chunk_.add(line, number, std::move(face));
    if (chunk_.size() >= chunk_frames_) reduce();
  }

  /// The chosen frame (line -1 when no frame could be aligned).
  ChosenFrame choose() {
    reduce();
    ChosenFrame out;
    out.label = "neutral";
    if (chunk_.size() == 1) out.line = chunk_.lines[0], out.number = chunk_.numbers[0], out.face = chunk_.faces[0];
    return out;
  }

 private:
  void reduce() {
    const Eigen::Index best = netsketch::choose_neutral_frame(chunk_.faces, examples_, plausibility_);
    LinedFrames kept;
    if (best >= 0) kept.add(chunk_, std::size_t(best));
    chunk_ = std::move(kept);
  }

  const netsketch::ExampleSet<double>& examples_;
  const netsketch::FramePlausibility<double>& plausibility_;
  std::size_t chunk_frames_;
  LinedFrames chunk_;
};

/// choose_expression_frames over a track in chunks. Its greedy choice gives each label its best
/// frame that no label with a higher score took; at most L-1 frames (L labels) are taken before a
/// label's turn, so the label's L best frames (the earlier first among equal scores) hold every
/// frame the choice can give it. Per chunk and label, the function itself finds them: given the
/// label L times and no score floor, its greedy hands the copies the label's L best distinct
/// frames. The final choice runs on the union of every label's candidates, in track order.
class ExpressionChoice {
 public:
  ExpressionChoice(const Face& neutral, const netsketch::ExampleSet<double>& examples,
                   std::vector<std::string> labels,
                   const netsketch::FramePlausibility<double>& plausibility,
                   netsketch::HeadPoseFit head_pose = netsketch::HeadPoseFit::similarity,
                   std::size_t chunk_frames = choice_chunk_frames)
      : source_(neutral, netsketch::ibug68(), head_pose), examples_(examples), plausibility_(plausibility), labels_(std::move(labels)),
        chunk_frames_(chunk_frames), candidates_(labels_.size()) {}

  void add(long line, long number, Face face) {
    chunk_.add(line, number, std::move(face));
    if (chunk_.size() >= chunk_frames_) reduce();
  }

  /// A frame per label, in the labels' order.
  std::vector<ChosenFrame> choose() {
    reduce();
    const LinedFrames all = union_of_candidates();
    std::vector<ChosenFrame> out;
    for (const auto& c : netsketch::choose_expression_frames(source_, all.faces, examples_, labels_, plausibility_)) {
      ChosenFrame chosen;
      chosen.label = c.label;
      chosen.score = c.score;
      if (c.frame >= 0) {
        const auto f = static_cast<std::size_t>(c.frame);
        chosen.line = all.lines[f], chosen.number = all.numbers[f], chosen.face = all.faces[f];
      }
      out.push_back(std::move(chosen));
    }
    return out;
  }

 private:
  // Each label's best L among its candidates and the chunk (candidates first: they come earlier
  // in the track, so the function's first-of-equals rule still means the earlier frame).
  void reduce() {
    if (chunk_.size() == 0) return;
    for (std::size_t l = 0; l < labels_.size(); ++l) {
      LinedFrames pool = candidates_[l];
      for (std::size_t f = 0; f < chunk_.size(); ++f) pool.add(chunk_, f);
      const std::vector<std::string> copies(labels_.size(), labels_[l]);
      LinedFrames best;
      for (const auto& c : netsketch::choose_expression_frames(
               source_, pool.faces, examples_, copies, plausibility_,
               -std::numeric_limits<double>::infinity()))
        if (c.frame >= 0) best.add(pool, std::size_t(c.frame));
      candidates_[l] = in_track_order(std::move(best));
    }
    chunk_ = {};
  }

  LinedFrames union_of_candidates() const {
    LinedFrames all;
    for (const LinedFrames& c : candidates_)
      for (std::size_t f = 0; f < c.size(); ++f) all.add(c, f);
    all = in_track_order(std::move(all));
    LinedFrames unique;
    for (std::size_t f = 0; f < all.size(); ++f)
      if (f == 0 || all.lines[f] != all.lines[f - 1]) unique.add(all, f);
    return unique;
  }

  static LinedFrames in_track_order(LinedFrames frames) {
    std::vector<std::size_t> order(frames.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return frames.lines[a] < frames.lines[b]; });
    LinedFrames out;
    for (std::size_t i : order) out.add(frames.lines[i], frames.numbers[i], std::move(frames.faces[i]));
    return out;
  }

  netsketch::SourceAlignment<double> source_;
  const netsketch::ExampleSet<double>& examples_;
  const netsketch::FramePlausibility<double>& plausibility_;
  std::vector<std::string> labels_;
  std::size_t chunk_frames_;
  std::vector<LinedFrames> candidates_;  // per label, at most L, in track order
  LinedFrames chunk_;
};

}  // namespace animate
