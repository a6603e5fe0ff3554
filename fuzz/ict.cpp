// libFuzzer target for read_ict_model, and generate_ict_pairs on whatever model it accepts.
// Expected outcomes: netsketch::parse_error from the reader; netsketch::invalid_argument from the
// generator (a model whose eye corners coincide, values that overflow in pixels). Anything else
// crashes.
// On success: every shape is 3 x 68 and finite, identity modes exist; the generated pairs have
// the asked-for count, 68 finite points per face, and the same neutral for each identity.
#include <netsketch/core/shape.hpp>
#include <netsketch/io/ict_pairs.hpp>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"

namespace {

bool good_shape(const Eigen::Matrix3Xd& s) {
  return s.cols() == netsketch::ict_landmark_count && netsketch::all_finite(s);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = netsketch_fuzz::text(data, size);
  netsketch::IctModel<> model;
  try {
    std::istringstream in(text);
    model = netsketch::read_ict_model(in, "fuzz_ict.txt");
  } catch (const netsketch::parse_error&) {
    return 0;
  }
  NETSKETCH_FUZZ_CHECK(good_shape(model.neutral));
  NETSKETCH_FUZZ_CHECK(!model.identity_modes.empty());
  for (const auto& m : model.identity_modes) NETSKETCH_FUZZ_CHECK(good_shape(m));
  for (const auto& [name, delta] : model.expressions) {
    NETSKETCH_FUZZ_CHECK(!name.empty());
    NETSKETCH_FUZZ_CHECK(good_shape(delta));
  }

  // Recipes from the shapes the model has (the basic six usually need shapes a mutated file
  // lacks), so that generation itself gets fuzzed.
  netsketch::IctSettings settings;
  settings.recipes.clear();
  for (const auto& [name, delta] : model.expressions) {
    (void)delta;
    if (settings.recipes.size() == 3) break;
    settings.recipes.push_back({name, {{name, 0.5}}});
  }
  // No expression rows: generation still checks and projects the neutral faces, and makes no
  // pairs.
  std::vector<netsketch::ExamplePair<>> pairs;
  try {
    pairs = netsketch::generate_ict_pairs(model, 2, size, settings);
  } catch (const netsketch::invalid_argument&) {
    return 0;
  }
  const std::size_t per_identity = settings.recipes.size();
  NETSKETCH_FUZZ_CHECK(pairs.size() == 2 * per_identity);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    NETSKETCH_FUZZ_CHECK(p.identity == (i < per_identity ? "ict/000" : "ict/001"));
    NETSKETCH_FUZZ_CHECK(p.neutral.cols() == 68 && p.expression.cols() == 68);
    NETSKETCH_FUZZ_CHECK(netsketch::all_finite(p.neutral) && netsketch::all_finite(p.expression));
    NETSKETCH_FUZZ_CHECK(p.neutral == pairs[i - i % per_identity].neutral);
  }

  // The generic face (no identity weights) has the subject's right eye corner image-left of the
  // left one, or level with it, whatever the model's x axis: the projection mirrors x when
  // needed, and rounding is monotonic.
  settings.identity_scale = 0.0;
  if (!settings.recipes.empty()) {
    // The generic face is not one of the random identities above: it may be the one that
    // projects beyond the pixel limit (netsketch::max_coordinate), a refusal like any other.
    std::vector<netsketch::ExamplePair<>> generic;
    try {
      generic = netsketch::generate_ict_pairs(model, 1, size, settings);
    } catch (const netsketch::invalid_argument&) {
      return 0;
    }
    NETSKETCH_FUZZ_CHECK(generic.front().neutral(0, 36) <= generic.front().neutral(0, 45));
  }
  return 0;
}
