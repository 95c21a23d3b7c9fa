#!/usr/bin/env bash
# bench/run.sh: ccr's benchmark in one command (docs/benchmarks.md).
#
# Builds ccr_bench in build/release (baseline x86-64 with the project's Release flags, and
# -march=native), then prints
#   1. the machine, the compiler and the flags;
#   2. instructions per call from callgrind, the difference of two runs of K1 and K2 calls
#      divided by K2 - K1 (so set-up cost cancels), for fk_jac, cables, clik_step and
#      baseline_step, baseline x86-64 and native, against the budget of DESIGN section 7;
#      the statics (statics_forward, statics_forward_cap, statics_no_load, statics_inverse; n = 2)
#      against issue 25's budgets, with the largest iteration count of any call;
#   3. the step as the paper robot runs it: clik_step_paper (limits off), clik_step_limits (the
#      paper scenario's options), clik_step_travel (and a binding cable travel): instructions per
#      step over whole spans of the path, the largest evaluation and solve counts of any step
#      against the solver's bounds;
#   4. the timing table (mean, p50, p99, worst per call; n = 1..32, fixed and Dynamic; the
#      clik_step_* cases with their largest counts, the statics' rows with their iterations);
#   5. the baselines side by side from this run, with ratios: the plain-Eigen C++ step
#      (bench/baseline.hpp), a plain NumPy step (bench/numpy_clik.py) and, when pyccr is
#      importable from .venv, pyccr's whole trajectory and batch FK (bench/pyccr_bench.py).
#
# Environment: CCR_BUILD_DIR (default build/release), CCR_JOBS (default 2),
# CCR_BENCH_K1 / CCR_BENCH_K2 (default 1000 / 3000), CCR_BENCH_SAMPLES (default 2000).
# Timings on a shared, loaded machine are noisy (they only ever grow); instruction counts are not.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${CCR_BUILD_DIR:-$ROOT/build/release}
JOBS=${CCR_JOBS:-2}
K1=${CCR_BENCH_K1:-1000}
K2=${CCR_BENCH_K2:-3000}
SAMPLES=${CCR_BENCH_SAMPLES:-2000}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

say() { printf '\n== %s\n' "$*"; }

# Installs a Debian package when its command is missing (through sudo when not root).
need() {
  command -v "$1" >/dev/null 2>&1 && return 0
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "bench/run.sh: installing $2" >&2
  $sudo apt-get install -y "$2" >/dev/null 2>&1 || { $sudo apt-get update >/dev/null 2>&1 && $sudo apt-get install -y "$2" >/dev/null 2>&1; } || return 1
}

need cmake cmake
need g++ g++ || true
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
echo "building ccr_bench, ccr_bench_native, ccr_bench_native_cg in $BUILD ..." >&2
cmake --build "$BUILD" -j "$JOBS" --target ccr_bench ccr_bench_native ccr_bench_native_cg >&2
BENCH="$BUILD/bench/ccr_bench"
NATIVE="$BUILD/bench/ccr_bench_native"
NATIVE_CG="$BUILD/bench/ccr_bench_native_cg"

cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt" | head -1; }
CXX=$(cache CMAKE_CXX_COMPILER)
FLAGS="$(cache CMAKE_CXX_FLAGS) $(cache CMAKE_CXX_FLAGS_RELEASE) -std=c++17"
HAS_AVX512=$(grep -q avx512f /proc/cpuinfo && echo yes || echo no)

say "Machine"
echo "cpu      : $(lscpu | sed -n 's/^Model name: *//p' | head -1) ($(nproc) logical cores; load average $(cut -d' ' -f1-3 /proc/loadavg))"
echo "compiler : $("$CXX" --version | head -1)"
echo "flags    : baseline x86-64: ${FLAGS# }"
echo "           native:          ${FLAGS# } -march=native"
echo "           native, callgrind: ${FLAGS# } -march=native -mno-avx512f$([ "$HAS_AVX512" = yes ] && echo '  (valgrind cannot decode AVX-512)')"
echo "eigen    : $(sed -n 's/#define EIGEN_\(WORLD\|MAJOR\|MINOR\)_VERSION \([0-9]*\)/\2/p' /usr/include/eigen3/Eigen/src/Core/util/Macros.h 2>/dev/null | paste -sd. -)"

say "Instructions per call (callgrind; n = 3, double, paper chart, fixed N; (I(K2) - I(K1)) / (K2 - K1), K1 = $K1, K2 = $K2)"
instr() {  # binary case iters [sections, default 3] [chart, default paper] -> total instructions
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$1" --case "$2" --sections "${4:-3}" --chart "${5:-paper}" \
    --iters "$3" 2>&1 | awk '/Collected/ {print $4}'
}
per_call() {  # binary case [sections, default 3] [chart, default paper]
  local a b
  a=$(instr "$1" "$2" "$K1" "${3:-3}" "${4:-paper}") && b=$(instr "$1" "$2" "$K2" "${3:-3}" "${4:-paper}") &&
    [ -n "$a" ] && [ -n "$b" ] && echo $(((b - a) / (K2 - K1))) || echo "n/a"
}
if need valgrind valgrind; then
  printf '%-15s %8s %16s %16s\n' case budget "baseline x86-64" native
  for c in fk_jac cables clik_step baseline_step; do
    case $c in clik_step) budget=5000 ;; *) budget=- ;; esac
    base=$(per_call "$BENCH" "$c")
    nat=$(per_call "$NATIVE_CG" "$c")
    printf '%-15s %8s %16s %16s\n' "$c" "$budget" "$base" "$nat"
    echo "$c $base $nat" >>"$TMP/instr.txt"
  done
  # The same step on a robot of three kinds (paper, inextensible, exponential; fixed N = 3): the
  # kernels' per-section dispatch (layout.hpp's Mixed) against clik_step's one kind.
  printf '%-15s %8s %16s %16s\n' "clik_step mixed" - "$(per_call "$BENCH" clik_step 3 mixed)" \
    "$(per_call "$NATIVE_CG" clik_step 3 mixed)"
  echo
  echo "statics, instructions per call (issue 25's benchmark robot, n = 2, double, fixed N; bench/bench_statics.hpp;"
  echo "budgets of issue 25; iterations: the largest of any of K2 calls, of the solver's cap):"
  printf '%-20s %8s %16s %16s   %s\n' case budget "baseline x86-64" native iterations
  for c in statics_forward statics_forward_cap statics_no_load statics_inverse; do
    case $c in statics_forward_cap) budget=100000 ;; statics_no_load) budget=3000 ;; statics_inverse) budget=5000 ;; *) budget=- ;; esac
    base=$(per_call "$BENCH" "$c" 2)
    nat=$(per_call "$NATIVE_CG" "$c" 2)
    its=$("$BENCH" --case "$c" --sections 2 --iters "$K2" 2>&1 | sed -n 's/^counts: largest per call \([0-9]*\) iterations; cap \([0-9]*\)$/\1 of \2/p')
    [ "$c" = statics_no_load ] && its="- (closed form)"
    printf '%-20s %8s %16s %16s   %s\n' "$c" "$budget" "$base" "$nat" "$its"
  done
  echo
  echo "batch cases, instructions per configuration (one thread; calls of 4096 configurations, K = 2, 6;"
  echo "the baseline build in the kernels' variant it runs here, then in its own SSE2 one: batch/isa.hpp):"
  printf '%-15s %22s %16s %16s\n' case "baseline x86-64 (auto)" "baseline, SSE2" native
  for c in batch_fk loop_fk batch_fk_jac loop_fk_jac; do
    row=""
    for run in "$BENCH --isa automatic" "$BENCH --isa baseline" "$NATIVE_CG --isa automatic"; do
      # shellcheck disable=SC2086  # $run is a command and its option
      a=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null $run --case "$c" --sections 3 --threads 1 --iters 2 2>&1 | awk '/Collected/ {print $4}')
      # shellcheck disable=SC2086
      b=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null $run --case "$c" --sections 3 --threads 1 --iters 6 2>&1 | awk '/Collected/ {print $4}')
      row="$row $(((b - a) / (4 * 4096)))"
    done
    printf '%-15s %22s %16s %16s\n' "$c" $row
  done
  echo
  echo "clik_step instructions per step against n (baseline x86-64; fixed N up to 8, Dynamic above; K = 200, 600):"
  K1=200 K2=600
  for n in 1 2 3 4 8 16 32; do
    size=fixed
    [ "$n" -gt 8 ] && size=dynamic
    a=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$BENCH" --case clik_step --sections "$n" --size "$size" --iters "$K1" 2>&1 | awk '/Collected/ {print $4}')
    b=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$BENCH" --case clik_step --sections "$n" --size "$size" --iters "$K2" 2>&1 | awk '/Collected/ {print $4}')
    echo "$n $size $(((b - a) / (K2 - K1)))" >>"$TMP/sweep.txt"
  done
  python3 - "$TMP/sweep.txt" <<'PYEOF'
import sys
rows = [line.split() for line in open(sys.argv[1])]
ns = [int(r[0]) for r in rows]; ys = [int(r[2]) for r in rows]
mn, my = sum(ns) / len(ns), sum(ys) / len(ys)
slope = sum((x - mn) * (y - my) for x, y in zip(ns, ys)) / sum((x - mn) ** 2 for x in ns)
icpt = my - slope * mn
worst = max(abs(y - (icpt + slope * x)) / y for x, y in zip(ns, ys))
for (n, size, y) in rows:
    print(f"  n = {n:>2} ({size:<7}): {int(y):>7} instructions, {int(y) / int(n):>6.0f} per section")
print(f"  least squares: {icpt:.0f} + {slope:.0f} n instructions; largest relative deviation from the line {100 * worst:.1f} %")
PYEOF
else
  echo "valgrind is not available: no instruction counts"
fi

say "The step as the paper robot runs it (double, n = 3, the paper scenario's gains; callgrind over whole spans of the path)"
# clik_step_paper: limits off, the first 3 s (3000 steps, where the path stays in the chart);
# clik_step_limits: the paper scenario's options (limits enforced, limit push), the whole path
# (6283 steps); clik_step_travel: the same with a cable travel of 0.2 m that binds. Instructions
# per step = (I(2 span) - I(span)) / span, so the mean covers one whole span.
if command -v valgrind >/dev/null 2>&1; then
  printf '%-18s %6s %16s %16s   %s\n' case span "baseline x86-64" native "largest step (baseline build): evaluations, solves of the bounds"
  for c in clik_step_paper clik_step_limits clik_step_travel; do
    span=6283
    [ "$c" = clik_step_paper ] && span=3000
    row=""
    for bin in "$BENCH" "$NATIVE_CG"; do
      a=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" --case "$c" --sections 3 --iters "$span" 2>&1 | awk '/Collected/ {print $4}')
      b=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" --case "$c" --sections 3 --iters $((2 * span)) 2>&1 | awk '/Collected/ {print $4}')
      row="$row $(((b - a) / span))"
    done
    counts=$("$BENCH" --case "$c" --sections 3 --iters $((2 * span)) 2>&1 | sed -n 's/^counts: //p')
    printf '%-18s %6s %16s %16s   %s\n' "$c" "$span" $row "$counts"
    echo "$c$row" >>"$TMP/instr_paper.txt"
  done
  python3 - "$TMP/instr_paper.txt" <<'PYEOF'
import sys
rows = {l.split()[0]: [int(x) for x in l.split()[1:]] for l in open(sys.argv[1])}
p, l = rows["clik_step_paper"], rows["clik_step_limits"]
for k, name in enumerate(("baseline x86-64", "native")):
    print(f"  clik_step_limits / clik_step_paper, {name}: {l[k] / p[k]:.2f} (budget 2.00); "
          f"clik_step_travel / clik_step_paper: {rows['clik_step_travel'][k] / p[k]:.2f}")
PYEOF
else
  echo "valgrind is not available: no instruction counts"
fi

say "Timings [ns per call] (double, paper chart; fk_jac, cables budget 250 / 50 ns; clik_step budget 1 us median)"
for v in baseline native; do
  bin=$BENCH
  [ "$v" = native ] && bin=$NATIVE
  "$bin" --scalar double --chart paper --samples "$SAMPLES" --format csv >"$TMP/$v.csv"
done
python3 - "$TMP" <<'EOF'
import csv, sys
tmp = sys.argv[1]
rows = {v: list(csv.DictReader(open(f"{tmp}/{v}.csv"))) for v in ("baseline", "native")}
print(f"{'case':<16} {'n':>3} {'size':<8}" + "".join(f"{v + ' ' + s:>15}" for v in ("baseline", "native") for s in ("mean", "p50", "p99", "worst")) + "  evals/solves (largest of bounds)")
native = {(r["case"], r["sections"], r["size"]): r for r in rows["native"]}
for r in rows["baseline"]:
    k = (r["case"], r["sections"], r["size"])
    cols = [r[c] for c in ("mean_ns", "p50_ns", "p99_ns", "max_ns")]
    n = native.get(k)
    cols += [n[c] for c in ("mean_ns", "p50_ns", "p99_ns", "max_ns")] if n else ["-"] * 4
    counts = f"  {r['max_evaluations']}/{r['max_solves']} of {r['bound_evaluations']}/{r['bound_solves']}" if int(r.get("bound_evaluations", 0) or 0) > 0 else ""
    if counts and r["case"].startswith("statics_"):  # the statics report iterations (Newton, active set) of their cap
        counts = f"  {r['max_evaluations']} iterations of {r['bound_evaluations']}"
    print(f"{r['case']:<16} {r['sections']:>3} {r['size']:<8}" + "".join(f"{c:>15}" for c in cols) + counts)
# The batch goals (DESIGN section 7, issue 16): two threads, 4096 configurations per call.
def row(v, case):
    return next((r for r in rows[v] if r["case"] == case and r["sections"] == "3" and r["size"] == "fixed"), None)
loop = {c: float(row("baseline", c)["p50_ns"]) for c in ("loop_fk", "loop_fk_jac") if row("baseline", c)}
print()
for case, loop_case, goal in (("batch_fk", "loop_fk", 30), ("batch_fk_jac", "loop_fk_jac", 60)):
    parts = []
    for v, name, label in (("baseline", f"{case}/t2", "baseline build"), ("baseline", f"{case}/t2/sse2", "its SSE2 variant"),
                           ("native", f"{case}/t2", "-march=native")):
        r = row(v, name)
        if r:
            ratio = f", {float(r['p50_ns']) / loop[loop_case]:.2f} of the loop" if loop_case in loop else ""
            parts.append(f"{label} {float(r['mean_ns']):.1f} mean / {float(r['p50_ns']):.1f} p50 ns{ratio}")
    print(f"{case} on 2 threads (goal {goal} ns per configuration): " + "; ".join(parts))
# Linear in n: ns per section of clik_step (Dynamic: every n).
print("\nclik_step median per section [ns / n], baseline x86-64:", ", ".join(
    f"n={r['sections']} {r['size']}: {float(r['p50_ns']) / int(r['sections']):.0f}"
    for r in rows["baseline"] if r["case"] == "clik_step"))
EOF

say "Baselines side by side (this run; n = 3, double, paper chart; per RK4 step unless noted)"
PY=python3
[ -x "$ROOT/.venv/bin/python" ] && PY="$ROOT/.venv/bin/python"
if ! "$PY" -c "import numpy" >/dev/null 2>&1; then
  echo "installing numpy into .venv ..." >&2
  [ -x "$ROOT/.venv/bin/python" ] || python3 -m venv "$ROOT/.venv" >&2
  PY="$ROOT/.venv/bin/python"
  "$PY" -m pip install -q numpy >&2 || true
fi
if "$PY" -c "import numpy" >/dev/null 2>&1; then
  "$PY" "$ROOT/bench/numpy_clik.py" --json --steps 3000 >"$TMP/numpy.json" || echo '{}' >"$TMP/numpy.json"
else
  echo '{}' >"$TMP/numpy.json"
fi
if "$PY" -c "import pyccr" >/dev/null 2>&1; then
  "$PY" "$ROOT/bench/pyccr_bench.py" --json >"$TMP/pyccr.json" || echo '{}' >"$TMP/pyccr.json"
else
  echo '{"skipped": "pyccr is not importable from .venv"}' >"$TMP/pyccr.json"
fi
python3 - "$TMP" <<'EOF'
import csv, json, sys
tmp = sys.argv[1]
def find(variant, case, size="fixed"):
    for r in csv.DictReader(open(f"{tmp}/{variant}.csv")):
        if r["case"] == case and r["sections"] == "3" and r["size"] == size:
            return {k: float(r[k]) for k in ("mean_ns", "p50_ns", "p99_ns", "max_ns")}
    return None
instr = {}
try:
    for line in open(f"{tmp}/instr.txt"):
        c, b, n = line.split()
        instr[c] = (b, n)
except FileNotFoundError:
    pass
ccr = find("baseline", "clik_step")
ccr_native = find("native", "clik_step")
rows = []
def add(name, stats, ref, note=""):
    if stats is None:
        rows.append((name, "-", "-", "-", "-", "-", note)); return
    ratio = stats["p50_ns"] / ref["p50_ns"] if ref else float("nan")  # medians: robust to a loaded machine
    rows.append((name, *(f"{stats[k] / 1000:.2f}" for k in ("mean_ns", "p50_ns", "p99_ns", "max_ns")), f"{ratio:.1f}", note))
add("ccr ClikSolver<double,3>::step", ccr, ccr, f"{instr.get('clik_step', ('?',))[0]} instructions")
add("  the same, -march=native", ccr_native, ccr, f"{instr.get('clik_step', ('?', '?'))[1]} instructions")
add("plain-Eigen baseline (baseline.hpp)", find("baseline", "baseline_step"), ccr, f"{instr.get('baseline_step', ('?',))[0]} instructions")
npy = json.load(open(f"{tmp}/numpy.json"))
if "mean_us" in npy:
    add(f"NumPy {npy['numpy']} (numpy_clik.py)", {k + "_ns": npy[k.replace("max", "worst") + "_us"] * 1000 for k in ("mean", "p50", "p99", "max")}, ccr, f"Python {npy['python']}")
else:
    add("NumPy (numpy_clik.py)", None, ccr, "numpy not available")
print(f"{'implementation':<38} {'mean us':>9} {'p50 us':>9} {'p99 us':>9} {'worst us':>9} {'x ccr':>7}  note (x ccr: ratio of medians)")
for r in rows:
    print(f"{r[0]:<38} {r[1]:>9} {r[2]:>9} {r[3]:>9} {r[4]:>9} {r[5]:>7}  {r[6]}")
py = json.load(open(f"{tmp}/pyccr.json"))
print()
if "trajectory_ns_per_step" in py:
    run_cpp = find("baseline", "clik_run")
    fk_cpp = find("baseline", "fk")
    t, f = py["trajectory_ns_per_step"], py["batch_fk_ns_per_config"]
    print(f"pyccr {py['pyccr']} Solver.run, {py['trajectory_steps']} steps in one call: {t:.0f} ns per step; "
          f"C++ ClikSolver::run (clik_run): {run_cpp['mean_ns']:.0f} ns per step mean, {run_cpp['p50_ns']:.0f} p50 "
          f"-> pyccr / C++ = {t / run_cpp['p50_ns']:.2f} (budget 1.2)")
    print(f"pyccr Robot.tip_positions over {py['batch_fk_configs']:.0e} configurations: {f:.0f} ns per configuration; "
          f"C++ forward_kinematics (fk): {fk_cpp['mean_ns']:.0f} ns mean, {fk_cpp['p50_ns']:.0f} p50 "
          f"-> pyccr / C++ = {f / fk_cpp['p50_ns']:.2f}")
else:
    print("pyccr:", py.get("skipped", "failed"))
EOF
