/// @file
/// What the hierarchy's levels share: the offline inputs and settings (RigInputs,
/// TransferInputs, TransferSettings), the rig's prepared data (TransferContext) and one frame's
/// working state (TransferFrame).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/head_pose.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/deformation/parabola.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/model/net_parameters.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The offline inputs of a TransferRig: everything that depends only on the database, the target
/// and its sketch, in the target's pixels.
template <typename Scalar>
struct RigInputs {
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  /// Example pairs of other people; align them with ExpressionAlignment::stable_points so they
  /// match the head-motion-free source frames. Read while the rig is built, never after: it need
  /// not outlive the rig's construction.
  const ExampleDatabase<Scalar>* database = nullptr;
  /// StructureLevel (the paper's level 1): the known expressions, by the database's labels; a
  /// performer gives one frame for each (TransferInputs::source_expressions).
  std::vector<std::string> expression_labels;
  Face target_neutral;                          ///< the sketch's neutral feature points
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> sketch_points;  ///< stroke points (level 3), may be empty
};

/// The offline inputs of HierarchicalTransfer::prepare: the rig's, and the performer's
/// calibration frames, in pixels of their own images.
template <typename Scalar>
struct TransferInputs : RigInputs<Scalar> {
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  Face source_neutral;                          ///< the performer's neutral frame
  std::vector<Face> source_expressions;         ///< one frame per expression_labels entry
};

/// The head motions a tracker really reports, relative to the source neutral frame's head. With
/// TransferSettings::reapply_head_motion the head motion is put back on the target, so one frame
/// a tracker teleported or blew up (a lost face it did not report) would throw the sketch far out
/// of the picture; beyond these bounds step() calls the frame lost instead
/// (Status::implausible_head_motion) and the output keeps the last good frame. Without
/// reapply_head_motion the head motion never reaches the output and is not judged.
struct HeadMotionBounds {
  /// The frame's face size over the neutral's: a performer does not come four times nearer the
  /// camera, or go four times farther, within one performance.
  double min_scale = 0.25;
  double max_scale = 4;
  /// How far the point between the neutral's outer eye corners may move, in the neutral's eye
  /// distances (outer corner to outer corner, about two thirds of a face's width): eight is about
  /// five face widths, more than a close shot's frame leaves room for.
  double max_shift = 8;
};

/// The method's knobs, with the defaults the tools use.
/// How much of the performer's motion one component of the target gets (TransferSettings::
/// component_motion; ComponentRefinementLevel).
struct ComponentMotion {
  std::string component;  ///< the layout's name, e.g. "mouth"
  /// The share in [0, 1] of the unexplained motion kept on this component; empty:
  /// TransferSettings::unexplained_motion.
  std::optional<double> unexplained_motion;
  /// Expression gain, >= 0: the component's motion from the target's neutral times this (1 as it
  /// is, below 1 damped, above 1 exaggerated). An exaggeration is clamped so that the component
  /// moves at most as far as the farthest of its synthesised examples (the target's own most
  /// extreme expression there), or as far as it moved ungained when that is farther: the face
  /// stays within the examples' reach.
  double gain = 1;
};

struct TransferSettings {
  Eigen::Index synthesis_k = 10;       ///< level 1: neighbours of special case 2 (the paper's K = 10)
  Eigen::Index curve_samples = 2;      ///< level 1-2: interior samples per structure-curve arc
  double curve_regularization = 1e-3;  ///< level 2: eta of T_neu and T_exp (normalised units)
  NETParameters component{10, 0.1};    ///< level 2: NET per component, when not selected
  bool select_component_parameters = true;  ///< level 2: K, lambda by cross-validation per component
  /// Level 2: K and lambda of each component (the layout's order), used instead of the selection
  /// and of `component` when not empty (with neighbours_per_label, component.k still says how
  /// many candidates each label gives). A prepared transfer's choice
  /// (ComponentLevel::components()) fed back here skips the cross-validation when the same target
  /// is prepared again, e.g. with other known-expression frames.
  std::vector<NETParameters> component_parameters;
  bool refine_components = true;       ///< level 2: Eq. 12 (NET per component) after Eq. 11
  /// ComponentRefinementLevel: the share in [0, 1] of the performer's motion that the examples do
  /// not explain (level 1's face minus NET's reconstruction) put back on the result, on every
  /// component component_motion does not name. 0 is NET's reconstruction alone (the most the
  /// target's own; a motion outside the examples' hull is compressed), 1 is level 1's face
  /// (Blanz's transfer). 0.75: the mouth and the eyes follow (an "O" mouth, a blink) with NET's
  /// share still damping the tracker's noise; all of it folded a sketch's strokes where its
  /// mouth or eyes are narrow. docs/results.md section 6 measures the choice.
  double unexplained_motion = 0.75;
  /// ComponentRefinementLevel, per component (by the layout's names; one entry per name): its own
  /// share of unexplained motion, and its expression gain. The defaults:
  /// - the contour and the nose keep none: a face's identity shows most there and an expression
  ///   moves them least, so the performer's motion there is mostly theirs (their jaw line, the
  ///   head turning out of the image plane, their tracker's noise);
  /// - the brows keep all of it: the examples' brows hardly move (smiles, and six full
  ///   expressions), so their hull cannot span a performer's (one brow, the brows of speech) and
  ///   compresses it; a brow's motion is a shift of the target's own brow.
  std::vector<ComponentMotion> component_motion{
      {"face_contour", 0.0, 1}, {"nose", 0.0, 1}, {"right_brow", 1.0, 1}, {"left_brow", 1.0, 1}};
  /// Level 2: NET's candidates are the K nearest neighbours of EACH expression label (their
  /// union), not the K nearest overall: the nearest neutral components may all come from one
  /// label (the London smiles, for a London target), and a hull of smiles cannot open a mouth.
  bool neighbours_per_label = true;
  SelectionSettings selection = [] {
    SelectionSettings s;
    s.folds = 10;
    return s;
  }();
  /// How a tracked frame's head motion is taken out (SourceAlignment). rotation_3d: a 3D pose of
  /// the layout's mean face, so a head turned out of the image plane is not read as expression
  /// (the contour and the nose stay the target's; docs/results.md section 6, "Head pose").
  /// similarity: the paper's 2D alignment (netsketch-animate's --method paper keeps it).
  HeadPoseFit head_pose = HeadPoseFit::rotation_3d;
  bool reapply_head_motion = false;    ///< put the performer's head motion back on the target
  HeadMotionBounds head_motion;        ///< with reapply_head_motion: beyond them a frame is lost
  /// Level 3: the paper's eta for the sketch warp's thin-plate spline (Eq. 10, canonical units;
  /// netsketch-animate's --sketch-smoothing). 0 interpolates the feature points exactly, but
  /// where nearly coincident points move apart (dlib's closed inner lips when the mouth opens)
  /// the interpolant's gradient is huge and folds the strokes around them; a bending penalty
  /// trades a lag of the strokes behind their points for no fold. The default is the smallest
  /// value of a grid with no folded frame on the shipped tracks (docs/results.md section 4).
  double sketch_smoothing = 30;
  /// How far (eye distances) a closing pair of the target's neutral face (Layout::closing_pairs:
  /// inner lips, eyelids) may cross and still be taken as closed (TransferContext); beyond it
  /// prepare() refuses the face as a failed landmark fit.
  double max_neutral_crossing = 0.05;
  /// false: the target's neutral face is taken exactly as given, crossed pairs and all (tools/eval
  /// keeps the paper's experiments on the database's own faces as they were).
  bool close_crossed_pairs = true;
};

/// Everything a TransferRig derives once from its RigInputs and every level reads: the target's
/// canonical frame and neutral face, the known expressions' labels, the structure curves and their
/// sampling, the sketch's points. Depends on no performer; immutable once built, so any number of
/// performers (and threads) read one.
template <typename Scalar>
struct TransferContext {
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  using Curves = StructureCurves<Scalar>;

  TransferContext(const RigInputs<Scalar>& in, const TransferSettings& s);

  /// A dlib fit of closed lips often crosses them by a pixel or two (0.3-1.5% of the eye
  /// distance on 28 of the 82 London faces); the sketch's strokes between them then fold once the
  /// mouth opens. Up to max_crossing (eye distances) the pair is taken as closed, at its mean
  /// height; beyond it the fit has failed (one London face crosses by 13%), which no transfer can
  /// mend: prepare() refuses it, naming the points.
  void close_closing_pairs(double max_crossing) {
    if (!(max_crossing >= 0 && netsketch::is_finite(max_crossing)))
      detail::raise_invalid_argument("max_neutral_crossing: expected a finite value >= 0, got " +
                                         std::to_string(max_crossing),
                                     Status::invalid_parameter);
    const double iod = static_cast<double>(
        (target_neutral.col(layout.eye_corners[1]) - target_neutral.col(layout.eye_corners[0])).norm());
    for (const std::array<int, 2>& pair : layout.closing_pairs) {
      const int upper = pair[0], lower = pair[1];
      const double crossing = static_cast<double>(target_neutral(1, upper) - target_neutral(1, lower)) / iod;
      if (!(crossing > 0)) continue;
      if (crossing > max_crossing)
        detail::raise_invalid_argument(
            "target neutral: points " + std::to_string(upper) + " and " + std::to_string(lower) +
                " cross: the upper one lies " + std::to_string(crossing) +
                " eye distances below the lower (at most max_neutral_crossing " +
                std::to_string(max_crossing) + " is taken for a closed feature): a failed landmark fit?",
            Status::degenerate_input);
      const Scalar mid = (target_neutral(1, upper) + target_neutral(1, lower)) / Scalar(2);
      target_neutral(1, upper) = mid;
      target_neutral(1, lower) = mid;
      target_closed_pairs.push_back({upper, lower, crossing});
    }
  }

  /// Curve samples of a face: `curve_samples` per arc, then both end points of every curve.
  Eigen::Index sample_count() const noexcept {
    return curves.sample_count(sample_t.size()) + 2 * curves.curve_count();
  }

  /// Per frame: the structure curves of `face` fitted into `params`, sampled into `out`
  /// (2 x sample_count()). Never allocates, never throws.
  template <typename DF, typename DP, typename DO>
  [[nodiscard]] Status sample_curves(const Eigen::MatrixBase<DF>& face,
                                     const Eigen::MatrixBase<DP>& params_,
                                     const Eigen::MatrixBase<DO>& out_) const noexcept {
    Eigen::MatrixBase<DP>& params = const_cast<Eigen::MatrixBase<DP>&>(params_);
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    if (out.rows() != 2 || out.cols() != sample_count()) return Status::size_mismatch;
    Status s = curves.fit(face, params);
    if (s != Status::ok) return s;
    const Eigen::Index interior = curves.sample_count(sample_t.size());
    s = curves.sample(params, sample_t, out.leftCols(interior));
    if (s != Status::ok) return s;
    for (Eigen::Index k = 0; k < curves.curve_count(); ++k)
      for (int end = 0; end < 2; ++end) {
        typename Curves::Point p;
        s = curves.evaluate(params, k, 0, Scalar(end), p);
        if (s != Status::ok) return s;
        out.col(interior + 2 * k + end) = p;
      }
    return Status::ok;
  }

  /// Offline form: allocates the parameters and the samples.
  Face sample_curves(const Face& face) const {
    typename Curves::Parameters params = curves.make_parameters();
    Face out(2, sample_count());
    const Status s = sample_curves(face, params, out);
    if (s != Status::ok)
      detail::raise_invalid_argument("structure curves: " + std::string(to_string(s)), s);
    return out;
  }

  TransferSettings settings;
  Layout layout;
  Similarity<Scalar, 2> target_canonical;       ///< target pixels -> canonical
  Face target_neutral;                          ///< canonical (crossed closing pairs closed)
  /// A closing pair of the layout that crossed in the target's neutral face (the upper point
  /// below the lower), by how much (eye distances), now closed at the pair's mean height.
  struct ClosedPair {
    int upper, lower;
    double crossing;
  };
  std::vector<ClosedPair> target_closed_pairs;
  std::vector<std::string> labels;              ///< "neutral", then the known expressions
  Curves curves;
  typename Curves::Parameters sample_t;
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> sketch_canonical;  ///< stroke points, canonical

 private:
  static const ExampleDatabase<Scalar>& checked_database(const ExampleDatabase<Scalar>* db) {
    if (!db || db->size() == 0)
      detail::raise_invalid_argument("database: expected example pairs, got none",
                                     Status::degenerate_input);
    // Every tracked frame is aligned on the stable points (SourceAlignment); pairs aligned only
    // by their neutral's transform keep the head motion between their two photos, which the
    // levels would then take for expression and put on the target.
    if (db->alignment() != ExpressionAlignment::stable_points)
      detail::raise_invalid_argument(
          "database: expected pairs aligned with ExpressionAlignment::stable_points, as the pipeline "
          "aligns the tracked frames (read_example_database does so), got "
          "ExpressionAlignment::neutral_transform",
          Status::invalid_parameter);
    if (db->stable_points() != db->layout().stable_points)
      detail::raise_invalid_argument(
          "database: expected pairs aligned on the layout's stable points, as the pipeline aligns "
          "the tracked frames, got " + std::to_string(db->stable_points().size()) +
              " other points (ExampleDatabase's stable_points argument)",
          Status::invalid_parameter);
    return *db;
  }
  static void check_head_motion_bounds(const HeadMotionBounds& b) {
    const auto bad = [](const char* name, const char* expected, double got) {
      detail::raise_invalid_argument(std::string("head_motion.") + name + ": expected " + expected +
                                         ", got " + std::to_string(got),
                                     Status::invalid_parameter);
    };
    // The neutral frame itself (scale 1, no shift) must be plausible.
    if (!(b.min_scale > 0 && b.min_scale <= 1)) bad("min_scale", "a value in (0, 1]", b.min_scale);
    if (!(b.max_scale >= 1 && netsketch::is_finite(b.max_scale)))
      bad("max_scale", "a finite value >= 1", b.max_scale);
    if (!(b.max_shift > 0 && netsketch::is_finite(b.max_shift)))
      bad("max_shift", "a finite value > 0", b.max_shift);
  }
  static Eigen::Index checked_samples(Eigen::Index m) {
    if (m < 1)
      detail::raise_invalid_argument("curve_samples: expected >= 1, got " + std::to_string(m),
                                     Status::invalid_parameter);
    return m;
  }
};

// Defined out of the class, so not inline: a unit linked with netsketch::compiled then takes it
// from that library instead of compiling it (the `extern template` list at the end).
template <typename Scalar>
TransferContext<Scalar>::TransferContext(const RigInputs<Scalar>& in, const TransferSettings& s)
    : settings(s),
      layout(checked_database(in.database).layout()),
      curves(layout),
      sample_t(Curves::interior_parameters(checked_samples(s.curve_samples))) {
  check_shape("target neutral", in.target_neutral, layout.point_count);
  check_head_motion_bounds(s.head_motion);
  const FramedFace<Scalar> target = in.database->normalize(in.target_neutral, "target neutral");
  target_canonical = target.transform;
  target_neutral = target.face;
  if (s.close_crossed_pairs) close_closing_pairs(s.max_neutral_crossing);
  labels.push_back("neutral");
  for (const std::string& label : in.expression_labels) labels.push_back(label);
  sketch_canonical.resize(2, in.sketch_points.cols());
  if (in.sketch_points.cols() > 0) {
    check_shape("sketch points", in.sketch_points);
    (void)target_canonical.apply(in.sketch_points, sketch_canonical);
  }
}

/// One frame's working state, passed through the levels in order. Sized when a performer is
/// created (each level's make_state); the levels write into it and never resize it.
template <typename Scalar>
struct TransferFrame {
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  Face source;                              ///< the frame, canonical, head motion removed
  Similarity<Scalar, 2> head;               ///< the head motion taken out (canonical)
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> weights;  ///< level 1: b over the known expressions
  Face source_samples, target_samples;      ///< level 1: curve samples U_new, V_new
  Face face;                                ///< the target's expression, canonical (latest level)
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> sketch;  ///< level 3: warped stroke points, canonical
};

#if defined(NETSKETCH_COMPILED_LEVELS)
// A unit linked with netsketch::compiled (CMake) takes these from that library instead of
// compiling its own (src/compiled_setup.cpp; docs/design.md, "Compiled set-up").
extern template TransferContext<float>::TransferContext(const RigInputs<float>&,
                                                        const TransferSettings&);
extern template TransferContext<double>::TransferContext(const RigInputs<double>&,
                                                         const TransferSettings&);
#endif

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
