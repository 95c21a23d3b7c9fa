# Toolchain file: Cortex-M7 with its double-precision FPU (FPv5-D16), hard float.
# QEMU: qemu-system-arm -M mps2-an500 (docs/embedded.md).
set(CCR_ARM_CPU_FLAGS -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard)
include("${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake")
