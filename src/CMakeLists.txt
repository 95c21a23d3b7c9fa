# ccr_io (alias ccr::io): the compiled parts — scenario files (TOML, via toml++),
# runs, CSV and JSON output. A static library with position-independent code, so
# that it links into the Python module as well as into ccr_sim.

# The sources of ccr_io, also compiled into the fuzzer (tests/fuzz) with toml++ header-only.
set(CCR_IO_SOURCES frames_output.cpp input_file.cpp output_file.cpp scenario.cpp sha256.cpp statics_run.cpp
    trajectory.cpp scenario/parser.cpp scenario/overrides.cpp)
list(TRANSFORM CCR_IO_SOURCES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
# The tables of a scenario file, one unit each (src/scenario/tables.hpp lists them): a
# new table's unit is picked up without a line here.
file(GLOB CCR_SCENARIO_TABLE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/scenario/*_table.cpp")
list(SORT CCR_SCENARIO_TABLE_SOURCES)
list(APPEND CCR_IO_SOURCES ${CCR_SCENARIO_TABLE_SOURCES})
set(CCR_IO_SOURCES "${CCR_IO_SOURCES}" PARENT_SCOPE)

# toml++ (Debian: libtomlplusplus-dev, installed by scripts/deps.sh). Without it the
# header-only core still builds; ccr_io, ccr_sim and the scenario bindings are left out.
find_package(tomlplusplus QUIET)
if(NOT tomlplusplus_FOUND)
  message(WARNING "ccr: toml++ not found (libtomlplusplus-dev): ccr_io and ccr_sim are not built")
  return()
endif()

# scenarios/paper.toml compiled into the library (paper_scenario_toml()).
set(CCR_PAPER_TOML "${PROJECT_SOURCE_DIR}/scenarios/paper.toml")
set(CCR_PAPER_TOML_CPP "${CMAKE_CURRENT_BINARY_DIR}/generated/paper_scenario_toml.cpp")
add_custom_command(
  OUTPUT "${CCR_PAPER_TOML_CPP}"
  COMMAND "${CMAKE_COMMAND}" "-DINPUT=${CCR_PAPER_TOML}" "-DOUTPUT=${CCR_PAPER_TOML_CPP}"
          -DNAMESPACE=ccr::io -DFUNCTION=paper_scenario_toml
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_file.cmake"
  DEPENDS "${CCR_PAPER_TOML}" "${CMAKE_CURRENT_SOURCE_DIR}/embed_file.cmake"
  COMMENT "Embedding scenarios/paper.toml"
  VERBATIM)

add_library(ccr_io STATIC ${CCR_IO_SOURCES} "${CCR_PAPER_TOML_CPP}")
add_library(ccr::io ALIAS ccr_io)
set_target_properties(ccr_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ccr_io PUBLIC ccr::ccr tomlplusplus::tomlplusplus)
target_compile_features(ccr_io PUBLIC cxx_std_17)
# Installed and exported beside the header-only core: find_package(ccr COMPONENTS io)
# gives ccr::io (its headers are include/ccr/io, installed with the rest).
set_target_properties(ccr_io PROPERTIES EXPORT_NAME io)
install(TARGETS ccr_io EXPORT ccrTargets ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
