#!/usr/bin/env python3
"""Fly one case in ftma and in JSBSim and compare them against the flight-dynamics tolerances.

For an aircraft: trim both at the IC (8,000 ft / Mach 0.6 by default; --altitude-ft, --mach
or --vc-kts, --gamma-deg, --lat-deg, --lon-deg and --heading-deg are passed the same to both),
compare the trims, then fly 30 s with a small elevator doublet (-0.05 at 5 s, +0.05 at 6 s, 0
at 7 s) and a throttle step (+0.1 at 15 s, from JSBSim's trimmed throttle of engine 0), and
compare the trajectories. The controls file sets the bare `fcs/throttle-cmd-norm`, which is
engine 0's throttle only (JSBSim's meaning, and ftma's): a multi-engine aircraft flies on with
throttles that differ. An aircraft without engines gets the doublet only. `--init-prop` sets
the same properties in both before the trim (a host property is created in both). `--trim none`
flies both from the untrimmed IC (an aircraft that cannot trim, such as a rocket, whose engines
do not run while a trim suspends the integration), engine 0's throttle at `--throttle` from 0 s.
Prints one JSON object; exit 0 when every tolerance holds, 1 otherwise, 2 on a failure to run.

    python scripts/compare_jsbsim.py --aircraft f16 [--ftma target/release/ftma] [--keep DIR]
    python scripts/compare_jsbsim.py --aircraft c172p --altitude-ft 2000 --vc-kts 90 --gamma-deg 3
    python scripts/compare_jsbsim.py --aircraft X15 --altitude-ft 40000 --mach 0.78 --trim none \
        --throttle 0.8 --init-prop propulsion/tank/contents-lbs=9470 --init-prop propulsion/tank[1]/contents-lbs=8236
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ORACLE = os.path.join(HERE, "jsbsim_oracle.py")

# Tolerances of the flight-dynamics issue.
TRIM_TOL = {"alpha_deg": 0.05, "throttle": 0.005, "pitch_trim": 0.005}
FLY_TOL = {
    "position/h-sl-ft": 5.0,
    "velocities/mach": 0.002,
    "aero/alpha-deg": 0.1,
    "attitude/theta-deg": 0.1,
}
RECORD = list(FLY_TOL) + ["velocities/vt-fps", "attitude/phi-deg", "attitude/psi-deg", "velocities/q-rad_sec", "fcs/elevator-pos-rad", "propulsion/engine/thrust-lbs", "inertia/weight-lbs"]


def run(cmd: list[str]) -> str:
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()[-2000:]}")
    return p.stdout


def read_csv(path: str) -> list[dict[str, float]]:
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def angle_diff(a: float, b: float) -> float:
    d = (a - b) % 360.0
    return min(d, 360.0 - d)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--aircraft", required=True)
    ap.add_argument("--ftma", default=os.path.join(HERE, "..", "target", "release", "ftma"))
    ap.add_argument("--python", default=sys.executable, help="Python with jsbsim installed")
    ap.add_argument("--altitude-ft", default="8000")
    ap.add_argument("--mach", default=None, help="Mach number (default 0.6 unless --vc-kts)")
    ap.add_argument("--vc-kts", default=None, help="calibrated airspeed (kt), instead of --mach")
    ap.add_argument("--gamma-deg", default=None)
    ap.add_argument("--lat-deg", default=None)
    ap.add_argument("--lon-deg", default=None)
    ap.add_argument("--heading-deg", default=None)
    ap.add_argument("--init-prop", action="append", default=[], metavar="NAME=VALUE",
                    help="a property set before the trim in both (repeatable; one the aircraft reads "
                         "and nothing defines is created in both: a host property)")
    ap.add_argument("--trim", choices=["full", "none"], default="full",
                    help="none: no trim in either; both fly from the untrimmed IC (for an aircraft "
                         "that cannot trim, a rocket), the throttle starting at --throttle")
    ap.add_argument("--throttle", type=float, default=None,
                    help="with --trim none: engine 0's throttle from t = 0 (the step adds 0.1 at 15 s)")
    ap.add_argument("--duration", default="30")
    ap.add_argument("--keep", help="directory to keep the CSV files in")
    a = ap.parse_args()
    if a.mach is not None and a.vc_kts is not None:
        ap.error("give --mach or --vc-kts, not both")
    # The same IC options, as the same strings, to ftma and to the oracle (`--opt=value`, so a
    # negative value is not taken for an option).
    ic = ["--aircraft", a.aircraft, f"--altitude-ft={a.altitude_ft}"]
    ic.append(f"--vc-kts={a.vc_kts}" if a.vc_kts is not None else f"--mach={a.mach if a.mach is not None else '0.6'}")
    for opt in ("gamma_deg", "lat_deg", "lon_deg", "heading_deg"):
        if getattr(a, opt) is not None:
            ic.append(f"--{opt.replace('_', '-')}={getattr(a, opt)}")
    ic += [f"--init-prop={p}" for p in a.init_prop]
    out: dict = {"aircraft": a.aircraft, "ic": ic[2:], "trim_mode": a.trim}
    if a.trim == "none":
        # No trim: both fly from the same untrimmed IC; engine 0's throttle as given.
        ic.append("--trim=none")
        trim = {k: 0.0 for k in TRIM_TOL}
        thr = a.throttle
    else:
        try:
            jt = json.loads(run([a.python, ORACLE, "trim", *ic, "--json"]))
            ft = json.loads(run([a.ftma, "trim", *ic, "--json"]))
        except RuntimeError as e:
            print(json.dumps({"aircraft": a.aircraft, "error": str(e)}))
            return 2
        trim = {
            "alpha_deg": abs(ft["alpha_deg"] - jt["alpha_deg"]),
            "throttle": max((abs(x - y) for x, y in zip(ft["throttle_cmd"], jt["throttle_cmd"])), default=0.0),
            "pitch_trim": abs(ft["pitch_trim_cmd"] - jt["pitch_trim_cmd"]),
        }
        out["trim"] = {"ftma": {k: ft[k] for k in ("alpha_deg", "throttle_cmd", "pitch_trim_cmd")}, "jsbsim": {k: jt[k] for k in ("alpha_deg", "throttle_cmd", "pitch_trim_cmd")}, "diff": trim}
        thr = jt["throttle_cmd"][0] if jt["throttle_cmd"] else None  # engine 0's; None: no engine
    d = a.keep or tempfile.mkdtemp(prefix="ftma-cmp-")
    os.makedirs(d, exist_ok=True)
    # File names from the aircraft's name (a path's stem), so a path does not leak into them.
    stem = os.path.splitext(os.path.basename(a.aircraft))[0]
    ctl = os.path.join(d, f"{stem}-controls.csv")
    with open(ctl, "w") as f:
        f.write("t,fcs/elevator-cmd-norm" + (",fcs/throttle-cmd-norm" if thr is not None else "") + "\n")
        for t, e, th in [(0, 0, thr), (5, -0.05, thr), (6, 0.05, thr), (7, 0, thr),
                         (15, 0, None if thr is None else min(thr + 0.1, 1.0))]:
            f.write(f"{t},{e}" + (f",{th}" if th is not None else "") + "\n")
    fo, jo = os.path.join(d, f"{stem}-ftma.csv"), os.path.join(d, f"{stem}-jsbsim.csv")
    record = [k for k in RECORD if thr is not None or not k.startswith("propulsion/")]
    rec = ",".join(record)
    try:
        run([a.ftma, "fly", *ic, "--duration", a.duration, "--controls", ctl, "--record", rec, "--out", fo])
        run([a.python, ORACLE, "fly", *ic, "--duration", a.duration, "--controls", ctl, "--record", rec, "--out", jo])
    except RuntimeError as e:
        out["error"] = str(e)
        print(json.dumps(out))
        return 2
    fr, jr = read_csv(fo), read_csv(jo)
    n = min(len(fr), len(jr))
    fly = {}
    for k in record:
        diff = angle_diff if k.startswith("attitude/ps") else (lambda x, y: abs(x - y))
        ds = [diff(fr[i][k], jr[i][k]) for i in range(n)]
        m = max(ds)
        fly[k] = {"max_abs_diff": m, "at_t": fr[ds.index(m)]["t"]}
    out["fly"] = fly
    out["rows"] = [len(fr), len(jr)]
    ok = all(trim[k] <= TRIM_TOL[k] for k in TRIM_TOL) and all(fly[k]["max_abs_diff"] <= tol for k, tol in FLY_TOL.items()) and len(fr) == len(jr)
    out["pass"] = ok
    print(json.dumps(out))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
