/// @file
/// Proof that a block of code allocates nothing: Eigen's runtime check made to throw (its check is
/// an eigen_assert, silent under NDEBUG) plus a count of every global operator new.
/// Include this first, before any Eigen header, in exactly one executable.
#pragma once

#define EIGEN_RUNTIME_NO_MALLOC
#include <cstddef>
#include <cstdlib>
#include <new>
#include <stdexcept>

namespace netsketch_test {
struct eigen_assert_failure : std::logic_error {
  using std::logic_error::logic_error;
};
}  // namespace netsketch_test

// Inside a noexcept per-frame call this ends in std::terminate, which names the failed check:
// a loud failure either way.
#define eigen_assert(x)                                                                   \
  do {                                                                                    \
    if (!(x)) throw ::netsketch_test::eigen_assert_failure("eigen_assert failed: " #x); \
  } while (false)

#include <Eigen/Core>

namespace netsketch_test {

inline std::size_t& allocation_count() {
  static std::size_t count = 0;
  return count;
}

/// While alive, Eigen refuses to allocate; allocations() tells how many operator new calls
/// happened since construction.
class NoAllocationScope {
 public:
  NoAllocationScope() : start_(allocation_count()) {
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAllocationScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoAllocationScope(const NoAllocationScope&) = delete;
  NoAllocationScope& operator=(const NoAllocationScope&) = delete;
  std::size_t allocations() const { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace netsketch_test
