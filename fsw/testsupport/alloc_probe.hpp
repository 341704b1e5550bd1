// Heap-allocation probe for tests and benchmarks.
//
// Linking fsw_alloc_probe into an executable replaces malloc/calloc/realloc/free (and the
// aligned variants) with thin forwards to glibc's __libc_* functions that count calls. Every
// C++ operator new ends up in malloc, so this catches all heap use. Counters:
//   thread_allocs()  allocations made by the calling thread since process start
//   total_allocs()   allocations made by every thread
// Take a difference around the code under test:
//   const auto before = fsw::test::AllocProbe::thread_allocs(); ...; CHECK_EQUAL(0, after - before)
// Under sanitizers (FSW_SANITIZED) the sanitizer owns malloc, the probe is inactive and
// enabled() returns false: tests should then skip their zero-allocation assertion.
#pragma once

#include <cstdint>

namespace fsw::test {

struct AllocProbe {
  static bool enabled();
  static std::uint64_t thread_allocs();
  static std::uint64_t total_allocs();
};

}  // namespace fsw::test
