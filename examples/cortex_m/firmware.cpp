/// \file firmware.cpp
/// The firmware: set-up (the model, the solver, the one-shot IK to the path's start, all of
/// which may allocate), then the heap is locked and the CLIK solver runs the paper's path
/// for paper_run::kSteps steps, each timed in instructions and the deepest one's stack
/// measured by painting. Output through semihosting, one line per result (report.hpp).
///
/// Build: CMakeLists.txt beside this file (CCR_FW_SCALAR = float or double). Run:
///   qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native
///     -icount shift=0 -kernel ccr_firmware.elf

#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware.hpp"
#include "paper_run.hpp"
#include "report.hpp"
#include "semihosting.hpp"

#ifndef CCR_FW_SCALAR
#define CCR_FW_SCALAR float
#endif

#if defined(__cpp_exceptions) || defined(__GXX_RTTI)
#error "the firmware is built with -fno-exceptions -fno-rtti"
#endif

extern "C" std::uint32_t __stack_limit[];

namespace firmware {
namespace {

using S = CCR_FW_SCALAR;

long heap_calls = 0;
bool heap_locked = false;

void out(const char* line) { semihosting::write0(line); }

// ---- the instruction clock: SysTick at the processor clock -------------------------
// Under qemu-system-arm -icount shift=0 every instruction advances the virtual clock by
// 1 ns, and SysTick counts the processor clock (25 MHz on the MPS2 boards), so one tick
// is a fixed number of instructions; calibrate() measures it.
struct SysTick {
  volatile std::uint32_t ctrl, load, val, calib;
};
SysTick& systick() { return *reinterpret_cast<SysTick*>(0xE000E010u); }

/// The 24-bit down-counter: it runs 2^24 - 1 ... 1, 0 and reloads, so the ticks between two
/// reads less than 2^24 ticks apart are their difference modulo 2^24.
std::uint32_t clock_now() { return systick().val; }
std::uint32_t ticks_since(std::uint32_t then) { return (then - clock_now()) & 0xFFFFFFu; }

void start_clock() {
  systick().load = 0xFFFFFFu;
  systick().val = 0;
  systick().ctrl = 0x5;  // processor clock, no interrupt, enabled
}

/// Instructions per SysTick tick, from a loop of a known 2 x 200000 instructions.
double instructions_per_tick() {
  const std::uint32_t t0 = clock_now();
  std::uint32_t n = 200000;
  __asm__ volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(n)
      :
      : "cc", "memory");
  const std::uint32_t dt = ticks_since(t0);
  return dt == 0 ? 0.0 : 400000.0 / static_cast<double>(dt);
}

/// Instructions of one ccr::detail::sincos in the run's scalar (the mean of 256 calls over
/// [0, 2 pi)): the step makes 27 of them (per RK4 stage one for each section's theta and
/// one for its arc functions, and the path at three instants).
long long sincos_instructions(double per_tick) {
  volatile S sink = S(0);
  const std::uint32_t t0 = clock_now();
  for (int k = 0; k < 256; ++k) {
    S s, c;
    ccr::detail::sincos(S(k) * S(0.0245436926), s, c);
    sink = sink + s + c;
  }
  const std::uint32_t dt = ticks_since(t0);
  return static_cast<long long>(static_cast<double>(dt) * per_tick / 256.0 + 0.5);
}

// ---- the stack's high-water mark by painting ---------------------------------------
constexpr std::uint32_t kPaint = 0xC5C5C5C5u;

/// Paints the free stack below the caller (from __stack_limit to just below this frame);
/// returns this frame's stack pointer, or 0 when it is not above __stack_limit (plus the 64
/// bytes left unpainted): the frames above have overflowed the stack into the heap, and
/// there is nothing to measure. (The M7's run() frame, 20,344 B in double at -O2, once
/// outgrew a 16 KiB stack so: the lowest painted word then lay above the frame, and
/// `from - p` wrapped to 2^32 - 3,968.)
__attribute__((noinline)) std::uintptr_t paint_stack() {
  std::uintptr_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  const auto limit = reinterpret_cast<std::uintptr_t>(__stack_limit);
  if (sp <= limit + 64) return 0;
  for (std::uint32_t* p = __stack_limit; reinterpret_cast<std::uintptr_t>(p) + 64 < sp; ++p) *p = kPaint;
  return sp;
}

/// Bytes of stack used below `from` (paint_stack()'s non-zero result) since paint_stack():
/// from `from` down to the lowest word that is no longer the paint, at most
/// from - __stack_limit (every painted word overwritten: the stack overflowed).
std::size_t stack_used_below(std::uintptr_t from) {
  const std::uint32_t* p = __stack_limit;
  while (reinterpret_cast<std::uintptr_t>(p) < from && *p == kPaint) ++p;
  return from - reinterpret_cast<std::uintptr_t>(p);
}

/// The chart mask (CCR_ENABLED_CHARTS): make_model must refuse a chart that was left out.
bool chart_mask_refuses_exponential() {
  ccr::RobotSpec<S> spec = ccr::paper_robot<S>();
  spec.chart = ccr::Chart::exponential;
  spec.angles = ccr::AngleConvention::absolute;
  ccr::Model<S, 3> model;
  const ccr::BuildResult b = ccr::make_model(spec, model);
  return b.status == ccr::Status::invalid_input && b.message.find("CCR_ENABLED_CHARTS") != std::string::npos;
}

/// The cable-travel switch (CCR_CABLE_TRAVEL = 0): make_model must refuse a finite travel.
bool travel_switch_refuses_travel() {
  ccr::RobotSpec<S> spec = ccr::paper_robot<S>();
  spec.cable_travel = S(0.1);
  ccr::Model<S, 3> model;
  const ccr::BuildResult b = ccr::make_model(spec, model);
  return b.status == ccr::Status::invalid_input && b.message.find("CCR_CABLE_TRAVEL") != std::string::npos;
}

int run() {
  report::Line(out).text("ccr firmware: scalar ").text(sizeof(S) == 4 ? "float" : "double");
  start_clock();
  const double per_tick = instructions_per_tick();

  // ---- set-up: may allocate ----
  ccr::Model<S, 3> model;
  {
    const ccr::BuildResult built = ccr::make_model(ccr::paper_robot<S>(), model);
    report::Line(out).text("setup ").text(ccr::to_string(built.status)).text(" ").text(built.message.c_str());
    if (built.status != ccr::Status::ok) return 1;
  }
  if (!ccr::chart_enabled(ccr::Chart::exponential))
    report::Line(out).text("chart_mask ").text(chart_mask_refuses_exponential() ? "ok" : "FAILED");
  report::Line(out).text("travel_switch ").text(ccr::kCableTravel ? "compiled_in" : travel_switch_refuses_travel() ? "ok" : "FAILED");
  paper_run::Run<S> run(model);
  const ccr::Status ik = run.start();
  report::Line(out).text("ik ").text(ccr::to_string(ik)).text(" iterations ").integer(run.ik_iterations);
  if (ik == ccr::Status::invalid_input || ik == ccr::Status::unreachable) return 1;
  const long setup_calls = heap_calls;
  heap_lock();

  // ---- the control loop: no heap from here on ----
  const std::uintptr_t loop_sp = paint_stack();
  if (loop_sp == 0) {
    report::Line(out).text("TRAP: the stack overflowed before the control loop (raise CCR_FW_STACK_KIB)");
    return 1;
  }
  std::uint64_t total = 0, worst = 0;
  for (long k = 0; k < paper_run::kSteps; ++k) {
    const std::uint32_t t0 = clock_now();
    const ccr::Status s = run.step();
    const std::uint32_t dt = ticks_since(t0);
    total += dt;
    if (dt > worst) worst = dt;
    if (s == ccr::Status::invalid_input || run.track() == ccr::Status::invalid_input) {
      report::Line(out).text("step ").integer(k).text(" failed: invalid_input");
      return 1;
    }
  }
  const std::size_t stack = stack_used_below(loop_sp);

  paper_run::report_run(out, run);
  report::Line(out).text("heap_calls setup ").integer(setup_calls).text(" after ").integer(heap_calls - setup_calls);
  // The step's depth and the stack that was free below the loop's frame: the first is below
  // the second unless the steps overflowed the stack (check_firmware.py checks it).
  const auto free_bytes = static_cast<long long>(loop_sp - reinterpret_cast<std::uintptr_t>(__stack_limit));
  report::Line(out).text("stack_step_bytes ").integer(static_cast<long long>(stack)).text(" free ").integer(free_bytes);
  // Instructions per step (the solver's step only), from ticks x instructions per tick (per
  // tick rounded to an integer: the clock's ratio); the largest is within one tick.
  const long long ipt = static_cast<long long>(per_tick + 0.5);
  report::Line(out)
      .text("instructions_per_step mean ")
      .integer(static_cast<long long>(total) * ipt / paper_run::kSteps)
      .text(" max ")
      .integer(static_cast<long long>(worst) * ipt)
      .text(" per_tick ")
      .integer(ipt);
  report::Line(out).text("sincos_instructions ").integer(sincos_instructions(per_tick));
  report::Line(out).text("done");
  return 0;
}

}  // namespace

void note_heap_call() {
  ++heap_calls;
  if (heap_locked) {
    semihosting::write0("TRAP: heap call after set-up\n");
    semihosting::exit(false);
  }
}

void heap_lock() { heap_locked = true; }

}  // namespace firmware

int main() { return firmware::run(); }
