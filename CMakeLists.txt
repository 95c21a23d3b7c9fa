cmake_minimum_required(VERSION 3.20...3.28)

project(ccr VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Kinematics of cable-driven multi-section continuum robots")

# ---------------------------------------------------------------------------
# Top-level detection (PROJECT_IS_TOP_LEVEL would need CMake 3.21).
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(CCR_IS_TOP_LEVEL ON)
else()
  set(CCR_IS_TOP_LEVEL OFF)
endif()

# ---------------------------------------------------------------------------
# Options (all prefixed CCR_).
option(CCR_BUILD_TESTS "Build the tests" ${CCR_IS_TOP_LEVEL})
option(CCR_BUILD_APPS "Build the command-line apps (ccr_sim)" ON)
option(CCR_BUILD_BENCH "Build the benchmarks" ON)
option(CCR_BUILD_PYTHON "Build the pybind11 Python bindings" OFF)
option(CCR_SANITIZE "Build everything with AddressSanitizer + UBSan" OFF)
option(CCR_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

if(CCR_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  message(STATUS "ccr: no build type given, defaulting to Release")
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(CCR_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Python builds (pip install .) on a machine without a system Eigen: the
# cmeel-eigen wheel (a build requirement in pyproject.toml) installs Eigen's
# CMake package under <site-packages>/cmeel.prefix. Make every such prefix on
# the interpreter's sys.path findable; a system Eigen is still preferred.
if(CCR_BUILD_PYTHON)
  find_package(Eigen3 3.4 QUIET NO_MODULE)
  if(NOT Eigen3_FOUND)
    if(NOT Python_EXECUTABLE)
      find_package(Python COMPONENTS Interpreter REQUIRED)
    endif()
    execute_process(
      COMMAND "${Python_EXECUTABLE}" -c
        "import os, sys; print(';'.join(sorted({os.path.join(p, 'cmeel.prefix') for p in sys.path if os.path.isdir(os.path.join(p, 'cmeel.prefix'))})))"
      OUTPUT_VARIABLE CCR_CMEEL_PREFIXES OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND CMAKE_PREFIX_PATH ${CCR_CMEEL_PREFIXES})
  endif()
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# ---------------------------------------------------------------------------
# Project-wide compile options. They are directory-scoped, so they apply to
# every target defined here and in the subdirectories (src, apps, bench,
# tests, python) but are NOT propagated to consumers of ccr::ccr.
set(CCR_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
# Sanitizer builds also compile without forced inlining (CCR_NO_FORCED_INLINE in
# include/ccr/detail/config.hpp): the same results on x86-64, and a third of the compile
# time and two thirds of the memory of the test units (docs/testing.md).
set(CCR_SANITIZE_COMPILE_FLAGS ${CCR_SANITIZE_FLAGS} -DCCR_NO_FORCED_INLINE)

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # -Wconversion is deliberately left out: Eigen floods it.
  add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
  if(CCR_WARNINGS_AS_ERRORS)
    add_compile_options(-Werror)
  endif()
  if(CCR_SANITIZE)
    add_compile_options(${CCR_SANITIZE_COMPILE_FLAGS})
    add_link_options(${CCR_SANITIZE_FLAGS})
  endif()
elseif(MSVC)
  add_compile_options(/W4 /permissive-)
  if(CCR_WARNINGS_AS_ERRORS)
    add_compile_options(/WX)
  endif()
  if(CCR_SANITIZE)
    message(WARNING "ccr: CCR_SANITIZE is only supported with GCC/Clang")
  endif()
endif()

# ---------------------------------------------------------------------------
# Generated version header: the version lives only in project() above.
set(CCR_GENERATED_INCLUDE_DIR "${PROJECT_BINARY_DIR}/include")
configure_file("${PROJECT_SOURCE_DIR}/cmake/version.hpp.in"
               "${CCR_GENERATED_INCLUDE_DIR}/ccr/version.hpp" @ONLY)

# ---------------------------------------------------------------------------
# The header-only library target.
add_library(ccr INTERFACE)
add_library(ccr::ccr ALIAS ccr)
target_include_directories(ccr INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CCR_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ccr INTERFACE Eigen3::Eigen)
target_compile_features(ccr INTERFACE cxx_std_17)

# ---------------------------------------------------------------------------
# Subdirectories. Each is added only if its CMakeLists.txt exists and its
# option is on. src (compiled parts such as ccr_io) comes first so that
# later directories can test for its targets with if(TARGET ...).
# The glob makes an existing build tree re-configure by itself when one of
# these CMakeLists.txt files appears or disappears.
file(GLOB CCR_SUBDIR_LISTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt")
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/CMakeLists.txt")
  add_subdirectory(src)
endif()
if(CCR_BUILD_APPS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt")
  add_subdirectory(apps)
endif()
if(CCR_BUILD_BENCH AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()
if(CCR_BUILD_TESTS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt")
  enable_testing()
  add_subdirectory(tests)
endif()
if(CCR_BUILD_PYTHON AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt")
  add_subdirectory(python)
endif()

# ---------------------------------------------------------------------------
# Install: headers (incl. detail/ and the generated version.hpp), the ccr
# target exported as ccr::ccr, ccr_io as ccr::io (component io, when toml++ was
# found; src/CMakeLists.txt), and the package config files.
set(CCR_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/ccr")
if(TARGET ccr_io)
  set(CCR_HAS_IO TRUE)
else()
  set(CCR_HAS_IO FALSE)
endif()

install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/ccr"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.ipp" PATTERN "*.inl")
install(FILES "${CCR_GENERATED_INCLUDE_DIR}/ccr/version.hpp"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/ccr")

install(TARGETS ccr EXPORT ccrTargets)
install(EXPORT ccrTargets
        NAMESPACE ccr::
        FILE ccrTargets.cmake
        DESTINATION "${CCR_INSTALL_CMAKEDIR}")

configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/ccrConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/ccrConfig.cmake"
  INSTALL_DESTINATION "${CCR_INSTALL_CMAKEDIR}")
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/ccrConfigVersion.cmake"
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/ccrConfig.cmake"
              "${PROJECT_BINARY_DIR}/ccrConfigVersion.cmake"
        DESTINATION "${CCR_INSTALL_CMAKEDIR}")
