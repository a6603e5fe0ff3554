/// @file
/// Version, feature macros and the few compiler attributes every header uses.
#pragma once

#define NETSKETCH_VERSION_MAJOR 0
#define NETSKETCH_VERSION_MINOR 1
#define NETSKETCH_VERSION_PATCH 0
#define NETSKETCH_VERSION_STRING "0.1.0"

// Engines built with -fno-exceptions still get every validator (they return a Status); the
// throwing set-up calls then hand their error to the set-up error handler, if one is installed,
// write their message to stderr and abort (errors.hpp).
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(_CPPUNWIND)
#define NETSKETCH_HAS_EXCEPTIONS 1
#else
#define NETSKETCH_HAS_EXCEPTIONS 0
#endif

// Everything is declared in netsketch::NETSKETCH_ABI, an inline namespace (users still write
// netsketch::X). With and without exceptions the set-up calls compile differently (throw, or
// print and abort), so the two builds' inline functions must not share names: a program that
// mixes an engine's runtime unit (-fno-exceptions) with a tool's (exceptions on) would otherwise
// get one of the two versions at the linker's choice, and a catch that is never reached
// (tests/engine_builds/abi_mix/).
#if NETSKETCH_HAS_EXCEPTIONS
#define NETSKETCH_ABI abi_v0
#else
#define NETSKETCH_ABI abi_v0_noexcept
#endif

// Error paths are cold and out of line so the per-frame code around them stays small.
#if defined(__GNUC__) || defined(__clang__)
#define NETSKETCH_COLD __attribute__((cold, noinline))
#define NETSKETCH_LIKELY(x) __builtin_expect(!!(x), 1)
#define NETSKETCH_UNLIKELY(x) __builtin_expect(!!(x), 0)
#elif defined(_MSC_VER)
#define NETSKETCH_COLD __declspec(noinline)
#define NETSKETCH_LIKELY(x) (x)
#define NETSKETCH_UNLIKELY(x) (x)
#else
#define NETSKETCH_COLD
#define NETSKETCH_LIKELY(x) (x)
#define NETSKETCH_UNLIKELY(x) (x)
#endif

#if defined(__cpp_concepts) && __cpp_concepts >= 201907L
#define NETSKETCH_HAS_CONCEPTS 1
#else
#define NETSKETCH_HAS_CONCEPTS 0
#endif
