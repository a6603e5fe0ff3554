/* Counting replacements of the C allocation functions, for c_program.c's no-allocation check:
 * the C interface's per-frame calls must not allocate, and Eigen allocates with malloc, not
 * operator new (which glibc's libstdc++ builds on malloc too), so malloc itself is counted.
 * glibc only (its __libc_* entry points are the real allocator); not under a sanitizer, whose
 * runtime owns malloc. Elsewhere netsketch_test_counting is 0 and the check is skipped, saying so. */
#include <errno.h>
#include <stddef.h>
#include <stdio.h> /* for __GLIBC__ */

#if defined(__has_feature) && !defined(NETSKETCH_TEST_SANITIZED)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define NETSKETCH_TEST_SANITIZED 1
#endif
#endif
#if (defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)) && !defined(NETSKETCH_TEST_SANITIZED)
#define NETSKETCH_TEST_SANITIZED 1
#endif

size_t netsketch_test_allocations = 0;

#if defined(__GLIBC__) && !defined(NETSKETCH_TEST_SANITIZED)
const int netsketch_test_counting = 1;

extern void* __libc_malloc(size_t size);
extern void __libc_free(void* p);
extern void* __libc_calloc(size_t count, size_t size);
extern void* __libc_realloc(void* p, size_t size);
extern void* __libc_memalign(size_t alignment, size_t size);

void* malloc(size_t size) {
  ++netsketch_test_allocations;
  return __libc_malloc(size);
}
void free(void* p) { __libc_free(p); }
void* calloc(size_t count, size_t size) {
  ++netsketch_test_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* p, size_t size) {
  ++netsketch_test_allocations;
  return __libc_realloc(p, size);
}
void* memalign(size_t alignment, size_t size) {
  ++netsketch_test_allocations;
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  ++netsketch_test_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  ++netsketch_test_allocations;
  void* p = __libc_memalign(alignment, size);
  if (p == NULL) return ENOMEM;
  *out = p;
  return 0;
}
#else
const int netsketch_test_counting = 0;
#endif
