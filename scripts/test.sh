#!/usr/bin/env bash
# Every test: the Release build with its CTest suite, the sanitizer build
# (ASan + UBSan) with its CTest suite, the Python package and its pytest
# suite, scripts/test_extra.sh when present, and the cross stages (Cortex-M
# firmware in QEMU, the core's suites on aarch64 under QEMU: scripts/test_cross.sh).
# Installs what is missing first (scripts/deps.sh). Re-running is incremental.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck source=scripts/common.sh
source scripts/common.sh

STAGE_SUMMARY=()
CURRENT_STAGE=""
CURRENT_STAGE_START=0
TOTAL_START=$SECONDS

on_exit() {
  local rc=$?
  if [[ $rc -ne 0 && -n "$CURRENT_STAGE" ]]; then
    STAGE_SUMMARY+=("$CURRENT_STAGE: FAILED after $((SECONDS - CURRENT_STAGE_START)) s")
  fi
  echo
  echo "==== test.sh summary ===="
  local line
  for line in "${STAGE_SUMMARY[@]}"; do
    echo "  [stage] $line"
  done
  echo "  total: $((SECONDS - TOTAL_START)) s (budget $CCR_TOTAL_BUDGET s, DESIGN section 7)"
  if [[ $rc -ne 0 ]]; then
    echo "test.sh: FAILED (exit $rc)"
  else
    echo "test.sh: all stages passed"
  fi
}
trap on_exit EXIT

# Time budget of each stage [s] on the CI machine class (2 cores), from cold
# build trees; they sum to the 20 minutes of DESIGN section 7, and the reasons and
# the measurements are in docs/testing.md. Over budget is reported, not failed
# (timings never fail).
declare -A STAGE_BUDGET=([deps]=90 [release]=300 [asan]=380 [python]=130 [extra]=120 [firmware]=40 [aarch64]=140)
CCR_TOTAL_BUDGET=1200

# stage <name> <command...>: runs the command, prints its duration beside its budget.
# stage NAME FUNCTION: runs the stage in a subshell with errexit, so that its first failing
# command ends it; a failed stage is recorded and the next stages still run (each builds what
# it needs), so one run reports every stage. test.sh fails at the end if any stage failed;
# deps is the exception: without the packages nothing after it can run.
FAILED_STAGES=()
stage() {
  CURRENT_STAGE="$1"
  shift
  CURRENT_STAGE_START=$SECONDS
  echo
  echo "==== [stage] $CURRENT_STAGE (budget ${STAGE_BUDGET[$CURRENT_STAGE]} s) ===="
  local rc=0
  set +e
  (
    set -e
    "$@"
  )
  rc=$?
  set -e
  local dt=$((SECONDS - CURRENT_STAGE_START)) budget="${STAGE_BUDGET[$CURRENT_STAGE]}" note=""
  if ((rc != 0)); then
    local name="$CURRENT_STAGE"
    echo "[stage] $name: FAILED (exit $rc) after $dt s"
    STAGE_SUMMARY+=("$name: FAILED (exit $rc) after $dt s")
    FAILED_STAGES+=("$name")
    CURRENT_STAGE=""
    [[ $name != deps ]] || exit "$rc"
    return 0
  fi
  ((dt <= budget)) || note=", OVER BUDGET"
  echo "[stage] $CURRENT_STAGE: $dt s (budget $budget s$note)"
  STAGE_SUMMARY+=("$CURRENT_STAGE: $dt s (budget $budget s$note)")
  CURRENT_STAGE=""
}

stage_deps() {
  bash scripts/deps.sh test
}

stage_release() {
  ccr_build_release
  ctest --test-dir "$CCR_RELEASE_DIR" --output-on-failure --no-tests=error -j2
}

stage_asan() {
  # clang (installed with the test set for the fuzz stage): the same units in 45 % of GCC 12's
  # CPU time and 40 % of its memory (docs/testing.md); CCR_ASAN_CXX / CCR_ASAN_CC choose
  # another compiler. -O1 -g1, no NDEBUG (so Eigen's asserts incl. EIGEN_RUNTIME_NO_MALLOC are
  # live): -g1 is line tables (clang's -gline-tables-only), all a sanitizer report needs for file:line.
  (
    export ASAN_OPTIONS="detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
    export UBSAN_OPTIONS="print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
    # The sweeps at full scale (CCR_SWEEP_SCALE unset): the release stage no longer runs the
    # units this build runs (CCR_TEST_SET=unsanitized there), so their sweeps are checked here.
    unset CCR_SWEEP_SCALE
    ccr_configure "$CCR_ROOT/build/asan" \
      "-DCMAKE_CXX_COMPILER=${CCR_ASAN_CXX:-clang++-14}" "-DCMAKE_C_COMPILER=${CCR_ASAN_CC:-clang-14}" \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
      -DCCR_SANITIZE=ON -DCCR_BUILD_PYTHON=OFF -DCCR_BUILD_BENCH=OFF
    ccr_build "$CCR_ROOT/build/asan"
    ctest --test-dir "$CCR_ROOT/build/asan" --output-on-failure --no-tests=error -j2
  )
}

stage_python() {
  ccr_pip_install_project
  if [[ -d tests/python ]]; then
    local rc=0
    # tests/cli/test_workspace_cli.py: python -m pyccr.workspace (the other CLI test, ccr_sim's, runs in CTest).
    # pytest-xdist: one worker per core (the tests are independent: each writes in its own
    # tmp_path; a module that shares an expensive fixture, test_design's LocalCluster, is one
    # xdist_group, so it starts once), the 15 slowest tests printed (docs/testing.md).
    .venv/bin/python -m pytest -q -n "$CCR_JOBS" --dist loadgroup --durations=15 \
      tests/python tests/cli/test_workspace_cli.py || rc=$?
    if [[ $rc -eq 5 ]]; then
      echo "python: pytest collected no tests in tests/python"
    elif [[ $rc -ne 0 ]]; then
      return "$rc"
    fi
  else
    echo "python: no tests/python directory"
  fi
}

stage_extra() {
  bash scripts/test_extra.sh
}

# The Cortex-M firmware (examples/cortex_m) for the M7 (double) and the M4F (float, -O2 and
# -Os), run in qemu-system-arm and checked against the host; prints the footprint.
stage_firmware() {
  bash scripts/test_cross.sh firmware
}

# The core's suites cross-compiled for aarch64 Linux, run under qemu-aarch64.
stage_aarch64() {
  bash scripts/test_cross.sh aarch64
}

stage deps stage_deps
stage release stage_release
stage asan stage_asan
if [[ -f pyproject.toml ]]; then
  stage python stage_python
else
  echo "[stage] python: skipped (no pyproject.toml)"
fi
if [[ -f scripts/test_extra.sh ]]; then
  stage extra stage_extra
fi
stage firmware stage_firmware
stage aarch64 stage_aarch64
if ((${#FAILED_STAGES[@]} > 0)); then
  echo "test.sh: failed stages: ${FAILED_STAGES[*]}" >&2
  exit 1
fi
