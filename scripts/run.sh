#!/usr/bin/env bash
# The main job: installs what is missing, builds ccr_sim in build/release (shared
# with scripts/test.sh), runs the paper's scenario with ccr_sim in out/ and plots
# it into out/figures. Extra arguments go to ccr_sim, e.g.
#   scripts/run.sh --set solver.dt=1e-3
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck source=scripts/common.sh
source scripts/common.sh

bash scripts/deps.sh
ccr_build_release --target ccr_sim  # only what it runs; scripts/test.sh builds the rest

SIM="$CCR_RELEASE_DIR/apps/ccr_sim"
if [[ ! -x "$SIM" ]]; then
  echo
  echo "run.sh: the simulator (ccr_sim) is not available in this version; nothing to run."
  echo "run.sh: built in $CCR_RELEASE_DIR:"
  find "$CCR_RELEASE_DIR" \( -name CMakeFiles -o -name downstream_work -o -name readme \) -prune \
    -o -type f -perm -u+x -print | sed "s|^$CCR_ROOT/|  |" | sort
  exit 0
fi

mkdir -p out
echo "run.sh: running ccr_sim $* in out/"
(cd out && "$SIM" "$@")

have_pyccr() {
  .venv/bin/python -c 'import importlib.util, sys; sys.exit(importlib.util.find_spec("pyccr") is None)' 2>/dev/null
}
if ! have_pyccr && [[ -f pyproject.toml ]]; then
  echo "run.sh: installing pyccr into .venv"
  ccr_pip_install_project
fi
if have_pyccr && [[ -f out/paper.csv ]]; then
  .venv/bin/python -m pyccr.plot out/paper.csv --out out/figures
fi

echo
echo "run.sh: outputs in $CCR_ROOT/out:"
find out -type f | sort | sed 's|^|  |'
