#!/usr/bin/env python3
"""Prints the markdown ablation table of batch-learner runs (learning.algorithm = "pqn").

usage: python scripts/ablation_table.py LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Per run (its summary.json, metrics.jsonl and learning.jsonl): evaluation flights captured,
agents ("seeds") capturing at least 4 of their 5 evaluation flights, the evaluation's mean
task return (no shaping term) against the proportional controller's on the same starts, the
fraction of agents whose greedy training flight captured over the last 10% of the trials,
the median trial of an agent's first greedy capture, with a training envelope the held-out
grid's captured fraction (agents; the controller's in parentheses), training flights per
agent, wall time.
"""
import json
import statistics
import sys
from pathlib import Path


def rows(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def one(label, run):
    run = Path(run)
    s = json.loads((run / "summary.json").read_text())
    ev = [r for r in rows(run / "metrics.jsonl") if r["kind"] == "eval"]
    per = {}
    for r in ev:
        per.setdefault(r["agent"], []).append(bool(r["captured"]))
    seeds_ok = sum(1 for v in per.values() if sum(v) >= 4)
    batch = rows(run / "learning.jsonl")
    trials = max(r["trial"] for r in batch) + 1
    tail = [r for r in batch if r["trial"] >= trials - max(1, trials // 10)]
    greedy_tail = statistics.mean(1.0 if r["greedy_captured"] else 0.0 for r in tail)
    first = {}
    for r in batch:
        if r["greedy_captured"] and r["agent"] not in first:
            first[r["agent"]] = r["trial"]
    first_txt = f"{statistics.median(first.values()):.0f} ({len(first)}/{len(per)})" if first else f"— (0/{len(per)})"
    captured = sum(1 for r in ev if r["captured"])
    grid = s.get("eval_grid_captured_fraction")
    grid_txt = f"{grid:.0%} ({s['baseline_pcontrol_grid_captured_fraction']:.0%})" if grid is not None else "—"
    return (
        f"| {label} | {captured} of {len(ev)} | {seeds_ok} of {len(per)} | {s['eval_task_return_mean']:.3f} | "
        f"{s['baseline_pcontrol_task_return']:.3f} | {greedy_tail:.2f} | {first_txt} | {grid_txt} | "
        f"{s['training_flights_per_agent']:,} | {s['wall_s']:.0f} s |"
    )


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("| variant | eval flights captured | seeds ≥ 4 of 5 | eval task return | P-controller | greedy capture, last 10% | first capture (trial, median) | held-out grid captured (P) | flights per agent | wall |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for arg in sys.argv[1:]:
        label, _, run = arg.partition("=")
        try:
            print(one(label, run))
        except (OSError, KeyError, ValueError) as e:
            print(f"| {label} | (no result: {e}) |")


if __name__ == "__main__":
    main()
