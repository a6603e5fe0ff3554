/// @file
/// Example pairs generated from the ICT-FaceKit model (io/ict.hpp): random identities, each
/// neutral and showing the six basic expressions, projected to 2D pixel faces.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/random.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/io/example_pair.hpp>
#include <netsketch/io/ict.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The most identities generate_ict_pairs makes. With the six basic expressions an identity is
/// six pairs, 13 KB of faces in double, so this cap is over a gigabyte before a database's own
/// aligned copies: no honest database comes near it (NET needs its K nearest neighbours, tens of
/// people), while a typo (a few extra digits) would otherwise end in an allocation failure.
inline constexpr int ict_max_identities = 100000;

/// One term of an expression recipe: `weight` (in [0, 1]) times the delta of `shape`. A shape
/// name the model lacks means its two halves `shape_L` and `shape_R` (the README's convention:
/// "browDown" is browDown_L + browDown_R, while "jawOpen" is one shape).
struct IctRecipeTerm {
  std::string shape;
  double weight = 1.0;
};

/// A basic expression as a blend of expression deltas, labelled like the pairs it produces.
struct IctRecipe {
  std::string label;
  std::vector<IctRecipeTerm> terms;
};

using IctExpressionRecipes = std::vector<IctRecipe>;

/// The six basic expressions of the data README, exactly (weights in [0, 1]):
/// happiness = mouthSmile + cheekSquint; sadness = browInnerUp + 0.5 browDown + mouthFrown;
/// surprise = browInnerUp + browOuterUp + eyeWide + 0.6 jawOpen; fear = browInnerUp +
/// browOuterUp + eyeWide + mouthStretch + 0.3 jawOpen; anger = browDown + eyeSquint + mouthPress;
/// disgust = noseSneer + mouthShrugUpper + 0.5 (mouthFrown + mouthLowerDown).
inline IctExpressionRecipes ict_basic_expressions() {
  return {
      {"happiness", {{"mouthSmile", 1.0}, {"cheekSquint", 1.0}}},
      {"sadness", {{"browInnerUp", 1.0}, {"browDown", 0.5}, {"mouthFrown", 1.0}}},
      {"surprise",
       {{"browInnerUp", 1.0}, {"browOuterUp", 1.0}, {"eyeWide", 1.0}, {"jawOpen", 0.6}}},
      {"fear",
       {{"browInnerUp", 1.0},
        {"browOuterUp", 1.0},
        {"eyeWide", 1.0},
        {"mouthStretch", 1.0},
        {"jawOpen", 0.3}}},
      {"anger", {{"browDown", 1.0}, {"eyeSquint", 1.0}, {"mouthPress", 1.0}}},
      {"disgust",
       {{"noseSneer", 1.0},
        {"mouthShrugUpper", 1.0},
        {"mouthFrown", 0.5},
        {"mouthLowerDown", 0.5}}},
  };
}

/// How generate_ict_pairs makes identities, expressions and pixels.
struct IctSettings {
  /// Identity weights are N(0, 1) times this. The README: 1.5 to 2 matches the spread of real
  /// faces (unit weights give faces that are all alike).
  double identity_scale = 1.75;
  /// Per identity and expression, each recipe weight is multiplied by a factor drawn uniformly
  /// from [1 - recipe_jitter, 1] (then clamped to [0, 1]). The model is additive: without jitter
  /// every identity would show exactly the same displacements, which favours plain displacement
  /// transfer unfairly. In [0, 1]; 0 gives the recipes' exact weights.
  double recipe_jitter = 0.4;
  /// Pixels between the outer eye corners (points 36, 45) of the model's generic neutral face.
  /// One scale for every generated face, so identities keep their different sizes.
  double eye_distance = 120.0;
  /// Where the generic neutral face's eye midpoint lands, in pixels (a 480 x 480 frame).
  double eye_center_x = 240.0;
  double eye_center_y = 200.0;
  /// The expressions made for every identity, in this order.
  IctExpressionRecipes recipes = ict_basic_expressions();
};

namespace detail {

// A recipe term resolved to the model's deltas (one shape, or its _L and _R halves).
template <typename Scalar>
struct IctResolvedTerm {
  double weight;
  std::vector<const typename IctModel<Scalar>::Shape3*> deltas;
};

template <typename Scalar>
std::vector<std::vector<IctResolvedTerm<Scalar>>> resolve_ict_recipes(
    const IctModel<Scalar>& model, const IctExpressionRecipes& recipes) {
  const auto raise = [](const std::string& what) {
    raise_invalid_argument(what, Status::invalid_parameter);
  };
  std::vector<std::vector<IctResolvedTerm<Scalar>>> resolved;
  std::vector<std::string> labels;
  for (const IctRecipe& recipe : recipes) {
    const std::string who = "ict recipe " + shown(recipe.label);
    if (recipe.label.empty()) raise("ict recipe: expected a label, got an empty one");
    if (std::find(labels.begin(), labels.end(), recipe.label) != labels.end())
      raise(who + ": the label appears twice in the recipes");
    labels.push_back(recipe.label);
    if (recipe.terms.empty()) raise(who + ": expected at least one term, got none");
    std::vector<IctResolvedTerm<Scalar>> terms;
    for (const IctRecipeTerm& term : recipe.terms) {
      if (!(term.weight >= 0.0 && term.weight <= 1.0))
        raise(who + ", term " + shown(term.shape) + ": expected a weight in [0, 1], got " +
              std::to_string(term.weight));
      IctResolvedTerm<Scalar> r{term.weight, {}};
      if (model.has_expression(term.shape)) {
        r.deltas.push_back(&model.expressions.at(term.shape));
      } else {
        const std::string left = term.shape + "_L", right = term.shape + "_R";
        const bool has_left = model.has_expression(left), has_right = model.has_expression(right);
        if (!has_left && !has_right)
          raise(who + ": the ict model " + model.source + " has no shape " + shown(term.shape) +
                " (nor its halves " + shown(left) + ", " + shown(right) + ")");
        if (!has_left || !has_right)
          raise(who + ": the ict model " + model.source + " has no shape " +
                shown(has_left ? right : left) + " (the other half of " + shown(term.shape) +
                ")");
        r.deltas.push_back(&model.expressions.at(left));
        r.deltas.push_back(&model.expressions.at(right));
      }
      terms.push_back(std::move(r));
    }
    resolved.push_back(std::move(terms));
  }
  return resolved;
}

template <typename Scalar>
void check_ict_model(const IctModel<Scalar>& model) {
  const auto check = [&](const char* what, const std::string& which, Eigen::Index cols) {
    if (cols != ict_landmark_count)
      raise_invalid_argument("ict model " + model.source + ": " + what + which + ": expected " +
                                 std::to_string(ict_landmark_count) + " landmarks, got " +
                                 std::to_string(cols),
                             Status::size_mismatch);
  };
  check("neutral", "", model.neutral.cols());
  for (std::size_t j = 0; j < model.identity_modes.size(); ++j)
    check("identity mode ", std::to_string(j), model.identity_modes[j].cols());
  for (const auto& [name, delta] : model.expressions) check("expression ", name, delta.cols());
}

}  // namespace detail

/// Generates `identities` random identities from the ICT model and, for each, one pair per
/// recipe (neutral face, expression face), labelled with the recipe's label; identities are named
/// "ict/000", "ict/001", ... and come in that order, recipes in settings.recipes' order.
///
/// Identity i: weights w_j = identity_scale * N(0, 1) over all identity modes; neutral = model
/// neutral + sum w_j mode_j; each expression = that neutral + sum over the recipe's terms of
/// clamp(weight * U[1 - recipe_jitter, 1], 0, 1) * delta. Faces are projected orthographically
/// (z dropped), y flipped to point down, and scaled and shifted by one similarity for all faces
/// (settings.eye_distance, eye_center_*); x keeps the model's orientation when point 36 (the
/// subject's right outer eye corner) lies at smaller x than point 45, as in the ICT file, and is
/// mirrored otherwise, so point 36 is always image-left of 45 as in dlib's output.
///
/// Deterministic for a seed (std::mt19937_64 with our own uniform and Box-Muller mappings,
/// core/random.hpp). The identities come from one stream and the jitter factors from another,
/// so the neutral faces
/// depend on the seed only: not on how many identities are asked for, nor on the recipes or the
/// jitter; a longer database extends a shorter one.
///
/// Throws netsketch::invalid_argument for: `identities` negative or above ict_max_identities;
/// settings out of their domain
/// (identity_scale < 0, recipe_jitter outside [0, 1], eye_distance <= 0, anything non-finite);
/// a recipe with an empty or repeated label, no terms, a weight outside [0, 1] or a shape the
/// model lacks (naming the missing shape); a model whose shapes are not 3 x 68; coincident outer
/// eye corners; a face with a landmark beyond netsketch::max_coordinate pixels (Status::overflow).
/// Allocates the pairs.
template <typename Scalar = double, typename ModelScalar>
std::vector<ExamplePair<Scalar>> generate_ict_pairs(const IctModel<ModelScalar>& model,
                                                    int identities, std::uint64_t seed,
                                                    const IctSettings& settings = {}) {
  using detail::raise_invalid_argument;
  const auto bad = [](const std::string& what) {
    raise_invalid_argument(what, Status::invalid_parameter);
  };
  if (identities < 0)
    bad("identities: expected a non-negative number, got " + std::to_string(identities));
  if (identities > ict_max_identities)
    bad("identities: expected at most " + std::to_string(ict_max_identities) +
        " (ict_max_identities), got " + std::to_string(identities));
  if (!(settings.identity_scale >= 0.0) || !netsketch::is_finite(settings.identity_scale))
    bad("identity_scale: expected a finite number >= 0, got " +
        std::to_string(settings.identity_scale));
  if (!(settings.recipe_jitter >= 0.0 && settings.recipe_jitter <= 1.0))
    bad("recipe_jitter: expected a number in [0, 1], got " +
        std::to_string(settings.recipe_jitter));
  if (!(settings.eye_distance > 0.0) || !netsketch::is_finite(settings.eye_distance))
    bad("eye_distance: expected a finite number > 0, got " +
        std::to_string(settings.eye_distance));
  if (!netsketch::is_finite(settings.eye_center_x) || !netsketch::is_finite(settings.eye_center_y))
    bad("eye_center: expected finite coordinates");
  detail::check_ict_model(model);
  const auto recipes = detail::resolve_ict_recipes(model, settings.recipes);

  // The pixel similarity, from the generic neutral face.
  const Eigen::Matrix3Xd neutral = model.neutral.template cast<double>();
  const double dx = neutral(0, 45) - neutral(0, 36), dy = neutral(1, 45) - neutral(1, 36);
  const double model_eye_distance = std::hypot(dx, dy);
  const double scale = settings.eye_distance / model_eye_distance;
  if (!(model_eye_distance > 0.0) || !netsketch::is_finite(scale))
    raise_invalid_argument("ict model " + model.source +
                               ": the neutral face's outer eye corners 36 and 45 coincide in the "
                               "image plane, so it has no pixel scale",
                           Status::degenerate_input);
  const double x_sign = dx > 0.0 ? 1.0 : -1.0;  // 36 at image-left, as dlib has it
  const double mid_x = 0.5 * (neutral(0, 36) + neutral(0, 45));
  const double mid_y = 0.5 * (neutral(1, 36) + neutral(1, 45));
  const auto project = [&](const Eigen::Matrix3Xd& face, const std::string& who) {
    Eigen::Matrix<Scalar, 2, Eigen::Dynamic> out(2, face.cols());
    // The pixel limit of the readers applies here, where model units become pixels; checked in
    // double before the cast (a double beyond float's range does not convert).
    for (Eigen::Index j = 0; j < face.cols(); ++j) {
      const double x = settings.eye_center_x + scale * x_sign * (face(0, j) - mid_x);
      const double y = settings.eye_center_y - scale * (face(1, j) - mid_y);
      if (!detail::within_coordinate_limit(x) || !detail::within_coordinate_limit(y))
        raise_invalid_argument("ict model " + model.source + ": " + who + ": landmark " +
                                   std::to_string(j) + " is " + detail::number_pair_text(x, y) +
                                   " in pixels, " + detail::coordinate_limit_text() +
                                   " (the model's values or the settings are too large)",
                               Status::overflow);
      out(0, j) = static_cast<Scalar>(x);
      out(1, j) = static_cast<Scalar>(y);
    }
    return out;
  };

  std::vector<Eigen::Matrix3Xd> modes;
  for (const auto& m : model.identity_modes) modes.push_back(m.template cast<double>());

  std::mt19937_64 rng(seed);
  // A second stream for the jitter (the seed mixed with the golden-ratio constant, as splitmix64
  // does), so that the identities do not depend on the recipes.
  std::mt19937_64 jitter_rng(seed ^ 0x9E3779B97F4A7C15ULL);
  std::vector<ExamplePair<Scalar>> pairs;
  pairs.reserve(static_cast<std::size_t>(identities) * recipes.size());
  Eigen::Matrix3Xd face(3, ict_landmark_count), expression(3, ict_landmark_count);
  for (int i = 0; i < identities; ++i) {
    std::string id = std::to_string(i);
    if (id.size() < 3) id.insert(0, 3 - id.size(), '0');
    const std::string identity = "ict/" + id;
    const std::string origin =
        "ict:" + model.source + " seed " + std::to_string(seed) + " identity " + std::to_string(i);

    face = neutral;
    for (const auto& mode : modes)
      face += (settings.identity_scale * detail::box_muller_normal(rng)) * mode;
    const auto neutral_px = project(face, identity + " neutral");

    for (std::size_t r = 0; r < recipes.size(); ++r) {
      expression = face;
      for (const auto& term : recipes[r]) {
        const double factor = 1.0 - settings.recipe_jitter * detail::uniform01(jitter_rng);
        const double weight = std::clamp(term.weight * factor, 0.0, 1.0);
        for (const auto* delta : term.deltas)
          expression += weight * delta->template cast<double>();
      }
      const std::string& label = settings.recipes[r].label;
      ExamplePair<Scalar> pair;
      pair.identity = identity;
      pair.label = label;
      pair.neutral = neutral_px;
      pair.expression = project(expression, identity + " " + label);
      pair.origin = origin + " " + label;
      pairs.push_back(std::move(pair));
    }
  }
  return pairs;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
