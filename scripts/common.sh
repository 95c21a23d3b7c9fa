# Shared helpers of scripts/test.sh and scripts/run.sh (sourced, not run).
# Both configure and build build/release the same way, so they share it.

CCR_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CCR_JOBS="${CCR_JOBS:-$(nproc)}"
CCR_RELEASE_DIR="$CCR_ROOT/build/release"
CCR_RELEASE_ARGS=(-DCMAKE_BUILD_TYPE=Release -DCCR_BUILD_PYTHON=OFF -DCCR_BUILD_TESTS=ON -DCCR_BUILD_BENCH=ON -DCCR_TEST_SET=unsanitized)
# The main job's configuration of the same tree: no tests or benchmarks, so it needs
# neither Catch2 nor valgrind (scripts/deps.sh run).
CCR_RUN_ARGS=(-DCMAKE_BUILD_TYPE=Release -DCCR_BUILD_PYTHON=OFF -DCCR_BUILD_TESTS=OFF -DCCR_BUILD_BENCH=OFF)

# ccr_configured_as <build dir> <cmake args...>: true if the tree is a Ninja tree
# configured with exactly these arguments.
ccr_configured_as() {
  local dir="$1"
  shift
  [[ -f "$dir/CMakeCache.txt" && -f "$dir/build.ninja" && -f "$dir/.ccr-configure-args" &&
     "$(cat "$dir/.ccr-configure-args")" == "$(printf '%s\n' "$@")" ]]
}

# ccr_configure <build dir> <cmake args...>
# Configures with Ninja only when needed: no cache yet, or different
# arguments than last time. Otherwise the build tree is kept as it is and
# `cmake --build` re-runs CMake by itself when a CMakeLists.txt changed.
ccr_configure() {
  ccr_configure_source "$CCR_ROOT" "$@"
}

# ccr_configure_source <source dir> <build dir> <cmake args...>: the same for another
# CMake project (examples/cortex_m).
ccr_configure_source() {
  local src="$1" dir="$2"
  shift 2
  local stamp="$dir/.ccr-configure-args"
  if ccr_configured_as "$dir" "$@"; then
    echo "configure: $dir is up to date"
    return 0
  fi
  if [[ -f "$dir/CMakeCache.txt" ]] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; then
    echo "configure: $dir was not made with Ninja, starting it afresh"
    rm -rf "$dir"
  fi
  rm -f "$stamp"
  cmake -S "$src" -B "$dir" -G Ninja "$@"
  printf '%s\n' "$@" >"$stamp"
}

# ccr_build DIR [cmake --build options, e.g. --target NAME]
ccr_build() {
  cmake --build "$1" -j "$CCR_JOBS" "${@:2}"
}

# ccr_build_release [cmake --build options]: configure and build build/release.
ccr_build_release() {
  ccr_configure "$CCR_RELEASE_DIR" "${CCR_RELEASE_ARGS[@]}"
  ccr_build "$CCR_RELEASE_DIR" "$@"
}

# ccr_build_sim: ccr_sim in build/release, for scripts/run.sh. A tree configured
# by scripts/test.sh (tests and benchmarks on) is used as it is.
ccr_build_sim() {
  if ! ccr_configured_as "$CCR_RELEASE_DIR" "${CCR_RELEASE_ARGS[@]}"; then
    ccr_configure "$CCR_RELEASE_DIR" "${CCR_RUN_ARGS[@]}"
  fi
  ccr_build "$CCR_RELEASE_DIR" --target ccr_sim
}

# ccr_pip_install_project: build and install the Python package into .venv.
ccr_pip_install_project() {
  (cd "$CCR_ROOT" && .venv/bin/pip install --disable-pip-version-check --no-build-isolation -v .)
}
