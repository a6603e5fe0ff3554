// Tests for deformation/concepts.hpp: the trait (and the C++20 concept) accept every policy of
// the library and reject types that miss any part of the interface.
#include <doctest/doctest.h>

#include <netsketch/deformation/concepts.hpp>
#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/radial_basis.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>

#include <Eigen/Core>

namespace {

using netsketch::Status;
using Pts = Eigen::Matrix<double, 2, Eigen::Dynamic>;

// A complete policy written by a user: the trait must accept it.
struct UserPolicy {
  using Scalar = double;
  static constexpr int dimension = 2;
  struct Workspace {};
  Workspace make_workspace() const { return {}; }
  template <typename D>
  Status fit(const Eigen::MatrixBase<D>&, Workspace&) const noexcept { return Status::ok; }
  template <typename DQ, typename DO>
  Status apply(const Workspace&, const Eigen::MatrixBase<DQ>&, const Eigen::MatrixBase<DO>&) const
      noexcept {
    return Status::ok;
  }
};

struct NoTypes {
  int make_workspace() const { return 0; }
};
struct NoWorkspaceFactory {
  using Scalar = double;
  static constexpr int dimension = 2;
  struct Workspace {};
  Status fit(const Pts&, Workspace&) const noexcept { return Status::ok; }
  Status apply(const Workspace&, const Pts&, Pts&) const noexcept { return Status::ok; }
};
struct WrongWorkspaceType {
  using Scalar = double;
  static constexpr int dimension = 2;
  struct Workspace {};
  int make_workspace() const { return 0; }
  Status fit(const Pts&, Workspace&) const noexcept { return Status::ok; }
  Status apply(const Workspace&, const Pts&, Pts&) const noexcept { return Status::ok; }
};
struct ThrowingFit {
  using Scalar = double;
  static constexpr int dimension = 2;
  struct Workspace {};
  Workspace make_workspace() const { return {}; }
  Status fit(const Pts&, Workspace&) const { return Status::ok; }  // not noexcept
  Status apply(const Workspace&, const Pts&, Pts&) const noexcept { return Status::ok; }
};
struct FitReturnsBool {
  using Scalar = double;
  static constexpr int dimension = 2;
  struct Workspace {};
  Workspace make_workspace() const { return {}; }
  bool fit(const Pts&, Workspace&) const noexcept { return true; }
  Status apply(const Workspace&, const Pts&, Pts&) const noexcept { return Status::ok; }
};
struct ThrowingApply {
  using Scalar = double;
  static constexpr int dimension = 2;
  struct Workspace {};
  Workspace make_workspace() const { return {}; }
  Status fit(const Pts&, Workspace&) const noexcept { return Status::ok; }
  Status apply(const Workspace&, const Pts&, Pts&) const { return Status::ok; }
};
struct NoApply {
  using Scalar = double;
  static constexpr int dimension = 2;
  struct Workspace {};
  Workspace make_workspace() const { return {}; }
  Status fit(const Pts&, Workspace&) const noexcept { return Status::ok; }
};

}  // namespace

TEST_CASE("deformation concepts: every library policy satisfies the trait") {
  namespace k = netsketch::kernels;
  CHECK(netsketch::is_deformation_v<netsketch::Offset<double>>);
  CHECK(netsketch::is_deformation_v<netsketch::Offset<float, 68>>);
  CHECK(netsketch::is_deformation_v<netsketch::Offset<double, Eigen::Dynamic, 3>>);
  CHECK(netsketch::is_deformation_v<netsketch::ThinPlateSpline<double>>);
  CHECK(netsketch::is_deformation_v<netsketch::ThinPlateSpline<float, 68>>);
  CHECK(netsketch::is_deformation_v<netsketch::ThinPlateSpline<double, 24, 3>>);
  CHECK(netsketch::is_deformation_v<netsketch::RadialBasis<k::Gaussian, double>>);
  CHECK(netsketch::is_deformation_v<netsketch::RadialBasis<k::Multiquadric, float, 68>>);
  CHECK(netsketch::is_deformation_v<netsketch::RadialBasis<k::InverseMultiquadric, double>>);
  CHECK(netsketch::is_deformation_v<netsketch::RadialBasis<k::Polyharmonic3, float>>);
  CHECK(netsketch::is_deformation_v<netsketch::RadialBasis<k::ThinPlate, double, 68, 2>>);
  CHECK(netsketch::is_deformation_v<UserPolicy>);
  static_assert(netsketch::assert_deformation<netsketch::ThinPlateSpline<double>>());
  static_assert(netsketch::assert_deformation<netsketch::Offset<double>>());
#if NETSKETCH_HAS_CONCEPTS
  static_assert(netsketch::Deformation<netsketch::ThinPlateSpline<double>>);
  static_assert(!netsketch::Deformation<int>);
#endif
}

TEST_CASE("deformation concepts: types missing part of the interface are rejected") {
  CHECK_FALSE(netsketch::is_deformation_v<int>);
  CHECK_FALSE(netsketch::is_deformation_v<Pts>);
  CHECK_FALSE(netsketch::is_deformation_v<NoTypes>);
  CHECK_FALSE(netsketch::is_deformation_v<NoWorkspaceFactory>);
  CHECK_FALSE(netsketch::is_deformation_v<WrongWorkspaceType>);
  CHECK_FALSE(netsketch::is_deformation_v<ThrowingFit>);
  CHECK_FALSE(netsketch::is_deformation_v<FitReturnsBool>);
  CHECK_FALSE(netsketch::is_deformation_v<ThrowingApply>);
  CHECK_FALSE(netsketch::is_deformation_v<NoApply>);
}
