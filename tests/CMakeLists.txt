# ccr tests: Catch2 unit tests (one executable per tests/test_*.cpp), the
# allocation-counter self-test, realtime no-exceptions builds, a downstream
# find_package(ccr) check and the README snippet check.

find_package(Catch2 2.13 REQUIRED)
include(Catch)

# ---------------------------------------------------------------------------
# Settings shared by every test executable.
add_library(ccr_test_options INTERFACE)
target_link_libraries(ccr_test_options INTERFACE ccr::ccr)
# CCR_NO_FORCED_INLINE (include/ccr/detail/config.hpp): the tests compile the kernels
# without always_inline/flatten, in every build. On x86-64 (SSE2, no contraction) that
# gives the same numbers as the shipped code, for a half to a third of the compile time
# (docs/testing.md); the shipped, forced-inline code is what the benchmarks, ccr_sim,
# pyccr (the python stage) and the firmware (checked against the host) run.
target_compile_definitions(ccr_test_options INTERFACE
  EIGEN_RUNTIME_NO_MALLOC
  CCR_NO_FORCED_INLINE
  CCR_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# -O2 instead of Release's -O3 for the tests (after it on the command line, so it wins): the
# same IEEE arithmetic (no -ffast-math, so neither level reassociates or contracts beyond the
# other), without -O3's extra inlining, unrolling and vectorisation of test code, which cost
# 45 % more compile time (test_clik_status.cpp: 102.5 s against 70.5 s of CPU,
# docs/testing.md). The shipped code (ccr_sim, pyccr, the benchmarks, the firmware) keeps -O3.
target_compile_options(ccr_test_options INTERFACE $<$<AND:$<CONFIG:Release>,$<CXX_COMPILER_ID:GNU,Clang>>:-O2>)
# The batch kernels' AVX2 variant (include/ccr/batch/isa.hpp) is flattened even with
# CCR_NO_FORCED_INLINE, and so compiled, instrumented, it took the sanitizer build's
# test_batch and test_workspace 5 minutes instead of 2.4 (two cores): the sanitizer build
# tests the build's own variant only (the release build compares the two bit for bit).
if(CCR_SANITIZE)
  target_compile_definitions(ccr_test_options INTERFACE CCR_BATCH_NO_DISPATCH)
endif()
# "support/alloc_counter.hpp" and "alloc_counter.hpp" both resolve.
target_include_directories(ccr_test_options INTERFACE
  "${CMAKE_CURRENT_SOURCE_DIR}"
  "${CMAKE_CURRENT_SOURCE_DIR}/support")

# The Catch2 main, compiled once.
add_library(ccr_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(ccr_catch_main PUBLIC Catch2::Catch2)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 + sanitizers: false -Wmaybe-uninitialized inside <regex>, used by Catch2.
  target_compile_options(ccr_catch_main PRIVATE -Wno-maybe-uninitialized)
endif()
# Catch2's own implementation (reporters, registry, matchers) is not what the sanitizers
# check, and instrumented at -O1 -g it costs 4x the CPU time of a plain -O1 build (59 s
# against 14 s, docs/testing.md): it is compiled uninstrumented, without debug information,
# and linked into the sanitized tests as any uninstrumented library is.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  if(CCR_SANITIZE)
    get_target_property(CCR_CATCH_MAIN_OPTIONS ccr_catch_main COMPILE_OPTIONS)
    list(REMOVE_ITEM CCR_CATCH_MAIN_OPTIONS ${CCR_SANITIZE_COMPILE_FLAGS})
    set_target_properties(ccr_catch_main PROPERTIES COMPILE_OPTIONS "${CCR_CATCH_MAIN_OPTIONS}")
  endif()
  target_compile_options(ccr_catch_main PRIVATE -O1 -g0)
endif()

# Counting global operator new/delete + ccr_test::AllocationGuard. An object
# library, so that its replacement operators always end up in the binary.
add_library(ccr_alloc_counter OBJECT support/alloc_counter.cpp)
target_link_libraries(ccr_alloc_counter PUBLIC ccr_test_options)

# Environment of every discovered Catch2 test (catch_discover_tests splits
# lists, so only one variable fits here; CCR_SWEEP_SCALE and the sanitizer
# options are inherited from the caller of ctest).
set(CCR_TEST_ENVIRONMENT "CCR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# Precompiled headers: Catch2, Eigen, the core and the standard headers the tests use,
# parsed once (in the first test target) instead of once per test executable. Every Catch2
# test has the same flags, so the others reuse that PCH (docs/testing.md: the
# sanitizer stage's time). Off with -DCCR_TEST_PCH=OFF.
option(CCR_TEST_PCH "Precompile Catch2, Eigen and ccr headers for the tests" ON)
set(CCR_TEST_PCH_HEADERS <algorithm> <cmath> <random> <string> <vector> <catch2/catch.hpp> <Eigen/Dense>
    "${PROJECT_SOURCE_DIR}/include/ccr/ccr.hpp" "${PROJECT_SOURCE_DIR}/include/ccr/error.hpp")
set(CCR_TEST_PCH_OWNER "")

# ccr_add_catch_test(<name> <sources>...)
function(ccr_add_catch_test name)
  # catch_discover_tests registers each test case by name in a CMake list: a ';' in a
  # name splits it into two ctest entries whose filters match nothing, and Catch2 then
  # passes without running the case. Refused here, by file.
  foreach(source IN LISTS ARGN)
    get_filename_component(path "${source}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    file(READ "${path}" text)
    string(REGEX MATCH "TEST_CASE\\(\"[^\"]*;[^\"]*\"" bad "${text}")
    if(bad)
      message(FATAL_ERROR "${path}: ${bad}...: a test case name must not contain ';' (ctest would "
                          "split it and run nothing)")
    endif()
  endforeach()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ccr::ccr ccr_test_options ccr_catch_main ccr_alloc_counter Catch2::Catch2)
  if(TARGET ccr_io)
    target_link_libraries(${name} PRIVATE ccr_io)
  endif()
  if(CCR_TEST_PCH AND CCR_TEST_PCH_OWNER)
    target_precompile_headers(${name} REUSE_FROM ${CCR_TEST_PCH_OWNER})
  elseif(CCR_TEST_PCH)
    target_precompile_headers(${name} PRIVATE ${CCR_TEST_PCH_HEADERS})
    set(CCR_TEST_PCH_OWNER ${name} PARENT_SCOPE)
  endif()
  catch_discover_tests(${name}
    TEST_PREFIX "${name}:"
    PROPERTIES ENVIRONMENT "${CCR_TEST_ENVIRONMENT}" TIMEOUT 900)
endfunction()

# First, so that it owns the precompiled header: the others wait for the whole owner
# target to be built (REUSE_FROM), and this one is small.
ccr_add_catch_test(test_alloc_counter_selftest support/test_alloc_counter_selftest.cpp)

# Not in the sanitizer build: units whose checks are numbers, of code other than the library's
# or of library calls that sanitized suites make too. test_statics_references calls no library
# code (tests/support's Cosserat rod, elastica and load sweep); test_statics_accuracy compares
# the statics with them over seeded load sweeps, through the solver calls test_statics makes
# sanitized (its sweeps took 370 s of the sanitizer stage's test time); test_baseline checks
# bench/baseline.hpp against ClikSolver<double, 3>'s step, which test_clik runs sanitized. They
# run in the release build; here they would cost compile and run time for no check of the
# library's memory or behaviour (docs/testing.md).
set(CCR_TEST_NOT_SANITIZED test_statics_references test_statics_accuracy test_baseline)
# Units that run in both builds: test_batch compares the batch kernels' AVX2 variant with the
# SSE2 one bit for bit, and the AVX2 variant exists only outside the sanitizer build
# (CCR_BATCH_NO_DISPATCH above; batch_avx2_calls below reads that binary).
set(CCR_TEST_ALSO_UNSANITIZED test_batch)

# CCR_TEST_SET: which Catch2 units this tree builds. "all" (the default): every unit. "unsanitized":
# only those the sanitizer build leaves out or cannot check (the two lists above), for a run whose
# sanitizer build runs the rest, as scripts/test.sh's release stage (each unit is compiled once per
# run, in the build that checks the most: its memory and undefined behaviour as well as its numbers;
# docs/testing.md). The other tests of this file (realtime, chart mask, downstream, README snippets)
# are in both.
set(CCR_TEST_SET "all" CACHE STRING "Catch2 units to build: all, or unsanitized (those a sanitizer build leaves out)")
set_property(CACHE CCR_TEST_SET PROPERTY STRINGS all unsanitized)
if(NOT CCR_TEST_SET MATCHES "^(all|unsanitized)$")
  message(FATAL_ERROR "CCR_TEST_SET is '${CCR_TEST_SET}': it must be 'all' or 'unsanitized'")
endif()
if(CCR_TEST_SET STREQUAL "unsanitized" AND CCR_SANITIZE)
  message(FATAL_ERROR "CCR_TEST_SET=unsanitized with CCR_SANITIZE=ON selects the units a sanitizer "
                      "build cannot check: use CCR_TEST_SET=all there")
endif()
file(GLOB CCR_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
list(SORT CCR_TEST_SOURCES)
foreach(src IN LISTS CCR_TEST_SOURCES)
  get_filename_component(name "${src}" NAME_WE)
  if(CCR_SANITIZE AND name IN_LIST CCR_TEST_NOT_SANITIZED)
    continue()
  endif()
  if(CCR_TEST_SET STREQUAL "unsanitized" AND NOT name IN_LIST CCR_TEST_NOT_SANITIZED
     AND NOT name IN_LIST CCR_TEST_ALSO_UNSANITIZED)
    continue()
  endif()
  ccr_add_catch_test(${name} "${src}")
endforeach()

# ---------------------------------------------------------------------------
# realtime_no_exceptions: the real-time path must build and run without
# exceptions and RTTI, for float and for double. Plain main, no Catch2. Not in the
# sanitizer build: what it adds is a build property (no exceptions, no RTTI, no double
# promotion), the same there, while the calls it makes run sanitized in the Catch2
# tests; its two units were a sixth of that build's compile time (docs/testing.md).
set(CCR_REALTIME_SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/realtime/no_exceptions.cpp")
if(EXISTS "${CCR_REALTIME_SOURCE}" AND NOT CCR_SANITIZE)
  foreach(scalar IN ITEMS float double)
    set(tgt realtime_no_exceptions_${scalar})
    add_executable(${tgt} "${CCR_REALTIME_SOURCE}")
    target_link_libraries(${tgt} PRIVATE ccr::ccr ccr_test_options ccr_alloc_counter)
    target_compile_definitions(${tgt} PRIVATE CCR_TEST_SCALAR=${scalar})
    if(MSVC)
      target_compile_options(${tgt} PRIVATE /EHs-c- /GR-)
    else()
      target_compile_options(${tgt} PRIVATE -fno-exceptions -fno-rtti)
      if(scalar STREQUAL "float")
        # The float path promotes nothing to double silently (a software call on a
        # single-precision FPU such as the Cortex-M4F's; docs/embedded.md).
        target_compile_options(${tgt} PRIVATE -Wdouble-promotion -Werror=double-promotion)
      endif()
      if(CCR_SANITIZE)
        # UBSan's vptr check needs RTTI.
        target_compile_options(${tgt} PRIVATE -fno-sanitize=vptr)
      endif()
    endif()
    add_test(NAME ${tgt} COMMAND ${tgt})
    set_tests_properties(${tgt} PROPERTIES ENVIRONMENT "${CCR_TEST_ENVIRONMENT}" TIMEOUT 900)
  endforeach()
endif()

# ---------------------------------------------------------------------------
# chart_mask: CCR_ENABLED_CHARTS with the paper chart only (docs/embedded.md). Its own
# definitions, so no precompiled header; plain main, no Catch2.
add_executable(chart_mask "${CMAKE_CURRENT_SOURCE_DIR}/realtime/chart_mask.cpp")
target_link_libraries(chart_mask PRIVATE ccr::ccr)
target_compile_definitions(chart_mask PRIVATE "CCR_ENABLED_CHARTS=CCR_CHART(paper)")
add_test(NAME chart_mask COMMAND chart_mask)
set_tests_properties(chart_mask PROPERTIES TIMEOUT 900)

# travel_switch: CCR_CABLE_TRAVEL = 0, the cable travel left out (docs/embedded.md); as chart_mask.
add_executable(travel_switch "${CMAKE_CURRENT_SOURCE_DIR}/realtime/travel_switch.cpp")
target_link_libraries(travel_switch PRIVATE ccr::ccr)
target_compile_definitions(travel_switch PRIVATE "CCR_CABLE_TRAVEL=0")
add_test(NAME travel_switch COMMAND travel_switch)
set_tests_properties(travel_switch PROPERTIES TIMEOUT 900)

# ---------------------------------------------------------------------------
# downstream_find_package: install this build tree to a temporary prefix,
# then configure, build and run tests/downstream against it.
find_program(CCR_NINJA_EXECUTABLE NAMES ninja ninja-build)
mark_as_advanced(CCR_NINJA_EXECUTABLE)
if(CCR_SANITIZE)
  string(JOIN " " CCR_DOWNSTREAM_CXX_FLAGS ${CCR_SANITIZE_COMPILE_FLAGS})
else()
  set(CCR_DOWNSTREAM_CXX_FLAGS "")
endif()
add_test(NAME downstream_find_package
  COMMAND "${CMAKE_COMMAND}"
    "-DCCR_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "-DCCR_CONFIG=$<CONFIG>"
    "-DCCR_DOWNSTREAM_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream"
    "-DCCR_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream_work"
    "-DCCR_EXPECTED_VERSION=${PROJECT_VERSION}"
    "-DCCR_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DCCR_CXX_FLAGS=${CCR_DOWNSTREAM_CXX_FLAGS}"
    "-DCCR_NINJA=${CCR_NINJA_EXECUTABLE}"
    "-DCCR_DOWNSTREAM_IO=$<BOOL:$<TARGET_EXISTS:ccr_io>>"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake")
set_tests_properties(downstream_find_package PROPERTIES TIMEOUT 900)

# ---------------------------------------------------------------------------
# readme_snippets: every ```cpp block of README.md must compile against the
# in-tree headers with the project's compiler and run successfully; a README
# without one fails. Not in the sanitizer build: compiling the snippets there took
# three minutes of a test run for calls the sanitized Catch2 tests make too.
find_program(CCR_PYTHON3_EXECUTABLE NAMES python3 python REQUIRED)
mark_as_advanced(CCR_PYTHON3_EXECUTABLE)
if(NOT CCR_SANITIZE)
  set(CCR_SNIPPET_FLAGS -std=c++17 -O1)
  # Commas inside generator expressions must be spelled $<COMMA>.
  set(_json_sep "\"$<COMMA>\n    \"")
  string(REPLACE "," "$<COMMA>" CCR_SNIPPET_FLAGS_GENEX "${CCR_SNIPPET_FLAGS}")
  set(CCR_SNIPPET_CONFIG "${CMAKE_CURRENT_BINARY_DIR}/readme/$<CONFIG>/snippet_config.json")
  file(GENERATE OUTPUT "${CCR_SNIPPET_CONFIG}" CONTENT "{
    \"cxx\": \"${CMAKE_CXX_COMPILER}\",
    \"flags\": [
      \"$<JOIN:${CCR_SNIPPET_FLAGS_GENEX},${_json_sep}>\"
    ],
    \"include_dirs\": [
      \"$<JOIN:$<REMOVE_DUPLICATES:$<TARGET_PROPERTY:ccr,INTERFACE_INCLUDE_DIRECTORIES>>,${_json_sep}>\"
    ],
    \"system_include_dirs\": [
      \"$<JOIN:$<REMOVE_DUPLICATES:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>>,${_json_sep}>\"
    ],
    \"definitions\": [
      \"$<JOIN:$<REMOVE_DUPLICATES:$<TARGET_PROPERTY:ccr,INTERFACE_COMPILE_DEFINITIONS>>,${_json_sep}>\"
    ]
  }
  ")
  add_test(NAME readme_snippets
    COMMAND "${CCR_PYTHON3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/readme/extract_snippets.py"
      "${PROJECT_SOURCE_DIR}/README.md" "${CMAKE_CURRENT_BINARY_DIR}/readme/snippets"
      --config "${CCR_SNIPPET_CONFIG}")
  set_tests_properties(readme_snippets PROPERTIES TIMEOUT 900)
endif()

# ---------------------------------------------------------------------------
# batch_avx2_calls: where the batch kernels have an AVX2 variant (include/ccr/batch/isa.hpp;
# x86 with GCC or Clang, no -mavx in the flags), no call is left in it to code that may be
# compiled without AVX2 (tests/isa/avx2_calls.py), checked in test_batch (the variant is
# flattened in every build, CCR_NO_FORCED_INLINE or not, so as pyccr and the benchmarks
# compile it). Needs objdump; not in the sanitizer build (its checks are calls).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_INCLUDES "${PROJECT_SOURCE_DIR}/include")
check_cxx_source_compiles("#include <ccr/batch/isa.hpp>
#if !defined(CCR_BATCH_AVX2_VARIANT)
#error no AVX2 variant
#endif
int main() { return 0; }" CCR_HAS_BATCH_AVX2_VARIANT)
unset(CMAKE_REQUIRED_INCLUDES)
find_program(CCR_OBJDUMP_EXECUTABLE NAMES objdump)
mark_as_advanced(CCR_OBJDUMP_EXECUTABLE)
if(CCR_HAS_BATCH_AVX2_VARIANT AND CCR_OBJDUMP_EXECUTABLE AND NOT CCR_SANITIZE AND TARGET test_batch)
  add_test(NAME batch_avx2_calls
    COMMAND "${CCR_PYTHON3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/isa/avx2_calls.py" "$<TARGET_FILE:test_batch>"
      --objdump "${CCR_OBJDUMP_EXECUTABLE}")
  set_tests_properties(batch_avx2_calls PROPERTIES TIMEOUT 300)
endif()

# ---------------------------------------------------------------------------
# The scenario fuzzer (libFuzzer, clang only): tests/fuzz, OFF by default.
option(CCR_BUILD_FUZZ "Build the libFuzzer scenario fuzzer (clang only)" OFF)
if(CCR_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
