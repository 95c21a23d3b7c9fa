// Counting replacement of the global operator new / delete for tests.
//
// alloc_counter.cpp (linked into every test executable) replaces all the
// standard global allocation functions of C++17 (plain, array, nothrow,
// aligned and sized forms) with versions that count every call to a
// global operator new. AllocationGuard measures a scope:
//
//     {
//       ccr_test::AllocationGuard guard;   // also disallows Eigen heap use
//       ccr::forward_kinematics(model, data, q);
//       CHECK(guard.count() == 0);
//     }
//
// Two mechanisms, because Eigen allocates with std::malloc, not with
// operator new:
//  - count(): number of global operator new calls and, on glibc without
//    AddressSanitizer, of malloc/calloc/realloc/aligned allocations (any
//    thread) since the guard was constructed.
//  - Eigen::internal::set_is_malloc_allowed(false) while the guard lives:
//    test executables are compiled with EIGEN_RUNTIME_NO_MALLOC, so Eigen
//    asserts on a dynamic allocation. eigen_assert is compiled out under
//    NDEBUG, so this check is live in the sanitizer build (-O1 -g, no
//    NDEBUG, where ASan owns malloc) and in Debug builds.
//
// Guards nest: each one restores the Eigen malloc flag it found.
// The header is usable with -fno-exceptions and -fno-rtti.
#ifndef CCR_TEST_ALLOC_COUNTER_HPP
#define CCR_TEST_ALLOC_COUNTER_HPP

#include <cstddef>

namespace ccr_test {

// Total number of calls to any global operator new / new[] since start-up.
std::size_t global_new_calls() noexcept;
// Total number of malloc-family calls since start-up (0 where not interposed).
std::size_t global_malloc_calls() noexcept;
// True where malloc is interposed and counted (glibc without AddressSanitizer).
bool malloc_is_counted() noexcept;
// Total number of calls to any global operator delete / delete[] with a
// non-null pointer since start-up.
std::size_t global_delete_calls() noexcept;

class AllocationGuard {
 public:
  AllocationGuard() noexcept;
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;

  // Number of heap allocations (operator new, and malloc where interposed) since construction.
  std::size_t count() const noexcept;

 private:
  std::size_t start_;
  bool eigen_malloc_was_allowed_;
};

}  // namespace ccr_test

#endif  // CCR_TEST_ALLOC_COUNTER_HPP
