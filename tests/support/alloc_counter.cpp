// Counting replacement of every global allocation function of C++17.
// See alloc_counter.hpp.
#include "alloc_counter.hpp"

#include <Eigen/Core>

#include <atomic>
#include <cstdlib>
#include <new>

#if !defined(EIGEN_RUNTIME_NO_MALLOC)
#error "alloc_counter.cpp must be compiled with EIGEN_RUNTIME_NO_MALLOC (as every test executable is)"
#endif

#if defined(_WIN32)
#include <malloc.h>
#endif

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CCR_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define CCR_TEST_ASAN 1
#endif
#if defined(__GLIBC__) && !defined(CCR_TEST_ASAN)
#define CCR_TEST_INTERPOSE_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);
}
#endif

namespace {

std::atomic<std::size_t> g_new_calls{0};
std::atomic<std::size_t> g_delete_calls{0};
std::atomic<std::size_t> g_malloc_calls{0};

[[noreturn]] void out_of_memory() {
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
  throw std::bad_alloc();
#else
  std::abort();
#endif
}

// The allocator behind operator new: glibc's own entry points where malloc is
// interposed, so that a new is counted once, as a new.
void* raw_malloc(std::size_t size) noexcept {
#if defined(CCR_TEST_INTERPOSE_MALLOC)
  return __libc_malloc(size);
#else
  return std::malloc(size);
#endif
}

void raw_free(void* p) noexcept {
#if defined(CCR_TEST_INTERPOSE_MALLOC)
  __libc_free(p);
#else
  std::free(p);
#endif
}

void* try_alloc(std::size_t size) noexcept { return raw_malloc(size == 0 ? 1 : size); }

void* try_alloc_aligned(std::size_t size, std::align_val_t al) noexcept {
  std::size_t alignment = static_cast<std::size_t>(al);
  if (alignment < sizeof(void*)) alignment = sizeof(void*);
  if (size == 0) size = 1;
#if defined(_WIN32)
  return _aligned_malloc(size, alignment);
#else
#if defined(CCR_TEST_INTERPOSE_MALLOC)
  return __libc_memalign(alignment, size);
#else
  void* p = nullptr;
  if (posix_memalign(&p, alignment, size) != 0) return nullptr;
  return p;
#endif
#endif
}

// The new-handler loops of [new.delete.single] / [new.delete.array], shared by the
// four counted operator new variants: count the call, then try alloc() until it
// returns memory, calling the installed new-handler after every failure.

/// Throwing form: without a new-handler it throws std::bad_alloc (aborts without exceptions).
template <typename Alloc>
void* new_loop(Alloc alloc) {
  g_new_calls.fetch_add(1, std::memory_order_relaxed);
  for (;;) {
    if (void* p = alloc()) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) out_of_memory();
    handler();
  }
}

/// Nothrow form: nullptr without a new-handler or when the handler throws.
template <typename Alloc>
void* new_loop_nothrow(Alloc alloc) noexcept {
  g_new_calls.fetch_add(1, std::memory_order_relaxed);
  for (;;) {
    if (void* p = alloc()) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) return nullptr;
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
    try {
      handler();
    } catch (...) {
      return nullptr;
    }
#else
    handler();
#endif
  }
}

void* counted_new(std::size_t size) {
  return new_loop([size]() noexcept { return try_alloc(size); });
}

void* counted_new_aligned(std::size_t size, std::align_val_t al) {
  return new_loop([size, al]() noexcept { return try_alloc_aligned(size, al); });
}

void* counted_new_nothrow(std::size_t size) noexcept {
  return new_loop_nothrow([size]() noexcept { return try_alloc(size); });
}

void* counted_new_aligned_nothrow(std::size_t size, std::align_val_t al) noexcept {
  return new_loop_nothrow([size, al]() noexcept { return try_alloc_aligned(size, al); });
}

void counted_delete(void* p) noexcept {
  if (p == nullptr) return;
  g_delete_calls.fetch_add(1, std::memory_order_relaxed);
  raw_free(p);
}

void counted_delete_aligned(void* p) noexcept {
  if (p == nullptr) return;
  g_delete_calls.fetch_add(1, std::memory_order_relaxed);
#if defined(_WIN32)
  _aligned_free(p);
#else
  raw_free(p);
#endif
}

}  // namespace

// ---- replaceable allocation functions --------------------------------------
void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_new_nothrow(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_new_nothrow(size); }
void* operator new(std::size_t size, std::align_val_t al) { return counted_new_aligned(size, al); }
void* operator new[](std::size_t size, std::align_val_t al) { return counted_new_aligned(size, al); }
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return counted_new_aligned_nothrow(size, al);
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return counted_new_aligned_nothrow(size, al);
}

// ---- replaceable deallocation functions ------------------------------------
void operator delete(void* p) noexcept { counted_delete(p); }
void operator delete[](void* p) noexcept { counted_delete(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_delete(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_delete(p); }
void operator delete(void* p, std::size_t) noexcept { counted_delete(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_delete(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_delete_aligned(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_delete_aligned(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { counted_delete_aligned(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { counted_delete_aligned(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_delete_aligned(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_delete_aligned(p); }

// ---- the C allocation functions (glibc, no AddressSanitizer) -----------------
// Eigen allocates with std::malloc, so operator new alone would not see it, and
// its EIGEN_RUNTIME_NO_MALLOC assert is compiled out under NDEBUG. Where glibc's
// own entry points exist, malloc and friends are interposed too and counted.
// AddressSanitizer interposes them itself: there the Eigen assert (live in the
// sanitizer build, which has no NDEBUG) does the job instead.
#if defined(CCR_TEST_INTERPOSE_MALLOC)
#include <cerrno>
extern "C" {

void* malloc(std::size_t size) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#endif

// ---- ccr_test ----------------------------------------------------------------
namespace ccr_test {

std::size_t global_new_calls() noexcept { return g_new_calls.load(std::memory_order_relaxed); }

std::size_t global_delete_calls() noexcept { return g_delete_calls.load(std::memory_order_relaxed); }

std::size_t global_malloc_calls() noexcept { return g_malloc_calls.load(std::memory_order_relaxed); }

bool malloc_is_counted() noexcept {
#if defined(CCR_TEST_INTERPOSE_MALLOC)
  return true;
#else
  return false;
#endif
}

AllocationGuard::AllocationGuard() noexcept
    : start_(global_new_calls() + global_malloc_calls()), eigen_malloc_was_allowed_(Eigen::internal::is_malloc_allowed()) {
  Eigen::internal::set_is_malloc_allowed(false);
}

AllocationGuard::~AllocationGuard() { Eigen::internal::set_is_malloc_allowed(eigen_malloc_was_allowed_); }

std::size_t AllocationGuard::count() const noexcept { return global_new_calls() + global_malloc_calls() - start_; }

}  // namespace ccr_test
