# Toolchain file: aarch64 Linux with Debian's cross compiler (g++-aarch64-linux-gnu),
# programs run under qemu-aarch64 (qemu-user) through CMAKE_CROSSCOMPILING_EMULATOR, so
# ctest runs the cross-built tests on an x86-64 host (scripts/test.sh, stage aarch64).
#
# The target's libraries (libstdc++, libc) are found by the cross compiler itself; the
# emulator is told where the target's dynamic loader and libraries are (-L).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CCR_AARCH64_SYSROOT "/usr/aarch64-linux-gnu" CACHE PATH "Target libraries of the aarch64 cross toolchain")
# The compiler: Debian's cross GCC (the default), or clang 14 targeting aarch64 with that GCC's
# libstdc++ and libc (CCR_AARCH64_COMPILER=clang: scripts/test_cross.sh, which compiles the
# template-heavy test units in about half of GCC's time, docs/testing.md).
set(CCR_AARCH64_COMPILER "gcc" CACHE STRING "gcc (aarch64-linux-gnu-g++) or clang (clang++-14 --target=aarch64-linux-gnu)")
if(CCR_AARCH64_COMPILER STREQUAL "clang")
  find_program(CMAKE_C_COMPILER clang-14 REQUIRED)
  find_program(CMAKE_CXX_COMPILER clang++-14 REQUIRED)
  set(CMAKE_C_COMPILER_TARGET aarch64-linux-gnu)
  set(CMAKE_CXX_COMPILER_TARGET aarch64-linux-gnu)
  # GCC's default on aarch64: multiply-adds contracted into FMAs across statements too (clang's
  # default contracts within an expression only), so the tests' tolerances meet the most
  # contraction either compiler chooses.
  set(CMAKE_C_FLAGS_INIT "-ffp-contract=fast")
  set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=fast")
elseif(CCR_AARCH64_COMPILER STREQUAL "gcc")
  find_program(CMAKE_C_COMPILER aarch64-linux-gnu-gcc REQUIRED)
  find_program(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++ REQUIRED)
else()
  message(FATAL_ERROR "CCR_AARCH64_COMPILER is '${CCR_AARCH64_COMPILER}': it must be 'gcc' or 'clang'")
endif()
find_program(CCR_QEMU_AARCH64 qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR "${CCR_QEMU_AARCH64};-L;${CCR_AARCH64_SYSROOT}")

# Headers and libraries: the host's architecture-independent ones (Eigen, Catch2 are
# header-only or built from source here) and the target's; programs of the host.
set(CMAKE_FIND_ROOT_PATH "${CCR_AARCH64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
