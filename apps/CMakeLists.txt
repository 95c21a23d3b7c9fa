# ccr_sim: the command-line simulator (scenario file -> CSV + JSON sidecar).
if(NOT TARGET ccr_io)
  message(STATUS "ccr: ccr_sim needs ccr_io (toml++): not built")
  return()
endif()
find_package(CLI11 QUIET)
if(NOT CLI11_FOUND)
  message(WARNING "ccr: CLI11 not found (libcli11-dev): ccr_sim is not built")
  return()
endif()

add_executable(ccr_sim ccr_sim.cpp)
target_link_libraries(ccr_sim PRIVATE ccr_io CLI11::CLI11)
install(TARGETS ccr_sim RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# The command-line test (tests/cli/test_ccr_sim.py): exit codes, messages, files.
# enable_testing() here as well: this directory is added before tests/.
if(CCR_BUILD_TESTS)
  enable_testing()
  find_program(CCR_SIM_PYTHON3 NAMES python3 python REQUIRED)
  mark_as_advanced(CCR_SIM_PYTHON3)
  add_test(NAME ccr_sim_cli
    COMMAND "${CCR_SIM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tests/cli/test_ccr_sim.py"
            "$<TARGET_FILE:ccr_sim>" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(ccr_sim_cli PROPERTIES TIMEOUT 900)
endif()
