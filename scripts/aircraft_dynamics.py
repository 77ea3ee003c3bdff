#!/usr/bin/env python3
"""Measure an aircraft's dynamic modes by flying step/pulse responses with ftma.

For each aircraft (default: the X-31A-class and F-106-class stand-ins in configs/aircraft/) it
trims at the IC (8,000 ft / Mach 0.6 unless told otherwise), then flies four short manoeuvres with
`ftma fly` and fits each response:

  short period  stick (fcs/elevator-cmd-norm) pulse -0.05 for 0.25 s at t = 1 s; the free
                pitch-rate response from 0.15 s after the pulse, over 4 s, is fitted with
                q(t) = e^(-s t) (A cos(wd t) + B sin(wd t)) + C + D t
                -> natural frequency wn = sqrt(s^2 + wd^2), damping ratio zeta = s / wn.
  phugoid       stick pulse -0.05 for 2 s at t = 1 s, then hands off for 300 s; true airspeed
                from t = 15 s to 240 s is fitted with the same damped-sinusoid model
                -> period 2 pi / wd, damping ratio.
  roll mode     aileron (fcs/aileron-cmd-norm) step +0.1 at t = 1 s; roll rate over the first
                1.5 s is fitted with p(t) = P (1 - e^(-(t - t0 - d)/tau)) (d = 0..2 frames)
                -> roll-mode time constant tau (and P, the rate per 0.1 of stick).
  dutch roll    rudder pulse +0.1 for 0.5 s at t = 1 s; the free yaw-rate response from 0.1 s
                after the pulse, over 8 s, is fitted with the damped-sinusoid model.

  climb         (x31a and f106 at 8,000 ft / M 0.6 only) the task's open-loop climb and acceleration: 120 s with the
                stick/throttle schedule in CLIMB below; reports altitude, Mach and the alpha range.

Fits are least squares: a grid over the nonlinear parameters (s, wd or tau, d), refined twice,
with the linear coefficients solved exactly at each grid point. Standard library only.

    python scripts/aircraft_dynamics.py --ftma target/release/ftma [--aircraft PATH ...]
        [--altitude-ft 8000 --mach 0.6] [--jsbsim --python .venv/bin/python] [--json] [--keep DIR]

--jsbsim also flies every manoeuvre in JSBSim (scripts/jsbsim_oracle.py) and fits it the same
way, and prints both simulators' trims. Exit 0 on success, 2 if a run fails.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
ORACLE = os.path.join(HERE, "jsbsim_oracle.py")
DEFAULT_AIRCRAFT = [
    os.path.join(ROOT, "configs", "aircraft", "x31a", "x31a.xml"),
    os.path.join(ROOT, "configs", "aircraft", "f106", "f106.xml"),
]
DT = 1.0 / 120.0

# name: (duration s, controls rows (t, {prop: value}), record, every)
MANEUVERS = {
    "short_period": (8.0, [(0.0, {"fcs/elevator-cmd-norm": 0.0}), (1.0, {"fcs/elevator-cmd-norm": -0.05}),
                           (1.25, {"fcs/elevator-cmd-norm": 0.0})], ["velocities/q-rad_sec", "aero/alpha-deg"], 1),
    "phugoid": (300.0, [(0.0, {"fcs/elevator-cmd-norm": 0.0}), (1.0, {"fcs/elevator-cmd-norm": -0.05}),
                        (3.0, {"fcs/elevator-cmd-norm": 0.0})], ["velocities/vt-fps", "position/h-sl-ft", "aero/alpha-deg"], 12),
    "roll": (4.0, [(0.0, {"fcs/aileron-cmd-norm": 0.0}), (1.0, {"fcs/aileron-cmd-norm": 0.1})],
             ["velocities/p-rad_sec", "attitude/phi-deg"], 1),
    "dutch_roll": (12.0, [(0.0, {"fcs/rudder-cmd-norm": 0.0}), (1.0, {"fcs/rudder-cmd-norm": 0.1}),
                          (1.5, {"fcs/rudder-cmd-norm": 0.0})], ["velocities/r-rad_sec", "aero/beta-deg"], 1),
}

# Open-loop climb/acceleration schedules (t, stick, throttle cmd) for the task 8,000 ft / M 0.6 ->
# 10,000 ft / M 0.65, keyed by the aircraft file's stem. Row 0 is the trimmed throttle.
CLIMB = {
    "x31a": [(0.0, 0.0, 0.277), (1.0, -0.004, 0.325), (30.0, 0.0, 0.31), (60.0, 0.0, 0.30)],
    "f106": [(0.0, 0.0, 0.2895), (1.0, -0.002, 0.35), (30.0, 0.0, 0.34), (60.0, 0.0, 0.32)],
}
CLIMB_RECORD = ["position/h-sl-ft", "velocities/mach", "aero/alpha-deg", "attitude/theta-deg", "attitude/phi-deg"]


# --------------------------------------------------------------------------- small linear algebra

def lstsq(cols: list[list[float]], y: list[float]) -> tuple[list[float], float]:
    """Least squares y ~ sum_k c_k cols[k]; returns (coefficients, residual sum of squares)."""
    n = len(cols)
    a = [[sum(ci * cj for ci, cj in zip(cols[i], cols[j])) for j in range(n)] for i in range(n)]
    b = [sum(ci * yi for ci, yi in zip(cols[i], y)) for i in range(n)]
    for c in range(n):  # Gaussian elimination with partial pivoting
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        if abs(a[p][c]) < 1e-300:
            return [0.0] * n, float("inf")
        a[c], a[p] = a[p], a[c]
        b[c], b[p] = b[p], b[c]
        for r in range(c + 1, n):
            f = a[r][c] / a[c][c]
            for k in range(c, n):
                a[r][k] -= f * a[c][k]
            b[r] -= f * b[c]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (b[r] - sum(a[r][k] * x[k] for k in range(r + 1, n))) / a[r][r]
    res = sum((yi - sum(x[k] * cols[k][i] for k in range(n))) ** 2 for i, yi in enumerate(y))
    return x, res


def grid(lo: float, hi: float, n: int) -> list[float]:
    return [lo + (hi - lo) * i / (n - 1) for i in range(n)]


def fit_damped(t: list[float], y: list[float], wd_range: tuple[float, float], s_range: tuple[float, float],
               trend: bool = True) -> dict:
    """y(t) ~ e^(-s t)(A cos wd t + B sin wd t) + C [+ D t], t measured from t[0]."""
    t0 = t[0]
    tt = [x - t0 for x in t]
    span = max(abs(v - y[0]) for v in y) or 1.0

    def cost(s, wd):
        e = [math.exp(-s * x) for x in tt]
        cols = [[ei * math.cos(wd * x) for ei, x in zip(e, tt)], [ei * math.sin(wd * x) for ei, x in zip(e, tt)],
                [1.0] * len(tt)]
        if trend:
            cols.append(list(tt))
        return lstsq(cols, y)

    (slo, shi), (wlo, whi) = s_range, wd_range
    best = None
    for level in range(3):
        ns, nw = (25, 40) if level == 0 else (15, 15)
        for s in grid(slo, shi, ns):
            for wd in grid(wlo, whi, nw):
                coef, res = cost(s, wd)
                if best is None or res < best[0]:
                    best = (res, s, wd, coef)
        _, s, wd, _ = best
        ds, dw = (shi - slo) / (ns - 1) * 2, (whi - wlo) / (nw - 1) * 2
        slo, shi, wlo, whi = s - ds, s + ds, max(1e-4, wd - dw), wd + dw
    res, s, wd, coef = best
    wn = math.hypot(s, wd)
    rms = math.sqrt(res / len(y))
    return {"wn_rad_s": wn, "zeta": s / wn if wn > 0 else float("nan"), "wd_rad_s": wd, "sigma_1_s": s,
            "period_s": 2 * math.pi / wd, "amplitude": math.hypot(coef[0], coef[1]),
            "rms_fit_error": rms, "rel_fit_error": rms / span}


def fit_first_order(t: list[float], y: list[float], t_step: float) -> dict:
    """y(t) ~ P (1 - e^(-(t - t_step - d)/tau)) for t > t_step + d, else 0."""
    best = None
    for d in (0.0, DT, 2 * DT):
        lo, hi = 0.01, 5.0
        for level in range(4):
            for tau in grid(lo, hi, 60):
                col = [(1.0 - math.exp(-(x - t_step - d) / tau)) if x > t_step + d else 0.0 for x in t]
                (p,), res = lstsq([col], y)
                if best is None or res < best[0]:
                    best = (res, tau, d, p)
            step = (hi - lo) / 59 * 2
            lo, hi = max(0.005, best[1] - step), best[1] + step
    res, tau, d, p = best
    span = max(abs(v) for v in y) or 1.0
    return {"tau_s": tau, "delay_s": d, "p_ss_deg_s": math.degrees(p), "rel_fit_error": math.sqrt(res / len(y)) / span}


# --------------------------------------------------------------------------- running the simulators

def run(cmd: list[str]) -> str:
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()[-1500:]}")
    return p.stdout


def write_controls(path: str, rows) -> None:
    props = sorted({k for _, r in rows for k in r})
    with open(path, "w") as f:
        f.write("t," + ",".join(props) + "\n")
        last = {k: 0.0 for k in props}
        for t, r in rows:
            last.update(r)
            f.write(f"{t}," + ",".join(repr(last[k]) for k in props) + "\n")


def read_csv(path: str) -> list[dict[str, float]]:
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def fly(sim: str, exe: list[str], aircraft: str, ic: list[str], name: str, d: str) -> list[dict[str, float]]:
    dur, rows, rec, every = MANEUVERS[name]
    tag = os.path.splitext(os.path.basename(aircraft))[0]
    ctl = os.path.join(d, f"{tag}-{name}-controls.csv")
    out = os.path.join(d, f"{tag}-{name}-{sim}.csv")
    write_controls(ctl, rows)
    run([*exe, "fly", "--aircraft", aircraft, *ic, "--duration", str(dur), "--controls", ctl,
         "--record", ",".join(rec), "--every", str(every), "--out", out])
    data = read_csv(out)
    for r in data:
        for k, v in r.items():
            if not math.isfinite(v):
                raise RuntimeError(f"{sim} {name}: non-finite {k} at t={r['t']}")
    return data


def window(data, key, t_from, t_to, scale=1.0):
    pts = [(r["t"], r[key] * scale) for r in data if t_from - 1e-9 <= r["t"] <= t_to + 1e-9]
    return [p[0] for p in pts], [p[1] for p in pts]


def measure(sim: str, exe: list[str], aircraft: str, ic: list[str], d: str) -> dict:
    out = {}
    sp = fly(sim, exe, aircraft, ic, "short_period", d)
    t, q = window(sp, "velocities/q-rad_sec", 1.25 + 0.15, 1.25 + 0.15 + 4.0, math.degrees(1))
    out["short_period"] = fit_damped(t, q, (0.3, 12.0), (0.0, 10.0))
    ph = fly(sim, exe, aircraft, ic, "phugoid", d)
    t, v = window(ph, "velocities/vt-fps", 15.0, 240.0)
    out["phugoid"] = fit_damped(t, v, (0.02, 0.4), (-0.03, 0.08))
    hs = [r["position/h-sl-ft"] for r in ph]
    out["phugoid"]["h_range_ft"] = max(hs) - min(hs)
    rl = fly(sim, exe, aircraft, ic, "roll", d)
    t, p = window(rl, "velocities/p-rad_sec", 1.0, 2.5)
    out["roll"] = fit_first_order(t, p, 1.0)
    out["roll"]["phi_at_4s_deg"] = rl[-1]["attitude/phi-deg"]
    dr = fly(sim, exe, aircraft, ic, "dutch_roll", d)
    t, r = window(dr, "velocities/r-rad_sec", 1.6, 9.6, math.degrees(1))
    out["dutch_roll"] = fit_damped(t, r, (0.3, 8.0), (-0.5, 5.0))
    return out


def climb(sim: str, exe: list[str], aircraft: str, ic: list[str], d: str) -> dict | None:
    tag = os.path.splitext(os.path.basename(aircraft))[0]
    if tag not in CLIMB or [float(x) for x in ic[1::2]] != [8000.0, 0.6]:
        return None  # the schedules are for the task's start, 8,000 ft / Mach 0.6
    ctl = os.path.join(d, f"{tag}-climb-controls.csv")
    out = os.path.join(d, f"{tag}-climb-{sim}.csv")
    with open(ctl, "w") as f:
        f.write("t,fcs/elevator-cmd-norm,fcs/throttle-cmd-norm[*]\n")
        for row in CLIMB[tag]:
            f.write(",".join(repr(x) for x in row) + "\n")
    run([*exe, "fly", "--aircraft", aircraft, *ic, "--duration", "120", "--controls", ctl,
         "--record", ",".join(CLIMB_RECORD), "--every", "12", "--out", out])
    data = read_csv(out)
    finite = all(math.isfinite(v) for r in data for v in r.values())
    al = [r["aero/alpha-deg"] for r in data]
    last = data[-1]
    return {"h_120s_ft": last["position/h-sl-ft"], "mach_120s": last["velocities/mach"],
            "h_max_ft": max(r["position/h-sl-ft"] for r in data), "mach_max": max(r["velocities/mach"] for r in data),
            "alpha_min_deg": min(al), "alpha_max_deg": max(al),
            "phi_max_abs_deg": max(abs(r["attitude/phi-deg"]) for r in data), "finite": finite,
            "departed": (not finite) or min(al) < -10 or max(al) > 30}


def trim(sim: str, exe: list[str], aircraft: str, ic: list[str]) -> dict:
    j = json.loads(run([*exe, "trim", "--aircraft", aircraft, *ic, "--json"]))
    return {"alpha_deg": j["alpha_deg"], "theta_deg": j["theta_deg"], "throttle_cmd": j["throttle_cmd"][0],
            "pitch_trim_cmd": j["pitch_trim_cmd"], "elevator_pos_deg": math.degrees(j["elevator_pos_rad"]),
            "thrust_lbs": j["thrust_lbs"][0], "weight_lbs": j["weight_lbs"]}


def fmt_row(name: str, m: dict) -> list[str]:
    sp, ph, rl, dr = m["short_period"], m["phugoid"], m["roll"], m["dutch_roll"]
    return [name, f"{sp['wn_rad_s']:.2f}", f"{sp['zeta']:.2f}", f"{ph['period_s']:.1f}", f"{ph['zeta']:.3f}",
            f"{rl['tau_s']:.3f}", f"{rl['p_ss_deg_s']:.1f}", f"{dr['wn_rad_s']:.2f}", f"{dr['zeta']:.2f}"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ftma", default=os.path.join(ROOT, "target", "release", "ftma"))
    ap.add_argument("--aircraft", action="append", help="aircraft XML (repeatable; default: x31a and f106)")
    ap.add_argument("--altitude-ft", default="8000")
    ap.add_argument("--mach", default="0.6")
    ap.add_argument("--jsbsim", action="store_true", help="also fly and fit every manoeuvre in JSBSim")
    ap.add_argument("--python", default=sys.executable, help="Python with jsbsim installed (for --jsbsim)")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
    ap.add_argument("--keep", help="directory to keep the control and response CSV files in")
    a = ap.parse_args()
    aircraft = a.aircraft or DEFAULT_AIRCRAFT
    ic = ["--altitude-ft", a.altitude_ft, "--mach", a.mach]
    d = a.keep or tempfile.mkdtemp(prefix="ftma-dyn-")
    os.makedirs(d, exist_ok=True)
    sims = [("ftma", [a.ftma])] + ([("jsbsim", [a.python, ORACLE])] if a.jsbsim else [])
    result = {"altitude_ft": float(a.altitude_ft), "mach": float(a.mach), "aircraft": {}}
    try:
        for ac in aircraft:
            ac = os.path.abspath(ac)
            r = result["aircraft"][ac] = {}
            for sim, exe in sims:
                r[sim] = {"trim": trim(sim, exe, ac, ic), "modes": measure(sim, exe, ac, ic, d),
                          "climb": climb(sim, exe, ac, ic, d)}
    except RuntimeError as e:
        print(json.dumps({"error": str(e)}))
        return 2
    if a.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"IC: {a.altitude_ft} ft, Mach {a.mach}; response files in {d}\n")
    print("trim        sim     alpha deg  theta deg  throttle cmd  pitch trim  elev/canard* deg  thrust lbf  weight lb")
    for ac, r in result["aircraft"].items():
        for sim, v in r.items():
            t = v["trim"]
            print(f"{os.path.basename(ac):11s} {sim:7s} {t['alpha_deg']:9.4f}  {t['theta_deg']:9.4f}  {t['throttle_cmd']:12.5f}"
                  f"  {t['pitch_trim_cmd']:10.5f}  {t['elevator_pos_deg']:16.3f}  {t['thrust_lbs']:10.1f}  {t['weight_lbs']:9.1f}")
    print("  * fcs/elevator-pos-rad in deg (the X-31A-class writes minus the canard angle there)\n")
    hdr = ["aircraft/sim", "SP wn rad/s", "SP zeta", "phugoid T s", "phugoid zeta", "roll tau s",
           "p per 0.1 stick deg/s", "DR wn rad/s", "DR zeta"]
    rows = [hdr]
    for ac, r in result["aircraft"].items():
        for sim, v in r.items():
            rows.append(fmt_row(f"{os.path.basename(ac)} {sim}", v["modes"]))
    w = [max(len(row[i]) for row in rows) for i in range(len(hdr))]
    for row in rows:
        print("  ".join(c.rjust(w[i]) if i else c.ljust(w[i]) for i, c in enumerate(row)))
    if any(v["climb"] for r in result["aircraft"].values() for v in r.values()):
        print("\nopen-loop climb (120 s, schedule CLIMB):")
    for ac, r in result["aircraft"].items():
        for sim, v in r.items():
            c = v["climb"]
            if c:
                print(f"  {os.path.basename(ac):9s} {sim:7s} h(120 s) {c['h_120s_ft']:8.1f} ft  Mach(120 s) {c['mach_120s']:.4f}"
                      f"  alpha {c['alpha_min_deg']:.2f}..{c['alpha_max_deg']:.2f} deg  departed: {c['departed']}")
    worst = max(m[k].get("rel_fit_error", 0) for r in result["aircraft"].values() for v in r.values()
                for m in [v["modes"]] for k in m)
    print(f"\nlargest fit residual (rms / response span): {worst:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
