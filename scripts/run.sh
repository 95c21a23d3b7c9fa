#!/usr/bin/env bash
# The main job: installs what is missing (scripts/deps.sh run: compiler, CMake, Eigen,
# toml++, CLI11; NumPy, matplotlib and pillow in .venv), builds ccr_sim in
# build/release (shared with scripts/test.sh), runs the paper's scenario in out/
# (CSV, sidecar and the CRVisToolkit frames file) and draws it into out/figures
# with python -m pyccr.plot from the checkout: the figures and robot.gif, without
# building the pyccr extension. Extra arguments go to ccr_sim, e.g.
#   scripts/run.sh --set solver.dt=1e-3
# It prints the time of each stage (docs/testing.md has a cold run's).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck source=scripts/common.sh
source scripts/common.sh

t0=$SECONDS
bash scripts/deps.sh run
t_deps=$SECONDS
ccr_build_sim  # only what it runs; scripts/test.sh builds the rest
t_build=$SECONDS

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
echo "run.sh: running ccr_sim --frames paper_frames.json $* in out/"
(cd out && "$SIM" --frames paper_frames.json "$@")
t_sim=$SECONDS

# The figures need the files only: the checkout's pyccr package, no compiled extension.
if [[ -f out/paper.csv ]]; then
  PYTHONPATH="$CCR_ROOT/python" .venv/bin/python -m pyccr.plot out/paper.csv --out out/figures --animate
fi
t_plot=$SECONDS

echo
echo "run.sh: outputs in $CCR_ROOT/out:"
find out -type f | sort | sed 's|^|  |'
echo "run.sh: packages $((t_deps - t0)) s, build $((t_build - t_deps)) s, ccr_sim $((t_sim - t_build)) s," \
  "figures $((t_plot - t_sim)) s, total $((t_plot - t0)) s"
