/// \file startup.cpp
/// What runs before and beneath main() on the bare Cortex-M: the vector table, the reset
/// handler (FPU on, .data copied from its load image, .bss zeroed, static constructors),
/// the fault handlers, the heap for newlib (_sbrk) and the wrapped allocator that counts
/// every heap call and traps one made after set-up (heap_lock()). Linker symbols come from
/// cortex_m.ld.in. No outside code: newlib and libstdc++ only.

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <reent.h>

#include "firmware.hpp"
#include "semihosting.hpp"

extern "C" {
// Linker script symbols.
extern std::uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern std::uint32_t __stack_top[];
extern char __heap_start[], __heap_end[];

void __libc_init_array();
int main();
[[noreturn]] void reset_handler();
[[noreturn]] void fault_handler();
[[noreturn]] void after_reset();

/// The reset handler's second half: memory set up as the C++ program expects, then main().
void after_reset() {
  for (std::uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = __bss_start; dst < __bss_end;) *dst++ = 0;
  __libc_init_array();
  const int rc = main();
  semihosting::exit(rc == 0);
}

/// Enables the FPU (CPACR: full access to CP10 and CP11) before any code that may use it,
/// then continues in C++.
__attribute__((naked, noreturn)) void reset_handler() {
  __asm__ volatile(
      "movw r0, #0xED88\n"
      "movt r0, #0xE000\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b after_reset\n");
}

void fault_handler() {
  semihosting::write0("FAULT: a Cortex-M fault exception\n");
  semihosting::exit(false);
}

using Handler = void (*)();
/// The Cortex-M vector table: the initial stack pointer, then the 15 system exceptions
/// (no interrupt is enabled: every one is a fault here).
__attribute__((section(".vectors"), used)) const Handler vector_table[16] = {
    reinterpret_cast<Handler>(__stack_top),
    reset_handler,
    fault_handler,  // NMI
    fault_handler,  // HardFault
    fault_handler,  // MemManage
    fault_handler,  // BusFault
    fault_handler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    fault_handler,  // SVCall
    fault_handler,  // DebugMonitor
    nullptr,
    fault_handler,  // PendSV
    fault_handler,  // SysTick
};

/// newlib's __libc_init_array calls _init (crti.o's, which -nostartfiles leaves out): nothing to do.
void _init() {}

/// abort() and exit() end here: a failure.
void _exit(int) {
  semihosting::write0("FAULT: _exit (abort or exit)\n");
  semihosting::exit(false);
}

/// raise() (from abort()) asks for these: there is one process and no signal to send.
int _getpid() { return 1; }
int _kill(int, int) {
  errno = EINVAL;
  return -1;
}

// ---- the heap: newlib's allocator on [__heap_start, __heap_end) --------------------
void* _sbrk(std::ptrdiff_t increment) {
  static char* brk = __heap_start;
  if (increment > __heap_end - brk) {
    errno = ENOMEM;
    return reinterpret_cast<void*>(-1);
  }
  char* old = brk;
  brk += increment;
  return old;
}

// ---- the wrapped allocator (-Wl,--wrap=malloc,...: every call below lands here) ----
void* __real__malloc_r(struct _reent*, std::size_t);
void* __real__calloc_r(struct _reent*, std::size_t, std::size_t);
void* __real__realloc_r(struct _reent*, void*, std::size_t);

void* __wrap__malloc_r(struct _reent* r, std::size_t n) {
  firmware::note_heap_call();
  return __real__malloc_r(r, n);
}
void* __wrap__calloc_r(struct _reent* r, std::size_t k, std::size_t n) {
  firmware::note_heap_call();
  return __real__calloc_r(r, k, n);
}
void* __wrap__realloc_r(struct _reent* r, void* p, std::size_t n) {
  firmware::note_heap_call();
  return __real__realloc_r(r, p, n);
}
// The plain entry points go through the counted ones once (not through newlib's malloc,
// whose own call of _malloc_r would count twice).
void* __wrap_malloc(std::size_t n) { return __wrap__malloc_r(_REENT, n); }
void* __wrap_calloc(std::size_t k, std::size_t n) { return __wrap__calloc_r(_REENT, k, n); }
void* __wrap_realloc(void* p, std::size_t n) { return __wrap__realloc_r(_REENT, p, n); }

}  // extern "C"
