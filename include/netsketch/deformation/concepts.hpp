/// @file
/// What a deformation policy offers (is_deformation_v, and a C++20 concept where available).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <type_traits>
#include <utility>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// A deformation policy learns a map from its fixed source points to target points and applies
/// it to any query points. Every policy (Offset, ThinPlateSpline, RadialBasis, ParabolaOffset)
/// has this shape, so NET<Deformation> and HierarchicalTransfer are generic over it:
///
///   Policy policy(source, ...);            // offline: everything that depends on source only
///   auto ws = policy.make_workspace();     // offline: the only other allocation
///   Status s = policy.fit(target, ws);     // per frame: noexcept, no allocation
///   s = policy.apply(ws, query, out);      // per frame: noexcept, no allocation (Dim x M)
///
/// with `typename Policy::Scalar`, `Policy::dimension` (Dim) and `typename Policy::Workspace`.
/// The policy object is immutable after construction (shareable across threads); all mutable
/// state lives in the Workspace, one per instance.
namespace detail {

template <typename P>
using deformation_points_t = Eigen::Matrix<typename P::Scalar, P::dimension, Eigen::Dynamic>;

template <typename P, typename = void>
struct has_deformation_types : std::false_type {};
template <typename P>
struct has_deformation_types<
    P, std::void_t<typename P::Scalar, typename P::Workspace, decltype(P::dimension)>>
    : std::true_type {};

template <typename P, typename = void>
struct has_make_workspace : std::false_type {};
template <typename P>
struct has_make_workspace<P, std::void_t<decltype(std::declval<const P&>().make_workspace())>>
    : std::is_same<decltype(std::declval<const P&>().make_workspace()), typename P::Workspace> {};

template <typename P, typename = void>
struct has_fit : std::false_type {};
template <typename P>
struct has_fit<P, std::void_t<decltype(std::declval<const P&>().fit(
                      std::declval<const deformation_points_t<P>&>(),
                      std::declval<typename P::Workspace&>()))>>
    : std::bool_constant<
          std::is_same_v<decltype(std::declval<const P&>().fit(
                             std::declval<const deformation_points_t<P>&>(),
                             std::declval<typename P::Workspace&>())),
                         Status> &&
          noexcept(std::declval<const P&>().fit(std::declval<const deformation_points_t<P>&>(),
                                                std::declval<typename P::Workspace&>()))> {};

template <typename P, typename = void>
struct has_apply : std::false_type {};
template <typename P>
struct has_apply<P, std::void_t<decltype(std::declval<const P&>().apply(
                        std::declval<const typename P::Workspace&>(),
                        std::declval<const deformation_points_t<P>&>(),
                        std::declval<deformation_points_t<P>&>()))>>
    : std::bool_constant<noexcept(std::declval<const P&>().apply(
          std::declval<const typename P::Workspace&>(),
          std::declval<const deformation_points_t<P>&>(),
          std::declval<deformation_points_t<P>&>()))> {};

template <typename P, bool = has_deformation_types<P>::value>
struct is_deformation_impl : std::false_type {};
template <typename P>
struct is_deformation_impl<P, true>
    : std::bool_constant<has_make_workspace<P>::value && has_fit<P>::value &&
                         has_apply<P>::value> {};

}  // namespace detail

/// True when P is a deformation policy (see above).
template <typename P>
inline constexpr bool is_deformation_v = detail::is_deformation_impl<P>::value;

/// Fails compilation with a message that says which part of the interface P lacks.
template <typename P>
constexpr bool assert_deformation() {
  static_assert(detail::has_deformation_types<P>::value,
                "deformation policy: needs the member types Scalar and Workspace and a static "
                "constexpr int dimension");
  if constexpr (detail::has_deformation_types<P>::value) {
    static_assert(detail::has_make_workspace<P>::value,
                  "deformation policy: needs `Workspace make_workspace() const`");
    static_assert(detail::has_fit<P>::value,
                  "deformation policy: needs `Status fit(const Points& target, Workspace&) const "
                  "noexcept`");
    static_assert(detail::has_apply<P>::value,
                  "deformation policy: needs `Status apply(const Workspace&, const Points& query, "
                  "Points& out) const noexcept` (out may be a block or a Map)");
  }
  return true;
}

#if NETSKETCH_HAS_CONCEPTS
template <typename P>
concept Deformation = is_deformation_v<P>;
#endif

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
