# pyccr: the pybind11 extension module _pyccr, installed into the pyccr package
# (the pure-Python part, python/pyccr, is packaged by scikit-build-core's
# wheel.packages). Built when CCR_BUILD_PYTHON is ON, normally through
# `pip install .` (pyproject.toml), also from a plain CMake tree.

find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)

# pybind11's CMake package: found through CMAKE_PREFIX_PATH (scikit-build-core
# adds the build environment), else asked from the interpreter.
find_package(pybind11 3.0 CONFIG QUIET)
if(NOT pybind11_FOUND)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE CCR_PYBIND11_CMAKEDIR OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE CCR_PYBIND11_RESULT ERROR_QUIET)
  if(CCR_PYBIND11_RESULT EQUAL 0)
    set(pybind11_DIR "${CCR_PYBIND11_CMAKEDIR}" CACHE PATH "pybind11 CMake package" FORCE)
  endif()
  find_package(pybind11 3.0 CONFIG REQUIRED)
endif()

# bind_solver.cpp first: it is the largest unit (the solver for five model types), about
# as long as all the others together, so Ninja starts it first and two cores finish
# together (docs/testing.md).
python_add_library(_pyccr MODULE WITH_SOABI
  bind_solver.cpp
  batch_calls.cpp
  module.cpp
  common.cpp
  bind_model.cpp
  bind_kinematics.cpp
  bind_cables.cpp
  bind_paths.cpp
  bind_scenario.cpp
  bind_frames.cpp
  bind_workspace.cpp
  bind_statics.cpp)
target_link_libraries(_pyccr PRIVATE ccr::ccr pybind11::headers)
# pybind11, Eigen and the core, parsed once for the ten units instead of once each
# (docs/testing.md: the python stage's time).
target_precompile_headers(_pyccr PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/common.hpp")
target_compile_definitions(_pyccr PRIVATE PYCCR_VERSION="${PROJECT_VERSION}")
set_target_properties(_pyccr PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# Scenario files (ccr_io, which needs toml++) are optional: without them the
# package still builds and pyccr.HAS_SCENARIOS is False.
if(TARGET ccr_io)
  target_link_libraries(_pyccr PRIVATE ccr_io)
  set_property(TARGET ccr_io PROPERTY POSITION_INDEPENDENT_CODE ON)
  target_compile_definitions(_pyccr PRIVATE CCR_PYTHON_HAS_SCENARIOS=1)
  message(STATUS "pyccr: scenario bindings on (ccr_io)")
else()
  # The output rules (ccr/io/output_file.hpp) need no toml++: write_frames uses them.
  target_sources(_pyccr PRIVATE "${PROJECT_SOURCE_DIR}/src/output_file.cpp" "${PROJECT_SOURCE_DIR}/src/input_file.cpp")
  target_compile_definitions(_pyccr PRIVATE CCR_PYTHON_HAS_SCENARIOS=0)
  message(STATUS "pyccr: scenario bindings off (no ccr_io target; toml++ missing?)")
endif()

# Component "python": the wheel installs only this (pyproject.toml install.components),
# not the C++ headers and CMake package of the top-level install rules.
install(TARGETS _pyccr LIBRARY DESTINATION pyccr COMPONENT python)
