#!/usr/bin/env python3
"""Each trained preset's agents flown in MIL-F-8785C / MIL-HDBK-1797 turbulence (JSBSim's
turb-type 3): `ftma eval` of every checkpoint of each run, at severity 0 (calm), 3 (light),
4 (moderate) and 6 (severe) (`atmosphere/turbulence/milspec/severity`, set through
`aircraft.init_props`), greedy, from the nominal start and 4 perturbed ones. Prints a
Markdown table: the fraction of flights captured, that fly the full 120 s, the mean return
and the median final |Δh| and |ΔMach| over every agent's flights, and the P-controller
baseline's return in the same air.

The turbulence draws are counter-based (seed, instance, frame): every evaluation flight of a
severity sees the same gusts for every agent, so the agents are compared in the same air.

    python scripts/turbulence_robustness.py --ftma target/release/ftma \\
        scratch-x31a=runs/scratch-x31a paper-x31a=runs/paper-x31a
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile

SEVERITIES = [(0, "calm"), (3, "light"), (4, "moderate"), (6, "severe")]
KEY = "aircraft.init_props.atmosphere/turbulence/milspec/severity"


def evaluate(ftma: str, checkpoint: str, severity: int, trials: int, out: str) -> dict:
    cmd = [ftma, "eval", "--checkpoint", checkpoint, "--trials", str(trials), "--json",
           "--out", out, "--overwrite", "--backend", "cpu", "--set", f"{KEY}={severity}"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()[-400:]}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ftma", default="target/release/ftma")
    ap.add_argument("--trials", type=int, default=5, help="evaluation flights per agent (default 5)")
    ap.add_argument("runs", nargs="+", metavar="LABEL=RUN_DIR")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory(prefix="ftma-robust-") as tmp:
        for spec in a.runs:
            label, _, run = spec.partition("=")
            if not run:
                ap.error(f"{spec!r} is not LABEL=RUN_DIR")
            cks = sorted(glob.glob(os.path.join(run, "checkpoints", "agent*.safetensors")))
            if not cks:
                ap.error(f"{run}: no checkpoints/agent*.safetensors")
            for sev, name in SEVERITIES:
                evs = [evaluate(a.ftma, ck, sev, a.trials, os.path.join(tmp, f"{label}-{sev}-{i}"))
                       for i, ck in enumerate(cks)]
                flights = sum(e["eval_flights"] for e in evs)
                w = lambda k: sum(e[k] * e["eval_flights"] for e in evs) / flights
                rows.append({
                    "preset": label, "severity": sev, "air": name, "agents": len(cks), "flights": flights,
                    "captured": w("eval_captured_fraction"), "full_120s": w("eval_full_duration_fraction"),
                    "return": w("eval_return_mean"),
                    "dh_ft": statistics.median(e["eval_final_abs_dh_ft_median"] for e in evs),
                    "dmach": statistics.median(e["eval_final_abs_dmach_median"] for e in evs),
                    "baseline_return": evs[0]["baseline_pcontrol_return"],
                })
                print(f"{label} severity {sev}: captured {rows[-1]['captured']:.3f}", file=sys.stderr)
    print("| preset | air (severity) | agents × flights | captured | full 120 s | mean return | median final abs Δh (ft) | median final abs ΔMach | P-controller return |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| `{r['preset']}` | {r['air']} ({r['severity']}) | {r['agents']} × {r['flights'] // r['agents']} | "
              f"{r['captured']:.2f} | {r['full_120s']:.2f} | {r['return']:.3f} | {r['dh_ft']:.0f} | "
              f"{r['dmach']:.4f} | {r['baseline_return']:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
