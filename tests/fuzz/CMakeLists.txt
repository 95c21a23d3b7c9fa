# The scenario fuzzer (libFuzzer), built only with CCR_BUILD_FUZZ=ON and clang:
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build/fuzz -G Ninja -DCCR_BUILD_FUZZ=ON
#   cmake --build build/fuzz --target fuzz_scenario
# scripts/test_extra.sh does this, replays the regressions and fuzzes for a bounded time.
#
# The fuzzer compiles ccr_io's sources itself and toml++ header-only
# (TOML_HEADER_ONLY=1, the shared libtomlplusplus is not linked), so that the
# sanitizers and the coverage instrumentation see inside both.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "ccr: CCR_BUILD_FUZZ needs clang (libFuzzer); the compiler is ${CMAKE_CXX_COMPILER_ID}: "
                  "configure with CC=clang-14 CXX=clang++-14. The fuzzer is not built.")
  return()
endif()
find_file(CCR_TOMLPP_HEADER NAMES toml++/toml.h toml++/toml.hpp)
mark_as_advanced(CCR_TOMLPP_HEADER)
if(NOT CCR_TOMLPP_HEADER)
  message(WARNING "ccr: CCR_BUILD_FUZZ needs toml++'s headers (libtomlplusplus-dev); the fuzzer is not built.")
  return()
endif()
get_filename_component(CCR_TOMLPP_INCLUDE_DIR "${CCR_TOMLPP_HEADER}" DIRECTORY)
get_filename_component(CCR_TOMLPP_INCLUDE_DIR "${CCR_TOMLPP_INCLUDE_DIR}" DIRECTORY)

# scenarios/paper.toml embedded as in src/ (its own copy, in this directory).
set(CCR_FUZZ_PAPER_CPP "${CMAKE_CURRENT_BINARY_DIR}/generated/paper_scenario_toml.cpp")
add_custom_command(
  OUTPUT "${CCR_FUZZ_PAPER_CPP}"
  COMMAND "${CMAKE_COMMAND}" "-DINPUT=${PROJECT_SOURCE_DIR}/scenarios/paper.toml" "-DOUTPUT=${CCR_FUZZ_PAPER_CPP}"
          -DNAMESPACE=ccr::io -DFUNCTION=paper_scenario_toml
          -P "${PROJECT_SOURCE_DIR}/src/embed_file.cmake"
  DEPENDS "${PROJECT_SOURCE_DIR}/scenarios/paper.toml" "${PROJECT_SOURCE_DIR}/src/embed_file.cmake"
  COMMENT "Embedding scenarios/paper.toml (fuzzer)"
  VERBATIM)

set(CCR_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
  "-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/ubsan_ignorelist.txt")
add_executable(fuzz_scenario
  fuzz_scenario.cpp
  ${CCR_IO_SOURCES}
  "${CCR_FUZZ_PAPER_CPP}")
target_link_libraries(fuzz_scenario PRIVATE ccr::ccr)
target_include_directories(fuzz_scenario PRIVATE "${PROJECT_SOURCE_DIR}/src" "${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(fuzz_scenario SYSTEM PRIVATE "${CCR_TOMLPP_INCLUDE_DIR}")
# CCR_NO_FORCED_INLINE: as in the sanitizer build (CMakeLists.txt), for a third of the
# compile time; the fuzzer looks for crashes and sanitizer reports, not speed.
target_compile_definitions(fuzz_scenario PRIVATE
  TOML_HEADER_ONLY=1
  CCR_NO_FORCED_INLINE
  "CCR_FUZZ_SCENARIO_DIR=\"${PROJECT_SOURCE_DIR}/scenarios\"")
target_compile_options(fuzz_scenario PRIVATE ${CCR_FUZZ_FLAGS} -g -O1
  "SHELL:-include ${CMAKE_CURRENT_SOURCE_DIR}/toml_assert.hpp")
target_link_options(fuzz_scenario PRIVATE ${CCR_FUZZ_FLAGS})

# Every input of tests/fuzz/regressions (one per crash found, plus hand-written edge
# cases) and of the seed corpus, run once (-runs=0: load, execute, no mutation).
foreach(set IN ITEMS regressions corpus)
  add_test(NAME fuzz_${set}
    COMMAND fuzz_scenario -runs=0 -timeout=10 -rss_limit_mb=2048 "-dict=${CMAKE_CURRENT_SOURCE_DIR}/scenario.dict"
            "${CMAKE_CURRENT_SOURCE_DIR}/${set}")
  set_tests_properties(fuzz_${set} PROPERTIES TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
endforeach()
