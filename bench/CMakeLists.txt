# ccr_bench: timings and instruction counts of the per-step calls (docs/benchmarks.md;
# bench/run.sh runs everything). Builds of the same source:
#   ccr_bench            the project's Release flags, baseline x86-64 (part of the default build)
#   ccr_bench_native     the same plus -march=native (built on demand by bench/run.sh)
#   ccr_bench_native_cg  -march=native without AVX-512, for callgrind: valgrind cannot decode
#                        AVX-512, so on such machines this is what "native" instruction counts mean
foreach(variant IN ITEMS baseline native native_cg)
  if(variant STREQUAL "baseline")
    set(target ccr_bench)
    add_executable(${target} ccr_bench.cpp)
  else()
    set(target ccr_bench_${variant})
    add_executable(${target} EXCLUDE_FROM_ALL ccr_bench.cpp)
  endif()
  target_link_libraries(${target} PRIVATE ccr::ccr)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    if(variant STREQUAL "native")
      target_compile_options(${target} PRIVATE -march=native)
    elseif(variant STREQUAL "native_cg")
      target_compile_options(${target} PRIVATE -march=native -mno-avx512f)
    endif()
    if(NOT variant STREQUAL "baseline" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12's AVX intrinsics headers trip -Wmaybe-uninitialized inside Eigen's GEMM kernels.
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
endforeach()
