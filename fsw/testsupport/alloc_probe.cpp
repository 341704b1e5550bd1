#include "alloc_probe.hpp"

#include <atomic>
#include <cstddef>

#if !defined(FSW_SANITIZED)

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {
// Initial-exec TLS: no allocation on first touch, safe inside malloc.
__thread std::uint64_t t_allocs __attribute__((tls_model("initial-exec"))) = 0;
std::atomic<std::uint64_t> g_allocs{0};
inline void count() {
  ++t_allocs;
  g_allocs.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  count();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* aligned_alloc(std::size_t align, std::size_t n) {
  count();
  return __libc_memalign(align, n);
}
void* memalign(std::size_t align, std::size_t n) {
  count();
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  count();
  void* p = __libc_memalign(align, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}

namespace fsw::test {
bool AllocProbe::enabled() { return true; }
std::uint64_t AllocProbe::thread_allocs() { return t_allocs; }
std::uint64_t AllocProbe::total_allocs() { return g_allocs.load(std::memory_order_relaxed); }
}  // namespace fsw::test

#else

namespace fsw::test {
bool AllocProbe::enabled() { return false; }
std::uint64_t AllocProbe::thread_allocs() { return 0; }
std::uint64_t AllocProbe::total_allocs() { return 0; }
}  // namespace fsw::test

#endif
