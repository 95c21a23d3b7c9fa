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

namespace {

std::atomic<std::size_t> g_new_calls{0};
std::atomic<std::size_t> g_delete_calls{0};

[[noreturn]] void out_of_memory() {
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
  throw std::bad_alloc();
#else
  std::abort();
#endif
}

void* try_alloc(std::size_t size) noexcept {
  return std::malloc(size == 0 ? 1 : size);
}

void* try_alloc_aligned(std::size_t size, std::align_val_t al) noexcept {
  std::size_t alignment = static_cast<std::size_t>(al);
  if (alignment < sizeof(void*)) alignment = sizeof(void*);
  if (size == 0) size = 1;
#if defined(_WIN32)
  return _aligned_malloc(size, alignment);
#else
  void* p = nullptr;
  if (posix_memalign(&p, alignment, size) != 0) return nullptr;
  return p;
#endif
}

void* counted_new(std::size_t size) {
  g_new_calls.fetch_add(1, std::memory_order_relaxed);
  for (;;) {
    if (void* p = try_alloc(size)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) out_of_memory();
    handler();
  }
}

void* counted_new_aligned(std::size_t size, std::align_val_t al) {
  g_new_calls.fetch_add(1, std::memory_order_relaxed);
  for (;;) {
    if (void* p = try_alloc_aligned(size, al)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) out_of_memory();
    handler();
  }
}

void* counted_new_nothrow(std::size_t size) noexcept {
  g_new_calls.fetch_add(1, std::memory_order_relaxed);
  for (;;) {
    if (void* p = try_alloc(size)) return p;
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

void* counted_new_aligned_nothrow(std::size_t size, std::align_val_t al) noexcept {
  g_new_calls.fetch_add(1, std::memory_order_relaxed);
  for (;;) {
    if (void* p = try_alloc_aligned(size, al)) return p;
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

void counted_delete(void* p) noexcept {
  if (p == nullptr) return;
  g_delete_calls.fetch_add(1, std::memory_order_relaxed);
  std::free(p);
}

void counted_delete_aligned(void* p) noexcept {
  if (p == nullptr) return;
  g_delete_calls.fetch_add(1, std::memory_order_relaxed);
#if defined(_WIN32)
  _aligned_free(p);
#else
  std::free(p);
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

// ---- ccr_test ----------------------------------------------------------------
namespace ccr_test {

std::size_t global_new_calls() noexcept { return g_new_calls.load(std::memory_order_relaxed); }

std::size_t global_delete_calls() noexcept { return g_delete_calls.load(std::memory_order_relaxed); }

AllocationGuard::AllocationGuard() noexcept
    : start_(global_new_calls()), eigen_malloc_was_allowed_(Eigen::internal::is_malloc_allowed()) {
  Eigen::internal::set_is_malloc_allowed(false);
}

AllocationGuard::~AllocationGuard() { Eigen::internal::set_is_malloc_allowed(eigen_malloc_was_allowed_); }

std::size_t AllocationGuard::count() const noexcept { return global_new_calls() - start_; }

}  // namespace ccr_test
