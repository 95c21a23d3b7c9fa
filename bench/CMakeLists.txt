# ccr_bench: timings and instruction counts of the per-step calls (docs/benchmarks.md;
# bench/run.sh runs everything). Builds of the same source:
#   ccr_bench            the project's Release flags, baseline x86-64 (built on demand, as all three)
#   ccr_bench_native     the same plus -march=native (built on demand by bench/run.sh)
#   ccr_bench_native_cg  -march=native without AVX-512, for callgrind: valgrind cannot decode
#                        AVX-512, so on such machines this is what "native" instruction counts mean
# Each (scalar, section count) instantiation of the cases is its own translation unit
# (bench_instance.cpp compiled once per pair), as in a program that uses one of them: in one
# large unit GCC's inlining limits change the code measured. It also lets the build run in parallel.
set(ccr_bench_scalars double float)
set(ccr_bench_sizes 1 2 3 4 8 Dynamic)
foreach(variant IN ITEMS baseline native native_cg)
  # Every variant is built on request only (bench/run.sh names them): no test runs them,
  # and scripts/test.sh's release stage builds what ctest runs (docs/testing.md).
  set(exclude EXCLUDE_FROM_ALL)
  if(variant STREQUAL "baseline")
    set(target ccr_bench)
  else()
    set(target ccr_bench_${variant})
  endif()
  set(options "")
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    if(variant STREQUAL "native")
      set(options -march=native)
    elseif(variant STREQUAL "native_cg")
      set(options -march=native -mno-avx512f)
    endif()
    if(NOT variant STREQUAL "baseline" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12's AVX intrinsics headers trip -Wmaybe-uninitialized inside Eigen's GEMM kernels.
      list(APPEND options -Wno-maybe-uninitialized)
    endif()
  endif()
  add_executable(${target} ${exclude} ccr_bench.cpp)
  target_link_libraries(${target} PRIVATE ccr::ccr)
  target_compile_options(${target} PRIVATE ${options})
  foreach(scalar IN LISTS ccr_bench_scalars)
    foreach(size IN LISTS ccr_bench_sizes)
      set(instance ${target}_${scalar}_${size})
      add_library(${instance} OBJECT ${exclude} bench_instance.cpp)
      target_link_libraries(${instance} PRIVATE ccr::ccr)
      target_compile_options(${instance} PRIVATE ${options})
      if(size STREQUAL "Dynamic")
        set(sections ccr::Dynamic)
      else()
        set(sections ${size})
      endif()
      target_compile_definitions(${instance} PRIVATE CCR_BENCH_SCALAR=${scalar} CCR_BENCH_SECTIONS=${sections})
      target_sources(${target} PRIVATE $<TARGET_OBJECTS:${instance}>)
    endforeach()
  endforeach()
endforeach()
