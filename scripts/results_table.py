#!/usr/bin/env python3
"""Markdown table of training runs from their summary.json and metrics.jsonl.

    python scripts/results_table.py LABEL=RUN_DIR [LABEL=RUN_DIR ...]
    python scripts/results_table.py --per-seed RUN_DIR [RUN_DIR ...]

The second form prints one row per seed (agent) and run: mean accuracy, mean steps and the
trials ending in a crash or departure over the last 50 training trials, then what its
evaluation flights did (ends, or the final altitude offsets of full-length flights).

Columns: agents, trials, training accuracy (the paper's 1 - mean xi; first and last 50
trials), last-50 median accuracy, steps per trial and crash/departure fraction over the last
50 trials, evaluation (full-duration fraction, captured fraction, agents whose every
evaluation flight captured, median final |dH| and |dM|, mean return), and the baselines'
returns from the same starts.
"""

import json
import os
import sys


def row(label: str, d: str) -> str:
    s = json.load(open(os.path.join(d, "summary.json")))
    f = lambda k, p=3: f"{s[k]:.{p}f}" if isinstance(s.get(k), (int, float)) and s[k] == s[k] else "—"
    return (
        f"| {label} | {s['aircraft'].split('/')[-1]} | {s['agents']} | {s['trials']} | {f('accuracy_first50_mean')} | {f('accuracy_last50_mean')} | "
        f"{f('accuracy_last50_median')} | {s['steps_last50_mean']:.0f} | {f('crash_or_departure_last50_fraction', 2)} | "
        f"{f('eval_full_duration_fraction', 2)} | {f('eval_captured_fraction', 2)} | {f('eval_agents_captured_fraction', 2)} | "
        f"{s['eval_final_abs_dh_ft_median']:.0f} | {f('eval_final_abs_dmach_median', 4)} | {f('eval_return_mean')} | "
        f"{f('baseline_pcontrol_return')} | {f('baseline_noop_return')} | {s['wall_s']:.0f} |"
    )


def per_seed(dirs: list) -> None:
    runs = []
    for d in dirs:
        rows = [json.loads(l) for l in open(os.path.join(d, "metrics.jsonl"))]
        runs.append(rows)
    agents = sorted({r["agent"] for r in runs[0] if r["kind"] == "train"})
    head = ["seed"]
    for d in dirs:
        name = os.path.basename(os.path.normpath(d))
        head += [f"{name} accuracy", "steps", "crashes", "evaluation"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for a in agents:
        cells = [str(a)]
        for rows in runs:
            train = [r for r in rows if r["kind"] == "train" and r["agent"] == a][-50:]
            ev = [r for r in rows if r["kind"] == "eval" and r["agent"] == a]
            acc = [r["accuracy"] for r in train if r["accuracy"] is not None]
            mean = lambda v: sum(v) / len(v) if v else float("nan")
            ends = {}
            for r in ev:
                ends[r["end"]] = ends.get(r["end"], 0) + 1
            full = [r["final_abs_dh_ft"] for r in ev if r["end"] == "time_limit"]
            parts = []
            if full:
                parts.append(f"{len(full)} full 120 s, {min(full):,.0f}–{max(full):,.0f} ft off")
            for end, word in (("crash", "crash"), ("departure", "departure"), ("diverged", "diverged")):
                if ends.get(end):
                    parts.append(f"{ends[end]} {word}{'es' if word == 'crash' and ends[end] > 1 else 's' if ends[end] > 1 else ''}")
            crashes = sum(1 for r in train if r["end"] != "time_limit")
            cells += [f"{mean(acc):.3f}", f"{mean([r['steps'] for r in train]):,.0f}", str(crashes), ", ".join(parts)]
        print("| " + " | ".join(cells) + " |")


def main() -> None:
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if sys.argv[1] == "--per-seed":
        per_seed(sys.argv[2:])
        return
    print("| run | aircraft | agents | trials | accuracy first 50 | accuracy last 50 | median accuracy last 50 | steps/trial last 50 | crash or departure last 50 | eval full 120 s | eval captured | agents all captured | eval final abs dH (ft) | eval final abs dM | eval return | P-controller return | hold-trim return | wall s |")
    print("|" + "---|" * 18)
    for a in sys.argv[1:]:
        label, d = a.split("=", 1)
        print(row(label, d))


if __name__ == "__main__":
    main()
