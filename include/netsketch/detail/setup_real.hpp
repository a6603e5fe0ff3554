/// @file
/// The precision of offline (set-up) arithmetic: at least double whatever the per-frame Scalar.
#pragma once

#include <netsketch/config.hpp>

#include <type_traits>

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

/// Set-up arithmetic (a factorisation, a decomposition) runs in at least double whatever the
/// per-frame Scalar is: it is paid once, and float pixel coordinates would lose a kernel's small
/// terms and a decomposition's digits; float then loses digits only where it must, per frame.
template <typename Scalar>
using setup_real_t = std::conditional_t<(sizeof(Scalar) < sizeof(double)), double, Scalar>;

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
