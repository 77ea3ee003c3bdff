#!/usr/bin/env bash
# The register generator against the slot generator in one run, on one adapter (default
# lavapipe, a software proxy: its figures say nothing absolute about a hardware GPU):
# `ftma bench fdm` (F-16) and `ftma bench train` (CONFIG, default configs/smoke.toml: the
# X-31A-class aircraft, 20 s trials) at 1,024 and 4,096, fdm twice per generator.
# JSON lines under OUT (default out/codegen-compare), a table on stdout.
#
#   scripts/codegen_compare.sh                 # needs the F-16 of the jsbsim package
#   ADAPTER=nvidia SIZES="65536 262144" scripts/codegen_compare.sh
set -euo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/codegen-compare}"
adapter="${ADAPTER:-llvmpipe}"
sizes="${SIZES:-1024 4096}"
seconds="${FDM_SECONDS:-5}"
config="${CONFIG:-configs/smoke.toml}"
ftma="${FTMA:-target/release/ftma}"
mkdir -p "$out"
: >"$out/fdm.jsonl"
: >"$out/train.jsonl"
for repeat in 1 2; do
  for c in slots registers; do
    for n in $sizes; do
      "$ftma" --codegen "$c" bench fdm --aircraft f16 --instances "$n" --seconds "$seconds" --backend gpu --adapter "$adapter" --json \
        | python3 -c "import json,sys; d=json.load(sys.stdin); d['repeat']=$repeat; print(json.dumps(d))" >>"$out/fdm.jsonl"
    done
  done
done
agents="${sizes// /,}"
for c in slots registers; do
  "$ftma" --codegen "$c" bench train --config "$config" --backend gpu --adapter "$adapter" --agents "$agents" --trials 2 --paper-trials 0 --json \
    | python3 -c "import json,sys; d=json.load(sys.stdin); d['codegen']='$c'; print(json.dumps(d))" >>"$out/train.jsonl"
done
python3 - "$out" <<'PY'
import json, sys, statistics
out = sys.argv[1]
fdm = [json.loads(l) for l in open(f"{out}/fdm.jsonl")]
print(f"adapter {fdm[0]['adapter']['name']} ({fdm[0]['adapter']['device_type']}); F-16, {fdm[0]['frames']} frames per instance")
print("codegen    instances  frames/s (best of 2)  state accesses/frame (static)")
for c in ("slots", "registers"):
    for n in sorted({d["instances"] for d in fdm}):
        rows = [d for d in fdm if d["kernel"]["codegen"] == c and d["instances"] == n]
        best = max(d["frames_per_second"] for d in rows)
        print(f"{c:<10} {n:>9}  {best:>20.0f}  {rows[0]['kernel']['kernel_state_accesses_per_frame']:>10.1f}")
print("codegen    backend  agents  agent-trials/s  rollout s  transfer s  learn s")
for l in open(f"{out}/train.jsonl"):
    d = json.loads(l)
    for p in d["populations"]:
        print(f"{d['codegen']:<10} {p['backend']:<7} {p['agents']:>7}  {p['agent_trials_per_second']:>14.1f}  {p['rollout_s']:>9.2f}  {p['transfer_s']:>10.3f}  {p['learn_s']:>7.2f}")
PY
