# The ccr firmware example for bare-metal Cortex-M (docs/embedded.md): copy this directory
# into a project, point CCR_INCLUDE_DIR at ccr's include/ and EIGEN3_INCLUDE_DIR at Eigen.
# From ccr's root (the toolchain file's path absolute: CMake resolves a relative one against
# the build folder):
#
#   cmake -S examples/cortex_m -B build/fw-m4f -G Ninja -DCMAKE_TOOLCHAIN_FILE=$PWD/cmake/arm-cortex-m4f.cmake
#   cmake --build build/fw-m4f          # ccr_firmware.elf, its map and its .su files
#
# The defaults fit the toolchain file's board: the M7 runs double at -O2 in 96 KiB of code,
# the M4F float at -Os in the 64 KiB of DESIGN's budget; scripts/test_cross.sh builds both with these
# defaults alone. Other choices are CCR_FW_SCALAR, CCR_FW_OPT, CCR_FW_CODE_BUDGET_KIB.
#
# Configured without a cross toolchain, it builds host_reference instead: the same run on
# the host, in float and in double (scripts/check_firmware.py compares the two).
cmake_minimum_required(VERSION 3.20...3.28)
project(ccr_cortex_m LANGUAGES CXX)

set(CCR_INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../include" CACHE PATH "ccr's include directory")
# Eigen is headers only: look on the build machine even when cross-compiling.
find_path(EIGEN3_INCLUDE_DIR Eigen/Core PATHS /usr/include/eigen3 /usr/local/include/eigen3
          PATH_SUFFIXES eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)

# Each board's defaults (CCR_ARM_CPU_FLAGS comes from the toolchain file): what builds, fits
# its code region and runs there as it is.
if(CCR_ARM_CPU_FLAGS MATCHES "cortex-m7")
  set(ccr_fw_default_scalar double)
  set(ccr_fw_default_opt -O2)
  set(ccr_fw_default_code_kib 96)
  # run()'s frame holds the model, the solver and its workspace: 20,344 B in double at -O2
  # (-fstack-usage), more than a 16 KiB stack (docs/embedded.md).
  set(ccr_fw_default_stack_kib 32)
elseif(CCR_ARM_CPU_FLAGS MATCHES "cortex-m4")
  set(ccr_fw_default_scalar float)
  set(ccr_fw_default_opt -Os)
  set(ccr_fw_default_code_kib 64)  # DESIGN's budget for n = 3, float, one chart
else()
  set(ccr_fw_default_scalar float)
  set(ccr_fw_default_opt -O2)
  set(ccr_fw_default_code_kib 96)
endif()
set(CCR_FW_SCALAR "${ccr_fw_default_scalar}" CACHE STRING "Scalar of the firmware's run: float or double")
set_property(CACHE CCR_FW_SCALAR PROPERTY STRINGS float double)
set(CCR_FW_OPT "${ccr_fw_default_opt}" CACHE STRING "Optimisation flags (-O2, -Os; more flags separated by spaces)")
set(CCR_FW_CHARTS "CCR_CHART(paper)" CACHE STRING
    "CCR_ENABLED_CHARTS: the charts compiled in (an OR of CCR_CHART(kind) bits, ccr/detail/config.hpp)")
set(CCR_FW_CABLE_TRAVEL "0" CACHE STRING
    "CCR_CABLE_TRAVEL: 1 compiles the cable-travel limit in (the paper's robot has none; 0 leaves its code out)")
set(CCR_FW_CODE_BUDGET_KIB "${ccr_fw_default_code_kib}" CACHE STRING
    "Length of the linker script's CODE region [KiB]: the code budget")
if(NOT DEFINED ccr_fw_default_stack_kib)
  set(ccr_fw_default_stack_kib 16)
endif()
set(CCR_FW_STACK_KIB "${ccr_fw_default_stack_kib}" CACHE STRING "Stack [KiB]")
set(CCR_FW_HEAP_KIB "64" CACHE STRING "Heap for set-up [KiB]")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# What both builds share: the optimisation, NDEBUG (no assert: it would pull in stdio), no
# exceptions or RTTI, one chart, and a float path with no silent promotion to double.
# -fno-math-errno: sqrt is the FPU's instruction, with no call to set errno for x < 0.
separate_arguments(CCR_FW_OPT_LIST UNIX_COMMAND "${CCR_FW_OPT}")
set(CCR_FW_COMMON_OPTIONS ${CCR_FW_OPT_LIST} -DNDEBUG -fno-exceptions -fno-rtti -fno-math-errno
    -Wall -Wextra -Wdouble-promotion -Werror=double-promotion)
set(CCR_FW_COMMON_DEFINITIONS "CCR_ENABLED_CHARTS=(${CCR_FW_CHARTS})" "CCR_CABLE_TRAVEL=${CCR_FW_CABLE_TRAVEL}")

if(NOT CMAKE_CROSSCOMPILING)
  add_executable(host_reference host_reference.cpp)
  target_include_directories(host_reference PRIVATE "${CCR_INCLUDE_DIR}")
  target_include_directories(host_reference SYSTEM PRIVATE "${EIGEN3_INCLUDE_DIR}")
  target_compile_options(host_reference PRIVATE ${CCR_FW_COMMON_OPTIONS})
  target_compile_definitions(host_reference PRIVATE ${CCR_FW_COMMON_DEFINITIONS})
  return()
endif()

configure_file(cortex_m.ld.in "${CMAKE_CURRENT_BINARY_DIR}/cortex_m.ld" @ONLY)

add_executable(ccr_firmware firmware.cpp startup.cpp)
set_target_properties(ccr_firmware PROPERTIES SUFFIX ".elf")
target_include_directories(ccr_firmware PRIVATE "${CCR_INCLUDE_DIR}")
target_include_directories(ccr_firmware SYSTEM PRIVATE "${EIGEN3_INCLUDE_DIR}")
target_compile_definitions(ccr_firmware PRIVATE ${CCR_FW_COMMON_DEFINITIONS} CCR_FW_SCALAR=${CCR_FW_SCALAR})
target_compile_options(ccr_firmware PRIVATE ${CCR_FW_COMMON_OPTIONS}
  -ffunction-sections -fdata-sections -fstack-usage)
target_link_options(ccr_firmware PRIVATE
  -nostartfiles --specs=nano.specs
  "-T${CMAKE_CURRENT_BINARY_DIR}/cortex_m.ld"
  -Wl,--gc-sections
  "-Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/ccr_firmware.map"
  # Every heap call goes through startup.cpp's counter.
  -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=_malloc_r,--wrap=_calloc_r,--wrap=_realloc_r)
set_property(TARGET ccr_firmware APPEND PROPERTY LINK_DEPENDS "${CMAKE_CURRENT_BINARY_DIR}/cortex_m.ld")
if(CMAKE_SIZE)
  add_custom_command(TARGET ccr_firmware POST_BUILD COMMAND "${CMAKE_SIZE}" "$<TARGET_FILE:ccr_firmware>" VERBATIM)
endif()
