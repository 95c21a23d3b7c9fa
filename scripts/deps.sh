#!/usr/bin/env bash
# Installs what a job of ccr needs, only what is missing (idempotent, non-interactive):
#  - Debian packages, with apt-get (through sudo when not root);
#  - a Python virtual environment .venv at the repo root with the Python
#    packages below.
#   bash scripts/deps.sh run    # the main job (scripts/run.sh): build ccr_sim, plot
#   bash scripts/deps.sh test   # every test (scripts/test.sh): the run set and the test set
#   bash scripts/deps.sh        # the same as test
# Run it or source it; scripts/run.sh and scripts/test.sh call it first.

# ---- the package lists: the one place to change them ----------------------
# The main job: compile ccr_sim (Eigen, toml++, CLI11) and draw its files with
# python -m pyccr.plot from the checkout (no extension: NumPy, matplotlib, pillow).
CCR_APT_RUN=(
  build-essential cmake ninja-build python3-venv
  libeigen3-dev libtomlplusplus-dev libcli11-dev
)
CCR_PIP_RUN=(numpy matplotlib pillow)
# The tests besides: Catch2, the pyccr build (python3-dev, pybind11,
# scikit-build-core, cmeel-eigen for the PyPI-only check), pytest,
# pytest-xdist (the python stage runs pytest on two workers) and hypothesis, valgrind (benchmarks), clang (the fuzz stage) and the cross tools; the design
# search's optimizer and cluster (pyproject's [design] extra: optuna, dask, distributed).
CCR_APT_TEST=(
  git python3-dev catch2 valgrind clang clang-14 libclang-rt-14-dev
  # The cross stages (docs/embedded.md): Cortex-M firmware in qemu-system-arm, the core's
  # suites for aarch64 Linux under qemu-aarch64. About 480 MB: the main job never pulls them.
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  g++-aarch64-linux-gnu qemu-system-arm qemu-user
)
CCR_PIP_TEST=(pytest pytest-xdist hypothesis scikit-build-core pybind11 cmeel-eigen optuna dask distributed)
# Optional test packages: installed when the platform has them (MuJoCo publishes wheels
# for x86-64 and aarch64 Linux only); a failure is a note, and the tests that need one
# skip saying why (tests/python/test_mujoco.py: the MJCF export read by MuJoCo).
CCR_PIP_TEST_OPTIONAL=(mujoco)
# -----------------------------------------------------------------------------

ccr_deps_main() {
  set -euo pipefail
  local root job="${1:-test}"
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  export DEBIAN_FRONTEND=noninteractive
  local apt=("${CCR_APT_RUN[@]}") pip=("${CCR_PIP_RUN[@]}") optional=()
  case "$job" in
    run) ;;
    test) apt+=("${CCR_APT_TEST[@]}") pip+=("${CCR_PIP_TEST[@]}") optional+=("${CCR_PIP_TEST_OPTIONAL[@]}") ;;
    *)
      echo "deps.sh: unknown job '$job' (run or test)" >&2
      return 2
      ;;
  esac

  # ---- Debian packages ----
  local missing=() pkg status
  for pkg in "${apt[@]}"; do
    status="$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)"
    if [[ "$status" != "install ok installed" ]]; then
      missing+=("$pkg")
    fi
  done
  if ((${#missing[@]} > 0)); then
    local sudo=()
    if [[ "$(id -u)" -ne 0 ]]; then
      if ! command -v sudo >/dev/null 2>&1; then
        echo "deps.sh: missing Debian packages (${missing[*]}) and not root, and sudo is not available" >&2
        return 1
      fi
      sudo=(sudo)
    fi
    echo "deps.sh: installing Debian packages: ${missing[*]}"
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
  fi

  # ---- Python virtual environment ----
  local venv="$root/.venv"
  if [[ -d "$venv" ]] && ! "$venv/bin/python" -c 'import sys' >/dev/null 2>&1; then
    echo "deps.sh: $venv is broken, recreating it"
    rm -rf "$venv"
  fi
  if [[ ! -d "$venv" ]]; then
    local candidates=() py
    if command -v python3 >/dev/null 2>&1; then candidates+=("$(command -v python3)"); fi
    if [[ -x /usr/bin/python3 ]]; then candidates+=(/usr/bin/python3); fi
    for py in "${candidates[@]}"; do
      echo "deps.sh: creating $venv with $py"
      if "$py" -m venv "$venv" && "$venv/bin/python" -m pip --version >/dev/null 2>&1; then
        break
      fi
      echo "deps.sh: venv creation with $py failed" >&2
      rm -rf "$venv"
    done
    if [[ ! -d "$venv" ]]; then
      echo "deps.sh: could not create $venv" >&2
      return 1
    fi
  fi

  # One stamp per job: a venv made for run.sh gets the test set when test.sh first runs.
  local stamp="$venv/.ccr-requirements-$job.sha256" want
  want="$(printf '%s\n' "${pip[@]}" "optional:" "${optional[@]}" | sha256sum | cut -d' ' -f1)"
  if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$want" ]]; then
    echo "deps.sh: installing Python packages into $venv: ${pip[*]}"
    "$venv/bin/python" -m pip install --disable-pip-version-check --no-input -q "${pip[@]}"
    for pkg in "${optional[@]}"; do
      if ! "$venv/bin/python" -m pip install --disable-pip-version-check --no-input -q "$pkg"; then
        echo "deps.sh: note: the optional test package $pkg could not be installed here; the tests that need it skip"
      fi
    done
    echo "$want" >"$stamp"
  fi
}

if [[ "${BASH_SOURCE[0]}" == "${0}" ]]; then
  ccr_deps_main "$@"
else
  # Sourced: run in a subshell so that set -euo pipefail does not leak.
  (ccr_deps_main "$@")
fi
