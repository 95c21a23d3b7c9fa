#!/usr/bin/env python3
"""Checks the firmware's output (examples/cortex_m, run in qemu-system-arm) against its host
reference (host_reference: the same run built for the host, in float and in double).

  check_firmware.py --host host.out m7.out m4f.out ...

Each target output must show: set-up ok, the chart mask refusing a chart left out (and the
cable travel, when CCR_CABLE_TRAVEL = 0 leaves it out), the IK to the path's start
converged, every step taken (paper_run::kSteps), no heap call after set-up, the step's
painted stack above 0 and below the stack free under the loop's frame, and "done" (AArch32 semihosting passes no exit status, so the output is the
verdict). Its final tip and its largest tracking error must agree with the host run in the
same scalar: to 1e-12 m in double; in float within 10 times the host's own float-versus-
double difference of that quantity. Prints one line per check; exit status 1 on a failure.
"""
import argparse
import struct
import sys

STEPS = 6284  # paper_run::kSteps
DOUBLE_TOL = 1e-12  # m


def parse(text):
    """Blocks of result lines keyed by scalar ("float", "double"), each a dict line key -> rest."""
    blocks, cur = {}, None
    for line in text.splitlines():
        if line.startswith("ccr firmware: scalar ") or line.startswith("ccr host: scalar "):
            cur = blocks.setdefault(line.split()[-1], {})
        elif cur is not None and line.strip():
            key, _, rest = line.partition(" ")
            cur[key] = rest
    return blocks


def number(field):
    """The exact value of '0x<IEEE bits> (decimal)'."""
    bits = field.split()[0]
    raw = bytes.fromhex(bits[2:])
    return struct.unpack(">f" if len(raw) == 4 else ">d", raw)[0]


def values(block):
    return [number(block[k]) for k in ("tip_x", "tip_y", "tip_z")], number(block["max_error"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--host", required=True)
    ap.add_argument("targets", nargs="+")
    args = ap.parse_args()
    host = parse(open(args.host).read())
    failures = 0

    def check(ok, what):
        nonlocal failures
        print(("  ok    " if ok else "  FAIL  ") + what)
        failures += 0 if ok else 1

    for name in ("float", "double"):
        check(name in host and "done" in host[name], f"host reference ran in {name}")
    if failures:
        return 1
    host_tip = {s: values(host[s])[0] for s in host}
    host_err = {s: values(host[s])[1] for s in host}
    # The host's own float-versus-double difference: the float tolerance's scale.
    fd_tip = max(abs(a - b) for a, b in zip(host_tip["float"], host_tip["double"]))
    fd_err = abs(host_err["float"] - host_err["double"])

    for path in args.targets:
        blocks = parse(open(path).read())
        print(f"{path}:")
        if len(blocks) != 1:
            check(False, "one firmware run in the output")
            continue
        scalar, b = next(iter(blocks.items()))
        check(b.get("setup", "").startswith("ok"), "set-up ok: " + b.get("setup", "(missing)"))
        check(b.get("chart_mask") == "ok", "make_model refuses a chart left out of CCR_ENABLED_CHARTS")
        # CCR_CABLE_TRAVEL = 0 (the example's default): make_model refuses a finite travel.
        check(b.get("travel_switch") in ("ok", "compiled_in"),
              "make_model refuses a cable travel left out by CCR_CABLE_TRAVEL = 0: " + b.get("travel_switch", "(missing)"))
        ik = b.get("ik", "(missing)")
        check(ik.split()[0] in ("ok", "limit_active"), "IK to the path's start: " + ik)
        steps = b.get("steps", "(missing)").split()
        check(steps[0] == str(STEPS), f"{STEPS} steps taken: " + " ".join(steps))
        heap = b.get("heap_calls", "").split()
        # Set-up allocates (make_model's vectors and strings): a count above 0 shows that the
        # wrapped allocator is the one in use, so that 0 after set-up means something.
        check(len(heap) == 4 and int(heap[1]) > 0, "the wrapped allocator counted set-up's heap calls")
        check(len(heap) == 4 and heap[3] == "0", "no heap call after set-up: " + " ".join(heap))
        check("done" in b, "the run finished (done)")
        # The painted stack (firmware.cpp): the deepest step's stack below the loop's frame,
        # at least one word and less than the stack that was free there (every painted word
        # overwritten, or a figure beyond it, means the stack overflowed).
        stack = b.get("stack_step_bytes", "").split()
        ok = len(stack) == 3 and stack[1] == "free" and all(x.isdigit() for x in stack[::2])
        check(ok and 0 < int(stack[0]) < int(stack[2]),
              "the step's painted stack within the stack free below the loop: " + b.get("stack_step_bytes", "(missing)"))
        if not all(k in b for k in ("tip_x", "tip_y", "tip_z", "max_error")):
            check(False, "tip and max_error printed")
            continue
        tip, err = values(b)
        d_tip = max(abs(a - c) for a, c in zip(tip, host_tip[scalar]))
        d_err = abs(err - host_err[scalar])
        if scalar == "double":
            check(d_tip <= DOUBLE_TOL, f"double tip within {DOUBLE_TOL:g} m of the host: {d_tip:.3g} m")
            check(d_err <= DOUBLE_TOL, f"double max_error within {DOUBLE_TOL:g} m of the host: {d_err:.3g} m")
        else:
            check(d_tip <= 10 * fd_tip,
                  f"float tip within 10 x the host's float-vs-double {fd_tip:.3g} m of the host: {d_tip:.3g} m")
            check(d_err <= 10 * fd_err,
                  f"float max_error within 10 x the host's float-vs-double {fd_err:.3g} m of the host: {d_err:.3g} m")
        print(f"  tip {tip} m, largest tracking error {err:.6g} m ({scalar}); host {host_tip[scalar]}, {host_err[scalar]:.6g}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
