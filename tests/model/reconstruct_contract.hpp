/// @file
/// The per-frame contract the models' reconstruct(input, out) keeps (NET, Blendshapes,
/// MorphableModel, ActiveShapeModel, DisplacementTransfer), written once and run by each model's
/// test file on its own model: any 2 x n output expression works (a Map over an engine's buffer,
/// a block, the input itself), and a bad frame returns its Status and writes nothing.
#pragma once

#include <netsketch/core/shape.hpp>
#include <netsketch/status.hpp>

#include <doctest/doctest.h>

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace netsketch_test {

/// Whether two shapes of one size agree to `tolerance` everywhere (a NaN anywhere disagrees).
template <typename A, typename B>
bool contract_agree(const A& a, const B& b, double tolerance) {
  return ((a.template cast<double>() - b.template cast<double>()).array().abs() <= tolerance).all();
}

/// No model state to compare: for models whose reconstruct keeps none.
struct NoModelState {
  bool operator==(const NoModelState&) const { return true; }
};

/// reconstruct into a plain shape, a Map over an interleaved buffer, a block of a larger matrix
/// (nothing outside the block touched) and in place gives one result. `tolerance`: 0 for the
/// closed-form models; a warm-started solver may differ in the last bits between calls.
template <typename Model, typename Face>
void check_output_forms(Model& model, const Face& input, double tolerance = 0) {
  using S = typename Face::Scalar;
  const Eigen::Index n = input.cols();
  Face expected(2, n);
  REQUIRE(model.reconstruct(input, expected) == netsketch::Status::ok);
  REQUIRE(expected.allFinite());

  std::vector<S> buffer(static_cast<std::size_t>(2 * n), S(-7));
  REQUIRE(model.reconstruct(input, netsketch::map_interleaved(buffer.data(), n)) == netsketch::Status::ok);
  CHECK(contract_agree(netsketch::map_interleaved(buffer.data(), n), expected, tolerance));

  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> big =
      Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>::Constant(4, n + 2, S(-1));
  REQUIRE(model.reconstruct(input, big.block(1, 2, 2, n)) == netsketch::Status::ok);
  CHECK(contract_agree(big.block(1, 2, 2, n), expected, tolerance));
  CHECK((big.row(0).array() == S(-1)).all());
  CHECK((big.row(3).array() == S(-1)).all());
  CHECK((big.block(1, 0, 2, 2).array() == S(-1)).all());

  Face in_place = input;
  REQUIRE(model.reconstruct(in_place, in_place) == netsketch::Status::ok);
  CHECK(contract_agree(in_place, expected, tolerance));
}

/// Bad frames: a NaN, +inf or -inf coordinate (non_finite_input), a point too few (a block of a
/// good frame), an output a point too small, three rows in or out (size_mismatch). Each returns
/// its Status and leaves `out`, and the model's `state()` (its weights or coefficients), as the
/// last good frame left them. `good` is a frame the model reconstructs.
template <typename Model, typename Face, typename State>
void check_bad_frames_change_nothing(Model& model, const Face& good, const State& state) {
  using S = typename Face::Scalar;
  using netsketch::Status;
  const Eigen::Index n = good.cols();
  Face scratch(2, n);
  REQUIRE(model.reconstruct(good, scratch) == Status::ok);
  const auto state_before = state();
  const Face before = Face::Constant(2, n, S(9));
  Face out = before;
  Face nan = good, inf = good, minus_inf = good;
  nan(1, n / 2) = std::numeric_limits<S>::quiet_NaN();
  inf(0, 0) = std::numeric_limits<S>::infinity();
  minus_inf(0, n - 1) = -std::numeric_limits<S>::infinity();
  CHECK(model.reconstruct(nan, out) == Status::non_finite_input);
  CHECK(model.reconstruct(inf, out) == Status::non_finite_input);
  CHECK(model.reconstruct(minus_inf, out) == Status::non_finite_input);
  CHECK(model.reconstruct(good.leftCols(n - 1), out) == Status::size_mismatch);
  Face small(2, n - 1);
  CHECK(model.reconstruct(good, small) == Status::size_mismatch);
  const Eigen::Matrix<S, 3, Eigen::Dynamic> three = Eigen::Matrix<S, 3, Eigen::Dynamic>::Zero(3, n);
  CHECK(model.reconstruct(three, out) == Status::size_mismatch);
  Eigen::Matrix<S, 3, Eigen::Dynamic> three_out = Eigen::Matrix<S, 3, Eigen::Dynamic>::Zero(3, n);
  CHECK(model.reconstruct(good, three_out) == Status::size_mismatch);
  CHECK(out == before);
  CHECK(state() == state_before);
}

/// The same for a model that keeps no state of its own.
template <typename Model, typename Face>
void check_bad_frames_change_nothing(Model& model, const Face& good) {
  check_bad_frames_change_nothing(model, good, [] { return NoModelState{}; });
}

/// A model built by its default constructor reconstructs nothing: not_initialized, `out` kept,
/// into another shape and in place.
template <typename Model, typename Face>
void check_not_initialized(Model& empty, const Face& frame) {
  Face out = Face::Constant(2, frame.cols(), typename Face::Scalar(9));
  const Face before = out;
  CHECK(empty.reconstruct(frame, out) == netsketch::Status::not_initialized);
  CHECK(empty.reconstruct(out, out) == netsketch::Status::not_initialized);
  CHECK(out == before);
}

}  // namespace netsketch_test
