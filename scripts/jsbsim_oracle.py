#!/usr/bin/env python3
"""JSBSim oracle for ftma.

Runs the reference JSBSim (python package ``jsbsim``, tested with 1.3.3) with
the same initial-condition / trim / controls conventions as the ``ftma`` Rust
CLI, and prints machine-readable results (CSV or JSON) so the two can be
compared.  Everything on stdout is data; diagnostics go to stderr.

Subcommands: trim, fly, frames, bench, survey (see ``--help`` of each and
scripts/README.md).

Exit codes: 0 ok, 1 other error (incl. jsbsim missing), 2 bad arguments or bad
input file (controls CSV, --record, --init-prop), 3 trim failure, 4 aircraft
not found / failed to load, 5 JSBSim stopped the run (run() returned false).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

DT = 1.0 / 120.0
TIME_EPS = 1e-9

EXIT_ERROR = 1
EXIT_USAGE = 2
EXIT_TRIM = 3
EXIT_LOAD = 4
EXIT_RUN = 5

DEFAULT_RECORD = [
    "position/h-sl-ft",
    "velocities/mach",
    "velocities/vt-fps",
    "aero/alpha-deg",
    "aero/beta-deg",
    "attitude/theta-deg",
    "attitude/phi-deg",
    "attitude/psi-deg",
    "velocities/p-rad_sec",
    "velocities/q-rad_sec",
    "velocities/r-rad_sec",
    "propulsion/engine/thrust-lbs",
    "inertia/weight-lbs",
    "fcs/elevator-pos-rad",
]

# A column `name[*]` writes name, name[1], ... (every index JSBSim defines, up to the first
# missing one): ftma's spelling for "every engine". A bare name is index 0, as in JSBSim.
EVERY_INDEX = "[*]"

# A plain decimal number (what both Python and Rust parse identically);
# rejects nan/inf/underscores/hex.
_NUMBER_RE = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


class OracleError(Exception):
    def __init__(self, msg: str, code: int = EXIT_ERROR):
        super().__init__(msg)
        self.code = code


def log(msg: str) -> None:
    print(f"jsbsim_oracle: {msg}", file=sys.stderr, flush=True)


# --------------------------------------------------------------------------
# stdout protection and lazy jsbsim import
# --------------------------------------------------------------------------

_STDOUT_PROTECTED = False


def protect_stdout() -> None:
    """Send file descriptor 1 (where JSBSim's C++ code prints) to stderr and
    keep a private duplicate of the real stdout for our own output."""
    global _STDOUT_PROTECTED
    if _STDOUT_PROTECTED:
        return
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    sys.stdout = os.fdopen(saved, "w", encoding="utf-8", closefd=True)
    _STDOUT_PROTECTED = True


def import_jsbsim():
    # JSBSIM_DEBUG=0 suppresses the banner printed by the FGFDMExec
    # constructor (debug level is read from the environment there).  A value
    # set by the user is respected (its output lands on stderr anyway).
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    protect_stdout()
    try:
        import jsbsim  # noqa: PLC0415  (lazy on purpose)
    except ImportError as e:
        raise OracleError(f"jsbsim not installed: pip install jsbsim==1.3.3 ({e})")
    install_logger(jsbsim)
    return jsbsim


def install_logger(jsbsim) -> None:
    """JSBSim >= 1.3 routes its messages through a logger whose default
    implementation prints to Python's sys.stdout; send them to stderr."""
    if not hasattr(jsbsim, "set_logger") or not hasattr(jsbsim, "FGLogger"):
        return  # older jsbsim: messages go to C++ cout, i.e. fd 1 -> stderr

    class StderrLogger(jsbsim.FGLogger):
        def __init__(self):
            super().__init__()
            self.buf = []
            self.captured = None  # list while capturing (see capture_jsbsim_log)

        def set_level(self, level):
            self.buf = []

        def file_location(self, filename, line):
            self.buf.append(f"In file {filename}: line {line}\n")

        def message(self, message):
            self.buf.append(message)

        def format(self, fmt):
            pass

        def flush(self):
            text = "".join(self.buf).strip("\n")
            self.buf = []
            if self.captured is not None:
                self.captured.append(text)
            elif text.strip():
                sys.stderr.write("jsbsim: " + text.replace("\n", "\njsbsim: ") + "\n")
                sys.stderr.flush()

    global _LOGGER
    _LOGGER = StderrLogger()
    jsbsim.set_logger(_LOGGER)


_LOGGER = None


def start_log_capture() -> None:
    if _LOGGER is not None:
        _LOGGER.captured = []


def stop_log_capture() -> str:
    if _LOGGER is None or _LOGGER.captured is None:
        return ""
    text = "\n".join(t for t in _LOGGER.captured if t.strip())
    _LOGGER.captured = None
    return text


def emit_json(obj, one_line: bool = False) -> None:
    text = json.dumps(sanitize(obj), allow_nan=False,
                      indent=None if one_line else 2)
    sys.stdout.write(text + "\n")
    sys.stdout.flush()


def sanitize(obj):
    """Replace non-finite floats by None so the JSON stays standard."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: sanitize(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [sanitize(v) for v in obj]
    return obj


def round_half_up(x: float) -> int:
    """Nearest integer, halves away from zero (same as Rust f64::round)."""
    return int(math.floor(abs(x) + 0.5)) * (1 if x >= 0 else -1)


def parse_number(text: str, what: str) -> float:
    s = text.strip()
    if s == "":
        raise OracleError(f"{what}: empty value", EXIT_USAGE)
    if not _NUMBER_RE.match(s):
        raise OracleError(f"{what}: not a finite decimal number: {text!r}", EXIT_USAGE)
    v = float(s)
    if not math.isfinite(v):
        raise OracleError(f"{what}: not finite: {text!r}", EXIT_USAGE)
    return v


# --------------------------------------------------------------------------
# aircraft resolution and loading
# --------------------------------------------------------------------------


def resolve_root(arg: str | None, jsbsim) -> str:
    root = arg or os.environ.get("JSBSIM_ROOT") or jsbsim.get_default_root_dir()
    root = os.path.abspath(os.path.expanduser(root))
    if not os.path.isdir(os.path.join(root, "aircraft")):
        raise OracleError(f"JSBSim root {root!r} has no aircraft/ directory", EXIT_LOAD)
    return root


def list_aircraft(root: str) -> list[str]:
    base = os.path.join(root, "aircraft")
    out = []
    for name in sorted(os.listdir(base)):
        if os.path.isfile(os.path.join(base, name, name + ".xml")):
            out.append(name)
    return out


class AircraftSpec:
    """Where JSBSim must look for one aircraft."""

    def __init__(self, label, xml, aircraft_path, model, add_model_to_path,
                 engine_path, systems_path):
        self.label = label                  # what we report as "aircraft"
        self.xml = xml                      # absolute path of the XML file
        self.aircraft_path = aircraft_path  # JSBSim AircraftPath
        self.model = model                  # name given to load_model
        self.add_model_to_path = add_model_to_path
        self.engine_path = engine_path
        self.systems_path = systems_path


def resolve_aircraft(spec: str, root: str) -> AircraftSpec:
    cand = os.path.abspath(os.path.expanduser(spec))
    root_engine = os.path.join(root, "engine")
    root_systems = os.path.join(root, "systems")
    if os.path.isdir(cand) and os.path.isfile(
            os.path.join(cand, os.path.basename(cand) + ".xml")):
        cand = os.path.join(cand, os.path.basename(cand) + ".xml")
    if os.path.isfile(cand):
        folder = os.path.dirname(cand)
        fname = os.path.basename(folder)
        stem = os.path.splitext(os.path.basename(cand))[0]
        # JSBSim itself looks in <folder>/Engines and <folder>/Systems first;
        # a lower-case engine/ or systems/ dir in the folder is used explicitly.
        eng = os.path.join(folder, "engine")
        sysd = os.path.join(folder, "systems")
        eng = eng if os.path.isdir(eng) else root_engine
        sysd = sysd if os.path.isdir(sysd) else root_systems
        if stem == fname:   # canonical aircraft/NAME/NAME.xml layout
            return AircraftSpec(stem, cand, os.path.dirname(folder), stem, True, eng, sysd)
        # file name differs from folder name: load it from its folder directly
        return AircraftSpec(stem, cand, folder, stem, False, eng, sysd)
    if os.sep in spec or spec.endswith(".xml") or spec in ("", ".", ".."):
        raise OracleError(f"unknown aircraft: no such file {spec!r}", EXIT_LOAD)
    xml = os.path.join(root, "aircraft", spec, spec + ".xml")
    if not os.path.isfile(xml):
        known = list_aircraft(root)
        raise OracleError(
            f"unknown aircraft {spec!r}: {xml} does not exist "
            f"(known under {root}/aircraft: {', '.join(known)})", EXIT_LOAD)
    return AircraftSpec(spec, xml, os.path.join(root, "aircraft"), spec, True,
                        root_engine, root_systems)


def load_fdm(jsbsim, root: str, ac: AircraftSpec):
    fdm = jsbsim.FGFDMExec(root)
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(ac.aircraft_path)
    fdm.set_engine_path(ac.engine_path)
    fdm.set_systems_path(ac.systems_path)
    try:
        ok = fdm.load_model(ac.model, ac.add_model_to_path)
    except Exception as e:  # jsbsim.BaseError and friends
        raise OracleError(f"failed to load aircraft {ac.xml}: {e}", EXIT_LOAD)
    if not ok:
        raise OracleError(f"failed to load aircraft {ac.xml} (JSBSim load_model returned "
                          "false; JSBSim's messages are on stderr above)", EXIT_LOAD)
    fdm.set_dt(DT)
    return fdm


def has_prop(fdm, name: str) -> bool:
    return bool(fdm.get_property_manager().hasNode(name))


def get_prop(fdm, name: str):
    """Property value, or None when the property does not exist."""
    if not has_prop(fdm, name):
        return None
    try:
        return float(fdm[name])
    except Exception:
        return None


def n_engines(fdm) -> int:
    return int(fdm.get_propulsion().get_num_engines())


def parse_init_props(items) -> list[tuple[str, float]]:
    out = []
    for item in items or []:
        if "=" not in item:
            raise OracleError(f"--init-prop {item!r}: expected NAME=VALUE", EXIT_USAGE)
        name, val = item.split("=", 1)
        name = name.strip()
        if not name:
            raise OracleError(f"--init-prop {item!r}: empty property name", EXIT_USAGE)
        out.append((name, parse_number(val, f"--init-prop {name}")))
    return out


def setup(args, jsbsim):
    """Load, set the IC, start the engines, trim.  Returns (fdm, ac, root, trim_ms)."""
    root = resolve_root(args.jsbsim_root, jsbsim)
    ac = resolve_aircraft(args.aircraft, root)
    init_props = parse_init_props(args.init_prop)
    vc_kts = getattr(args, "vc_kts", None)
    vt_fps = getattr(args, "vt_fps", None)
    if sum(v is not None for v in (vc_kts, args.mach, vt_fps)) > 1:
        raise OracleError("give one of --mach, --vc-kts and --vt-fps", EXIT_USAGE)
    if vc_kts is None and args.mach is None and vt_fps is None:
        args.mach = 0.6  # ftma's default speed
    fdm = load_fdm(jsbsim, root, ac)
    trim_ms = init_and_trim(fdm, jsbsim, ac, args.altitude_ft, args.mach,
                            args.lat_deg, args.lon_deg, args.heading_deg,
                            args.gamma_deg, init_props, args.trim, vc_kts=vc_kts, vt_fps=vt_fps)
    return fdm, ac, root, trim_ms


WIND_PROPS = ("atmosphere/wind-north-fps", "atmosphere/wind-east-fps", "atmosphere/wind-down-fps")


def set_steady_wind(fdm, init_props, psi_deg, gamma_deg):
    """Takes a steady wind out of the init props (`atmosphere/wind-north-fps` and
    `-east-fps`, the air's velocity as JSBSim's run time reads it) and sets it up as the
    initial condition that flies the IC's airspeed in it: JSBSim's run_ic and trim overwrite
    atmosphere/wind-* with the IC's wind, and the IC takes its wind with the opposite sign
    to the run time. So: the airspeed (read back as ic/vt-fps), then ic/vw-mag-fps and
    ic/vw-dir-deg (the direction the air moves towards), then the ground velocity = air
    velocity along the heading + wind. Returns the other init props."""
    wind = {n: v for n, v in init_props if n in WIND_PROPS}
    rest = [(n, v) for n, v in init_props if n not in WIND_PROPS]
    if not wind:
        return rest
    if wind.get("atmosphere/wind-down-fps", 0.0) != 0.0:
        raise OracleError("--init-prop atmosphere/wind-down-fps: a vertical steady wind is not "
                          "supported here (JSBSim's initial condition takes horizontal wind only)",
                          EXIT_USAGE)
    if gamma_deg != 0.0:
        raise OracleError("a steady wind needs --gamma-deg 0 here (the ground velocity is set "
                          "level along the heading)", EXIT_USAGE)
    wn = wind.get("atmosphere/wind-north-fps", 0.0)
    we = wind.get("atmosphere/wind-east-fps", 0.0)
    va = fdm["ic/vt-fps"]
    fdm["ic/vw-mag-fps"] = math.hypot(wn, we)
    fdm["ic/vw-dir-deg"] = math.degrees(math.atan2(we, wn))
    psi = math.radians(psi_deg)
    fdm["ic/vn-fps"] = va * math.cos(psi) + wn
    fdm["ic/ve-fps"] = va * math.sin(psi) + we
    fdm["ic/vd-fps"] = 0.0
    return rest


def init_and_trim(fdm, jsbsim, ac, alt_ft, mach, lat, lon, psi, gamma,
                  init_props, mode, vc_kts=None, vt_fps=None):
    """Set the IC (speed: ic/vc-kts when vc_kts is given, ic/vt-fps when vt_fps is, else
    ic/mach), start the engines and trim in `mode`."""
    speed = ("--vc-kts", vc_kts) if vc_kts is not None else ("--vt-fps", vt_fps) if vt_fps is not None else ("--mach", mach)
    for what, v in (("--altitude-ft", alt_ft), speed, ("--lat-deg", lat),
                    ("--lon-deg", lon), ("--heading-deg", psi), ("--gamma-deg", gamma)):
        if not math.isfinite(v):
            raise OracleError(f"{what} must be finite", EXIT_USAGE)
    if speed[1] is not None and speed[0] != "--mach" and not speed[1] > 0:
        raise OracleError(f"{speed[0]} {speed[1]} must be > 0", EXIT_USAGE)
    speed_text = f"{vc_kts} kt CAS" if vc_kts is not None else f"{vt_fps} ft/s true" if vt_fps is not None else f"Mach {mach}"
    # Order matters: latitude changes the gravity/atmosphere reference, so
    # set position first, then altitude, then the speed (Mach or calibrated
    # airspeed), then angles.
    fdm["ic/lat-geod-deg"] = lat
    fdm["ic/long-gc-deg"] = lon
    fdm["ic/h-sl-ft"] = alt_ft
    if vc_kts is not None:
        fdm["ic/vc-kts"] = vc_kts
    elif vt_fps is not None:
        fdm["ic/vt-fps"] = vt_fps
    else:
        fdm["ic/mach"] = mach
    fdm["ic/psi-true-deg"] = psi
    fdm["ic/gamma-deg"] = gamma
    init_props = set_steady_wind(fdm, init_props, psi, gamma)
    for name, val in init_props:
        if not has_prop(fdm, name):
            # A property the model reads but nothing defines (one FlightGear would provide,
            # e.g. systems/radar/range): create it, as ftma's --init-prop defines it, so that
            # run_ic can evaluate the functions that read it.
            log(f"--init-prop: {name!r} is not defined by {ac.label}; creating it (a host property)")
            fdm.get_property_manager().get_node(name, True).set_double_value(val)
            continue
        fdm[name] = val
    try:
        ok = fdm.run_ic()
        if has_prop(fdm, "propulsion/set-running"):
            fdm["propulsion/set-running"] = -1
    except Exception as e:  # e.g. the model reads a property nobody defines
        raise OracleError(f"run_ic failed for {ac.label}: {type(e).__name__}: {e}", EXIT_LOAD)
    if not ok:
        raise OracleError(f"run_ic failed for {ac.label} (returned false)", EXIT_LOAD)
    if mode == "none":
        return None
    # Debug level 1 during the trim makes JSBSim report each trim control and
    # its residual acceleration; it is captured and shown only on failure.
    capture = _LOGGER is not None
    if capture:
        fdm.set_debug_level(1)
        start_log_capture()
    t0 = time.perf_counter()
    try:
        fdm["simulation/do_simple_trim"] = 1 if mode == "full" else 0
    except jsbsim.BaseError as e:
        report = stop_log_capture() if capture else ""
        if report:
            log("JSBSim trim report:\n" + report)
        raise OracleError(f"{mode} trim failed for {ac.label} at {alt_ft} ft / {speed_text}: "
                          f"{type(e).__name__}: {e}; "
                          f"{summarize_trim_report(report) or failed_trim_state(fdm)}",
                          EXIT_TRIM)
    finally:
        if capture:
            stop_log_capture()
            fdm.set_debug_level(0)
    trim_ms = (time.perf_counter() - t0) * 1e3
    alpha = get_prop(fdm, "aero/alpha-deg")
    if alpha is None or not math.isfinite(alpha):
        raise OracleError(f"{mode} trim for {ac.label} produced a non-finite alpha", EXIT_TRIM)
    return trim_ms


def summarize_trim_report(report: str) -> str:
    """One line from JSBSim's trim report: the controls whose residual failed."""
    failed = []
    for line in report.splitlines():
        if line.rstrip().endswith("Failed") and ":" in line:
            # e.g. "Throttle   : 0.5    udot : -8.20e+01 Tolerance: 1e-03  Failed"
            parts = [p.strip() for p in line.split(":")]
            if len(parts) >= 3:
                ctrl = parts[0]
                val = parts[1].split()[0] if parts[1].split() else "?"
                acc = parts[1].split()[-1] if len(parts[1].split()) > 1 else "?"
                res = parts[2].split()[0] if parts[2].split() else "?"
                failed.append(f"{ctrl}={val} ({acc}={res})")
    return ("not converged: " + ", ".join(failed)) if failed else ""


def failed_trim_state(fdm) -> str:
    """Where the trim gave up (saturated controls / residual accelerations)."""
    def fmt(name, prop):
        v = get_prop(fdm, prop)
        return f"{name}={v:.4g}" if v is not None else f"{name}=n/a"
    thr = [get_prop(fdm, f"fcs/throttle-cmd-norm[{i}]") for i in range(n_engines(fdm))]
    parts = [fmt("alpha_deg", "aero/alpha-deg"), fmt("theta_deg", "attitude/theta-deg"),
             "throttle_cmd=[" + ",".join("n/a" if v is None else f"{v:.4g}" for v in thr) + "]",
             fmt("pitch_trim_cmd", "fcs/pitch-trim-cmd-norm"),
             fmt("udot", "accelerations/udot-ft_sec2"), fmt("wdot", "accelerations/wdot-ft_sec2"),
             fmt("qdot", "accelerations/qdot-rad_sec2")]
    return " ".join(parts)


# --------------------------------------------------------------------------
# controls
# --------------------------------------------------------------------------


class Controls:
    """Piecewise-constant control schedule from a CSV file."""

    def __init__(self, header, targets, times, rows):
        self.header = header      # column names (without t)
        self.targets = targets    # per column: list of property names to set
        self.times = times
        self.rows = rows
        self.idx = -1             # last row whose t <= current time

    @classmethod
    def empty(cls):
        return cls([], [], [], [])

    def apply(self, fdm, t_prev: float) -> None:
        """Apply before the frame that starts at sim time t_prev: a row's values are set once,
        before the first frame at or after its t (as ftma sets them, and as a JSBSim script's
        event sets a property), so a property the model itself changes afterwards (a cosine
        gust's `start`, which falls back to 0 when the gust ends) keeps the model's value."""
        n = len(self.times)
        before = self.idx
        while self.idx + 1 < n and self.times[self.idx + 1] <= t_prev + TIME_EPS:
            self.idx += 1
        if self.idx < 0 or self.idx == before:
            return
        row = self.rows[self.idx]
        for props, v in zip(self.targets, row):
            for p in props:
                fdm[p] = v


def load_controls(path: str | None, fdm, jsbsim) -> Controls:
    if not path:
        return Controls.empty()
    try:
        fh = open(path, newline="", encoding="utf-8")
    except OSError as e:
        raise OracleError(f"controls file {path}: {e}", EXIT_USAGE)
    with fh:
        reader = csv.reader(fh)
        header = None
        times, rows = [], []
        for rec in reader:
            if not rec or all(c.strip() == "" for c in rec):
                continue  # blank line
            line = reader.line_num
            if header is None:
                header = [c.strip() for c in rec]
                if header[0] != "t":
                    raise OracleError(f"controls file {path}: first header column must be 't', "
                                      f"got {header[0]!r}", EXIT_USAGE)
                seen = set()
                for c in header:
                    if c == "":
                        raise OracleError(f"controls file {path}: empty column name in header",
                                          EXIT_USAGE)
                    if c in seen:
                        raise OracleError(f"controls file {path}: duplicate column {c!r}",
                                          EXIT_USAGE)
                    seen.add(c)
                continue
            if len(rec) != len(header):
                raise OracleError(f"controls file {path} line {line}: {len(rec)} cells, header "
                                  f"has {len(header)}", EXIT_USAGE)
            vals = [parse_number(cell, f"controls file {path} line {line} column {col!r}")
                    for cell, col in zip(rec, header)]
            if times and vals[0] < times[-1]:
                raise OracleError(f"controls file {path} line {line}: t={vals[0]!r} is before "
                                  f"the previous row's t={times[-1]!r} (rows must be sorted by t)",
                                  EXIT_USAGE)
            times.append(vals[0])
            rows.append(vals[1:])
    if header is None:
        raise OracleError(f"controls file {path}: empty (no header)", EXIT_USAGE)
    targets = []
    pm = fdm.get_property_manager()
    for col in header[1:]:
        props = every_index(pm, col) if EVERY_INDEX in col else [col]
        if not props:
            raise OracleError(f"controls file {path}: column {col!r}: no property "
                              f"{col.replace(EVERY_INDEX, '')!r}", EXIT_USAGE)
        for p in props:
            if not pm.hasNode(p):
                raise OracleError(f"controls file {path}: column {col!r}: unknown property {p!r}",
                                  EXIT_USAGE)
            node = pm.get_node(p)
            if node is not None and not node.get_attribute(jsbsim.Attribute.WRITE):
                raise OracleError(f"controls file {path}: column {col!r}: property {p!r} is "
                                  "read-only", EXIT_USAGE)
        targets.append(props)
    return Controls(header[1:], targets, times, rows)


def every_index(pm, col: str) -> list[str]:
    """The properties a `name[*]` column writes: index 0 (the bare name), 1, ... while defined."""
    head, tail = col.split(EVERY_INDEX, 1)
    out = []
    i = 0
    while True:
        p = f"{head}{tail}" if i == 0 else f"{head}[{i}]{tail}"
        if not pm.hasNode(p):
            return out
        out.append(p)
        i += 1


def check_readable(fdm, jsbsim, names, what):
    pm = fdm.get_property_manager()
    for p in names:
        if not pm.hasNode(p):
            raise OracleError(f"{what}: unknown property {p!r}", EXIT_USAGE)
        node = pm.get_node(p)
        if node is not None and not node.get_attribute(jsbsim.Attribute.READ):
            raise OracleError(f"{what}: property {p!r} is write-only", EXIT_USAGE)


def run_frame(fdm, k: int) -> None:
    if not fdm.run():
        raise OracleError(f"JSBSim run() returned false at frame {k} (t={k * DT!r})", EXIT_RUN)


# --------------------------------------------------------------------------
# subcommands
# --------------------------------------------------------------------------


def trim_report(fdm, ac, args, trim_ms, jsbsim) -> dict:
    ne = n_engines(fdm)
    idx = range(ne)
    return {
        "aircraft": ac.label,
        "aircraft_xml": ac.xml,
        "altitude_ft": args.altitude_ft,
        "mach": args.mach,
        "vc_kts": getattr(args, "vc_kts", None),
        "trim": args.trim,
        "n_engines": ne,
        "alpha_deg": get_prop(fdm, "aero/alpha-deg"),
        "beta_deg": get_prop(fdm, "aero/beta-deg"),
        "theta_deg": get_prop(fdm, "attitude/theta-deg"),
        "phi_deg": get_prop(fdm, "attitude/phi-deg"),
        "throttle_cmd": [get_prop(fdm, f"fcs/throttle-cmd-norm[{i}]") for i in idx],
        "throttle_pos": [get_prop(fdm, f"fcs/throttle-pos-norm[{i}]") for i in idx],
        "elevator_cmd": get_prop(fdm, "fcs/elevator-cmd-norm"),
        "pitch_trim_cmd": get_prop(fdm, "fcs/pitch-trim-cmd-norm"),
        "aileron_cmd": get_prop(fdm, "fcs/aileron-cmd-norm"),
        "rudder_cmd": get_prop(fdm, "fcs/rudder-cmd-norm"),
        "elevator_pos_rad": get_prop(fdm, "fcs/elevator-pos-rad"),
        "thrust_lbs": [get_prop(fdm, f"propulsion/engine[{i}]/thrust-lbs") for i in idx],
        "weight_lbs": get_prop(fdm, "inertia/weight-lbs"),
        "udot_ft_sec2": get_prop(fdm, "accelerations/udot-ft_sec2"),
        "vdot_ft_sec2": get_prop(fdm, "accelerations/vdot-ft_sec2"),
        "wdot_ft_sec2": get_prop(fdm, "accelerations/wdot-ft_sec2"),
        "pdot_rad_sec2": get_prop(fdm, "accelerations/pdot-rad_sec2"),
        "qdot_rad_sec2": get_prop(fdm, "accelerations/qdot-rad_sec2"),
        "rdot_rad_sec2": get_prop(fdm, "accelerations/rdot-rad_sec2"),
        "mach_actual": get_prop(fdm, "velocities/mach"),
        "h_sl_ft_actual": get_prop(fdm, "position/h-sl-ft"),
        "vt_fps": get_prop(fdm, "velocities/vt-fps"),
        "trim_ms": trim_ms,
        "jsbsim_version": jsbsim.__version__,
    }


def cmd_trim(args) -> int:
    jsbsim = import_jsbsim()
    fdm, ac, _root, trim_ms = setup(args, jsbsim)
    rep = trim_report(fdm, ac, args, trim_ms, jsbsim)
    if args.json:
        emit_json(rep)
    else:
        for k, v in sanitize(rep).items():
            if isinstance(v, float):
                s = repr(v)
            elif isinstance(v, str):
                s = v
            else:
                s = json.dumps(v)
            sys.stdout.write(f"{k} {s}\n")
        sys.stdout.flush()
    return 0


def cmd_fly(args) -> int:
    if not math.isfinite(args.duration) or args.duration < 0:
        raise OracleError("--duration must be a finite number >= 0", EXIT_USAGE)
    if args.every < 1:
        raise OracleError("--every must be >= 1", EXIT_USAGE)
    record = DEFAULT_RECORD
    if args.record:
        record = [p.strip() for p in args.record.split(",")]
        if any(not p for p in record):
            raise OracleError("--record: empty property name in list", EXIT_USAGE)
    jsbsim = import_jsbsim()
    fdm, ac, _root, _ = setup(args, jsbsim)
    check_readable(fdm, jsbsim, record, "--record")
    controls = load_controls(args.controls, fdm, jsbsim)
    nframes = round_half_up(args.duration / DT)

    def row(k):
        return ",".join([repr(k * DT)] + [repr(float(fdm[p])) for p in record])

    lines = [",".join(["t"] + record), row(0)]
    err = None
    t_start = time.perf_counter()
    k = 0
    try:
        for k in range(1, nframes + 1):
            controls.apply(fdm, (k - 1) * DT)
            run_frame(fdm, k)
            if k % args.every == 0:
                lines.append(row(k))
    except OracleError as e:
        err = e
    wall = time.perf_counter() - t_start
    try:
        with open(args.out, "w", encoding="utf-8", newline="") as fh:
            fh.write("\n".join(lines) + "\n")
    except OSError as e:
        raise OracleError(f"cannot write {args.out}: {e}")
    if err is not None:
        log(f"partial output ({len(lines) - 1} rows) written to {args.out}")
        raise err
    emit_json({"frames": nframes, "rows": len(lines) - 1, "wall_s": wall,
               "out": args.out}, one_line=True)
    return 0


def catalog_readable(fdm) -> list[str]:
    names = []
    for line in fdm.query_property_catalog("").split("\n"):
        line = line.strip()
        if not line:
            continue
        for suffix, readable in ((" (RW)", True), (" (R)", True), (" (W)", False)):
            if line.endswith(suffix):
                if readable:
                    names.append(line[: -len(suffix)])
                break
        else:
            names.append(line)  # no access suffix: try to read it
    return names


def cmd_frames(args) -> int:
    if not math.isfinite(args.t0) or args.t0 < 0:
        raise OracleError("--t0 must be a finite number >= 0", EXIT_USAGE)
    if args.count < 0:
        raise OracleError("--count must be >= 0", EXIT_USAGE)
    jsbsim = import_jsbsim()
    fdm, ac, _root, _ = setup(args, jsbsim)
    controls = load_controls(args.controls, fdm, jsbsim)
    k0 = round_half_up(args.t0 / DT)
    for k in range(1, k0 + 1):
        controls.apply(fdm, (k - 1) * DT)
        run_frame(fdm, k)
    names = catalog_readable(fdm)
    skipped = set()

    def snapshot(k):
        props = {}
        for n in names:
            if n in skipped:
                continue
            try:
                v = fdm[n]
                v = float(v)
            except Exception:
                skipped.add(n)
                continue
            props[n] = v if math.isfinite(v) else None
        return {"frame": k, "t": k * DT, "props": props}

    frames = [snapshot(k0)]
    for j in range(1, args.count + 1):
        k = k0 + j
        controls.apply(fdm, (k - 1) * DT)
        run_frame(fdm, k)
        frames.append(snapshot(k))
    if skipped:
        log(f"skipped {len(skipped)} unreadable properties: {', '.join(sorted(skipped)[:10])}")
    doc = {"aircraft": ac.label, "aircraft_xml": ac.xml, "dt": DT, "trim": args.trim,
           "jsbsim_version": jsbsim.__version__, "frames": frames}
    try:
        with open(args.out, "w", encoding="utf-8") as fh:
            json.dump(sanitize(doc), fh, allow_nan=False)
            fh.write("\n")
    except OSError as e:
        raise OracleError(f"cannot write {args.out}: {e}")
    emit_json({"frames": len(frames), "first_frame": k0, "properties": len(frames[0]["props"]),
               "out": args.out}, one_line=True)
    return 0


def cpu_model() -> str | None:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return None


def cmd_bench(args) -> int:
    if not math.isfinite(args.seconds) or args.seconds <= 0:
        raise OracleError("--seconds must be > 0", EXIT_USAGE)
    if args.repeat < 1:
        raise OracleError("--repeat must be >= 1", EXIT_USAGE)
    jsbsim = import_jsbsim()
    if args.pin_cpu is not None:
        os.sched_setaffinity(0, {args.pin_cpu})
    nframes = round_half_up(args.seconds / DT)
    walls = []
    ac = None
    for _ in range(args.repeat):
        # fresh model each repeat so every repeat flies the same trimmed state
        fdm, ac, _root, _ = setup(args, jsbsim)
        run = fdm.run
        t0 = time.perf_counter()
        for _k in range(nframes):
            run()
        walls.append(time.perf_counter() - t0)
        del fdm
    best = min(walls)
    emit_json({"aircraft": ac.label, "frames": nframes, "seconds": nframes * DT,
               "repeat": args.repeat, "wall_s_best": best, "wall_s_all": walls,
               "frames_per_second": nframes / best if best > 0 else None,
               "realtime_factor": nframes * DT / best if best > 0 else None,
               "threads": 1, "cpu": cpu_model(), "jsbsim_version": jsbsim.__version__,
               "python": sys.version.split()[0]})
    return 0


# ---- survey ---------------------------------------------------------------

SURVEY_ALT_FT = 8000.0
SURVEY_MACH = 0.6


def cmd_survey_one(args) -> int:
    """Worker: one aircraft; prints one cumulative JSON line after each stage
    so the parent keeps the partial result if a later stage hangs."""
    jsbsim = import_jsbsim()
    root = resolve_root(args.jsbsim_root, jsbsim)
    res = {"aircraft": args.aircraft, "loads": None, "load_error": None,
           "trim_full": None, "trim_full_error": None,
           "trim_long": None, "trim_long_error": None,
           "alpha_deg": None, "theta_deg": None, "throttle_cmd": None, "n_engines": None,
           "stage": "load"}

    def out():
        emit_json(res, one_line=True)

    try:
        ac = resolve_aircraft(args.aircraft, root)
        fdm = load_fdm(jsbsim, root, ac)
        res["loads"] = True
        res["n_engines"] = n_engines(fdm)
    except Exception as e:
        res["loads"] = False
        res["load_error"] = str(e)
        res["stage"] = "done"
        out()
        return 0
    res["stage"] = "trim_full"
    out()
    for mode in ("full", "longitudinal"):
        key = "trim_full" if mode == "full" else "trim_long"
        try:
            if mode != "full":
                fdm = load_fdm(jsbsim, root, ac)  # fresh state after a failed trim
            init_and_trim(fdm, jsbsim, ac, SURVEY_ALT_FT, SURVEY_MACH, 0.0, 0.0, 0.0, 0.0,
                          [], mode)
            res[key] = True
            res["alpha_deg"] = get_prop(fdm, "aero/alpha-deg")
            res["theta_deg"] = get_prop(fdm, "attitude/theta-deg")
            res["throttle_cmd"] = [get_prop(fdm, f"fcs/throttle-cmd-norm[{i}]")
                                   for i in range(n_engines(fdm))]
            break
        except Exception as e:
            res[key] = False
            res[key + "_error"] = str(e)
            if mode == "full":
                res["stage"] = "trim_long"
                out()
    res["stage"] = "done"
    out()
    return 0


def survey_run_one(script, name, root, timeout):
    cmd = [sys.executable, script, "_survey-one", "--aircraft", name, "--jsbsim-root", root]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    timed_out = False
    try:
        so, se = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        so, se = proc.communicate()
        timed_out = True
    res = None
    for line in so.splitlines():
        line = line.strip()
        if line.startswith("{"):
            try:
                res = json.loads(line)
            except ValueError:
                pass
    if res is None:
        res = {"aircraft": name, "loads": False, "load_error": None, "trim_full": None,
               "trim_full_error": None, "trim_long": None, "trim_long_error": None,
               "alpha_deg": None, "theta_deg": None, "throttle_cmd": None,
               "n_engines": None, "stage": "load"}
    stage = res.get("stage")
    tail = " | ".join([ln.strip() for ln in se.splitlines() if ln.strip()][-3:])
    if timed_out or (stage != "done"):
        why = (f"timeout after {timeout:g} s" if timed_out
               else f"worker exited with code {proc.returncode}")
        if tail:
            why += f" ({tail})"
        if stage == "load":
            res["loads"] = False
            res["load_error"] = why
        elif stage == "trim_full":
            res["trim_full"] = False
            res["trim_full_error"] = why
        elif stage == "trim_long":
            res["trim_long"] = False
            res["trim_long_error"] = why
    elif res.get("loads") is False and tail:
        res["load_error"] = f"{res.get('load_error')} ({tail})"
    res.pop("stage", None)
    return res


def cmd_survey(args) -> int:
    jsbsim = import_jsbsim()
    root = resolve_root(args.jsbsim_root, jsbsim)
    names = list_aircraft(root)
    script = os.path.abspath(__file__)
    jobs = max(1, args.jobs)
    log(f"survey: {len(names)} aircraft under {root}/aircraft, {jobs} jobs, "
        f"timeout {args.timeout:g} s each")
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        results = list(pool.map(lambda n: survey_run_one(script, n, root, args.timeout), names))
    if args.json:
        emit_json(results)
        return 0

    def fmt(v):
        if v is None:
            return "-"
        if v is True:
            return "ok"
        if v is False:
            return "FAIL"
        return str(v)

    rows = [("aircraft", "loads", "trim_full", "trim_long", "alpha_deg", "throttle_cmd", "error")]
    def short(e):
        # "full trim failed for X at ...: TrimFailureError: Trim Failed; not converged: ..."
        e = str(e or "")
        return e.split("; ", 1)[1] if "Trim Failed; " in e else e

    for r in results:
        err = r.get("load_error") or short(r.get("trim_full_error"))
        if r.get("trim_long") is False and short(r.get("trim_long_error")) != err:
            err = f"{err}; long: {short(r.get('trim_long_error'))}"
        thr = r.get("throttle_cmd")
        rows.append((r["aircraft"], fmt(r.get("loads")), fmt(r.get("trim_full")),
                     fmt(r.get("trim_long")),
                     "-" if r.get("alpha_deg") is None else f"{r['alpha_deg']:.3f}",
                     "-" if not thr else ",".join("-" if x is None else f"{x:.3f}" for x in thr),
                     err.replace("\n", " ")[:args.width]))
    widths = [max(len(r[i]) for r in rows) for i in range(6)]
    for r in rows:
        sys.stdout.write("  ".join(r[i].ljust(widths[i]) for i in range(6)) + "  " + r[6] + "\n")
    sys.stdout.flush()
    return 0


# --------------------------------------------------------------------------
# argument parsing
# --------------------------------------------------------------------------


def add_root(p):
    p.add_argument("--jsbsim-root", default=None, metavar="R",
                   help="JSBSim data root (default: $JSBSIM_ROOT, else the jsbsim package's root)")


def add_common(p):
    p.add_argument("--aircraft", required=True, metavar="A",
                   help="aircraft XML file path, or a name under the root: aircraft/A/A.xml")
    add_root(p)
    p.add_argument("--altitude-ft", type=float, default=8000.0, metavar="H")
    p.add_argument("--mach", type=float, default=None, metavar="M",
                   help="Mach number (default 0.6 unless --vc-kts is given)")
    p.add_argument("--vc-kts", type=float, default=None, metavar="KTS",
                   help="calibrated airspeed in kt (sets ic/vc-kts), instead of --mach")
    p.add_argument("--vt-fps", type=float, default=None, metavar="FPS",
                   help="true airspeed in ft/s (sets ic/vt-fps), instead of --mach")
    p.add_argument("--lat-deg", type=float, default=0.0)
    p.add_argument("--lon-deg", type=float, default=0.0)
    p.add_argument("--heading-deg", type=float, default=0.0)
    p.add_argument("--gamma-deg", type=float, default=0.0)
    p.add_argument("--trim", choices=("full", "longitudinal", "none"), default="full",
                   help="full = simulation/do_simple_trim 1, longitudinal = 0, none = "
                        "run_ic + engines running only (default: full)")
    p.add_argument("--init-prop", action="append", default=[], metavar="NAME=VALUE",
                   help="property set after load, before run_ic/trim (repeatable); one the "
                        "model does not define (a host property FlightGear would provide) is created")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="jsbsim_oracle.py",
        description="Run reference JSBSim with ftma's IC/trim/controls conventions "
                    "(dt = 1/120 s). stdout is CSV/JSON only; diagnostics on stderr.",
        epilog="Exit codes: 0 ok, 1 error, 2 bad arguments/input file, 3 trim failure, "
               "4 aircraft not found/failed to load, 5 JSBSim run() returned false.")
    sub = ap.add_subparsers(dest="cmd", required=True,
                            metavar="{trim,fly,frames,bench,survey}")

    p = sub.add_parser("trim", help="trim and print the trim state")
    add_common(p)
    p.add_argument("--json", action="store_true", help="one JSON object instead of key value lines")
    p.set_defaults(func=cmd_trim)

    ctl_help = ("controls CSV: header 't,<property>,...'; a row's values are set once, before "
                "the first frame whose start time >= t, and hold until the next row (unless the "
                "model changes them); nothing is applied before "
                "the first row's t, and properties without a column keep their trimmed values. "
                "A bare name is index 0, as in JSBSim (fcs/throttle-cmd-norm is engine 0's "
                "throttle); 'fcs/throttle-cmd-norm[*]' sets every engine's.")

    p = sub.add_parser("fly", help="fly a controls schedule and record properties to CSV")
    add_common(p)
    p.add_argument("--duration", type=float, required=True, metavar="S",
                   help="seconds of sim time; frames = round(S/dt)")
    p.add_argument("--controls", default=None, metavar="FILE.csv", help=ctl_help)
    p.add_argument("--record", default=None, metavar="P1,P2,...",
                   help="properties to record (default: " + ",".join(DEFAULT_RECORD) + ")")
    p.add_argument("--every", type=int, default=1, metavar="N",
                   help="record a row after every N-th frame (default 1)")
    p.add_argument("--out", required=True, metavar="FILE.csv")
    p.set_defaults(func=cmd_fly)

    p = sub.add_parser("frames", help="dump every readable property for K+1 frames from t0")
    add_common(p)
    p.add_argument("--t0", type=float, required=True, metavar="S",
                   help="first recorded frame is round(t0/dt)")
    p.add_argument("--controls", default=None, metavar="FILE.csv", help=ctl_help)
    p.add_argument("--count", type=int, required=True, metavar="K",
                   help="record K+1 consecutive frames")
    p.add_argument("--out", required=True, metavar="FILE.json")
    p.set_defaults(func=cmd_frames)

    p = sub.add_parser("bench", help="time flying S seconds after trim (single core)")
    add_common(p)
    p.add_argument("--seconds", type=float, required=True, metavar="S")
    p.add_argument("--repeat", type=int, default=3, metavar="R")
    p.add_argument("--pin-cpu", type=int, default=None, metavar="CPU",
                   help="pin the process to this CPU (sched_setaffinity)")
    p.set_defaults(func=cmd_bench)

    p = sub.add_parser("survey", help="load + trim every aircraft under the root at 8000 ft / M0.6")
    add_root(p)
    p.add_argument("--json", action="store_true", help="JSON list instead of a table")
    p.add_argument("--timeout", type=float, default=20.0, metavar="S",
                   help="per-aircraft timeout in seconds (default 20)")
    p.add_argument("--width", type=int, default=160, metavar="N",
                   help="truncate the table's error column to N characters (default 160)")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, metavar="J",
                   help="aircraft surveyed in parallel (default: CPU count)")
    p.set_defaults(func=cmd_survey)

    p = sub.add_parser("_survey-one")  # internal worker for survey
    p.add_argument("--aircraft", required=True)
    add_root(p)
    p.set_defaults(func=cmd_survey_one)
    return ap


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except OracleError as e:
        log(f"error: {e}")
        return e.code
    except KeyboardInterrupt:
        log("interrupted")
        return 130


if __name__ == "__main__":
    sys.exit(main())
