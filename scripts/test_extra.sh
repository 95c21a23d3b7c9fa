#!/usr/bin/env bash
# The fuzz stage of scripts/test.sh (which runs this file when it exists):
#  1. configures build/fuzz with clang (CCR_BUILD_FUZZ=ON) and builds the libFuzzer
#     target fuzz_scenario (tests/fuzz; ASan + UBSan + libFuzzer, toml++ header-only);
#  2. replays tests/fuzz/regressions and the seed corpus once (ctest fuzz_*);
#  3. fuzzes for a bounded time from a copy of the corpus in build/fuzz/run (the
#     repository's corpus is never written): CCR_FUZZ_SECONDS (default 60) worker-seconds
#     shared by CCR_JOBS workers (libFuzzer's -fork; 30 s of wall time on two cores),
#     -timeout=10 s per input, -rss_limit_mb=2048.
# A crash, sanitizer report, leak, timeout or out-of-memory fails the stage; the
# input is kept in build/fuzz/run/artifacts/ (make it a regression: copy it into
# tests/fuzz/regressions/, see docs/robustness.md).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck source=scripts/common.sh
source scripts/common.sh

FUZZ_DIR="$CCR_ROOT/build/fuzz"
FUZZ_SECONDS="${CCR_FUZZ_SECONDS:-60}"
CLANGXX="${CCR_FUZZ_CXX:-clang++-14}"
CLANGC="${CCR_FUZZ_CC:-clang-14}"
if ! [[ "$FUZZ_SECONDS" =~ ^[0-9]+$ ]]; then
  echo "test_extra.sh: CCR_FUZZ_SECONDS must be a whole number of seconds (got '$FUZZ_SECONDS')" >&2
  exit 2
fi
if ! command -v "$CLANGXX" >/dev/null 2>&1; then
  echo "test_extra.sh: $CLANGXX not found (scripts/deps.sh installs clang-14 and libclang-rt-14-dev)" >&2
  exit 1
fi

t_start=$SECONDS

# ---- 1. build -------------------------------------------------------------
export CC="$CLANGC" CXX="$CLANGXX"
ccr_configure "$FUZZ_DIR" -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_COMPILER=$CLANGXX" \
  -DCCR_BUILD_FUZZ=ON -DCCR_BUILD_PYTHON=OFF -DCCR_BUILD_BENCH=OFF -DCCR_BUILD_APPS=OFF
cmake --build "$FUZZ_DIR" --target fuzz_scenario -j "$CCR_JOBS"
FUZZER="$FUZZ_DIR/tests/fuzz/fuzz_scenario"
t_built=$SECONDS
echo "fuzz: build: $((t_built - t_start)) s"

# ---- 2. regressions and seed corpus, each input once ----------------------
ctest --test-dir "$FUZZ_DIR" -R '^fuzz_' --output-on-failure --no-tests=error
t_replayed=$SECONDS
echo "fuzz: replay of tests/fuzz/regressions and tests/fuzz/corpus: $((t_replayed - t_built)) s"

# ---- 3. bounded fuzzing from a copy of the corpus -------------------------
RUN_DIR="$FUZZ_DIR/run"
rm -rf "$RUN_DIR"
mkdir -p "$RUN_DIR/corpus" "$RUN_DIR/artifacts"
cp tests/fuzz/corpus/* "$RUN_DIR/corpus/"
cp tests/fuzz/regressions/* "$RUN_DIR/corpus/"
for f in scenarios/*.toml; do cp "$f" "$RUN_DIR/corpus/scenarios_$(basename "$f")"; done
LOG="$RUN_DIR/fuzz.log"
# The worker-seconds shared by one worker per core (libFuzzer's fork mode, which merges what
# the workers find into the corpus): the same fuzzing in 1/CCR_JOBS of the wall time. Fork
# mode ignores timeouts and out-of-memory inputs by default; here they fail the stage, as
# crashes do.
FUZZ_WORKERS=$((CCR_JOBS > 1 ? CCR_JOBS : 1))
FUZZ_WALL=$(((FUZZ_SECONDS + FUZZ_WORKERS - 1) / FUZZ_WORKERS))
echo "fuzz: fuzzing for $FUZZ_SECONDS worker-seconds (CCR_FUZZ_SECONDS), $FUZZ_WORKERS workers for $FUZZ_WALL s," \
  "from $(ls "$RUN_DIR/corpus" | wc -l) seed inputs; log: $LOG"
rc=0
(
  cd "$RUN_DIR"
  ASAN_OPTIONS="detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}" \
  UBSAN_OPTIONS="print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}" \
    "$FUZZER" -fork="$FUZZ_WORKERS" -ignore_crashes=0 -ignore_timeouts=0 -ignore_ooms=0 \
      -max_total_time="$FUZZ_WALL" -timeout=10 -rss_limit_mb=2048 \
      -dict="$CCR_ROOT/tests/fuzz/scenario.dict" -artifact_prefix="$RUN_DIR/artifacts/" \
      -print_final_stats=1 -print_pcs=0 "$RUN_DIR/corpus" >"$LOG" 2>&1
) || rc=$?
t_fuzzed=$SECONDS

# The last status line of the merged run ("#N: cov: ... corp: ... exec/s ... oom/timeout/crash: ...").
last_status="$(grep -E '^#[0-9]+' "$LOG" | tail -n 1 || true)"
echo "fuzz: last status: ${last_status:-none}"
grep -E '^fuzz_scenario: note:' "$LOG" | sort -u | sed 's/^/fuzz: /' || true
echo "fuzz: fuzzing: $((t_fuzzed - t_replayed)) s (asked for $FUZZ_SECONDS worker-seconds); the fuzz stage: $((t_fuzzed - t_start)) s"

artifacts=("$RUN_DIR"/artifacts/*)
if [[ $rc -ne 0 || -e "${artifacts[0]}" ]]; then
  echo "fuzz: FAILED (fuzzer exit code $rc); the log's end:" >&2
  grep -v -E '^#[0-9]+[[:space:]]+(NEW|REDUCE|pulse|INITED)' "$LOG" | tail -n 60 >&2
  if [[ -e "${artifacts[0]}" ]]; then
    echo "fuzz: inputs kept: ${artifacts[*]}" >&2
    echo "fuzz: reproduce with: $FUZZER <input>; keep it as a regression in tests/fuzz/regressions/" >&2
  fi
  exit 1
fi
echo "fuzz: no crash, leak, timeout or sanitizer report"
