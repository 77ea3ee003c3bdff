#!/usr/bin/env bash
# GPU throughput of ftma on a lent device machine (which has no Rust toolchain and no
# network), in two steps:
#
#   scripts/device_bench.sh prepare     # here: stripped release binary, the F-16 files of the
#                                       # installed jsbsim package and the Vulkan loader debs,
#                                       # into dist/ and .gl/ (git-ignored, never committed)
#   scripts/device_bench.sh run         # there (carry dist and .gl), in about 8 minutes, each
#                                       # step under `timeout` with its own JSON under $OUT (or
#                                       # out/device): an nvidia-smi sampler; fly GPU vs CPU
#                                       # with thresholds; bench fdm --verify at scale; the F-16
#                                       # at 65k-1M perturbed lanes (2 repeats of >= 2 s);
#                                       # ablations (identical lanes, --codegen slots, frames
#                                       # per dispatch, other aircraft); F-16 training 4k-65k
#
# Sizes can be narrowed for a quick local try on lavapipe:
#   FTMA=target/release/ftma FTMA_DEVICE_ADAPTER=llvmpipe BIG=1024 FDM_INSTANCES=1024 TRAIN_AGENTS=256 scripts/device_bench.sh run
set -euo pipefail
cd "$(dirname "$0")/.."

prepare() {
  source scripts/env.sh
  # A separate target dir: the main one keeps its debug info.
  CARGO_TARGET_DIR=target/dist cargo build --release --config profile.release.debug=false --config profile.release.strip=true
  mkdir -p dist
  cp target/dist/release/ftma dist/ftma
  # The F-16, the 737 and the engines from the installed jsbsim package (read at run time; not committed).
  local root
  root="$("$FTMA_PYTHON" -c 'import jsbsim; print(jsbsim.get_default_root_dir())')"
  rm -rf dist/jsbsim-root && mkdir -p dist/jsbsim-root/aircraft dist/jsbsim-root/engine dist/jsbsim-root/systems
  cp -r "$root/aircraft/f16" "$root/aircraft/737" dist/jsbsim-root/aircraft/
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

# One step: `step NAME SECONDS CMD...` runs CMD under `timeout`, its stdout to $out/NAME.json
# (NAME ending in -txt: .txt), stderr to $out/NAME.err, and appends {step, rc, wall_s} to
# $out/steps.jsonl, so a run cut off by the machine's time limit keeps every finished step.
step() {
  local name="$1" limit="$2"
  shift 2
  local ext=json t0 rc
  case "$name" in *-txt) ext=txt ;; esac
  echo "== $name (at most ${limit} s)"
  t0=$(date +%s)
  rc=0
  timeout --kill-after=5 "$limit" "$@" >"$out/$name.$ext" 2>"$out/$name.err" || rc=$?
  printf '{"step":"%s","rc":%d,"wall_s":%d}\n' "$name" "$rc" "$(($(date +%s) - t0))" | tee -a "$out/steps.jsonl"
  tail -c 800 "$out/$name.$ext"
  echo
  if [ "$rc" -ne 0 ]; then tail -n 5 "$out/$name.err"; fi
  return 0
}

run() {
  out="${OUT:-out/device}"
  mkdir -p "$out"
  : >"$out/steps.jsonl"
  if compgen -G ".gl/*.deb" >/dev/null; then
    for f in .gl/*.deb; do dpkg -x "$f" /; done
    ldconfig
  fi
  local icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
  if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$icd" ]; then export VK_DRIVER_FILES="$icd"; fi
  export JSBSIM_ROOT="${JSBSIM_ROOT:-$PWD/dist/jsbsim-root}"
  local ftma="${FTMA:-dist/ftma}"
  local adapter=()
  if [ -n "${FTMA_DEVICE_ADAPTER:-}" ]; then adapter=(--adapter "$FTMA_DEVICE_ADAPTER"); fi
  local big="${BIG:-262144}"
  local sizes="${FDM_INSTANCES:-65536 262144 1048576}"
  local agents="${TRAIN_AGENTS:-4096,16384,65536}"
  local fdm=(bench fdm --backend gpu "${adapter[@]}" --json)
  local long=(--seconds 10 --repeat 2 --min-wall 2)
  local sampler=""
  # (0) A background sampler: clocks, memory, utilisation, power, throttle reasons.
  if command -v nvidia-smi >/dev/null; then
    nvidia-smi -q >"$out/nvidia-smi-q.txt" 2>&1 || true
    nvidia-smi --query-gpu=timestamp,clocks.sm,clocks.mem,utilization.gpu,memory.used,power.draw,clocks_throttle_reasons.active \
      --format=csv -lms 500 >"$out/nvidia-smi-samples.csv" 2>&1 &
    sampler=$!
  fi
  step devices-txt 30 "$ftma" devices
  step figures-f16 30 "$ftma" aircraft wgsl f16 --figures
  # (1) Correctness first: fly GPU against CPU with thresholds, then a read-back at scale.
  printf 't,fcs/elevator-cmd-norm\n0,0\n5,-0.05\n6,0.05\n7,0\n' >"$out/controls.csv"
  for b in cpu gpu; do
    step "fly-$b-txt" 60 "$ftma" fly --aircraft f16 --altitude-ft 8000 --mach 0.6 --duration 30 \
      --controls "$out/controls.csv" --every 12 --backend "$b" "${adapter[@]}" --out "$out/fly-$b.csv"
  done
  step fly-compare-txt 20 python3 scripts/device_compare.py fly "$out/fly-cpu.csv" "$out/fly-gpu.csv"
  step "verify-$big" 120 "$ftma" "${fdm[@]}" --aircraft f16 --instances "$big" --seconds 2 --perturb --verify
  # (2) The F-16 sweep: perturbed lanes, two repeats of at least 2 s of GPU work each.
  for n in $sizes; do
    step "fdm-$n" 150 "$ftma" "${fdm[@]}" --aircraft f16 --instances "$n" "${long[@]}" --perturb
  done
  # (3) Ablations at $big: identical lanes, the slot generator, frames per dispatch, other
  # aircraft (frames/s × slots constant across aircraft means memory-bound).
  step "ablate-identical-$big" 90 "$ftma" "${fdm[@]}" --aircraft f16 --instances "$big" "${long[@]}"
  step "ablate-slots-$big" 120 "$ftma" --codegen slots "${fdm[@]}" --aircraft f16 --instances "$big" "${long[@]}" --perturb
  for fpd in 12 1200; do
    FTMA_GPU_FRAMES_PER_DISPATCH=$fpd step "ablate-fpd$fpd-$big" 90 "$ftma" "${fdm[@]}" --aircraft f16 --instances "$big" "${long[@]}" --perturb
  done
  for ac in x31a 737; do
    step "ablate-$ac-$big" 90 "$ftma" "${fdm[@]}" --aircraft "$ac" --instances "$big" "${long[@]}" --perturb
  done
  # (4) Training on the F-16, 10 s trials: GPU rollout, history read-back and learner apart.
  step train-f16 240 "$ftma" bench train --config configs/smoke.toml --set aircraft.name=f16 --set task.trial_seconds=10 \
    --backend gpu "${adapter[@]}" --agents "$agents" --trials 2 --paper-trials 0 --json
  if [ -n "$sampler" ]; then kill "$sampler" 2>/dev/null || true; fi
  step summary-txt 20 python3 scripts/device_compare.py summary "$out"
}

case "${1:-}" in
  prepare) prepare ;;
  run) run ;;
  *) echo "usage: scripts/device_bench.sh prepare|run" >&2; exit 2 ;;
esac
