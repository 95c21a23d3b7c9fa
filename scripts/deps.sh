#!/usr/bin/env bash
# Installs what ccr needs, only what is missing (idempotent, non-interactive):
#  - Debian packages, with apt-get (through sudo when not root);
#  - a Python virtual environment .venv at the repo root with the Python
#    packages below.
# Run it (bash scripts/deps.sh) or source it; scripts/test.sh and
# scripts/run.sh call it first.

# ---- the package lists: the one place to change them ----------------------
CCR_APT_PACKAGES=(
  build-essential cmake ninja-build git python3-dev python3-venv
  libeigen3-dev catch2 libtomlplusplus-dev libcli11-dev libsleef-dev
  valgrind clang clang-14 libclang-rt-14-dev
)
CCR_PIP_PACKAGES=(
  numpy matplotlib pytest hypothesis scikit-build-core pybind11 cmeel-eigen
)
# -----------------------------------------------------------------------------

ccr_deps_main() {
  set -euo pipefail
  local root
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  export DEBIAN_FRONTEND=noninteractive

  # ---- Debian packages ----
  local missing=() pkg status
  for pkg in "${CCR_APT_PACKAGES[@]}"; do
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

  local stamp="$venv/.ccr-requirements.sha256" want
  want="$(printf '%s\n' "${CCR_PIP_PACKAGES[@]}" | sha256sum | cut -d' ' -f1)"
  if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$want" ]]; then
    echo "deps.sh: installing Python packages into $venv: ${CCR_PIP_PACKAGES[*]}"
    "$venv/bin/python" -m pip install --disable-pip-version-check --no-input -q "${CCR_PIP_PACKAGES[@]}"
    echo "$want" >"$stamp"
  fi
}

if [[ "${BASH_SOURCE[0]}" == "${0}" ]]; then
  ccr_deps_main "$@"
else
  # Sourced: run in a subshell so that set -euo pipefail does not leak.
  (ccr_deps_main "$@")
fi
