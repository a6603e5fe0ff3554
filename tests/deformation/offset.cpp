// Tests for deformation/offset.hpp: identity when target == source, the displacement is
// reproduced exactly on any face in the same layout, float and fixed sizes, and every error.
#include <doctest/doctest.h>

#include <netsketch/deformation/offset.hpp>
#include <netsketch/io/pts.hpp>

#include <Eigen/Core>

#include <limits>
#include <string>

#include "test_data.hpp"

namespace {
using netsketch::Status;
using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

Points offset_face(const std::string& set, const std::string& id) {
  return netsketch::read_pts<double>(
      netsketch_test::require_data("london/" + set + "/" + id + ".pts"));
}

template <typename Scalar_, int N_>
struct OffsetConfig {
  using Scalar = Scalar_;
  static constexpr int N = N_;
};
}  // namespace

TEST_CASE_TEMPLATE("offset: identity when target == source, and the displacement transfers", C,
                   OffsetConfig<double, 68>, OffsetConfig<double, Eigen::Dynamic>, OffsetConfig<float, 68>,
                   OffsetConfig<float, Eigen::Dynamic>) {
  using S = typename C::Scalar;
  using Shape = netsketch::Shape<S, C::N>;
  const Shape neutral = offset_face("neutral", "001").cast<S>();
  const Shape smile = offset_face("smiling", "001").cast<S>();
  const Shape other = offset_face("neutral", "002").cast<S>();
  const netsketch::Offset<S, C::N> offset(neutral);
  CHECK(offset.size() == 68);
  auto ws = offset.make_workspace();
  Shape out = other;
  REQUIRE(offset.fit(neutral, ws) == Status::ok);
  REQUIRE(offset.apply(ws, other, out) == Status::ok);
  CHECK(out == other);
  REQUIRE(offset.fit(smile, ws) == Status::ok);
  REQUIRE(offset.apply(ws, other, out) == Status::ok);
  const S tol = std::is_same<S, float>::value ? S(1e-3) : S(1e-12);
  CHECK(((out - other) - (smile - neutral)).cwiseAbs().maxCoeff() <= tol);
  REQUIRE(offset.apply(ws, neutral, out) == Status::ok);
  CHECK((out - smile).cwiseAbs().maxCoeff() <= tol);
  // In place, and into a Map.
  Shape in_place = other;
  REQUIRE(offset.apply(ws, in_place, in_place) == Status::ok);
  CHECK((in_place - (other + smile - neutral)).cwiseAbs().maxCoeff() <= tol);
  S buffer[136];
  REQUIRE(offset.apply(ws, other, netsketch::map_interleaved<C::N>(buffer, 68)) == Status::ok);
  CHECK(buffer[0] == in_place(0, 0));
}

TEST_CASE("offset: errors") {
  const Points neutral = offset_face("neutral", "001");
  Points bad = neutral;
  bad(1, 5) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH_AS(netsketch::Offset<double>{bad}, "source: landmark 5 is not finite",
                       netsketch::invalid_argument);
  CHECK_THROWS_WITH_AS(netsketch::Offset<double>{Points(2, 0)},
                       "source: expected at least 1 landmark, got 0", netsketch::invalid_argument);
  // Not tested here: Offset<double, 68> built from 60 landmarks. Its constructor copies the
  // source into the fixed 2 x 68 member before check_shape runs, so Eigen's resize assertion
  // fires (undefined behaviour under NDEBUG) instead of the invalid_argument; reported.
  const netsketch::Offset<double> offset(neutral);
  auto ws = offset.make_workspace();
  REQUIRE(offset.fit(neutral, ws) == Status::ok);
  const auto before = ws.displacement;
  CHECK(offset.fit(bad, ws) == Status::non_finite_input);
  CHECK(offset.fit(neutral.leftCols(10), ws) == Status::size_mismatch);
  CHECK(ws.displacement == before);
  Points out = Points::Constant(2, 68, 3);
  CHECK(offset.apply(ws, bad, out) == Status::non_finite_input);
  CHECK(offset.apply(ws, neutral.leftCols(10), out) == Status::size_mismatch);
  Points small(2, 10);
  CHECK(offset.apply(ws, neutral, small) == Status::size_mismatch);
  CHECK(out == Points::Constant(2, 68, 3));
}
