/// @file
/// FaceParameters: an animated face as the parameters other rigs read, so a netsketch rig can
/// drive a Live2D model or an ARKit-style blendshape rig too: the Live2D (Cubism) standard
/// parameters and the ARKit blendshape names that map cleanly, each measured on the face against
/// its own neutral (docs/design.md, "Parameters out").
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// One frame's parameters. "Left" and "right" are the face's own (iBUG 68's left eye is 42-47,
/// on the image's right for a face looking at the camera). At the neutral every parameter is 0
/// except the eyes' openness, 1.
struct FaceParameters {
  // Live2D standard parameters (Cubism's IDs and default ranges).
  float angle_x = 0;       ///< ParamAngleX, degrees -30..30: the head turned, + towards the image's right
  float angle_y = 0;       ///< ParamAngleY, degrees -30..30: the head tilted, + up
  float angle_z = 0;       ///< ParamAngleZ, degrees -30..30: the head rolled, + clockwise in the image
  float eye_l_open = 1;    ///< ParamEyeLOpen, 0 (closed) .. 1 (as at rest)
  float eye_r_open = 1;    ///< ParamEyeROpen
  float brow_l_y = 0;      ///< ParamBrowLY, -1 (lowered) .. 1 (raised)
  float brow_r_y = 0;      ///< ParamBrowRY
  float mouth_open_y = 0;  ///< ParamMouthOpenY, 0 (as at rest) .. 1 (wide open)
  float mouth_form = 0;    ///< ParamMouthForm, -1 (corners down) .. 1 (a smile)
  // ARKit blendshapes, 0..1.
  float jaw_open = 0;
  float mouth_smile_left = 0, mouth_smile_right = 0;
  float brow_inner_up = 0;
  float brow_down_left = 0, brow_down_right = 0;
  float eye_blink_left = 0, eye_blink_right = 0;
};

/// The parameters' names, in the order of to_values(): what a VMC or OSC receiver is sent.
inline constexpr std::array<std::string_view, 17> face_parameter_names{
    "ParamAngleX", "ParamAngleY", "ParamAngleZ", "ParamEyeLOpen", "ParamEyeROpen", "ParamBrowLY",
    "ParamBrowRY", "ParamMouthOpenY", "ParamMouthForm", "jawOpen", "mouthSmileLeft",
    "mouthSmileRight", "browInnerUp", "browDownLeft", "browDownRight", "eyeBlinkLeft",
    "eyeBlinkRight"};

/// Where the ARKit names start in face_parameter_names (the Live2D ones come first; their angles
/// are degrees, the rest 0..1 or -1..1).
inline constexpr std::size_t first_arkit_parameter = 9;

/// The parameters as values, in face_parameter_names' order.
inline std::array<float, 17> to_values(const FaceParameters& p) noexcept {
  return {p.angle_x, p.angle_y, p.angle_z, p.eye_l_open, p.eye_r_open, p.brow_l_y, p.brow_r_y,
          p.mouth_open_y, p.mouth_form, p.jaw_open, p.mouth_smile_left, p.mouth_smile_right,
          p.brow_inner_up, p.brow_down_left, p.brow_down_right, p.eye_blink_left, p.eye_blink_right};
}

/// How far from the neutral a parameter reaches its full value, in eye distances (IOD, |p36 -
/// p45|). The defaults come from the shipped tracks and the London smiles (docs/design.md,
/// "Parameters out", has the figures).
struct FaceParameterScales {
  double mouth_open = 0.2;   ///< inner lips' gap |p62 - p66| grown by this: MouthOpenY, jawOpen 1
  double corner_lift = 0.08; ///< a mouth corner risen by this towards the nose's base (33): a smile of 1
  double brow_raise = 0.08;  ///< a brow's middle (19, 24) risen over its eye's corners: BrowY 1
  double nose_depth = 0.4;   ///< the nose tip's depth in front of the eye corners (for the angles)
};

/// The parameters of faces of one identity (iBUG 68, 2 x 68, pixels or any units, head motion
/// in them or not): built once on that face's neutral, then measure() per frame.
class FaceParameterizer {
 public:
  /// Offline: the neutral's measures (every parameter's zero). Throws netsketch::invalid_argument
  /// for a neutral that is not 68 finite points with distinct eye corners and open eyes, or a
  /// scale that is not positive.
  template <typename D>
  explicit FaceParameterizer(const Eigen::MatrixBase<D>& neutral, const FaceParameterScales& scales = {})
      : scales_(scales) {
    if (!(scales.mouth_open > 0 && scales.corner_lift > 0 && scales.brow_raise > 0 && scales.nose_depth > 0) ||
        !netsketch::is_finite(scales.mouth_open + scales.corner_lift + scales.brow_raise + scales.nose_depth))
      detail::raise_invalid_argument("FaceParameterizer: scales: expected finite values > 0", Status::invalid_parameter);
    const Status s = raw(neutral, neutral_);
    if (s != Status::ok)
      detail::raise_invalid_argument(std::string("FaceParameterizer: neutral: expected 68 finite points with "
                                                 "distinct eye corners (") + to_string(s) + ")",
                                     s);
    // The eyes' openness is measured against the neutral's: closed there, it has no scale.
    if (!(neutral_.eye_l > 0 && neutral_.eye_r > 0))
      detail::raise_invalid_argument("FaceParameterizer: neutral: expected open eyes (the lids' gaps are the "
                                     "openness's scale), got a closed eye",
                                     Status::degenerate_input);
  }

  /// Per frame: the face's parameters against the neutral, each clamped to its range. Returns
  /// size_mismatch (not 2 x 68), non_finite_input or degenerate_input (coincident eye corners)
  /// with `out` untouched. Never allocates, never throws.
  template <typename D>
  [[nodiscard]] Status measure(const Eigen::MatrixBase<D>& face, FaceParameters& out) const noexcept {
    Raw m;
    const Status s = raw(face, m);
    if (s != Status::ok) return s;
    FaceParameters p;
    p.angle_z = angle(m.roll - neutral_.roll);
    p.angle_x = angle(degrees(std::asin(std::clamp((m.nose_x - neutral_.nose_x) / scales_.nose_depth, -1.0, 1.0))));
    p.angle_y = angle(degrees(std::asin(std::clamp(-(m.nose_y - neutral_.nose_y) / scales_.nose_depth, -1.0, 1.0))));
    p.eye_l_open = unit(m.eye_l / neutral_.eye_l);
    p.eye_r_open = unit(m.eye_r / neutral_.eye_r);
    p.eye_blink_left = 1 - p.eye_l_open;
    p.eye_blink_right = 1 - p.eye_r_open;
    const double brow_l = (m.brow_l - neutral_.brow_l) / scales_.brow_raise;
    const double brow_r = (m.brow_r - neutral_.brow_r) / scales_.brow_raise;
    p.brow_l_y = signed_unit(brow_l);
    p.brow_r_y = signed_unit(brow_r);
    p.brow_down_left = unit(-brow_l);
    p.brow_down_right = unit(-brow_r);
    p.brow_inner_up = unit((m.inner_brows - neutral_.inner_brows) / scales_.brow_raise);
    p.mouth_open_y = unit((m.mouth_open - neutral_.mouth_open) / scales_.mouth_open);
    p.jaw_open = p.mouth_open_y;
    const double lift_l = (m.lift_l - neutral_.lift_l) / scales_.corner_lift;
    const double lift_r = (m.lift_r - neutral_.lift_r) / scales_.corner_lift;
    p.mouth_smile_left = unit(lift_l);
    p.mouth_smile_right = unit(lift_r);
    p.mouth_form = signed_unit((lift_l + lift_r) / 2);
    out = p;
    return Status::ok;
  }

 private:
  // A face's measures, over its IOD: the quantities the parameters compare with the neutral's.
  struct Raw {
    double roll = 0;                 // the eye line's angle, degrees (image y down: clockwise +)
    double nose_x = 0, nose_y = 0;   // the nose tip (30) from the eye corners' midpoint
    double eye_l = 0, eye_r = 0;     // each eye's lid gap
    double brow_l = 0, brow_r = 0;   // each brow's middle over its eye corners, + up
    double inner_brows = 0;          // the inner brow ends (21, 22) over the inner eye corners, + up
    double mouth_open = 0;           // |p62 - p66|
    double lift_l = 0, lift_r = 0;   // each mouth corner over the nose's base, + up
  };

  template <typename D>
  static Status raw(const Eigen::MatrixBase<D>& f, Raw& m) noexcept {
    if (f.rows() != 2 || f.cols() != 68) return Status::size_mismatch;
    for (Eigen::Index j = 0; j < 68; ++j)
      if (!netsketch::is_finite(double(f(0, j))) || !netsketch::is_finite(double(f(1, j)))) return Status::non_finite_input;
    const auto p = [&](int i) { return Eigen::Vector2d(double(f(0, i)), double(f(1, i))); };
    const Eigen::Vector2d eye_line = p(45) - p(36);
    const double iod = eye_line.norm();
    if (!(iod > 0) || !netsketch::is_finite(iod)) return Status::degenerate_input;
    // The measures along the face's own axes (its eye line and the normal to it), so a roll of the
    // head is not taken for a raised brow or a smile.
    const Eigen::Vector2d across = eye_line / iod, down(-across.y(), across.x());
    const Eigen::Vector2d eyes = (p(36) + p(45)) / 2;
    const auto height = [&](int i) { return -p(i).dot(down) / iod; };  // + up, in IOD
    m.roll = degrees(std::atan2(eye_line.y(), eye_line.x()));
    m.nose_x = (p(30) - eyes).dot(across) / iod;
    m.nose_y = (p(30) - eyes).dot(down) / iod;
    m.eye_r = ((p(37) - p(41)).norm() + (p(38) - p(40)).norm()) / 2 / iod;
    m.eye_l = ((p(43) - p(47)).norm() + (p(44) - p(46)).norm()) / 2 / iod;
    // Over the eye corners, which neither a blink nor a squint moves (the lids would).
    m.brow_r = height(19) - (height(36) + height(39)) / 2;
    m.brow_l = height(24) - (height(42) + height(45)) / 2;
    m.inner_brows = (height(21) + height(22)) / 2 - (height(39) + height(42)) / 2;
    m.mouth_open = (p(62) - p(66)).norm() / iod;
    // Over the nose's base (33), which the jaw does not move (the lower lip would: an open
    // mouth is not a smile).
    m.lift_r = height(48) - height(33);
    m.lift_l = height(54) - height(33);
    return Status::ok;
  }

  static double degrees(double radians) noexcept { return radians * 57.29577951308232; }
  static float angle(double deg) noexcept { return float(std::clamp(deg, -30.0, 30.0)); }
  static float unit(double v) noexcept { return float(std::clamp(netsketch::is_finite(v) ? v : 0.0, 0.0, 1.0)); }
  static float signed_unit(double v) noexcept { return float(std::clamp(v, -1.0, 1.0)); }

  FaceParameterScales scales_;
  Raw neutral_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
