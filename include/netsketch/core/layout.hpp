/// @file
/// Landmark layouts as data: components, structure curves and alignment points (iBUG 68 built in).
#pragma once

#include <array>
#include <cstddef>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/mean_face.hpp>
#include <netsketch/detail/report.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

// A layout is plain data rather than code (eos's landmark mappers are the model): an 80-point ASM
// scheme or a MediaPipe subset is described by filling in another Layout, and everything
// downstream (alignment, structure curves, components) reads indices from here.
//
// "Right" and "left" are the subject's: the right eye is on the image's left in a frontal photo.

/// A facial component of the paper's level 2: a named set of landmark indices, independent of
/// the other components. Order within `points` is the layout's own and carries no meaning.
struct Component {
  std::string name;
  std::vector<int> points;
};

/// The parabola model of a structure curve (the paper's level 1).
enum class CurveKind {
  single_parabola,  ///< one arc through both end points (brows, nose base, jaw)
  double_parabola,  ///< an upper and a lower arc sharing both end points (eyes, lips)
};

/// A structure curve: two end points and the interior points the parabola is fitted through.
///
/// Ordering convention (the one every consumer may rely on): `ends[0]` is the end point on the
/// image's left in a frontal face (the subject's right), `ends[1]` the one on the image's right,
/// and every interior list runs from `ends[0]` towards `ends[1]`. A double parabola's two arcs thus
/// share one parameter direction; for the lower arcs this is the reverse of the iBUG contour order
/// (the right eye's lower arc is 41, 40, not 40, 41; the outer mouth's is 59 ... 55).
struct StructureCurve {
  std::string name;
  CurveKind kind = CurveKind::single_parabola;
  std::array<int, 2> ends{{0, 0}};
  /// Interior points of a single parabola, or of a double parabola's upper arc.
  std::vector<int> upper;
  /// Interior points of a double parabola's lower arc; empty for a single parabola.
  std::vector<int> lower;
};

/// A landmark scheme: how many points, which components and curves they form, and which two
/// points align faces (the paper aligns by the outer eye corners).
struct Layout {
  std::string name;
  int point_count = 0;
  std::vector<Component> components;
  std::vector<StructureCurve> curves;
  /// Outer eye corners: [0] the subject's right eye (image left), [1] the subject's left eye.
  std::array<int, 2> eye_corners{{0, 0}};
  /// Point pairs a closed feature brings together, {upper, lower} (image y grows downwards): a
  /// closed mouth's inner lips, a closed eye's lids. In a plausible face the upper point is not
  /// below the lower one; a landmark fit of a closed mouth often crosses them by a pixel or two,
  /// which folds a sketch's strokes between them once the mouth opens (TransferContext takes
  /// such a neutral face as closed there).
  std::vector<std::array<int, 2>> closing_pairs;
  /// A mean face in 3D, one vertex per point, in image axes (x to the image's right, y down, z
  /// away from the camera; any unit): the depth a 2D tracker's points lack, which a 3D head pose
  /// (HeadPoseFit::rotation_3d) needs to take a head turned out of the image plane out of the
  /// expression. Empty: the layout has none, and only the 2D similarity can align its frames.
  std::vector<std::array<double, 3>> mean_face;
  /// The points a 3D head pose is fitted to (with mean_face): points an expression hardly moves,
  /// at different depths, so that a turn shows in how they shift against each other.
  std::vector<int> pose_points;
  /// The points an expression moves least, which the 2D similarity of a frame (or of a photo
  /// pair, ExpressionAlignment::stable_points) is fitted on. Empty, or at least 2 distinct points.
  std::vector<int> stable_points;
};

namespace detail {

inline std::vector<int> index_range(int first, int last) {
  std::vector<int> v;
  v.reserve(static_cast<std::size_t>(last - first + 1));
  for (int i = first; i <= last; ++i) v.push_back(i);
  return v;
}

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

inline std::string range_text(int count) { return "[0, " + std::to_string(count) + ")"; }

/// Index `i` repeated within `list`, or -1. Quadratic, allocation-free: lists are a few dozen long.
inline int first_repeat(const std::vector<int>& list) noexcept {
  for (std::size_t a = 0; a < list.size(); ++a)
    for (std::size_t b = a + 1; b < list.size(); ++b)
      if (list[a] == list[b]) return list[a];
  return -1;
}

/// Checks one index list for range and uniqueness. `prefix()` builds the start of the message
/// ("layout 'ibug68': component 'nose': "); it runs only when a message is wanted.
template <typename Prefix, typename Report>
Status check_index_list(const Prefix& prefix, const char* list_name, const std::vector<int>& list,
                        int count, Report& report) {
  for (int i : list)
    if (i < 0 || i >= count) {
      report(Status::invalid_parameter, [&] {
        return prefix() + list_name + " index " + std::to_string(i) + " out of range " +
               range_text(count);
      });
      return Status::invalid_parameter;
    }
  if (const int r = first_repeat(list); r >= 0) {
    report(Status::invalid_parameter,
           [&] { return prefix() + list_name + " index " + std::to_string(r) + " appears twice"; });
    return Status::invalid_parameter;
  }
  return Status::ok;
}

/// mean_face and pose_points: none, or one finite vertex per point and at least 4 pose points
/// (a 3D pose has 6 unknowns, each point gives 2 equations).
template <typename Prefix, typename Report>
Status check_mean_face(const Layout& layout, const Prefix& prefix, Report& report) {
  const std::size_t n = static_cast<std::size_t>(layout.point_count);
  if (layout.mean_face.empty() && layout.pose_points.empty()) return Status::ok;
  if (layout.mean_face.size() != n) {
    report(Status::invalid_parameter, [&] {
      return prefix() + "mean_face: expected 0 or " + std::to_string(n) + " vertices, got " +
             std::to_string(layout.mean_face.size());
    });
    return Status::invalid_parameter;
  }
  for (std::size_t j = 0; j < n; ++j)
    for (double c : layout.mean_face[j])
      if (!is_finite(c)) {
        report(Status::invalid_parameter,
               [&] { return prefix() + "mean_face: vertex " + std::to_string(j) + " is not finite"; });
        return Status::invalid_parameter;
      }
  if (layout.pose_points.size() < 4) {
    report(Status::invalid_parameter, [&] {
      return prefix() + "pose_points: expected at least 4 with a mean_face, got " +
             std::to_string(layout.pose_points.size());
    });
    return Status::invalid_parameter;
  }
  return check_index_list(prefix, "pose_points", layout.pose_points, layout.point_count, report);
}

/// The one implementation behind validate_layout and check_layout.
template <typename Report>
Status check_layout_impl(const Layout& layout, Report report) {
  // Messages start with the layout's name: a program may load several schemes. The prefix is a
  // lambda so that the noexcept validator never builds it.
  const auto prefix = [&] { return "layout " + quoted(layout.name) + ": "; };
  const int n = layout.point_count;
  if (n <= 0) {
    report(Status::invalid_parameter, [&] {
      return prefix() + "point_count: expected a positive number, got " + std::to_string(n);
    });
    return Status::invalid_parameter;
  }

  for (std::size_t c = 0; c < layout.components.size(); ++c) {
    const Component& comp = layout.components[c];
    if (comp.name.empty()) {
      report(Status::invalid_parameter,
             [&] { return prefix() + "component " + std::to_string(c) + ": empty name"; });
      return Status::invalid_parameter;
    }
    for (std::size_t d = 0; d < c; ++d)
      if (layout.components[d].name == comp.name) {
        report(Status::invalid_parameter,
               [&] { return prefix() + "component " + quoted(comp.name) + " is defined twice"; });
        return Status::invalid_parameter;
      }
    if (comp.points.empty()) {
      report(Status::invalid_parameter,
             [&] { return prefix() + "component " + quoted(comp.name) + ": no points"; });
      return Status::invalid_parameter;
    }
    const auto comp_prefix = [&] { return prefix() + "component " + quoted(comp.name) + ": "; };
    if (const Status s = check_index_list(comp_prefix, "point", comp.points, n, report);
        s != Status::ok)
      return s;
  }

  for (std::size_t k = 0; k < layout.curves.size(); ++k) {
    const StructureCurve& curve = layout.curves[k];
    if (curve.name.empty()) {
      report(Status::invalid_parameter,
             [&] { return prefix() + "curve " + std::to_string(k) + ": empty name"; });
      return Status::invalid_parameter;
    }
    for (std::size_t d = 0; d < k; ++d)
      if (layout.curves[d].name == curve.name) {
        report(Status::invalid_parameter,
               [&] { return prefix() + "curve " + quoted(curve.name) + " is defined twice"; });
        return Status::invalid_parameter;
      }
    const auto curve_prefix = [&] { return prefix() + "curve " + quoted(curve.name) + ": "; };
    for (int e : curve.ends)
      if (e < 0 || e >= n) {
        report(Status::invalid_parameter, [&] {
          return curve_prefix() + "end point index " + std::to_string(e) + " out of range " +
                 range_text(n);
        });
        return Status::invalid_parameter;
      }
    if (curve.ends[0] == curve.ends[1]) {
      report(Status::invalid_parameter, [&] {
        return curve_prefix() + "end points coincide (both are index " +
               std::to_string(curve.ends[0]) + ")";
      });
      return Status::invalid_parameter;
    }
    const bool is_double = curve.kind == CurveKind::double_parabola;
    if (curve.upper.empty()) {
      // A parabola through its two end points has one more parameter to fit: at least one interior
      // point per arc.
      report(Status::invalid_parameter, [&] {
        return curve_prefix() + (is_double ? "upper arc" : "single parabola") +
               " has no interior points";
      });
      return Status::invalid_parameter;
    }
    if (is_double && curve.lower.empty()) {
      report(Status::invalid_parameter,
             [&] { return curve_prefix() + "lower arc has no interior points"; });
      return Status::invalid_parameter;
    }
    if (!is_double && !curve.lower.empty()) {
      report(Status::invalid_parameter, [&] {
        return curve_prefix() + "a single parabola has no lower arc, got " +
               std::to_string(curve.lower.size()) + " lower points";
      });
      return Status::invalid_parameter;
    }
    const std::pair<const char*, const std::vector<int>*> arcs[2] = {
        {is_double ? "upper arc" : "interior", &curve.upper}, {"lower arc", &curve.lower}};
    for (const auto& arc : arcs) {
      for (int i : *arc.second) {
        if (i < 0 || i >= n) {
          report(Status::invalid_parameter, [&] {
            return curve_prefix() + arc.first + " index " + std::to_string(i) + " out of range " +
                   range_text(n);
          });
          return Status::invalid_parameter;
        }
        if (i == curve.ends[0] || i == curve.ends[1]) {
          report(Status::invalid_parameter, [&] {
            return curve_prefix() + arc.first + " index " + std::to_string(i) +
                   " is also an end point";
          });
          return Status::invalid_parameter;
        }
      }
    }
    // Interior points are unique across both arcs: a point on both arcs would be a third
    // shared point, which a double parabola does not have.
    for (std::size_t a = 0; a < curve.upper.size() + curve.lower.size(); ++a) {
      const auto at = [&](std::size_t q) {
        return q < curve.upper.size() ? curve.upper[q] : curve.lower[q - curve.upper.size()];
      };
      for (std::size_t b = a + 1; b < curve.upper.size() + curve.lower.size(); ++b)
        if (at(a) == at(b)) {
          report(Status::invalid_parameter, [&] {
            return curve_prefix() + "interior index " + std::to_string(at(a)) + " appears twice";
          });
          return Status::invalid_parameter;
        }
    }
  }

  for (int e : layout.eye_corners)
    if (e < 0 || e >= n) {
      report(Status::invalid_parameter, [&] {
        return prefix() + "eye_corners: index " + std::to_string(e) + " out of range " +
               range_text(n);
      });
      return Status::invalid_parameter;
    }
  if (layout.eye_corners[0] == layout.eye_corners[1]) {
    report(Status::invalid_parameter, [&] {
      return prefix() + "eye_corners: both are index " + std::to_string(layout.eye_corners[0]);
    });
    return Status::invalid_parameter;
  }
  for (const auto& pair : layout.closing_pairs) {
    for (int e : pair)
      if (e < 0 || e >= n) {
        report(Status::invalid_parameter, [&] {
          return prefix() + "closing_pairs: index " + std::to_string(e) + " out of range " + range_text(n);
        });
        return Status::invalid_parameter;
      }
    if (pair[0] == pair[1]) {
      report(Status::invalid_parameter, [&] {
        return prefix() + "closing_pairs: a pair of index " + std::to_string(pair[0]) + " with itself";
      });
      return Status::invalid_parameter;
    }
  }
  if (const Status s = check_index_list(prefix, "stable_points", layout.stable_points, n, report); s != Status::ok)
    return s;
  if (layout.stable_points.size() == 1) {
    // One point fixes no rotation or scale: every similarity fit on it would fail.
    report(Status::invalid_parameter, [&] {
      return prefix() + "stable_points: expected none or at least 2 points, got 1 (index " +
             std::to_string(layout.stable_points[0]) + ")";
    });
    return Status::invalid_parameter;
  }
  return check_mean_face(layout, prefix, report);
}

}  // namespace detail

/// Validator: `ok`, or `invalid_parameter` when an index is out of [0, point_count), repeated
/// within a component or a curve, an interior point repeats an end point, a curve's end points
/// coincide, an arc has no interior points, a single parabola has a lower arc, a name is empty or
/// defined twice, the eye corners coincide, stable_points has one point or a bad or repeated
/// index, or mean_face is neither empty nor one finite vertex per point with at least 4 valid
/// pose_points. Points shared between components are allowed
/// (other schemes need that). Never allocates, never throws.
inline Status validate_layout(const Layout& layout) noexcept {
  return detail::check_layout_impl(layout, detail::IgnoreIssue{});
}

/// Throwing check for offline code, the same rules as validate_layout. Throws
/// netsketch::invalid_argument whose message names the layout, the component or curve and the bad
/// index ("layout 'ibug68': curve 'jaw': end point index 70 out of range [0, 68)"). Allocates only
/// to build that message.
inline void check_layout(const Layout& layout) {
  (void)detail::check_layout_impl(layout, detail::RaiseIssue{});
}

/// The component called `name`, or nullptr. Never allocates, never throws.
inline const Component* find_component(const Layout& layout, std::string_view name) noexcept {
  for (const Component& c : layout.components)
    if (c.name == name) return &c;
  return nullptr;
}

/// The structure curve called `name`, or nullptr. Never allocates, never throws.
inline const StructureCurve* find_curve(const Layout& layout, std::string_view name) noexcept {
  for (const StructureCurve& c : layout.curves)
    if (c.name == name) return &c;
  return nullptr;
}

/// The iBUG / Multi-PIE 68-point layout, 0-based (what dlib's shape predictor produces).
///
/// Components (level 2), in this order: right_eye 36-41, left_eye 42-47, right_brow 17-21,
/// left_brow 22-26, nose 27-35, mouth 48-67, face_contour 0-16; together they cover every point
/// exactly once.
/// Curves (level 1), in this order, interior lists running from ends[0] to ends[1]:
/// single parabolas right_brow (17, 21; 18-20), left_brow (22, 26; 23-25), nose_base
/// (31, 35; 32-34), jaw (0, 16; 1-15); double parabolas right_eye (36, 39; upper 37, 38; lower
/// 41, 40), left_eye (42, 45; upper 43, 44; lower 47, 46), outer_mouth (48, 54; upper 49-53;
/// lower 59, 58, 57, 56, 55), inner_mouth (60, 64; upper 61-63; lower 67, 66, 65).
/// Eye corners for alignment: 36, 45. stable_points: the nose bridge 27-30 and the eye corners
/// 36, 39, 42, 45. mean_face: ICT-FaceKit's generic neutral (core/mean_face.hpp); pose_points
/// the stable points and 0, 1, 15, 16. Allocates (it builds the vectors); throws only
/// std::bad_alloc.
inline Layout ibug68() {
  using detail::index_range;
  Layout l;
  l.name = "ibug68";
  l.point_count = 68;
  l.components = {
      {"right_eye", index_range(36, 41)},   {"left_eye", index_range(42, 47)},
      {"right_brow", index_range(17, 21)},  {"left_brow", index_range(22, 26)},
      {"nose", index_range(27, 35)},        {"mouth", index_range(48, 67)},
      {"face_contour", index_range(0, 16)},
  };
  const auto single = [](const char* name, int a, int b, std::vector<int> interior) {
    return StructureCurve{name, CurveKind::single_parabola, {{a, b}}, std::move(interior), {}};
  };
  const auto dbl = [](const char* name, int a, int b, std::vector<int> up, std::vector<int> low) {
    return StructureCurve{
        name, CurveKind::double_parabola, {{a, b}}, std::move(up), std::move(low)};
  };
  l.curves = {
      single("right_brow", 17, 21, index_range(18, 20)),
      single("left_brow", 22, 26, index_range(23, 25)),
      single("nose_base", 31, 35, index_range(32, 34)),
      single("jaw", 0, 16, index_range(1, 15)),
      dbl("right_eye", 36, 39, {37, 38}, {41, 40}),
      dbl("left_eye", 42, 45, {43, 44}, {47, 46}),
      dbl("outer_mouth", 48, 54, index_range(49, 53), {59, 58, 57, 56, 55}),
      dbl("inner_mouth", 60, 64, {61, 62, 63}, {67, 66, 65}),
  };
  l.eye_corners = {{36, 45}};
  // Inner lips 61-63 over 67-65; upper lids 37, 38 over 41, 40 and 43, 44 over 47, 46.
  l.closing_pairs = {{{61, 67}}, {{62, 66}}, {{63, 65}}, {{37, 41}}, {{38, 40}}, {{43, 47}}, {{44, 46}}};
  // ICT-FaceKit's generic neutral, turned into image axes (its y is up, its z towards the camera).
  for (const auto& v : ibug68_ict_neutral()) l.mean_face.push_back({{v[0], -v[1], -v[2]}});
  // The nose bridge and the eye corners (the 2D alignment's stable points) and the contour at the
  // ears (0, 1, 15, 16): the ears lie about 5 cm behind the outer eye corners, so a turn moves them
  // against the eyes by far more than the bridge alone shows, and no expression moves them. The
  // nose base is left out: a smile lifts it, and a fit to it took the smile for a nod
  // (docs/results.md section 6, "Head pose").
  l.stable_points = {27, 28, 29, 30, 36, 39, 42, 45};
  l.pose_points = l.stable_points;
  l.pose_points.insert(l.pose_points.end(), {0, 1, 15, 16});
  return l;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
