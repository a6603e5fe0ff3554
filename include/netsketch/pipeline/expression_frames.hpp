/// @file
/// choose_expression_frames: which frames of a performance show the known expressions best.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/head_pose.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_set.hpp>
#include <netsketch/pipeline/frame_plausibility.hpp>
#include <netsketch/pipeline/source_alignment.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

namespace detail {

/// The plausibility of a whole iBUG 68 track, for the choosers' short forms; empty when no frame
/// can be judged from (every frame is then lost to the choice).
template <typename Scalar>
std::optional<FramePlausibility<Scalar>> ibug68_track_plausibility(
    const std::vector<Shape<Scalar, Eigen::Dynamic, 2>>& frames, const char* who) {
  const Layout layout = ibug68();
  bool usable = false;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].cols() != layout.point_count)
      raise_invalid_argument(std::string(who) + ": frame " + std::to_string(i) + ": expected " +
                                 std::to_string(layout.point_count) +
                                 " landmarks (iBUG 68; for another layout pass a "
                                 "FramePlausibility built with it), got " +
                                 std::to_string(frames[i].cols()),
                             Status::size_mismatch);
    usable = usable || FramePlausibility<Scalar>::usable_for_statistics(frames[i], layout);
  }
  if (!usable) return std::nullopt;
  return FramePlausibility<Scalar>(frames, layout);
}

}  // namespace detail

/// One known expression and the frame chosen to show it.
struct ExpressionFrame {
  std::string label;
  Eigen::Index frame = -1;  ///< index into the frames given (-1: none matched)
  double score = 0;         ///< see choose_expression_frames
};

/// For each label, the frame whose change from the neutral frame best matches the database's
/// mean expression change for that label (the mean of expression - neutral over its pairs; the
/// database should be aligned with ExpressionAlignment::stable_points like the frames, which
/// SourceAlignment removes the head motion from). The score is the cosine between the two
/// changes times min(1, |frame change| / |mean change|): the direction must match and the
/// expression must be about as strong. Labels take frames greedily, best score first, and no
/// frame serves two labels (two labels on one frame would make level 1's weights ambiguous); a
/// label whose best remaining score is below `min_score` gets frame -1. Only frames that
/// `plausibility` judges plausible (and that can be aligned) are candidates: a collapsed,
/// mirrored or teleported fit can match an expression's direction better than any real frame.
/// Offline: allocates; throws netsketch::invalid_argument for a label without examples or frames
/// of the wrong size.
template <typename Scalar>
std::vector<ExpressionFrame> choose_expression_frames(
    const SourceAlignment<Scalar>& source,
    const std::vector<Shape<Scalar, Eigen::Dynamic, 2>>& frames_pixels,
    const ExampleSet<Scalar>& examples, const std::vector<std::string>& labels,
    const FramePlausibility<Scalar>& plausibility, double min_score = 0.3) {
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  const Eigen::Index n = source.points();
  std::vector<Face> change;
  std::vector<bool> candidate(frames_pixels.size(), false);
  for (std::size_t f = 0; f < frames_pixels.size(); ++f) {
    Face aligned(2, n);
    Similarity<Scalar, 2> head;
    const Status s = source.align(frames_pixels[f], aligned, head);
    if (s == Status::size_mismatch)
      detail::raise_invalid_argument("frame " + std::to_string(f) + ": expected " +
                                         std::to_string(n) + " landmarks, got " +
                                         std::to_string(frames_pixels[f].cols()),
                                     s);
    candidate[f] = s == Status::ok && plausibility.plausible(frames_pixels[f]);
    change.push_back(candidate[f] ? Face(aligned - source.neutral_canonical()) : Face::Zero(2, n));
  }
  // scores[l][f]
  std::vector<std::vector<double>> scores(labels.size(), std::vector<double>(frames_pixels.size(), 0));
  for (std::size_t l = 0; l < labels.size(); ++l) {
    const ExampleSet<Scalar> pairs = examples.with_label(labels[l]);
    if (pairs.empty())
      detail::raise_invalid_argument("choose_expression_frames: no example of '" + labels[l] + "'",
                                     Status::invalid_parameter);
    if (pairs.points() != n)
      detail::raise_invalid_argument("choose_expression_frames: examples have " +
                                         std::to_string(pairs.points()) + " landmarks, frames " +
                                         std::to_string(n),
                                     Status::size_mismatch);
    Face mean = Face::Zero(2, n);
    for (Eigen::Index i = 0; i < pairs.size(); ++i) mean += pairs.expression(i) - pairs.neutral(i);
    mean /= static_cast<Scalar>(pairs.size());
    const double mean_norm = static_cast<double>(mean.norm());
    for (std::size_t f = 0; f < change.size(); ++f) {
      const double norm = static_cast<double>(change[f].norm());
      if (norm == 0 || mean_norm == 0) continue;
      const double cosine = static_cast<double>((change[f].array() * mean.array()).sum()) / (norm * mean_norm);
      scores[l][f] = cosine * std::min(1.0, norm / mean_norm);
    }
  }
  std::vector<ExpressionFrame> out(labels.size());
  std::vector<bool> label_done(labels.size(), false), frame_used(frames_pixels.size(), false);
  for (std::size_t round = 0; round < labels.size(); ++round) {
    double best = -2;
    std::size_t best_l = 0, best_f = 0;
    for (std::size_t l = 0; l < labels.size(); ++l)
      if (!label_done[l])
        for (std::size_t f = 0; f < frames_pixels.size(); ++f)
          if (candidate[f] && !frame_used[f] && scores[l][f] > best)
            best = scores[l][f], best_l = l, best_f = f;
    if (best == -2) break;
    label_done[best_l] = true;
    out[best_l].label = labels[best_l];
    out[best_l].score = best;
    if (best >= min_score) {
      out[best_l].frame = static_cast<Eigen::Index>(best_f);
      frame_used[best_f] = true;
    }
  }
  for (std::size_t l = 0; l < labels.size(); ++l) out[l].label = labels[l];
  return out;
}

/// The same for an iBUG 68 track, its plausibility judged against all its frames (O(frames)).
/// Throws netsketch::invalid_argument also for a frame of another landmark count.
template <typename Scalar>
std::vector<ExpressionFrame> choose_expression_frames(
    const SourceAlignment<Scalar>& source,
    const std::vector<Shape<Scalar, Eigen::Dynamic, 2>>& frames_pixels,
    const ExampleSet<Scalar>& examples, const std::vector<std::string>& labels,
    double min_score = 0.3) {
  const auto plausibility =
      detail::ibug68_track_plausibility(frames_pixels, "choose_expression_frames");
  if (plausibility)
    return choose_expression_frames(source, frames_pixels, examples, labels, *plausibility,
                                    min_score);
  // No frame can be judged, so none is a candidate; the labels are still checked.
  return choose_expression_frames(source, std::vector<Shape<Scalar, Eigen::Dynamic, 2>>{},
                                  examples, labels, min_score);
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The frame that looks most neutral: least Procrustes distance (a similarity fitted on all
/// points) to the mean neutral face of the examples. Across one performance the identity is
/// constant, so what the distance sees is mostly the expression. Only frames `plausibility`
/// judges plausible are candidates. Returns -1 when no candidate can be aligned. Offline:
/// allocates.
template <typename Scalar>
Eigen::Index choose_neutral_frame(const std::vector<Shape<Scalar, Eigen::Dynamic, 2>>& frames_pixels,
                                  const ExampleSet<Scalar>& examples,
                                  const FramePlausibility<Scalar>& plausibility) {
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  if (examples.empty()) return -1;
  Face mean = Face::Zero(2, examples.points());
  for (Eigen::Index i = 0; i < examples.size(); ++i) mean += examples.neutral(i);
  mean /= static_cast<Scalar>(examples.size());
  Eigen::Index best = -1;
  double best_distance = 0;
  Face aligned(2, examples.points());
  for (std::size_t f = 0; f < frames_pixels.size(); ++f) {
    if (frames_pixels[f].cols() != examples.points()) continue;
    if (!plausibility.plausible(frames_pixels[f])) continue;
    Similarity<Scalar, 2> to_mean;
    if (similarity_procrustes(frames_pixels[f], mean, to_mean) != Status::ok) continue;
    if (to_mean.apply(frames_pixels[f], aligned) != Status::ok) continue;
    const double d = static_cast<double>((aligned - mean).squaredNorm());
    if (best < 0 || d < best_distance) best = static_cast<Eigen::Index>(f), best_distance = d;
  }
  return best;
}

/// The same for an iBUG 68 track, its plausibility judged against all its frames (O(frames)).
/// Throws netsketch::invalid_argument for frames of another landmark count.
template <typename Scalar>
Eigen::Index choose_neutral_frame(const std::vector<Shape<Scalar, Eigen::Dynamic, 2>>& frames_pixels,
                                  const ExampleSet<Scalar>& examples) {
  const auto plausibility = detail::ibug68_track_plausibility(frames_pixels, "choose_neutral_frame");
  return plausibility ? choose_neutral_frame(frames_pixels, examples, *plausibility) : -1;
}

/// A performer's calibration frames chosen from a whole performance, as TransferInputs takes
/// them (source_neutral, expression_labels, source_expressions).
template <typename Scalar>
struct CalibrationFrames {
  Shape<Scalar, Eigen::Dynamic, 2> neutral;
  std::vector<std::string> labels;  ///< the labels some frame shows, in the order asked
  std::vector<Shape<Scalar, Eigen::Dynamic, 2>> expressions;  ///< one frame per label
};

/// The recipe the benchmarks and tests share with netsketch-animate's --method paper (which runs
/// it in bounded memory over a track file): the most neutral frame of an iBUG 68 performance
/// (choose_neutral_frame), then for each of `labels` the frame that best shows it measured from
/// that neutral (choose_expression_frames, with a SourceAlignment of `fit`); a label no frame
/// shows is left out. Offline: allocates; throws netsketch::invalid_argument when no frame can
/// be the neutral one (none plausible), and as those two do.
template <typename Scalar>
CalibrationFrames<Scalar> choose_calibration_frames(const std::vector<Shape<Scalar, Eigen::Dynamic, 2>>& frames_pixels,
                                                    const ExampleSet<Scalar>& examples,
                                                    const std::vector<std::string>& labels,
                                                    HeadPoseFit fit = HeadPoseFit::rotation_3d) {
  const Eigen::Index neutral = choose_neutral_frame(frames_pixels, examples);
  if (neutral < 0)
    detail::raise_invalid_argument("choose_calibration_frames: no frame of the " +
                                       std::to_string(frames_pixels.size()) +
                                       " given can be the neutral one (none is a plausible, alignable face)",
                                   Status::degenerate_input);
  CalibrationFrames<Scalar> out;
  out.neutral = frames_pixels[static_cast<std::size_t>(neutral)];
  const SourceAlignment<Scalar> source(out.neutral, ibug68(), fit);
  for (const ExpressionFrame& c : choose_expression_frames(source, frames_pixels, examples, labels))
    if (c.frame >= 0) {
      out.labels.push_back(c.label);
      out.expressions.push_back(frames_pixels[static_cast<std::size_t>(c.frame)]);
    }
  return out;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
