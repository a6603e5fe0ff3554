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
  template <std::size_t I>
  const auto& level() const noexcept { return std::get<I>(levels_); }
  const std::tuple<Levels...>& levels() const noexcept { return levels_; }

 private:
  TransferContext<Scalar> context_;
  std::tuple<Levels...> levels_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
