# ccr_bench: timings of the per-step calls (see bench/README in docs/benchmarks.md).
# Two builds of the same source: the project's Release flags for baseline x86-64,
# and the same plus -march=native.
foreach(variant IN ITEMS baseline native)
  if(variant STREQUAL "baseline")
    set(target ccr_bench)
  else()
    set(target ccr_bench_native)
  endif()
  if(variant STREQUAL "native")
    # Built on demand by bench/run.sh; the test build compiles the baseline variant only.
    add_executable(${target} EXCLUDE_FROM_ALL ccr_bench.cpp)
  else()
    add_executable(${target} ccr_bench.cpp)
  endif()
  target_link_libraries(${target} PRIVATE ccr::ccr)
  if(variant STREQUAL "native" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endforeach()
