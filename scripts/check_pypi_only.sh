#!/usr/bin/env bash
# The PyPI-only check of pyccr, run by hand (not by scripts/test.sh: it builds
# pyccr from scratch, ~5 min on 2 cores):
#   bash scripts/check_pypi_only.sh
# A machine with nothing but Debian's compiler, cmake, python3-dev and
# python3-venv, everything else from PyPI. In a fresh temporary directory:
#   1. a fresh venv (Debian's /usr/bin/python3, or $PYTHON);
#   2. pip install "<repo>[plot]" with build isolation ON, so pip fetches
#      scikit-build-core, pybind11 and cmeel-eigen from PyPI; the system's
#      Eigen, toml++ and pybind11 CMake packages (if installed) are hidden from
#      CMake with CMAKE_IGNORE_PATH, so toml++ is missing as on such a machine;
#   3. proves that the build used cmeel's Eigen and the isolated pybind11
#      (CMakeCache.txt, compile_commands.json, the compiler's header deps) and
#      that toml++ was not found;
#   4. checks the version (= project(ccr VERSION ...)), the wheel's files (the
#      .pyi stub and py.typed beside the module, no C++ headers or CMake files),
#      HAS_SCENARIOS False, matplotlib from the [plot] extra, python -m pyccr.plot
#      --help;
#   5. runs tests/python (pytest, hypothesis): the scenario tests and the ccr_sim
#      comparisons skip, with their reasons listed.
# Environment: PYTHON (interpreter for the venv), CCR_PYPI_BUILD_DIR (reuse a
# build dir instead of a fresh one), CCR_PYPI_KEEP=1 (keep the temp directory;
# it is kept anyway when a step fails), CMAKE_BUILD_PARALLEL_LEVEL (default 2).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

PY="${PYTHON:-/usr/bin/python3}"
[[ -x "$PY" ]] || PY="$(command -v python3)"
export CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-2}"
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INPUT=1

TMP="$(mktemp -d "${TMPDIR:-/tmp}/ccr-pypi-only.XXXXXX")"
VENV="$TMP/venv"
BUILD="${CCR_PYPI_BUILD_DIR:-$TMP/build}"
LOG="$TMP/pip-install.log"
ok=0
cleanup() {
  if [[ $ok -eq 1 && "${CCR_PYPI_KEEP:-0}" != 1 ]]; then
    rm -rf "$TMP"
  else
    echo "check_pypi_only: kept $TMP (build log: $LOG)"
  fi
}
trap cleanup EXIT
fail() {
  echo "check_pypi_only: FAILED: $*" >&2
  exit 1
}
step() { echo; echo "==== $* ===="; }

step "venv: $PY -> $VENV"
"$PY" -m venv "$VENV"
VPY="$VENV/bin/python"
"$VPY" --version

# The system's CMake packages of Eigen, toml++ and pybind11, wherever they are
# (with the /lib <-> /usr/lib alias of a merged /usr), hidden from find_package.
step "hiding the system's Eigen, toml++ and pybind11 CMake packages"
IGNORE=()
while IFS= read -r dir; do
  IGNORE+=("$dir")
  case "$dir" in
    /usr/lib/* | /usr/share/*) IGNORE+=("${dir#/usr}") ;;
  esac
done < <(find /usr /opt \( -iname 'eigen3config.cmake' -o -iname 'eigen3-config.cmake' \
                          -o -iname 'tomlplusplusconfig.cmake' -o -iname 'tomlplusplus-config.cmake' \
                          -o -iname 'pybind11config.cmake' -o -iname 'pybind11-config.cmake' \) \
              -printf '%h\n' 2>/dev/null | sort -u)
IGNORE_LIST="$(IFS=';'; echo "${IGNORE[*]:-}")"
printf '  %s\n' "${IGNORE[@]:-(none installed)}"

step "pip install $ROOT[plot] (build isolation on; build dir $BUILD)"
if ! "$VENV/bin/pip" install -v "$ROOT[plot]" \
    "--config-settings=build-dir=$BUILD" \
    "--config-settings=cmake.define.CMAKE_IGNORE_PATH=$IGNORE_LIST" >"$LOG" 2>&1; then
  tail -40 "$LOG"
  fail "pip install (log: $LOG)"
fi
grep -E "^ *Successfully installed|pyccr: scenario bindings|toml\+\+ not found" "$LOG" || true

step "the build used PyPI's Eigen and pybind11, and no toml++"
CACHE="$BUILD/CMakeCache.txt"
[[ -f "$CACHE" ]] || fail "no $CACHE"
grep -E '^(Eigen3_DIR|pybind11_DIR|tomlplusplus_DIR):' "$CACHE"
grep -qE '^Eigen3_DIR:PATH=.*/site-packages/cmeel\.prefix/' "$CACHE" || fail "Eigen3_DIR is not cmeel-eigen's"
grep -qE '^pybind11_DIR:PATH=.*/site-packages/pybind11/' "$CACHE" || fail "pybind11_DIR is not PyPI's pybind11"
if grep -E '^tomlplusplus_DIR:' "$CACHE" | grep -qv 'NOTFOUND'; then fail "toml++ was found"; fi
"$VPY" - "$BUILD/compile_commands.json" <<'EOF'
import json, sys
commands = [c["command"] for c in json.load(open(sys.argv[1]))]
assert commands, "no compile commands"
bad = [c for c in commands if "/usr/include/eigen3" in c or "toml++" in c]
assert not bad, f"a compile command uses the system's Eigen or toml++: {bad[0]}"
assert all("cmeel.prefix/include/eigen3" in c for c in commands), "a compile command lacks cmeel's Eigen"
print(f"  {len(commands)} compile commands: Eigen from cmeel.prefix/include/eigen3, none from /usr/include/eigen3")
EOF
if [[ -f "$BUILD/build.ninja" ]] && command -v ninja >/dev/null 2>&1; then
  deps="$(ninja -C "$BUILD" -t deps)"
  if grep -qE '/usr/include/(eigen3|toml\+\+)/' <<<"$deps"; then fail "a header from /usr/include/eigen3 or toml++ was read"; fi
  echo "  headers read: $(grep -c 'cmeel\.prefix/include/eigen3/' <<<"$deps") from cmeel's Eigen, none from /usr/include/eigen3 or toml++"
fi

step "the installed package"
(cd "$TMP" && "$VPY" - "$ROOT/CMakeLists.txt" <<'EOF'
import importlib.metadata as md, re, subprocess, sys
import pyccr, matplotlib
want = re.search(r"project\(\s*ccr\s+VERSION\s+([0-9]+\.[0-9]+\.[0-9]+)", open(sys.argv[1]).read()).group(1)
print(f"  pyccr {pyccr.__version__} (metadata {md.version('pyccr')}, CMakeLists.txt {want}) from {pyccr.__file__}")
assert pyccr.__version__ == md.version("pyccr") == want, "version mismatch"
files = [str(f) for f in md.files("pyccr")]
need = ["pyccr/__init__.py", "pyccr/plot.py", "pyccr/_pyccr.pyi", "pyccr/py.typed"]
missing = [f for f in need if f not in files]
assert not missing, f"not in the wheel: {missing}"
assert any(re.fullmatch(r"pyccr/_pyccr\..*\.so", f) for f in files), "no extension module in the wheel"
extra = [f for f in files if not f.startswith(("pyccr/", "pyccr-"))]
assert not extra, f"the wheel installs more than the package: {extra}"
print(f"  wheel: {sorted(f for f in files if f.startswith('pyccr/') and '__pycache__' not in f)}")
assert pyccr.HAS_SCENARIOS is False, "scenario support without toml++?"
try:
    pyccr.load_scenario("paper.toml")
except pyccr.CcrError as e:
    print(f"  HAS_SCENARIOS False; load_scenario raises CcrError: {e}")
else:
    raise AssertionError("load_scenario did not raise")
print(f"  matplotlib {matplotlib.__version__} (the [plot] extra)")
subprocess.run([sys.executable, "-m", "pyccr.plot", "--help"], check=True, stdout=subprocess.DEVNULL)
print("  python -m pyccr.plot --help: ok")
EOF
) || fail "installed package"

step "pytest tests/python"
"$VENV/bin/pip" install -q pytest hypothesis
# No ccr_sim on such a machine (unless $CCR_SIM names one): its comparisons skip.
export CCR_SIM="${CCR_SIM:-$TMP/no-ccr_sim}"
(cd "$ROOT" && "$VPY" -m pytest -q -rs -p no:cacheprovider tests/python) || fail "pytest"

ok=1
echo
echo "check_pypi_only: passed"
