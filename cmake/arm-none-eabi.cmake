# Toolchain file: bare-metal Arm Cortex-M with the GNU Arm Embedded toolchain (Debian:
# gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib).
#
#   cmake -S examples/cortex_m -B build/m7 -DCMAKE_TOOLCHAIN_FILE=cmake/arm-cortex-m7.cmake
#
# Not used directly: cmake/arm-cortex-m7.cmake and cmake/arm-cortex-m4f.cmake set
# CCR_ARM_CPU_FLAGS (the core and its FPU) and include this file. Every object and the
# link get the same CPU flags, so newlib and libstdc++ come from the matching multilib
# (arm-none-eabi-gcc -print-multi-directory with the same flags).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CCR_ARM_PREFIX "arm-none-eabi-" CACHE STRING "Prefix of the GNU Arm Embedded tools")
find_program(CMAKE_C_COMPILER ${CCR_ARM_PREFIX}gcc REQUIRED)
find_program(CMAKE_CXX_COMPILER ${CCR_ARM_PREFIX}g++ REQUIRED)
set(CMAKE_ASM_COMPILER "${CMAKE_C_COMPILER}")
find_program(CMAKE_SIZE ${CCR_ARM_PREFIX}size)
find_program(CMAKE_OBJCOPY ${CCR_ARM_PREFIX}objcopy)

# No operating system to link a test program against: try_compile builds a library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

string(JOIN " " _ccr_arm_flags ${CCR_ARM_CPU_FLAGS} -mthumb)
set(CMAKE_C_FLAGS_INIT "${_ccr_arm_flags}")
set(CMAKE_CXX_FLAGS_INIT "${_ccr_arm_flags}")
set(CMAKE_ASM_FLAGS_INIT "${_ccr_arm_flags}")
# (The link line gets them from CMAKE_CXX_FLAGS.)

# Headers and libraries of the target only; programs of the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
