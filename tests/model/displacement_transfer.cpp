// Tests for model/displacement_transfer.hpp (Blanz's baseline): the closed form on real London
// faces, identity for a neutral source frame, agreement with the Offset policy, outputs into
// Maps and blocks, and every invalid input.
#include <doctest/doctest.h>

#include <netsketch/deformation/offset.hpp>
#include <netsketch/model/displacement_transfer.hpp>
#include <netsketch/model/evaluation.hpp>

#include <Eigen/Core>

#include <limits>
#include <string>

#include "model/london_smiles.hpp"
#include "model/reconstruct_contract.hpp"
#include "test_errors.hpp"

namespace {
using netsketch::DisplacementTransfer;
using netsketch::Status;
using netsketch_test::message_of;
template <typename S>
using BlanzPoints = Eigen::Matrix<S, 2, Eigen::Dynamic>;
}  // namespace

TEST_CASE_TEMPLATE("model/displacement_transfer: the closed form on real London faces", S, float,
                   double) {
  const auto& smiles = netsketch_test::london_smiles();
  const auto ids = netsketch_test::london_ids();
  const double tol = std::is_same<S, float>::value ? 1e-4 : 1e-12;
  for (std::size_t i = 0; i + 1 < ids.size(); i += 9) {
    // Source: one identity's aligned neutral and smile; target: the next identity's neutral.
    const auto source = smiles.of_identity(ids[i]);
    const auto target = smiles.of_identity(ids[i + 1]);
    const BlanzPoints<S> sn = source.neutral(0).cast<S>(), se = source.expression(0).cast<S>();
    const BlanzPoints<S> tn = target.neutral(0).cast<S>();
    const DisplacementTransfer<S> blanz(tn, sn);
    CHECK(blanz.points() == 68);
    BlanzPoints<S> out(2, 68);
    REQUIRE(blanz.reconstruct(se, out) == Status::ok);
    // Per landmark, in long double: target neutral plus the source's displacement.
    for (Eigen::Index j = 0; j < 68; ++j)
      for (Eigen::Index r = 0; r < 2; ++r) {
        const long double expected = static_cast<long double>(tn(r, j)) +
                                     (static_cast<long double>(se(r, j)) - sn(r, j));
        CHECK(std::abs(double(out(r, j) - expected)) <= tol);
      }
    // The displacement is the source's exactly, so the output's change from its neutral is too.
    CHECK(((out - tn) - (se - sn)).cwiseAbs().maxCoeff() <= S(tol));
    // A neutral source frame leaves the target exactly neutral.
    REQUIRE(blanz.reconstruct(sn, out) == Status::ok);
    CHECK(out == tn);
    // The Offset policy learned on the source and applied to the target: the same transfer.
    const netsketch::Offset<S> offset(sn);
    auto ws = offset.make_workspace();
    BlanzPoints<S> by_offset(2, 68);
    REQUIRE(offset.fit(se, ws) == Status::ok);
    REQUIRE(offset.apply(ws, tn, by_offset) == Status::ok);
    REQUIRE(blanz.reconstruct(se, out) == Status::ok);
    CHECK((out - by_offset).cwiseAbs().maxCoeff() <= S(tol));
  }
}

TEST_CASE("model/displacement_transfer: transferring an identity's smile onto itself is exact") {
  // Source == target: the reconstruction is the identity's own aligned smile (MSE 0 up to
  // rounding), the only case where Blanz's transfer needs no model of faces.
  const auto& smiles = netsketch_test::london_smiles();
  for (const std::string& id : {std::string("001"), std::string("173")}) {
    const auto pair = smiles.of_identity(id);
    const DisplacementTransfer<double> blanz(pair.neutral(0), pair.neutral(0));
    BlanzPoints<double> out(2, 68);
    REQUIRE(blanz.reconstruct(pair.expression(0), out) == Status::ok);
    CHECK(netsketch::mean_squared_error(out, pair.expression(0)) <= 1e-20);
  }
}

TEST_CASE_TEMPLATE("model/displacement_transfer: outputs into Maps and blocks, and in place", S,
                   float, double) {
  const BlanzPoints<S> tn = BlanzPoints<S>::Random(2, 10) * S(100), sn = BlanzPoints<S>::Random(2, 10) * S(100);
  const BlanzPoints<S> se = sn + BlanzPoints<S>::Constant(2, 10, S(2));
  const DisplacementTransfer<S> blanz(tn, sn);
  netsketch_test::check_output_forms(blanz, se);
}

TEST_CASE("model/displacement_transfer: invalid neutral faces are rejected, naming them") {
  const BlanzPoints<double> face = BlanzPoints<double>::Random(2, 68);
  BlanzPoints<double> nan = face;
  nan(1, 7) = std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd three = Eigen::MatrixXd::Zero(3, 68);  // (a fixed 3-row type does not compile)
  CHECK(message_of([&] { DisplacementTransfer<double> b(nan, face); }, Status::non_finite_input) ==
        "target_neutral: landmark 7 is not finite");
  CHECK(message_of([&] { DisplacementTransfer<float> b(face, nan); }, Status::non_finite_input) ==
        "source_neutral: landmark 7 is not finite");
  CHECK(message_of([&] { DisplacementTransfer<double> b(face, face.leftCols(67)); },
                   Status::size_mismatch) == "source_neutral: expected 68 landmarks, got 67");
  CHECK(message_of([&] { DisplacementTransfer<double> b(three, face); }, Status::size_mismatch) ==
        "target_neutral: expected 2 coordinates per landmark, got 3");
  CHECK(message_of([&] { DisplacementTransfer<double> b(face, three); }, Status::size_mismatch) ==
        "source_neutral: expected 2 coordinates per landmark, got 3");
  CHECK(message_of([&] { DisplacementTransfer<double> b(BlanzPoints<double>(2, 0), BlanzPoints<double>(2, 0)); },
                   Status::degenerate_input) == "target_neutral: expected at least 1 landmark, got 0");
  CHECK(DisplacementTransfer<double>::validate(face, face) == Status::ok);
  CHECK(DisplacementTransfer<double>::validate(nan, face) == Status::non_finite_input);
  CHECK(DisplacementTransfer<double>::validate(face, face.leftCols(60)) == Status::size_mismatch);
  CHECK(DisplacementTransfer<double>::validate(BlanzPoints<double>(2, 0), face) ==
        Status::degenerate_input);
}

TEST_CASE_TEMPLATE("model/displacement_transfer: per-frame errors leave out untouched", S, float,
                   double) {
  DisplacementTransfer<S> empty;
  netsketch_test::check_not_initialized(empty, BlanzPoints<S>(BlanzPoints<S>::Zero(2, 10)));

  const BlanzPoints<S> tn = BlanzPoints<S>::Random(2, 10) * S(100), sn = BlanzPoints<S>::Random(2, 10) * S(100);
  const DisplacementTransfer<S> blanz(tn, sn);
  netsketch_test::check_bad_frames_change_nothing(blanz, sn);
  BlanzPoints<S> out = BlanzPoints<S>::Constant(2, 10, 9);
  // Finite, but target + displacement overflows: reported, nothing written.
  BlanzPoints<S> huge = sn;
  huge(0, 0) = std::numeric_limits<S>::max();
  huge(0, 1) = -std::numeric_limits<S>::max();
  const DisplacementTransfer<S> shifted(BlanzPoints<S>::Constant(2, 10, std::numeric_limits<S>::max() / 2),
                                        -BlanzPoints<S>::Constant(2, 10, std::numeric_limits<S>::max() / 2));
  CHECK(shifted.reconstruct(huge, out) == Status::overflow);
  CHECK(out == BlanzPoints<S>::Constant(2, 10, 9));
}
