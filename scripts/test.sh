#!/usr/bin/env bash
# The test command (README): set up the JSBSim oracle venv, then build and run every test
# in release mode (the JSBSim comparisons fly thousands of frames).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
# Headless, Mesa's Vulkan device-select layer prints "XDG_RUNTIME_DIR is invalid" at every
# adapter probe of the GPU tests; with no display it has nothing to select (ftma does the same).
if [ -z "${XDG_RUNTIME_DIR:-}${WAYLAND_DISPLAY:-}${DISPLAY:-}" ]; then export NODEVICE_SELECT="${NODEVICE_SELECT:-1}"; fi
cargo fmt --all -- --check
cargo clippy --release --all-targets -- -D warnings
cargo clippy --release -p ftma-python -- -D warnings
cargo test --release "$@"
# The Python package (python/): built by maturin and installed into the oracle venv, then its
# tests, against the binary just built and the jsbsim package's aircraft.
"$FTMA_PYTHON" -m pip install --quiet --disable-pip-version-check ./python pytest mypy
# The type stubs (python/ftma/_ftma.pyi) against the built module, and the package and
# examples against the stubs.
(cd "$(mktemp -d)" && "$FTMA_PYTHON" -m mypy.stubtest ftma._ftma)
"$FTMA_PYTHON" -m mypy --ignore-missing-imports --no-error-summary python/ftma examples/python
JSBSIM_ROOT="${JSBSIM_ROOT:-$("$FTMA_PYTHON" -c 'import jsbsim; print(jsbsim.get_default_root_dir())')}" \
  FTMA_BIN="$PWD/target/release/ftma" "$FTMA_PYTHON" -m pytest -q python/tests
