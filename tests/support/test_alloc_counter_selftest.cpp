// Self-test of the counting operator new and of ccr_test::AllocationGuard.
#include "alloc_counter.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cstdlib>

#include <cstddef>
#include <memory>
#include <new>
#include <vector>

namespace {
// Escape hatch so the optimiser cannot elide the allocations under test.
void* volatile g_sink = nullptr;
}  // namespace

TEST_CASE("AllocationGuard counts a new int", "[alloc_counter]") {
  std::size_t n = 0;
  {
    ccr_test::AllocationGuard guard;
    int* p = new int(42);
    g_sink = p;
    n = guard.count();
    delete p;
  }
  CHECK(n == 1);
}

TEST_CASE("AllocationGuard counts array, nothrow and aligned new", "[alloc_counter]") {
  struct alignas(64) Wide {
    double v[8];
  };
  std::size_t n = 0;
  {
    ccr_test::AllocationGuard guard;
    double* a = new double[16];
    g_sink = a;
    int* b = new (std::nothrow) int(1);
    g_sink = b;
    Wide* w = new Wide();
    g_sink = w;
    n = guard.count();
    delete w;
    delete b;
    delete[] a;
  }
  CHECK(n == 3);
}

TEST_CASE("AllocationGuard counts std::vector::push_back", "[alloc_counter]") {
  std::size_t n = 0;
  {
    std::vector<int> v;
    ccr_test::AllocationGuard guard;
    v.push_back(1);
    g_sink = v.data();
    n = guard.count();
  }
  CHECK(n >= 1);
}

TEST_CASE("AllocationGuard counts nothing when nothing is allocated", "[alloc_counter]") {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  Eigen::Vector3d x(1.0, 2.0, 3.0);
  std::size_t n = 0;
  {
    ccr_test::AllocationGuard guard;
    for (int i = 0; i < 10; ++i) {
      a = (a * a).eval() * 0.5 + Eigen::Matrix3d::Identity();
      x = a * x;
    }
    n = guard.count();
  }
  CHECK(n == 0);
  CHECK(x.allFinite());
}

TEST_CASE("AllocationGuard disallows Eigen heap allocation and restores it", "[alloc_counter]") {
  REQUIRE(Eigen::internal::is_malloc_allowed());
  bool inside = true;
  bool nested_inside = true;
  bool after_nested = true;
  {
    ccr_test::AllocationGuard outer;
    inside = Eigen::internal::is_malloc_allowed();
    {
      ccr_test::AllocationGuard inner;
      nested_inside = Eigen::internal::is_malloc_allowed();
    }
    after_nested = Eigen::internal::is_malloc_allowed();
  }
  CHECK_FALSE(inside);
  CHECK_FALSE(nested_inside);
  CHECK_FALSE(after_nested);
  CHECK(Eigen::internal::is_malloc_allowed());

  // Outside any guard a dynamic Eigen allocation is fine.
  Eigen::VectorXd v = Eigen::VectorXd::Ones(100);
  CHECK(v.sum() == 100.0);
}

TEST_CASE("Deletes are counted", "[alloc_counter]") {
  const std::size_t before = ccr_test::global_delete_calls();
  {
    auto p = std::make_unique<long>(7);
    g_sink = p.get();
  }
  CHECK(ccr_test::global_delete_calls() - before == 1);
}

TEST_CASE("AllocationGuard counts malloc, hence Eigen's heap use, where malloc is interposed", "[alloc_counter]") {
  if (!ccr_test::malloc_is_counted()) {
    WARN("malloc is not interposed in this build (AddressSanitizer owns it); the Eigen assert checks instead");
    return;
  }
  {
    static void* volatile block = nullptr;  // volatile: the compiler may not elide the pair
    ccr_test::AllocationGuard guard;
    block = std::malloc(64);
    CHECK(guard.count() == 1);
    std::free(block);
  }
#if defined(NDEBUG)
  // Eigen's own assert is compiled out here, so the counter must see its allocation.
  std::size_t seen = 0;
  {
    ccr_test::AllocationGuard guard;
    Eigen::VectorXd v = Eigen::VectorXd::Ones(100);
    seen = guard.count();
    CHECK(v.sum() == 100.0);
  }
  CHECK(seen >= 1);
#endif
}
