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
cargo test --release "$@"
