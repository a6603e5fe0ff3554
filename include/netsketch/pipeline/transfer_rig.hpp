/// @file
/// TransferRig<Levels...>: the hierarchy's levels prepared for one target and its sketch, the
/// immutable half of a transfer that any number of Performers share (docs/design.md, "Rig and
/// performer").
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <cstddef>
#include <tuple>
#include <type_traits>

namespace netsketch {
inline namespace NETSKETCH_ABI {

namespace detail {
/// Whether a level reads level 1's curve samples (TransferFrame::source_samples, target_samples),
/// which only StructureLevel writes.
template <typename Level, typename = void>
struct reads_curve_samples : std::false_type {};
template <typename Level>
struct reads_curve_samples<Level, std::void_t<decltype(Level::reads_curve_samples)>>
    : std::bool_constant<Level::reads_curve_samples> {};
/// Whether a level 1 measures every frame from the source's neutral as it is now
/// (DisplacementLevel), rather than from a basis a performer built on it (StructureLevel).
template <typename Level, typename = void>
struct recalibrates_live : std::false_type {};
template <typename Level>
struct recalibrates_live<Level, std::void_t<decltype(Level::recalibrates_live)>>
    : std::bool_constant<Level::recalibrates_live> {};
/// Whether the paper's level numbers rise strictly along a composition (1, 2, 3; 1, 3; ...).
template <int... Numbers>
constexpr bool levels_rise() noexcept {
  const int n[] = {Numbers...};
  for (std::size_t i = 1; i < sizeof...(Numbers); ++i)
    if (n[i] <= n[i - 1]) return false;
  return true;
}
/// The position in a composition of the level numbered N (-1: none). Levels rise, so at most one.
template <int N, int... Numbers>
constexpr int position_of_level() noexcept {
  const int n[] = {Numbers...};
  for (std::size_t i = 0; i < sizeof...(Numbers); ++i)
    if (n[i] == N) return int(i);
  return -1;
}
}  // namespace detail

template <typename Scalar_>
class StructureLevel;

/// The levels, in order (HierarchicalTransfer lists the compositions), prepared from the
/// database, the target's neutral feature points and its sketch: everything that depends on no
/// performer. Built once, offline; after that only read (every member function is const), so one
/// rig serves any number of Performers, in any number of threads, with no lock. The database is
/// read while the rig is built and not kept.
template <typename... Levels>
class TransferRig {
  using First = std::tuple_element_t<0, std::tuple<Levels...>>;

 public:
  using Scalar = typename First::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  static_assert(First::level == 1,
                "TransferRig: the first level must be a level 1 (StructureLevel or DisplacementLevel)");
  static_assert(!(... || detail::reads_curve_samples<Levels>::value) ||
                    std::is_same_v<First, StructureLevel<Scalar>>,
                "TransferRig: ComponentLevel reads StructureLevel's curve samples; after "
                "DisplacementLevel use ComponentRefinementLevel");
  static_assert((std::is_same_v<typename Levels::Scalar, Scalar> && ...),
                "TransferRig: every level must use one Scalar");
  static_assert(detail::levels_rise<Levels::level...>(),
                "TransferRig: the levels go in the paper's order, each at most once (1, 2, 3; 1, 3; ...)");
  static constexpr bool renders = (... || (Levels::level == 3));
  /// Whether a performer's rest pose can be replaced live (Performer::recalibrate).
  static constexpr bool recalibrates_live = detail::recalibrates_live<First>::value;

  /// Offline: the context, then every level's rig part. Allocates; throws
  /// netsketch::invalid_argument naming the input.
  explicit TransferRig(const RigInputs<Scalar>& inputs, const TransferSettings& settings = {})
      : context_(inputs, settings) {
    std::apply([&](auto&... level) { (level.prepare(context_, *inputs.database), ...); }, levels_);
  }

  const TransferContext<Scalar>& context() const noexcept { return context_; }
  /// The composition's level numbered N as in the paper (1 structure curves, 2 components, 3 the
  /// sketch's strokes), wherever it sits: TransferRig<L1, L3>::level<3>() is its L3.
  template <int N>
  const auto& level() const noexcept {
    constexpr int position = detail::position_of_level<N, Levels::level...>();
    static_assert(position >= 0, "TransferRig::level<N>: the composition has no level N");
    return std::get<std::size_t(position)>(levels_);
  }
  /// The I-th level of the composition, counting from 0 as std::get does (the per-level loops').
  template <std::size_t I>
  const auto& at() const noexcept { return std::get<I>(levels_); }
  const std::tuple<Levels...>& levels() const noexcept { return levels_; }

 private:
  TransferContext<Scalar> context_;
  std::tuple<Levels...> levels_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
