#pragma once
/// \file semihosting.hpp
/// Arm semihosting on M-profile cores (bkpt 0xab): text out through the debugger or QEMU
/// (-semihosting-config enable=on,target=native), and the end of the program. Nothing
/// here allocates or uses newlib's stdio.

namespace semihosting {

enum Op : int {
  SYS_WRITEC = 0x03,  ///< one character, at the address in r1
  SYS_WRITE0 = 0x04,  ///< a NUL-terminated string, at the address in r1
  SYS_EXIT = 0x18,    ///< the end; on AArch32 r1 is the reason code itself
};

/// Reason codes of SYS_EXIT: QEMU exits with status 0 for the first, 1 for any other.
enum Reason : int {
  ADP_Stopped_ApplicationExit = 0x20026,
  ADP_Stopped_RunTimeErrorUnknown = 0x20023,
};

inline int call(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

/// Writes s (NUL-terminated) to the host's console.
inline void write0(const char* s) { call(SYS_WRITE0, s); }

/// Ends the program: QEMU exits with 0 when ok, else 1.
[[noreturn]] inline void exit(bool ok) {
  for (;;) {
    call(SYS_EXIT, reinterpret_cast<const void*>(ok ? ADP_Stopped_ApplicationExit : ADP_Stopped_RunTimeErrorUnknown));
  }
}

}  // namespace semihosting
