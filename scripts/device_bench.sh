#!/usr/bin/env bash
# GPU throughput of ftma on a lent device machine (which has no Rust toolchain and no
# network), in two steps:
#
#   scripts/device_bench.sh prepare     # here: stripped release binary, the F-16 files of the
#                                       # installed jsbsim package and the Vulkan loader debs,
#                                       # into dist/ and .gl/ (git-ignored, never committed)
#   scripts/device_bench.sh run         # there (carry dist and .gl): devices, bench fdm and
#                                       # bench train on the GPU and on the machine's CPUs,
#                                       # fly gpu vs cpu; JSON and text under $OUT (or out/device)
#
# Sizes can be narrowed for a quick local try on lavapipe:
#   FTMA_DEVICE_ADAPTER=llvmpipe FDM_INSTANCES="4096" TRAIN_AGENTS="256" scripts/device_bench.sh run
set -euo pipefail
cd "$(dirname "$0")/.."

prepare() {
  source scripts/env.sh
  # A separate target dir: the main one keeps its debug info.
  CARGO_TARGET_DIR=target/dist cargo build --release --config profile.release.debug=false --config profile.release.strip=true
  mkdir -p dist
  cp target/dist/release/ftma dist/ftma
  # The F-16 and its engine from the installed jsbsim package (read at run time; not committed).
  local root
  root="$("$FTMA_PYTHON" -c 'import jsbsim; print(jsbsim.get_default_root_dir())')"
  rm -rf dist/jsbsim-root && mkdir -p dist/jsbsim-root/aircraft dist/jsbsim-root/engine dist/jsbsim-root/systems
  cp -r "$root/aircraft/f16" dist/jsbsim-root/aircraft/
  cp "$root"/engine/*.xml dist/jsbsim-root/engine/
  cp -r "$root"/systems/. dist/jsbsim-root/systems/ 2>/dev/null || true
  # The Vulkan loader (the device image has the NVIDIA driver but may lack libvulkan).
  grep -qx '/.gl/' .git/info/exclude 2>/dev/null || echo /.gl/ >>.git/info/exclude
  grep -qx '/dist/' .git/info/exclude 2>/dev/null || echo /dist/ >>.git/info/exclude
  mkdir -p .gl /tmp/amd64/partial
  local o='-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/amd64'
  # shellcheck disable=SC2086
  apt-get $o update -qq && (cd .gl && apt-get $o download libvulkan1)
  du -sh dist .gl
  echo "carry: [\"dist\", \".gl\"]; command: scripts/device_bench.sh run"
}

run() {
  local out="${OUT:-out/device}"
  mkdir -p "$out"
  # One failing step (e.g. a population that exceeds the adapter's buffer limits, which ftma
  # reports clearly) must not cost the others: keep going, list failures at the end.
  set +e
  local failed=()
  trap 'failed+=("line $LINENO: $BASH_COMMAND")' ERR
  if compgen -G ".gl/*.deb" >/dev/null; then
    for f in .gl/*.deb; do dpkg -x "$f" /; done
    ldconfig
  fi
  local icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
  if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$icd" ]; then export VK_DRIVER_FILES="$icd"; fi
  export JSBSIM_ROOT="$PWD/dist/jsbsim-root"
  local ftma=dist/ftma adapter=()
  if [ -n "${FTMA_DEVICE_ADAPTER:-}" ]; then adapter=(--adapter "$FTMA_DEVICE_ADAPTER"); fi
  local instances="${FDM_INSTANCES:-4096 65536 262144 1048576}"
  local agents="${TRAIN_AGENTS:-256,1024,4096,16384,65536}"
  (nvidia-smi || true) >"$out/nvidia-smi.txt" 2>&1
  "$ftma" devices | tee "$out/devices.txt"
  for n in $instances; do
    echo "== bench fdm gpu, $n instances"
    "$ftma" bench fdm --aircraft f16 --instances "$n" --seconds 10 --backend gpu "${adapter[@]}" --json 2> >(tee "$out/fdm-gpu-$n.err" >&2) | tee "$out/fdm-gpu-$n.json"
    echo
  done
  echo "== bench fdm cpu, 65536 instances, all cores"
  "$ftma" bench fdm --aircraft f16 --instances 65536 --seconds 2 --backend cpu --json 2> >(tee "$out/fdm-cpu.err" >&2) | tee "$out/fdm-cpu.json"
  echo
  echo "== bench train, gpu then cpu rows, agents $agents"
  "$ftma" bench train --backend gpu "${adapter[@]}" --agents "$agents" --trials 2 --paper-trials 0 --json >"$out/train.json" 2> >(tee "$out/train.err" >&2)
  python3 - "$out/train.json" <<'EOF' | tee "$out/train.txt"
import json, sys
d = json.load(open(sys.argv[1]))
print("adapter:", (d.get("adapter") or {}).get("name"), " cpu:", d.get("cpu"))
for p in d["populations"]:
    print("  ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in p.items()))
EOF
  echo "== fly gpu against cpu (F-16, 30 s, elevator doublet)"
  printf 't,fcs/elevator-cmd-norm\n0,0\n5,-0.05\n6,0.05\n7,0\n' >"$out/controls.csv"
  for b in cpu gpu; do
    "$ftma" fly --aircraft f16 --altitude-ft 8000 --mach 0.6 --duration 30 --controls "$out/controls.csv" --every 12 --backend "$b" "${adapter[@]}" --out "$out/fly-$b.csv"
  done
  python3 - "$out/fly-cpu.csv" "$out/fly-gpu.csv" <<'EOF' | tee "$out/fly-compare.txt"
import csv, sys
a, b = ([r for r in csv.DictReader(open(p))] for p in sys.argv[1:3])
for k in ["position/h-sl-ft", "velocities/mach", "aero/alpha-deg", "attitude/theta-deg"]:
    d = max(abs(float(x[k]) - float(y[k])) for x, y in zip(a, b))
    print(f"max |gpu - cpu| {k}: {d:.3e}")
EOF
  trap - ERR
  if [ ${#failed[@]} -gt 0 ]; then printf 'failed: %s\n' "${failed[@]}" | tee "$out/failed.txt"; fi
}

case "${1:-}" in
  prepare) prepare ;;
  run) run ;;
  *) echo "usage: scripts/device_bench.sh prepare|run" >&2; exit 2 ;;
esac
