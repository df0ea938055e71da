#pragma once
// Test-only: counts every heap allocation of the process — malloc, calloc,
// realloc, aligned_alloc, posix_memalign, memalign, valloc, pvalloc, and so
// every operator new (libstdc++'s calls malloc or aligned_alloc) and Eigen's
// aligned allocator (malloc). Linking allocation_counter.cpp replaces glibc's
// allocation entry points; the sanitizer build keeps its own allocator, and
// there counting is unavailable (tests skip with a reason, visibly).
namespace imbrt::test {

// False in the sanitizer build (IMBRT_SANITIZED): allocations() means nothing there.
bool allocation_counting_available();
// Allocations so far in this process (all threads).
long allocations();

}  // namespace imbrt::test

// Skips the current test, with the reason, where allocations cannot be counted.
#define IMBRT_SKIP_WITHOUT_ALLOCATION_COUNTER()                                                        \
  do {                                                                                                 \
    if (!::imbrt::test::allocation_counting_available())                                               \
      GTEST_SKIP() << "sanitizer build: ASan owns malloc/operator new, allocations are not counted"; \
  } while (0)
