#!/usr/bin/env bash
# The cross-compiled stages of scripts/test.sh (docs/embedded.md, docs/testing.md):
#   bash scripts/test_cross.sh firmware   # Cortex-M firmware images in qemu-system-arm
#   bash scripts/test_cross.sh aarch64    # the core's Catch2 suites under qemu-aarch64
# Without the cross tools: a failure in CI (CI=true), else "skipped: run scripts/deps.sh test".
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck source=scripts/common.sh
source scripts/common.sh

# cross_tools <tool...>: true when every tool is on PATH; otherwise false after saying so
# (CI: as an error, so that the stage fails).
cross_tools() {
  local missing=() tool
  for tool in "$@"; do command -v "$tool" >/dev/null 2>&1 || missing+=("$tool"); done
  ((${#missing[@]} == 0)) && return 0
  if [[ "${CI:-}" == "true" ]]; then
    echo "cross: missing ${missing[*]} (CI=true: a failure; scripts/deps.sh test installs them)" >&2
    exit 1
  fi
  echo "skipped: run scripts/deps.sh test (missing ${missing[*]})"
  return 1
}

FW_SRC="$CCR_ROOT/examples/cortex_m"
FW_DIR="$CCR_ROOT/build/fw"
# The images: name, toolchain file, QEMU machine, scalar, optimisation, code budget [KiB],
# stack [KiB], and how they are configured: "defaults" with the toolchain file alone (what a
# newcomer runs first: examples/cortex_m/CMakeLists.txt's per-board defaults, which must equal
# the values listed), "options" with the four options given. The -Os float image on the M4F
# carries the code budget: DESIGN's 64 KiB for n = 3, float, one chart (docs/embedded.md);
# outgrowing the region fails the link.
FW_IMAGES=(
  "m7 arm-cortex-m7 mps2-an500 double -O2 96 32 defaults"
  "m4f arm-cortex-m4f mps2-an386 float -O2 96 16 options"
  "m4f-os arm-cortex-m4f mps2-an386 float -Os 64 16 defaults"
)

# fw_cache_value DIR NAME: a variable's value in a build tree's CMakeCache.txt.
fw_cache_value() { sed -n "s/^$2:[A-Z]*=//p" "$1/CMakeCache.txt"; }
# fw_configured DIR: its scalar, optimisation, code budget and stack, as "float -Os 64 16".
fw_configured() {
  echo "$(fw_cache_value "$1" CCR_FW_SCALAR) $(fw_cache_value "$1" CCR_FW_OPT) $(fw_cache_value "$1" CCR_FW_CODE_BUDGET_KIB)" \
    "$(fw_cache_value "$1" CCR_FW_STACK_KIB)"
}

firmware() {
  cross_tools arm-none-eabi-g++ arm-none-eabi-size qemu-system-arm || return 0
  local spec name tc machine scalar opt budget stack how
  for spec in "${FW_IMAGES[@]}"; do
    read -r name tc machine scalar opt budget stack how <<<"$spec"
    local args=(-DCMAKE_BUILD_TYPE= "-DCMAKE_TOOLCHAIN_FILE=$CCR_ROOT/cmake/$tc.cmake")
    [[ $how == defaults ]] ||
      args+=("-DCCR_FW_SCALAR=$scalar" "-DCCR_FW_OPT=$opt" "-DCCR_FW_CODE_BUDGET_KIB=$budget" "-DCCR_FW_STACK_KIB=$stack")
    # A tree configured before the defaults changed keeps the old ones in its cache: afresh.
    if [[ $how == defaults && -f "$FW_DIR/$name/CMakeCache.txt" && $(fw_configured "$FW_DIR/$name") != "$scalar $opt $budget $stack" ]]; then
      rm -rf "${FW_DIR:?}/$name"
    fi
    ccr_configure_source "$FW_SRC" "$FW_DIR/$name" "${args[@]}"
    local got
    got=$(fw_configured "$FW_DIR/$name")
    if [[ $got != "$scalar $opt $budget $stack" ]]; then
      echo "firmware: $name is configured as '$got', expected '$scalar $opt $budget $stack' ($how)" >&2
      return 1
    fi
  done
  ccr_configure_source "$FW_SRC" "$FW_DIR/host" -DCMAKE_BUILD_TYPE= -DCCR_FW_OPT=-O2
  # One unit per image (plus the small startup.cpp), two at a time on two cores.
  local pids=() dir
  for dir in m7 m4f m4f-os host; do
    cmake --build "$FW_DIR/$dir" -j 1 >"$FW_DIR/$dir.build.log" 2>&1 &
    pids+=($!)
    if ((${#pids[@]} == 2)); then
      wait "${pids[0]}" || { cat "$FW_DIR"/*.build.log; return 1; }
      pids=("${pids[1]}")
    fi
  done
  for dir in "${pids[@]}"; do wait "$dir" || { cat "$FW_DIR"/*.build.log; return 1; }; done

  "$FW_DIR/host/host_reference" >"$FW_DIR/host.out"
  local outs=()
  for spec in "${FW_IMAGES[@]}"; do
    read -r name tc machine scalar opt budget _ <<<"$spec"
    # -icount shift=0: one instruction per ns of virtual time, so SysTick counts instructions
    # (firmware.cpp). Semihosting writes to QEMU's stderr; AArch32 semihosting passes no exit
    # status beyond ok/failed, so the output is checked, not only the status.
    timeout 300 qemu-system-arm -M "$machine" -nographic -monitor none -serial none \
      -semihosting-config enable=on,target=native -icount shift=0 \
      -kernel "$FW_DIR/$name/ccr_firmware.elf" >"$FW_DIR/$name.out" 2>&1 ||
      { cat "$FW_DIR/$name.out"; echo "firmware: $name failed in QEMU" >&2; return 1; }
    outs+=("$FW_DIR/$name.out")
  done
  python3 tests/embedded/check_firmware.py --host "$FW_DIR/host.out" "${outs[@]}"
  # Nothing of the C++ exception machinery, stdio's printf or the C locale in an image
  # (std::string's error paths end in abort() with newlib-nano's libstdc++).
  local banned='__cxa_throw|_Unwind_|__gxx_personality|__cxa_demangle|printf|localeconv'
  for spec in "${FW_IMAGES[@]}"; do
    read -r name _ <<<"$spec"
    if arm-none-eabi-nm "$FW_DIR/$name/ccr_firmware.elf" | grep -E "$banned"; then
      echo "firmware: $name links exception, printf or locale code (above)" >&2
      return 1
    fi
  done
  echo "  ok    no exception machinery, printf or locale in the images"
  firmware_footprint
}

# Prints the footprint of every image: sizes, the step's stack and its instructions.
firmware_footprint() {
  echo
  echo "footprint ($(qemu-system-arm --version | sed -n 1p), $(arm-none-eabi-gcc --version | sed -n 1p))"
  local spec name tc machine scalar opt budget stack
  for spec in "${FW_IMAGES[@]}"; do
    read -r name tc machine scalar opt budget stack _ <<<"$spec"
    local elf="$FW_DIR/$name/ccr_firmware.elf" out="$FW_DIR/$name.out"
    echo "  $name ($machine, $scalar, $opt, CODE region $budget KiB, stack $stack KiB):"
    arm-none-eabi-size "$elf" | sed 's/^/    /'
    echo "    step stack: $(grep '^stack_step_bytes' "$out" | cut -d' ' -f2) bytes measured (painted stack, deepest of the run's steps;" \
      "$(grep '^stack_step_bytes' "$out" | cut -d' ' -f4) bytes free below the loop's frame)"
    echo "    run()'s frame (the model, the solver, its workspace): $(grep -h 'firmware.cpp.*run()' \
      "$FW_DIR/$name"/CMakeFiles/ccr_firmware.dir/firmware.cpp.su | cut -f2) bytes (-fstack-usage)"
    echo "    step instructions: $(grep '^instructions_per_step' "$out" | cut -d' ' -f2-5) (QEMU -icount shift=0, SysTick)"
    echo "    largest frames of the step (-fstack-usage, bytes):"
    grep -h -E 'Run<S>::step|ClikSolver|forward_kinematics_in|evaluate_task|project_to_limits|secondary_objective|ActiveSet|add_limit_push|damped_solve|sincos' \
      "$FW_DIR/$name"/CMakeFiles/ccr_firmware.dir/*.su | awk -F'\t' '{print $2 "\t" $1}' | sort -rn | sed -n 1,5p |
      sed -E 's/\t[^\t]*:([^:]*[^ ]+ )?([^ (]*::)?([A-Za-z_]+)(<[^(]*)?\(.*/\t\3/' | sed 's/^/      /'
  done
}

aarch64() {
  local compiler="${CCR_AARCH64_COMPILER:-clang}" tools=(aarch64-linux-gnu-g++ qemu-aarch64)
  [[ $compiler != clang ]] || tools+=(clang++-14)
  cross_tools "${tools[@]}" || return 0
  local dir="$CCR_ROOT/build/aarch64"
  # The core's suites only: no toml++ (ccr_io is x86-64 here), no apps, benchmarks or Python.
  # The tests compile without forced inlining (tests/CMakeLists.txt); their tolerances hold
  # for any contraction GCC chooses (tests/support/platform.hpp), and the firmware stage runs
  # the forced-inline code on ARM against the host to 1e-12 m.
  # clang targeting aarch64 (with the cross GCC's libstdc++): these template-heavy units in
  # about 60 % of the cross GCC's CPU time (docs/testing.md); the firmware stage builds with GCC.
  ccr_configure "$dir" "-DCMAKE_TOOLCHAIN_FILE=$CCR_ROOT/cmake/aarch64-linux-gnu.cmake" \
    "-DCCR_AARCH64_COMPILER=$compiler" \
    -DCMAKE_BUILD_TYPE=Release -DCCR_BUILD_APPS=OFF -DCCR_BUILD_BENCH=OFF -DCCR_BUILD_PYTHON=OFF \
    -DCMAKE_DISABLE_FIND_PACKAGE_tomlplusplus=ON
  local suites=(test_alloc_counter_selftest test_kinematics test_cables test_clik test_clik_tasks)
  ccr_build "$dir" --target "${suites[@]}"
  # long double is IEEE quad in software on aarch64, and everything runs emulated: the
  # reference sample counts are scaled down (tests/support/test_scale.hpp).
  local regex
  regex="^($(IFS='|'; echo "${suites[*]}")):"
  CCR_SWEEP_SCALE="${CCR_SWEEP_SCALE:-0.1}" \
    ctest --test-dir "$dir" --output-on-failure --no-tests=error -j2 -R "$regex"
}

case "${1:-}" in
  firmware) firmware ;;
  aarch64) aarch64 ;;
  *)
    echo "usage: $0 firmware|aarch64" >&2
    exit 2
    ;;
esac
