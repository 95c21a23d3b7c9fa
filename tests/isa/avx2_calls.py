#!/usr/bin/env python3
"""The calls in the batch kernels' AVX2 variant (include/ccr/batch/isa.hpp).

The variant's code passes packets of four doubles (32-byte vectors) around, which the
x86-64 calling convention passes differently in AVX2 code and in the baseline code around
it; lanes.hpp silences GCC's warning about that because every call in the variant is
inlined (the kernel is flattened into it). This check holds that up: it disassembles a
binary's evaluate_range_avx2 functions and fails on any call (or tail jump) in them but the
scalar fallback of the lanes' sincos (sincos_libm(double), for arguments beyond its range).

usage: avx2_calls.py BINARY [--objdump OBJDUMP]
"""

import argparse
import re
import subprocess
import sys

# Calls that cannot take a packet: the lanes' scalar sincos fallback, and functions of other
# libraries through the PLT (libm's sqrt for the lanes' square roots, whose errno path GCC
# keeps as a call).
ALLOWED = re.compile(r"(sincos_libm\(double\)|@plt)$")
CALL = re.compile(r"\t(call|jmp)\S*\s+[0-9a-f]+ <(.*)>$")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--objdump", default="objdump")
    args = parser.parse_args()
    listing = subprocess.run([args.objdump, "-d", "--no-show-raw-insn", "-C", args.binary],
                             capture_output=True, text=True, check=True).stdout
    kernels, bad, allowed = 0, [], 0
    current = None
    for line in listing.splitlines():
        header = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if header:
            current = header.group(1) if "evaluate_range_avx2<" in header.group(1) else None
            kernels += current is not None
            continue
        # A call, or a jump to the start of another function (a tail call); a jump within
        # the function shows as <name+0x...>.
        found = CALL.search(line) if current is not None else None
        if not found or re.search(r"\+0x[0-9a-f]+$", found.group(2)):
            continue
        if ALLOWED.search(found.group(2)):
            allowed += 1
        else:
            bad.append(f"{current.split('(')[0]}: {line.strip()}")
    if kernels == 0:
        print(f"avx2_calls: no evaluate_range_avx2 in {args.binary}: the AVX2 variant was not compiled")
        return 1
    if bad:
        print(f"avx2_calls: {len(bad)} call(s) out of the AVX2 variant into code maybe compiled without it "
              "(a packet passed by value there would use the wrong calling convention; inline the callee):")
        for b in bad[:20]:
            print("  " + b)
        return 1
    print(f"avx2_calls: {kernels} AVX2 kernels, no call out of them but {allowed} to sincos_libm or the PLT")
    return 0


if __name__ == "__main__":
    sys.exit(main())
