# Toolchain file: Cortex-M4F with its single-precision FPU (FPv4-SP-D16), hard float:
# a double operation is a software call here. QEMU: qemu-system-arm -M mps2-an386.
set(CCR_ARM_CPU_FLAGS -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
include("${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake")
