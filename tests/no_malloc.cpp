// The per-frame paths allocate nothing: Eigen's EIGEN_RUNTIME_NO_MALLOC made to throw, and a
// counting global operator new, around every per-frame call (and the offline set-up calls that
// promise the same). This file is the executable's main and the counting operator new; the
// cases are tests/no_malloc/*.cpp (core.cpp: the QP and the alignment), compiled as one unit.
#include "no_malloc_guard.hpp"

#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cstdlib>
#include <new>

// Counting replacements of the global allocation functions (the sized and aligned forms forward
// here too, by the standard's default definitions of delete; new[] is replaced explicitly).
void* operator new(std::size_t n) {
  ++netsketch_test::allocation_count();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++netsketch_test::allocation_count();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The nothrow forms too (std::stable_sort's temporary buffer uses them): left to the runtime,
// they would allocate with its operator new and free through ours, which ASan reports.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++netsketch_test::allocation_count();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++netsketch_test::allocation_count();
  return std::malloc(n ? n : 1);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
