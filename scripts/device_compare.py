#!/usr/bin/env python3
"""The checks and the summary of scripts/device_bench.sh (Python 3 standard library only).

  device_compare.py fly CPU.csv GPU.csv   # max |gpu - cpu| of four properties against the
                                          # tolerances of ftma's fly test; exit 1 on FAIL
  device_compare.py summary OUT           # one line per bench JSON under OUT
"""
import csv
import json
import pathlib
import sys

# The tolerances of tests/it/gpu_parity.rs (F-16, 30 s): ft, Mach, degrees, degrees.
FLY_TOL = {"position/h-sl-ft": 5.0, "velocities/mach": 0.002, "aero/alpha-deg": 0.1, "attitude/theta-deg": 0.1}


def fly(cpu_csv, gpu_csv):
    a, b = ([r for r in csv.DictReader(open(p))] for p in (cpu_csv, gpu_csv))
    ok = len(a) == len(b) and len(a) > 0
    print(f"rows cpu {len(a)} gpu {len(b)}")
    for k, t in FLY_TOL.items():
        d = max(abs(float(x[k]) - float(y[k])) for x, y in zip(a, b))
        ok = ok and d <= t
        print(f"max |gpu - cpu| {k}: {d:.3e} (tolerance {t})")
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


def summary(out):
    for p in sorted(pathlib.Path(out).glob("*.json")):
        try:
            d = json.loads(p.read_text())
        except (ValueError, OSError):
            continue
        if "frames_per_second" in d:
            k = d.get("kernel") or {}
            v = d.get("verify") or {}
            reps = ", ".join(f"{x:.3e}" for x in d.get("repeat_frames_per_second", []))
            print(
                f"{p.stem:<26} {d['aircraft']:<5} {d['instances']:>8}  {d['frames_per_second']:.3e} frames/s"
                f"  repeats [{reps}]  codegen {k.get('codegen')}"
                f"  accesses/frame {k.get('kernel_state_accesses_per_frame')}  verify {v.get('pass', '-')}"
            )
        elif "populations" in d:
            for r in d["populations"]:
                print(
                    f"{p.stem:<26} {r['backend']:<4} agents {r['agents']:>6}  {r['agent_trials_per_second']:.1f} agent-trials/s"
                    f"  rollout {r['rollout_s']:.2f} s  transfer {r['transfer_s']:.2f} s  learn {r['learn_s']:.2f} s"
                )
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "fly":
        sys.exit(fly(sys.argv[2], sys.argv[3]))
    if len(sys.argv) == 3 and sys.argv[1] == "summary":
        sys.exit(summary(sys.argv[2]))
    print(__doc__, file=sys.stderr)
    sys.exit(2)
