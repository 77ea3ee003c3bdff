"""Fly 1,024 F-16s from one trim with ftma.Fleet: trim at 8,000 ft / Mach 0.6, spread the
elevator over the fleet (-0.05 to +0.05), fly 10 simulated seconds, and print the frame rate
and how far the altitudes spread.

    pip install ./python
    JSBSIM_ROOT=$(python -c 'import jsbsim; print(jsbsim.get_default_root_dir())') \\
        python examples/python/fly_1024_f16.py
"""

import time

import numpy as np

import ftma

N = 1024
SECONDS = 10.0

fleet = ftma.Fleet("f16", N)
trim = fleet.trim(altitude_ft=8000, mach=0.6)
print(f"trimmed: alpha {trim['alpha_deg']:.3f} deg, throttle {trim['throttle_cmd'][0]:.4f}")
start = fleet.snapshot()
fleet.set("fcs/elevator-cmd-norm", np.linspace(-0.05, 0.05, N))
frames = round(SECONDS / fleet.dt)
t0 = time.perf_counter()
fleet.step(frames)
wall = time.perf_counter() - t0
h = fleet.get("position/h-sl-ft")
print(f"{N} F-16s x {frames} frames in {wall:.2f} s: {N * frames / wall:,.0f} frames/s")
print(f"after {SECONDS:.0f} s: altitude {h.min():,.0f} to {h.max():,.0f} ft; diverged: {len(fleet.diverged())}")
fleet.restore(start)
print(f"restored: altitude {fleet.get('position/h-sl-ft').min():,.0f} ft (the trim's)")
