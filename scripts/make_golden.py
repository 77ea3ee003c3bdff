#!/usr/bin/env python3
"""Regenerate the committed JSBSim golden vectors under tests/golden/ (needs jsbsim==1.3.3).

For each aircraft: the full trim at 8,000 ft / Mach 0.6 (trim.json), the controls of the
standard check (controls.csv: elevator doublet -0.05/+0.05 at 5-7 s, throttle +0.1 at 15 s),
the 30 s flight recorded every 12th frame (a bare `fcs/throttle-cmd-norm` is engine 0's
throttle, as in JSBSim, so a multi-engine aircraft flies with throttles that differ) (fly.csv), and four consecutive full-state frames
around t = 6 s (frames.json) for the one-frame test.

Untrimmed free flights (FREE) get fly.csv alone.

    python scripts/make_golden.py [--aircraft f16,A4,...]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ORACLE = os.path.join(HERE, "jsbsim_oracle.py")
OUT = os.path.join(HERE, "..", "tests", "golden")
AIRCRAFT = ["f16", "A4", "F4N", "T38", "737", "global5000", "Concorde"]
# The project's own aircraft, at the task's start and goal conditions: (golden dir, aircraft, ft, Mach).
OWN = [
    ("x31a-8000", "configs/aircraft/x31a/x31a.xml", "8000", "0.6"),
    ("x31a-10000", "configs/aircraft/x31a/x31a.xml", "10000", "0.65"),
    ("f106-8000", "configs/aircraft/f106/f106.xml", "8000", "0.6"),
    ("f106-10000", "configs/aircraft/f106/f106.xml", "10000", "0.65"),
]
# JSBSim aircraft at a condition of their own (golden dir, aircraft, ft, Mach), the standard
# controls: c172p level at the altitude and 90 kt calibrated of its reset01.xml (Mach 0.141).
AT = [
    ("c172p-2000", "c172p", "2000", "0.141"),
    # A twin turboprop at its stated cruise (docs/aircraft-support.md): the throttle step on
    # engine 0 alone.
    ("DHC6-10000", "DHC6", "10000", "0.25"),
]
# JSBSim aircraft at their survey condition with its own initial-condition options (golden dir,
# aircraft, oracle IC options): the standard controls, trim.json, controls.csv and fly.csv
# (no frames.json). Each needs a propeller engine's march to its steady state where it does
# not settle: the L410's windmilling propellers (engines that do not run after set-running)
# alternate from one march to the next; the C130's turbines hand their thrust to their
# propellers as power; the B17's governors cycle between their pitch stops.
AT_IC = [
    ("L410-glide", "L410", ["--altitude-ft", "10000", "--mach", "0.25", "--gamma-deg", "-6.6523",
                            "--init-prop", "gear/gear-cmd-norm=0"]),
    ("C130-descent", "C130", ["--altitude-ft", "10000", "--mach", "0.35", "--gamma-deg", "-5.798",
                              "--init-prop", "gear/gear-cmd-norm=0"]),
    ("B17-3500", "B17", ["--altitude-ft", "3500", "--vc-kts", "120", "--init-prop", "gear/gear-cmd-norm=0"]),
    ("pc7-descent", "pc7", ["--altitude-ft", "10000", "--vc-kts", "120", "--gamma-deg", "-7.8302"]),
]
# Cases with their own controls: (golden dir, aircraft, ft, Mach, rows (t, elevator, throttle of
# engine 0)). global5000-asym: engine 0 to 0.95 from the trim, elevator -0.03 at 15 s (the
# case where reading the bare throttle as every engine's parts from JSBSim by 30 ft).
OWN_CONTROLS = [
    ("global5000-asym", "global5000", "8000", "0.6", [(0, 0, 0.95), (15, -0.03, 0.95)]),
]
# Untrimmed free flights from a given state (golden dir, aircraft, oracle IC options, seconds,
# recorded properties): the ball of JSBSim's ball/reset00.xml (800,000 ft, 23,869.976 ft/s
# east over 0°/0°) under a 2,000 lbf rocket along its ECI velocity (an INERTIAL external force
# whose direction the FCS computes from velocities/eci-*-fps), every 120th frame (fly.csv).
FREE = [
    ("ball-rocket", "ball",
     ["--altitude-ft", "800000", "--vt-fps", "23869.9759596", "--heading-deg", "90", "--trim", "none",
      "--init-prop", "propulsion/rocket_thrust=2000"], "30",
     ["position/h-sl-ft", "velocities/vt-fps", "aero/alpha-deg", "attitude/theta-deg",
      "velocities/eci-x-fps", "velocities/eci-y-fps", "velocities/eci-z-fps",
      "velocities/eci-velocity-mag-fps", "external_reactions/rocket/x", "external_reactions/rocket/y",
      "external_reactions/rocket/z", "forces/fbx-external-lbs", "forces/fby-external-lbs",
      "forces/fbz-external-lbs", "position/long-gc-deg"]),
]
RECORD = [
    "position/h-sl-ft", "velocities/mach", "velocities/vt-fps", "aero/alpha-deg", "aero/beta-deg",
    "attitude/theta-deg", "attitude/phi-deg", "attitude/psi-deg", "velocities/p-rad_sec",
    "velocities/q-rad_sec", "velocities/r-rad_sec", "propulsion/engine/thrust-lbs",
    "inertia/weight-lbs", "fcs/elevator-pos-rad",
]
DT = 1.0 / 120.0


def portable(path: str) -> str:
    """An aircraft file's path without this machine in it: under the JSBSim root as
    `$JSBSIM_ROOT/...`, under the repository relative to it."""
    path = os.path.abspath(path)
    repo = os.path.abspath(os.path.join(HERE, ".."))
    marker = os.sep + os.path.join("jsbsim", "aircraft") + os.sep
    if marker in path:
        return "$JSBSIM_ROOT/aircraft/" + path.split(marker, 1)[1].replace(os.sep, "/")
    if path.startswith(repo + os.sep):
        return os.path.relpath(path, repo).replace(os.sep, "/")
    return os.path.basename(path)


def scrub(value):
    """`value` with every `aircraft_xml` made portable (trim.json, frames.json)."""
    if isinstance(value, dict):
        return {k: portable(v) if k == "aircraft_xml" and isinstance(v, str) else scrub(v) for k, v in value.items()}
    if isinstance(value, list):
        return [scrub(v) for v in value]
    return value


def run(cmd: list[str]) -> str:
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed: {p.stderr[-2000:]}")
    return p.stdout


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--aircraft", default=",".join(AIRCRAFT + [o[0] for o in OWN] + [o[0] for o in AT] + [o[0] for o in OWN_CONTROLS] + [o[0] for o in AT_IC] + [o[0] for o in FREE]))
    a = ap.parse_args()
    py = sys.executable
    free = {o[0]: o[1:] for o in FREE}
    cases = {ac: (ac, "8000", "0.6") for ac in AIRCRAFT}
    cases.update({o[0]: (os.path.join(HERE, "..", o[1]), o[2], o[3]) for o in OWN})
    cases.update({o[0]: (o[1], o[2], o[3]) for o in AT + OWN_CONTROLS})
    rows_of = {o[0]: o[4] for o in OWN_CONTROLS}
    at_ic = {o[0]: o[1:] for o in AT_IC}
    for ac in a.aircraft.split(","):
        if ac in free:
            aircraft, opts, seconds, record = free[ac]
            d = os.path.join(OUT, ac)
            os.makedirs(d, exist_ok=True)
            run([py, ORACLE, "fly", "--aircraft", aircraft, *opts, "--duration", seconds, "--record", ",".join(record),
                 "--every", "120", "--out", os.path.join(d, "fly.csv")])
            print(ac, "ok", file=sys.stderr)
            continue
        if ac in at_ic:
            aircraft, opts = at_ic[ac]
            ic = ["--aircraft", aircraft, *opts]
        else:
            aircraft, alt, mach = cases[ac]
            ic = ["--aircraft", aircraft, "--altitude-ft", alt, "--mach", mach]
        d = os.path.join(OUT, ac)
        os.makedirs(d, exist_ok=True)
        trim = scrub(json.loads(run([py, ORACLE, "trim", *ic, "--json"])))
        with open(os.path.join(d, "trim.json"), "w") as f:
            json.dump(trim, f, indent=1, sort_keys=True)
        thr = trim["throttle_cmd"][0]
        ctl = os.path.join(d, "controls.csv")
        with open(ctl, "w") as f:
            f.write("t,fcs/elevator-cmd-norm,fcs/throttle-cmd-norm\n")
            standard = [(0, 0, thr), (5, -0.05, thr), (6, 0.05, thr), (7, 0, thr), (15, 0, min(thr + 0.1, 1.0))]
            for t, e, th in rows_of.get(ac, standard):
                f.write(f"{t},{e},{th!r}\n")
        run([py, ORACLE, "fly", *ic, "--duration", "30", "--controls", ctl, "--record", ",".join(RECORD), "--every", "12", "--out", os.path.join(d, "fly.csv")])
        if ac in at_ic:
            print(ac, "ok", file=sys.stderr)
            continue
        frames = os.path.join(d, "frames.json")
        run([py, ORACLE, "frames", *ic, "--controls", ctl, "--t0", repr(6.25 - 2 * DT), "--count", "3", "--out", frames])
        with open(frames) as f:
            data = scrub(json.load(f))
        with open(frames, "w") as f:
            json.dump(data, f, separators=(",", ":"))
        print(ac, "ok", file=sys.stderr)


if __name__ == "__main__":
    main()
