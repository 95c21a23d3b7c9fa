# Driver of the downstream_find_package test:
#   cmake -DCCR_BUILD_DIR=... -DCCR_DOWNSTREAM_SOURCE_DIR=... -DCCR_WORK_DIR=...
#         -DCCR_EXPECTED_VERSION=... [-DCCR_CONFIG=...] [-DCCR_CXX_COMPILER=...]
#         [-DCCR_CXX_FLAGS=...] [-DCCR_NINJA=...] [-DCCR_DOWNSTREAM_IO=1] -P run.cmake
# 1. cmake --install <build dir> --prefix <work>/prefix
# 2. configure + build tests/downstream against that prefix (Ninja if given)
# 3. run the app, check that it prints the expected version.
cmake_minimum_required(VERSION 3.20)

foreach(var CCR_BUILD_DIR CCR_DOWNSTREAM_SOURCE_DIR CCR_WORK_DIR CCR_EXPECTED_VERSION)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run.cmake: ${var} is not set")
  endif()
endforeach()

set(prefix "${CCR_WORK_DIR}/prefix")
set(build "${CCR_WORK_DIR}/build")
file(REMOVE_RECURSE "${CCR_WORK_DIR}")
file(MAKE_DIRECTORY "${CCR_WORK_DIR}")

function(run_step what)
  execute_process(COMMAND ${ARGN}
                  RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "downstream: ${what} failed (${rc})\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# 1. install
set(install_cmd "${CMAKE_COMMAND}" --install "${CCR_BUILD_DIR}" --prefix "${prefix}")
if(CCR_CONFIG)
  list(APPEND install_cmd --config "${CCR_CONFIG}")
endif()
run_step("install" ${install_cmd})
message(STATUS "installed ccr to ${prefix}")

# 2. configure + build
set(configure_cmd "${CMAKE_COMMAND}" -S "${CCR_DOWNSTREAM_SOURCE_DIR}" -B "${build}"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release)
if(CCR_NINJA)
  list(APPEND configure_cmd -G Ninja "-DCMAKE_MAKE_PROGRAM=${CCR_NINJA}")
endif()
if(CCR_CXX_COMPILER)
  list(APPEND configure_cmd "-DCMAKE_CXX_COMPILER=${CCR_CXX_COMPILER}")
endif()
if(CCR_DOWNSTREAM_IO)
  list(APPEND configure_cmd -DCCR_DOWNSTREAM_IO=ON)
endif()
if(CCR_CXX_FLAGS)
  list(APPEND configure_cmd "-DCMAKE_CXX_FLAGS=${CCR_CXX_FLAGS}"
                            "-DCMAKE_EXE_LINKER_FLAGS=${CCR_CXX_FLAGS}")
endif()
run_step("configure" ${configure_cmd})
set(configure_output "${step_output}")

# find_package must have found the freshly installed copy.
string(REGEX MATCH "ccr_DIR: ([^\n]*)" _ "${configure_output}")
set(found_dir "${CMAKE_MATCH_1}")
file(REAL_PATH "${prefix}" real_prefix)
if(found_dir STREQUAL "")
  message(FATAL_ERROR "downstream: could not read ccr_DIR from configure output\n${configure_output}")
endif()
file(REAL_PATH "${found_dir}" real_found_dir)
string(FIND "${real_found_dir}" "${real_prefix}/" pos)
if(NOT pos EQUAL 0)
  message(FATAL_ERROR "downstream: found ccr in ${found_dir}, not in the test prefix ${prefix}")
endif()

run_step("build" "${CMAKE_COMMAND}" --build "${build}" --config Release)

# 3. run
find_program(app NAMES app PATHS "${build}" "${build}/Release" NO_DEFAULT_PATH)
if(NOT app)
  message(FATAL_ERROR "downstream: built app not found in ${build}")
endif()
run_step("run" "${app}")
string(FIND "${step_output}" "${CCR_EXPECTED_VERSION}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "downstream: app printed '${step_output}', expected it to contain ${CCR_EXPECTED_VERSION}")
endif()
message(STATUS "downstream app: ${step_output}")
message(STATUS "downstream_find_package: OK (ccr ${CCR_EXPECTED_VERSION} from ${found_dir})")
