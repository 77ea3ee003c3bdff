#!/usr/bin/env python3
"""JSBSim's own MIL-SPEC (Dryden) turbulence statistics, for ftma's turbulence test.

Trims an aircraft (default the f16 at 8,000 ft / Mach 0.6, heading north), switches on
`atmosphere/turb-type` 3 at a severity and 20 ft wind, flies N simulated seconds with a
simple autopilot holding heading, altitude and airspeed (the turbulence depends on the
airspeed and altitude only, so the flight must stay near its start), and prints one JSON
object: per gust component (u, v, w: north, east and down, as no steady wind turns
JSBSim's turbulence axes), the standard deviation and the variance in frequency bands
(a Welch estimate of the one-sided spectrum, summed over each band).

    python scripts/jsbsim_turbulence.py --severity 4 --w20-fps 50.6 --seconds 600 --seed 1

`--series FILE` instead reads gust series another program flew (CSV `lane,u,v,w`, one row
per frame at --dt) and prints the same statistics, averaged over the lanes: ftma's test
measures both with this one estimator. Needs jsbsim==1.3.3 (not for --series) and numpy.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys

import numpy as np

#: Frequency bands (Hz) whose gust variance is reported; ftma's test uses the same.
BANDS = [(0.0, 0.1), (0.1, 0.5), (0.5, 2.0), (2.0, 60.0)]
SEGMENT = 8192


def band_variances(x: np.ndarray, fs: float) -> list[float]:
    """Welch (Hann, 50 % overlap) one-sided PSD of x, integrated over each band."""
    n = min(SEGMENT, len(x))
    win = np.hanning(n)
    scale = 1.0 / (fs * (win ** 2).sum())
    psd = None
    count = 0
    for start in range(0, len(x) - n + 1, n // 2):
        seg = x[start:start + n] - x[start:start + n].mean()
        p = np.abs(np.fft.rfft(seg * win)) ** 2 * scale
        p[1:-1] *= 2.0
        psd = p if psd is None else psd + p
        count += 1
    psd /= count
    f = np.fft.rfftfreq(n, 1.0 / fs)
    df = f[1] - f[0]
    return [float(psd[(f >= lo) & (f < hi)].sum() * df) for lo, hi in BANDS]


def series_stats(path: str, dt: float) -> int:
    """Statistics of gust series read from a CSV (lane,u,v,w), averaged over the lanes."""
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    lanes = sorted(set(data[:, 0].astype(int)))
    sig, bands = [], []
    for lane in lanes:
        g = data[data[:, 0] == lane][:, 1:4]
        sig.append([float(g[:, i].std()) for i in range(3)])
        bands.append([band_variances(g[:, i], 1.0 / dt) for i in range(3)])
    print(json.dumps({"lanes": len(lanes), "frames": int(len(data) / len(lanes)), "bands_hz": BANDS,
                      "sigma": np.mean(sig, axis=0).tolist(), "band_variance": np.mean(bands, axis=0).tolist()}))
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--aircraft", default="f16")
    ap.add_argument("--altitude-ft", type=float, default=8000.0)
    ap.add_argument("--mach", type=float, default=0.6)
    ap.add_argument("--severity", type=int, default=4, help="JSBSim's severity row 1..7 (3 light, 4 moderate, 6 severe)")
    ap.add_argument("--w20-fps", type=float, default=50.6, help="wind at 20 ft (ft/s; used below 2,000 ft)")
    ap.add_argument("--seconds", type=float, default=600.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--series", help="CSV lane,u,v,w of gusts flown elsewhere: report their statistics")
    ap.add_argument("--dt", type=float, default=1.0 / 120.0, help="frame time of --series (s)")
    a = ap.parse_args()
    if a.series:
        return series_stats(a.series, a.dt)
    import jsbsim

    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)  # JSBSim's banner goes to fd 1: keep stdout for the JSON
    f = jsbsim.FGFDMExec(None)
    f.set_debug_level(0)
    f.load_model(a.aircraft)
    f["ic/lat-geod-deg"] = 0.0
    f["ic/long-gc-deg"] = 0.0
    f["ic/h-sl-ft"] = a.altitude_ft
    f["ic/mach"] = a.mach
    f["ic/psi-true-deg"] = 0.0
    f["ic/gamma-deg"] = 0.0
    f.run_ic()
    f["propulsion/set-running"] = -1
    f["simulation/do_simple_trim"] = 1
    os.dup2(saved, 1)
    os.close(saved)
    # The trim leaves a round-off wind that would turn the turbulence axes; clear it.
    for c in ("north", "east", "down"):
        f[f"atmosphere/wind-{c}-fps"] = 0.0
    f["atmosphere/psiw-rad"] = 0.0
    # On only after the trim (the trim re-runs the initial condition).
    f["atmosphere/randomseed"] = a.seed
    f["atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"] = a.w20_fps
    f["atmosphere/turbulence/milspec/severity"] = a.severity
    f["atmosphere/turb-type"] = 3
    dt = f.get_delta_t()
    h0, psi0, th0 = f["position/h-sl-ft"], f["attitude/psi-rad"], f["attitude/theta-rad"]
    thr0, el0, ail0 = f["fcs/throttle-cmd-norm"], f["fcs/elevator-cmd-norm"], f["fcs/aileron-cmd-norm"]
    clamp = lambda x, lo, hi: max(lo, min(hi, x))

    def airspeed() -> float:
        # The turbulence-free airspeed FGWinds uses (no steady wind here): the body speed.
        return math.sqrt(f["velocities/u-fps"] ** 2 + f["velocities/v-fps"] ** 2 + f["velocities/w-fps"] ** 2)

    v0, iv = airspeed(), 0.0
    n = int(round(a.seconds / dt))
    g = np.empty((n, 3))
    vh = np.empty((n, 2))
    for k in range(n):
        dpsi = math.atan2(math.sin(psi0 - f["attitude/psi-rad"]), math.cos(psi0 - f["attitude/psi-rad"]))
        phi_cmd = clamp(dpsi, -0.17, 0.17)
        f["fcs/aileron-cmd-norm"] = clamp(ail0 + 0.8 * (phi_cmd - f["attitude/phi-rad"]) - 0.1 * f["velocities/p-rad_sec"], -1, 1)
        th_cmd = th0 + clamp(1.75e-4 * (h0 - f["position/h-sl-ft"]) - 1.75e-3 * f["velocities/h-dot-fps"], -0.09, 0.09)
        f["fcs/elevator-cmd-norm"] = clamp(el0 - 1.9 * ((th_cmd - f["attitude/theta-rad"]) - f["velocities/q-rad_sec"]), -1, 1)
        v = airspeed()
        iv = clamp(iv + (v0 - v) * dt, -50.0, 50.0)
        f["fcs/throttle-cmd-norm"] = clamp(thr0 + 0.01 * (v0 - v) + 0.001 * iv, 0, 1)
        f.run()
        g[k] = [f["atmosphere/turb-north-fps"], f["atmosphere/turb-east-fps"], f["atmosphere/turb-down-fps"]]
        vh[k] = [airspeed(), f["position/h-sl-ft"]]
    out = {
        "aircraft": a.aircraft, "altitude_ft": a.altitude_ft, "mach": a.mach, "severity": a.severity,
        "w20_fps": a.w20_fps, "seconds": a.seconds, "seed": a.seed, "dt": dt, "bands_hz": BANDS,
        "airspeed_fps": [float(vh[:, 0].min()), float(vh[:, 0].max())],
        "altitude_ft_range": [float(vh[:, 1].min()), float(vh[:, 1].max())],
        "sigma": [float(g[:, i].std()) for i in range(3)],
        "band_variance": [band_variances(g[:, i], 1.0 / dt) for i in range(3)],
    }
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
