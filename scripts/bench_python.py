#!/usr/bin/env python3
"""Steps per second, from Python, of ftma's vector environment, a plain JSBSim loop and jsbgym.

What it measures (one run prints one table):

1. ``ftma.ManeuverVectorEnv`` at 1, 64 and 1,024 aircraft (``--counts``) on JSBSim's c172p,
   flying ftma's maneuvering task configured for it (the built-in defaults, i.e. the preset
   ``default`` / configs/default.toml: 10 decisions/s = 12 frames of 1/120 s, Table 1's five
   actions, Table 3's cost, 120 s trials; with a start the c172p trims at, 2,000 ft and Mach
   0.141, targets 2,500 ft and Mach 0.15, and Mach limits widened to [0.05, 0.4]). Twice:
   with every core (``RAYON_NUM_THREADS`` = the cores this process may use) and with one thread
   (``RAYON_NUM_THREADS=1``). Each runs in a subprocess of this script, because rayon reads the
   variable when its pool first starts.
2. The same task as a plain JSBSim Python loop: one ``jsbsim.FGFDMExec`` with the c172p, the
   same start (``ic/...``, the same init props, ``run_ic``, ``propulsion/set-running = -1``, a
   full trim with ``do_trim(1)``), then per step one Table 1 action (an increment of
   ``fcs/elevator-cmd-norm`` or ``fcs/throttle-cmd-norm``, clamped), 12 ``run()`` calls at
   dt = 1/120 s, the 16 observed properties read and scaled, and the Table 3 cost; an
   episode ends at the time limit, a crash or a departure (the configured limits) and restarts
   by ``reset_to_initial_conditions(0)`` and a new trim. Single-threaded by nature.
3. jsbgym's c172p heading task (``C172-HeadingControlTask-Shaping.STANDARD-NoFG-v0`` through
   ``gymnasium.make``): reset, random actions, reset on terminated or truncated. Its steps are
   not ftma's: 5 decisions/s (``agent_interaction_freq``) of 12 frames at JSBSim's 60 Hz,
   continuous aileron/elevator/rudder positions, 60 s episodes, no trim.

Actions are drawn before timing (``action_space.sample()`` for jsbgym, uniform integers for
the others) and cycled, so the timings measure the environments, not the sampling. Each
measurement runs ``--warmup`` seconds, then ``--seconds`` (default 5) of wall time by
``time.perf_counter``. Steps/s counts decisions: aircraft-steps that applied an action (the
vector env's ``NEXT_STEP`` autoreset steps, which only restart an aircraft, are timed but not
counted). "per core" divides by the threads used; the last column is that against the JSBSim
loop's steps/s. Every row flies 12 frames per step, so frames/s = 12 × steps/s (jsbgym's
frames are 1/60 s, the others' 1/120 s). At 1,024 aircraft 5 s is about one 1,200-step trial
per aircraft, all started together; ``--seconds 20`` covers several, with resets spread out.

How to run it (from the repository root; a venv of its own so the project's venv is untouched;
jsbgym 0.4.3 leaves the jsbsim pin open, so pin it to the version ftma is compared with)::

    python3 -m venv ../benchvenv
    ../benchvenv/bin/pip install jsbgym==0.4.3 jsbsim==1.3.3 numpy
    ../benchvenv/bin/pip install ./python          # ftma (maturin builds it)
    export JSBSIM_ROOT=$(../benchvenv/bin/python -c "import jsbsim, os; print(os.path.dirname(jsbsim.__file__))")
    ../benchvenv/bin/python scripts/bench_python.py [--seconds 5] [--counts 1,64,1024] [--skip-jsbgym]

Not run in CI. Run it on a quiet machine: ``uptime`` before it; the script prints the load
average it started and ended with.
"""

from __future__ import annotations

import argparse
import collections
import importlib.util
import json
import math
import os
import subprocess
import sys
import time

# Before jsbsim is imported anywhere: no start-up banner.
os.environ.setdefault("JSBSIM_DEBUG", "0")

try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib  # type: ignore[no-redef]

import numpy as np

AIRCRAFT = "c172p"
#: ftma's frame rate (Hz).
FRAME_HZ = 120
#: Pre-drawn actions per environment, cycled.
ACTION_ROWS = 4096
#: The c172p's scaling of the observed variables (ftma's defaults are a fighter's envelope);
#: both ftma and the JSBSim loop scale by these.
C172_RANGES = {"u_fps": [100.0, 250.0], "mach": [0.05, 0.4], "h_ft": [0.0, 5000.0],
               "hdot_fps": [-30.0, 30.0]}
#: The task for the c172p, over ftma's built-in defaults.
TASK = {
    "aircraft.name": AIRCRAFT,
    "task.start_altitude_ft": 2000.0,
    "task.start_mach": 0.141,
    "task.target_altitude_ft": 2500.0,
    "task.target_mach": 0.15,
    "task.mach_limits": [0.05, 0.4],
    **{f"observation.ranges.{k}": v for k, v in C172_RANGES.items()},
}
#: ftma's 16 default observed variables (src/task/observation.rs VARIABLES): name, JSBSim
#: property, factor to the variable's unit, default scaling range.
DEG = 57.29578
VARIABLES = [
    ("d_long", "fcs/elevator-cmd-norm", 1.0, (-1.0, 1.0)),
    ("aoa_deg", "aero/alpha-deg", 1.0, (-10.0, 30.0)),
    ("theta_deg", "attitude/theta-deg", 1.0, (-90.0, 90.0)),
    ("q_dps", "velocities/q-rad_sec", DEG, (-30.0, 30.0)),
    ("u_fps", "velocities/u-fps", 1.0, (300.0, 1100.0)),
    ("d_thr", "fcs/throttle-cmd-norm", 1.0, (0.0, 1.0)),
    ("mach", "velocities/mach", 1.0, (0.3, 1.0)),
    ("h_ft", "position/h-sl-ft", 1.0, (0.0, 20000.0)),
    ("hdot_fps", "velocities/h-dot-fps", 1.0, (-300.0, 300.0)),
    ("d_lat", "fcs/aileron-cmd-norm", 1.0, (-1.0, 1.0)),
    ("p_dps", "velocities/p-rad_sec", DEG, (-90.0, 90.0)),
    ("phi_deg", "attitude/phi-deg", 1.0, (-180.0, 180.0)),
    ("beta_deg", "aero/beta-deg", 1.0, (-10.0, 10.0)),
    ("psi_deg", "attitude/psi-deg", 1.0, (-180.0, 180.0)),
    ("r_dps", "velocities/r-rad_sec", DEG, (-30.0, 30.0)),
    ("d_rp", "fcs/rudder-cmd-norm", 1.0, (-1.0, 1.0)),
]
JSBGYM_ID = "C172-HeadingControlTask-Shaping.STANDARD-NoFG-v0"


class BenchError(Exception):
    """A setup problem, reported as one line and exit status 2."""


def jsbsim_root() -> str:
    root = os.environ.get("JSBSIM_ROOT")
    if not root:
        raise BenchError("JSBSIM_ROOT is not set: point it at JSBSim's data (the folder holding aircraft/), e.g.\n"
                         "  export JSBSIM_ROOT=$(python -c \"import jsbsim, os; print(os.path.dirname(jsbsim.__file__))\")")
    if not os.path.isfile(os.path.join(root, "aircraft", AIRCRAFT, AIRCRAFT + ".xml")):
        raise BenchError(f"JSBSIM_ROOT={root}: no aircraft/{AIRCRAFT}/{AIRCRAFT}.xml there")
    return root


def import_ftma():
    try:
        import ftma
    except ImportError as e:
        raise BenchError(f"cannot import ftma ({e}): pip install ./python (from the repository root)") from e
    return ftma


def make_ftma_env(n: int, root: str):
    """`n` c172ps flying the task: the built-in defaults (config_toml="" is the preset "default")."""
    ftma = import_ftma()
    return ftma.ManeuverVectorEnv(n, config_toml="", set=TASK, jsbsim_root=root)


def run_for(step, seconds: float) -> tuple[int, float]:
    """Calls `step()` (which returns the decisions it made) until `seconds` have passed; the
    decisions made and the seconds taken."""
    done = 0
    t0 = time.perf_counter()
    end = t0 + seconds
    while True:
        done += step()
        t = time.perf_counter()
        if t >= end:
            return done, t - t0


class Episodes:
    """End reasons and lengths (decisions) of the episodes that ended."""

    def __init__(self):
        self.clear()

    def clear(self):
        self.ends = collections.Counter()
        self.lengths = []

    def add(self, reason: str, length: int):
        self.ends[reason] += 1
        self.lengths.append(length)

    def summary(self) -> dict:
        return {"ends": dict(self.ends), "mean_length": float(np.mean(self.lengths)) if self.lengths else None}


# --------------------------------------------------------------------------------------------
# 1. ftma's vector environment (in a subprocess per thread count)
# --------------------------------------------------------------------------------------------

def measure_ftma(n: int, root: str, seconds: float, warmup: float, seed: int) -> dict:
    """Decisions per second of `ManeuverVectorEnv(n)` under random pre-drawn actions."""
    t0 = time.perf_counter()
    env = make_ftma_env(n, root)
    obs, _ = env.reset(seed=seed)
    setup_s = time.perf_counter() - t0
    frames = round(env.task.decision_dt * FRAME_HZ)
    actions = np.random.default_rng(seed).integers(0, env.single_action_space.n, size=(ACTION_ROWS, n))
    episodes = Episodes()
    age = np.zeros(n, np.int64)  # decisions of each aircraft's current episode
    restarting = np.zeros(n, np.bool_)  # this step is an autoreset step
    k = 0

    def step() -> int:
        nonlocal k, restarting
        _, _, terminated, truncated, info = env.step(actions[k % ACTION_ROWS])
        k += 1
        acted = ~restarting
        age[acted] += 1
        if "_end" in info:
            for i in np.flatnonzero(info["_end"]):
                episodes.add(info["end"][i], int(age[i]))
                age[i] = 0
        decisions = n - int(restarting.sum())
        restarting = terminated | truncated
        return decisions

    run_for(step, warmup)
    episodes.clear()
    done, dt = run_for(step, seconds)
    return {"n": n, "steps_per_s": done / dt, "frames_per_step": frames, "setup_s": setup_s,
            "steps_per_aircraft": done / n, "steps_per_trial": env.task.steps_per_trial, **episodes.summary()}


def ftma_worker(args) -> None:
    """The subprocess: measures every count, prints one JSON line."""
    root = jsbsim_root()
    out = [measure_ftma(n, root, args.seconds, args.warmup, args.seed) for n in args.counts]
    print(json.dumps(out), flush=True)


def run_ftma(threads: int, args) -> list[dict]:
    """This script as an ftma worker with `threads` rayon threads."""
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    cmd = [sys.executable, os.path.abspath(__file__), "--ftma-worker", "--seconds", str(args.seconds),
           "--warmup", str(args.warmup), "--seed", str(args.seed), "--counts", ",".join(map(str, args.counts))]
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        sys.stderr.write(p.stderr)
        raise BenchError(f"the ftma measurement with {threads} thread(s) failed (exit {p.returncode})")
    return json.loads(p.stdout.strip().splitlines()[-1])


# --------------------------------------------------------------------------------------------
# 2. The plain JSBSim loop
# --------------------------------------------------------------------------------------------

def task_config(root: str) -> tuple[dict, list]:
    """ftma's resolved configuration of the task (parsed TOML) and its action tableau, each
    action (d_lat, d_long, d_rp, d_thr): what the JSBSim loop flies."""
    env = make_ftma_env(1, root)
    return tomllib.loads(env.task.config_toml), list(env.task.tableau)


class JSBSimTask:
    """ftma's task flown by one `jsbsim.FGFDMExec`, as a JSBSim user would write it."""

    def __init__(self, cfg: dict, tableau: list, root: str):
        import jsbsim
        self.jsbsim = jsbsim
        task, cost = cfg["task"], cfg["cost"]
        if cost["kind"] != "table3":
            raise BenchError(f"the JSBSim loop implements cost.kind = 'table3', not {cost['kind']!r}")
        self.full_trim = cfg["aircraft"]["trim"] == "full"
        self.tableau = tableau
        self.frames = round(FRAME_HZ / task["decision_hz"])
        self.steps_per_trial = round(task["trial_seconds"] * task["decision_hz"])
        self.target = (task["target_altitude_ft"], task["target_mach"])
        self.gains = (cost["g_h"] / cost["h_tol_ft"], cost["g_m"] / cost["m_tol"])
        self.floor, self.ceiling = task["crash_altitude_ft"], task["ceiling_ft"]
        self.alpha_limits, self.beta_limit = task["alpha_limits_deg"], task["beta_limit_deg"]
        self.mach_limits = task["mach_limits"]
        ranges = cfg.get("observation", {}).get("ranges", {})
        by_name = {v[0]: v for v in VARIABLES}
        inputs = cfg["observation"]["inputs"]
        self.props = [by_name[name][1] for name in inputs]
        self.factors = np.array([by_name[name][2] for name in inputs])
        lo_hi = np.array([ranges.get(name, by_name[name][3]) for name in inputs], dtype=np.float64)
        self.lo, self.span = lo_hi[:, 0], lo_hi[:, 1] - lo_hi[:, 0]
        self.psi = inputs.index("psi_deg") if "psi_deg" in inputs else None

        fdm = jsbsim.FGFDMExec(root)
        fdm.set_debug_level(0)
        if not fdm.load_model(cfg["aircraft"]["name"]):
            raise BenchError(f"JSBSim could not load {cfg['aircraft']['name']!r} from {root}")
        fdm.set_dt(1.0 / FRAME_HZ)
        fdm["ic/lat-geod-deg"] = 0.0
        fdm["ic/long-gc-deg"] = 0.0
        fdm["ic/h-sl-ft"] = task["start_altitude_ft"]
        fdm["ic/mach"] = task["start_mach"]
        fdm["ic/psi-true-deg"] = 0.0
        fdm["ic/gamma-deg"] = 0.0
        for name, value in cfg["aircraft"].get("init_props", {}).items():
            fdm[name] = value
        if not fdm.run_ic():
            raise BenchError("JSBSim run_ic failed")
        self.fdm = fdm
        engines = fdm.get_propulsion().get_num_engines()
        self.throttles = [f"fcs/throttle-cmd-norm[{i}]" for i in range(engines)]
        self.trim_ms = []
        self.start()
        self.trimmed = self.observe_raw()

    def start(self) -> None:
        """Engines on and a trim (the first start, and after every reset)."""
        self.fdm["propulsion/set-running"] = -1
        t0 = time.perf_counter()
        try:
            self.fdm.do_trim(1 if self.full_trim else 0)
        except self.jsbsim.TrimFailureError as e:
            raise BenchError(f"JSBSim's trim of the c172p failed: {e}") from e
        self.trim_ms.append((time.perf_counter() - t0) * 1e3)
        self.t = 0

    def reset(self) -> None:
        self.fdm.reset_to_initial_conditions(0)
        self.start()

    def residuals(self) -> dict:
        """The trimmed state's accelerations (a converged trim has them near 0)."""
        names = ["accelerations/udot-ft_sec2", "accelerations/wdot-ft_sec2", "accelerations/qdot-rad_sec2",
                 "accelerations/pdot-rad_sec2", "accelerations/rdot-rad_sec2"]
        return {n.split("/")[1]: self.fdm[n] for n in names}

    def observe_raw(self) -> np.ndarray:
        raw = np.array([self.fdm[p] for p in self.props]) * self.factors
        if self.psi is not None and raw[self.psi] > 180.0:
            raw[self.psi] -= 360.0
        return raw

    def end(self, raw: np.ndarray) -> str | None:
        fdm = self.fdm
        h, alpha, beta, mach = (fdm["position/h-sl-ft"], fdm["aero/alpha-deg"], fdm["aero/beta-deg"],
                                fdm["velocities/mach"])
        if not all(math.isfinite(x) for x in (h, alpha, beta, mach)) or not np.isfinite(raw).all():
            return "diverged"
        if h < self.floor:
            return "crash"
        if (h > self.ceiling or not self.alpha_limits[0] <= alpha <= self.alpha_limits[1]
                or abs(beta) > self.beta_limit or not self.mach_limits[0] <= mach <= self.mach_limits[1]):
            return "departure"
        if self.t >= self.steps_per_trial:
            return "time_limit"
        return None

    def step(self, action: int) -> tuple[np.ndarray, float, str | None]:
        """One decision: the observation, the cost and the end reason (None while flying)."""
        fdm = self.fdm
        d_lat, d_long, d_rp, d_thr = self.tableau[action]
        for prop, d in (("fcs/elevator-cmd-norm", d_long), ("fcs/aileron-cmd-norm", d_lat),
                        ("fcs/rudder-cmd-norm", d_rp)):
            if d:
                fdm[prop] = min(max(fdm[prop] + d, -1.0), 1.0)
        if d_thr:
            for prop in self.throttles:
                fdm[prop] = min(max(fdm[prop] + d_thr, 0.0), 1.0)
        for _ in range(self.frames):
            fdm.run()
        self.t += 1
        raw = self.observe_raw()
        obs = np.clip(2.0 * (raw - self.lo) / self.span - 1.0, -1.0, 1.0).astype(np.float32)
        h, m = fdm["position/h-sl-ft"], fdm["velocities/mach"]
        cost = self.gains[0] * abs(h - self.target[0]) + self.gains[1] * abs(m - self.target[1])
        return obs, cost, self.end(raw)


def measure_jsbsim_loop(cfg: dict, tableau: list, root: str, seconds: float, warmup: float, seed: int) -> dict:
    """Decisions per second of the plain JSBSim loop (resets and their trims included)."""
    sim = JSBSimTask(cfg, tableau, root)
    residuals = sim.residuals()
    # A reset and re-trim must give the first trim's state back.
    sim.reset()
    if not np.allclose(sim.observe_raw(), sim.trimmed, rtol=1e-6, atol=1e-6):
        raise BenchError("JSBSim: reset_to_initial_conditions + trim did not return to the trimmed start")
    actions = np.random.default_rng(seed).integers(0, len(tableau), size=ACTION_ROWS).tolist()
    episodes = Episodes()
    k = 0

    def step() -> int:
        nonlocal k
        _, _, end = sim.step(actions[k % ACTION_ROWS])
        k += 1
        if end is not None:
            episodes.add(end, sim.t)
            sim.reset()
        return 1

    run_for(step, warmup)
    episodes.clear()
    done, dt = run_for(step, seconds)
    return {"steps_per_s": done / dt, "frames_per_step": sim.frames, "trim_ms": float(np.median(sim.trim_ms)),
            "trim_residuals": residuals, "trimmed": {name: round(float(x), 4) for name, x in zip(cfg["observation"]["inputs"], sim.trimmed)},
            **episodes.summary()}


# --------------------------------------------------------------------------------------------
# 3. jsbgym
# --------------------------------------------------------------------------------------------

def measure_jsbgym(seconds: float, warmup: float, seed: int) -> dict:
    """Steps per second of jsbgym's c172p heading task under random pre-drawn actions."""
    try:
        import gymnasium as gym
        import jsbgym  # noqa: F401 (registers the environments)
    except ImportError as e:
        raise BenchError(f"cannot import jsbgym ({e}): pip install jsbgym==0.4.3 jsbsim==1.3.3 "
                         "(or run with --skip-jsbgym)") from e
    env = gym.make(JSBGYM_ID)
    core = env.unwrapped
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(ACTION_ROWS)]
    episodes = Episodes()
    k = 0
    length = 0

    def step() -> int:
        nonlocal k, length
        _, _, terminated, truncated, _ = env.step(actions[k % ACTION_ROWS])
        k += 1
        length += 1
        if terminated or truncated:
            task, sim = core.task, core.sim
            if sim[task.steps_left] <= 0:
                why = "time_limit"
            elif task._altitude_out_of_bounds(sim):
                why = "altitude_error>1000ft"
            else:
                why = "other"
            episodes.add(why, length)
            length = 0
            env.reset()
        return 1

    run_for(step, warmup)
    episodes.clear()
    done, dt = run_for(step, seconds)
    return {"steps_per_s": done / dt, "frames_per_step": core.sim_steps_per_agent_step,
            "jsbsim_hz": core.JSBSIM_DT_HZ, "decision_hz": core.JSBSIM_DT_HZ // core.sim_steps_per_agent_step,
            "episode_steps": int(core.task.steps_left.max), **episodes.summary()}


# --------------------------------------------------------------------------------------------
# The report
# --------------------------------------------------------------------------------------------

def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def ends_text(r: dict) -> str:
    ends = ", ".join(f"{k} {v}" for k, v in sorted(r["ends"].items(), key=lambda kv: -kv[1])) or "none"
    mean = f"; mean length {r['mean_length']:.0f} steps" if r["mean_length"] is not None else ""
    return f"episode ends: {ends}{mean}"


def print_table(rows: list[dict], base: float) -> None:
    head = f"{'what':<34} {'aircraft':>8} {'threads':>7} {'steps/s':>11} {'frames/s':>12} {'steps/s/core':>12} {'× JSBSim/core':>13}"
    print(head)
    print("-" * len(head))
    for r in rows:
        per_core = r["steps_per_s"] / r["threads"]
        print(f"{r['what']:<34} {r['aircraft']:>8,} {r['threads']:>7} {r['steps_per_s']:>11,.0f} "
              f"{r['steps_per_s'] * r['frames_per_step']:>12,.0f} {per_core:>12,.0f} {per_core / base:>13.2f}")


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=5.0, help="timed wall seconds per measurement (default 5)")
    p.add_argument("--warmup", type=float, default=1.0, help="untimed seconds before each (default 1)")
    p.add_argument("--counts", type=lambda s: [int(x) for x in s.split(",")], default=[1, 64, 1024],
                   help="ftma aircraft counts, comma-separated (default 1,64,1024)")
    p.add_argument("--skip-jsbgym", action="store_true", help="leave out the jsbgym row")
    p.add_argument("--seed", type=int, default=0, help="seed of the actions and resets (default 0)")
    p.add_argument("--ftma-worker", action="store_true", help=argparse.SUPPRESS)
    return p.parse_args()


def main() -> int:
    args = parse_args()
    try:
        if args.ftma_worker:
            ftma_worker(args)
            return 0
        root = jsbsim_root()
        ftma = import_ftma()
        import jsbsim
        if not args.skip_jsbgym and importlib.util.find_spec("jsbgym") is None:
            raise BenchError("jsbgym is not installed in this Python: pip install jsbgym==0.4.3 jsbsim==1.3.3 "
                             "(a venv of its own keeps the project's untouched), or run with --skip-jsbgym")
        n_cores = cores()
        print(f"CPU: {cpu_model()}, {n_cores} cores usable (os.cpu_count() = {os.cpu_count()})")
        print(f"Python {sys.version.split()[0]}, ftma {ftma.__version__}, jsbsim {jsbsim.__version__}, "
              f"numpy {np.__version__}; {args.seconds:g} s per measurement after {args.warmup:g} s of warm-up")
        print(f"load average at start: {load()}")
        print(f"aircraft {AIRCRAFT}; ftma task: {json.dumps({k: v for k, v in TASK.items() if k.startswith('task.')})}")
        cfg, tableau = task_config(root)

        rows = []
        jsb = measure_jsbsim_loop(cfg, tableau, root, args.seconds, args.warmup, args.seed)
        rows.append({"what": "JSBSim Python loop (same task)", "aircraft": 1, "threads": 1, **jsb})
        notes = [f"JSBSim loop: full trim {jsb['trim_ms']:.1f} ms (median, per reset); trim residuals "
                 + ", ".join(f"{k} {v:.1e}" for k, v in jsb["trim_residuals"].items()) + f"; {ends_text(jsb)}"]
        for threads, label in ((n_cores, "all cores"), (1, "1 thread")):
            for r in run_ftma(threads, args):
                rows.append({"what": f"ftma ManeuverVectorEnv ({label})", "aircraft": r["n"], "threads": threads, **r})
                notes.append(f"ftma {r['n']:>5} aircraft, {threads} thread(s): setup (load + trim + reset) "
                             f"{r['setup_s']:.2f} s; {r['steps_per_aircraft']:,.0f} timed steps per aircraft "
                             f"(a trial is {r['steps_per_trial']}); {ends_text(r)}")
        if not args.skip_jsbgym:
            g = measure_jsbgym(args.seconds, args.warmup, args.seed)
            rows.append({"what": "jsbgym C172 HeadingControlTask", "aircraft": 1, "threads": 1, **g})
            notes.append(f"jsbgym ({JSBGYM_ID}): {g['decision_hz']} decisions/s of {g['frames_per_step']} frames "
                         f"at {g['jsbsim_hz']} Hz, {g['episode_steps']}-step episodes, no trim; {ends_text(g)}")
    except BenchError as e:
        print(f"bench_python: {e}", file=sys.stderr)
        return 2

    print()
    print_table(rows, jsb["steps_per_s"])
    print()
    print(f"ftma and the JSBSim loop: {jsb['frames_per_step']} frames of 1/{FRAME_HZ} s per step, "
          f"{round(cfg['task']['trial_seconds'] * cfg['task']['decision_hz'])}-step trials; "
          f"trimmed start: {jsb['trimmed']}")
    for n in notes:
        print("  " + n)
    print(f"load average at end: {load()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
