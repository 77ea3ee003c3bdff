#!/usr/bin/env python3
"""Survey every JSBSim aircraft: does ftma load it, trim it, and fly it like JSBSim?

For each ROOT/aircraft/NAME/NAME.xml (ROOT = the jsbsim package's data, or $JSBSIM_ROOT):

1. `ftma aircraft check NAME`: loads yes/no; the problems it lists are grouped into reasons.
2. At two conditions, each passed identically to ftma and to JSBSim:
   - "own": a condition the aircraft can fly. The first airborne reset*.xml of the aircraft
     (forward speed > 0 and more than 100 ft above the ground), read as JSBSim reads it (see
     read_reset); else a stated cruise chosen by its propulsion (STATED, propulsion_class),
     or an entry of OVERRIDES where that class rule is clearly wrong for the aircraft.
   - "fixed": the paper's 8,000 ft / Mach 0.6.
   A condition may carry init props (`init_props`, e.g. gear up); an aircraft that reads
   properties FlightGear provides has them in HOST_PROPS, defined at both conditions. Both are
   passed as `--init-prop NAME=VALUE` to ftma (check, trim), the oracle and compare_jsbsim.py.
   At each: the full trim in ftma (`ftma trim --json`, only when it loads) and in JSBSim
   (`jsbsim_oracle.py trim --json`, for every aircraft); when both trim, `compare_jsbsim.py`
   (30 s with an elevator doublet and a throttle step on engine 0: the bare
   `fcs/throttle-cmd-norm`, JSBSim's meaning, so a multi-engine aircraft flies on with
   throttles that differ) and its pass/fail against the flight-dynamics tolerances, with the
   largest differences. Where the own condition is 8,000 ft / Mach 0.6 itself, the fixed
   condition's run is reused.

Each aircraft has one time budget per condition (--timeout; the check counts against the own
condition's); at most --jobs aircraft run at once. Writes docs/aircraft-support.md (tables)
and docs/aircraft-support.json (raw).

    python scripts/survey_aircraft.py --ftma target/release/ftma [--jobs 2] [--only f16,737]

With --only, the named aircraft are re-run and merged into the existing JSON (other rows are
kept as they were) and the Markdown is rebuilt from the merged results.
Stdlib only. ftma needs FTMA_PYTHON (set here to --python when it is not already set).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import importlib.util
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from collections import Counter, OrderedDict
from concurrent.futures import ThreadPoolExecutor

sys.dont_write_bytecode = True

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
ORACLE = os.path.join(HERE, "jsbsim_oracle.py")
COMPARE = os.path.join(HERE, "compare_jsbsim.py")
ALT_FT = "8000"
MACH = "0.6"
CONDITIONS = ("own", "fixed")  # JSON keys of the two condition groups, in report order
REGEN = "python scripts/survey_aircraft.py --ftma target/release/ftma"


def load_compare_module():
    """compare_jsbsim.py's tolerances, so the two scripts cannot disagree."""
    spec = importlib.util.spec_from_file_location("compare_jsbsim", COMPARE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


CMP = load_compare_module()
TRIM_TOL: dict[str, float] = dict(CMP.TRIM_TOL)
FLY_TOL: dict[str, float] = dict(CMP.FLY_TOL)
FLY_SHORT = {
    "position/h-sl-ft": ("Δh", "ft"),
    "velocities/mach": ("ΔMach", ""),
    "aero/alpha-deg": ("Δα", "deg"),
    "attitude/theta-deg": ("Δθ", "deg"),
}
TRIM_SHORT = {"alpha_deg": ("trim Δα", "deg"), "throttle": ("trim Δthrottle", ""),
              "pitch_trim": ("trim Δpitch-trim", "")}


# --------------------------------------------------------------------------
# subprocesses with a deadline
# --------------------------------------------------------------------------


class Timeout(Exception):
    pass


def run(cmd: list[str], deadline: float, env: dict) -> tuple[int, str, str]:
    """Run cmd in its own process group; on the deadline kill that group (and only it)."""
    left = deadline - time.monotonic()
    if left <= 0:
        raise Timeout()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=env, start_new_session=True, cwd=REPO)
    try:
        so, se = p.communicate(timeout=left)
    except subprocess.TimeoutExpired:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.communicate()
        raise Timeout()
    return p.returncode, so, se


def last_lines(text: str, n: int = 1) -> str:
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    return " | ".join(lines[-n:])


def finite(x):
    """JSON-safe numbers: non-finite floats become the strings 'nan', 'inf', '-inf'."""
    if isinstance(x, float) and not math.isfinite(x):
        return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    if isinstance(x, dict):
        return {k: finite(v) for k, v in x.items()}
    if isinstance(x, list):
        return [finite(v) for v in x]
    return x


# --------------------------------------------------------------------------
# ftma aircraft check: problems -> reasons
# --------------------------------------------------------------------------

# "  /path/file.xml:123: <element>: message"   or   "  /path/file:0: message"
PROBLEM_RE = re.compile(r"^\s+(?P<file>.+?):(?P<line>\d+): (?:<(?P<elem>[^>]+)>: )?(?P<msg>.*)$")


def feature_of(msg: str) -> tuple[str, str | None]:
    """(feature key, detail) of one problem message; the key is what gets counted across
    aircraft, the detail (a property or file name) is listed in the reason."""
    m = re.match(r"unknown property '([^']*)'", msg)
    if m:
        return "unknown property", m.group(1)
    m = re.match(r"cannot read file: (.*)", msg)
    if m:
        return "missing include file", None
    msg = re.sub(r" in '[^']*' \(only '[^']*' is supported\)$", "", msg)
    msg = re.sub(r" \(only turbine_engine is supported\)$", "", msg)
    return msg, None


def parse_check(rc: int, so: str, se: str) -> dict:
    text = so + "\n" + se
    problems = []
    for ln in text.splitlines():
        m = PROBLEM_RE.match(ln)
        if m and not ln.strip().startswith("files:"):
            problems.append({"file": m["file"], "line": int(m["line"]), "element": m["elem"],
                             "message": m["msg"]})
    notes = [ln[len("note: "):].strip() for ln in text.splitlines() if ln.startswith("note: ")]
    summary = next((ln.strip() for ln in text.splitlines() if ": OK (" in ln), None)
    m = re.search(r"error: (\d+) problem\(s\)", text)
    return {"rc": rc, "loads": rc == 0, "summary": summary, "problems": problems,
            "n_problems": int(m.group(1)) if m else len(problems), "notes": notes,
            "error_tail": None if rc == 0 else last_lines(se or so, 2)}


def group_features(problems: list[dict]) -> "OrderedDict[str, list]":
    g: OrderedDict[str, list] = OrderedDict()
    for p in problems:
        key, detail = feature_of(p["message"])
        if key == "missing include file":
            detail = os.path.basename(p["file"])
        g.setdefault(key, []).append(detail)
    return g


def reason_from_features(g: "OrderedDict[str, list]", max_props: int = 3) -> str:
    parts = []
    for key, details in g.items():
        n = len(details)
        if key == "unknown property":
            names = list(OrderedDict.fromkeys(d for d in details if d))
            shown = ", ".join(f"'{x}'" for x in names[:max_props])
            more = f" +{len(names) - max_props} more" if len(names) > max_props else ""
            parts.append(f"unknown property ×{n}: {shown}{more}" if n > 1
                         else f"unknown property {shown}")
        elif key == "missing include file":
            names = list(OrderedDict.fromkeys(details))
            parts.append(f"missing include file{'s' if n > 1 else ''} {', '.join(names)}")
        else:
            parts.append(key + (f" ×{n}" if n > 1 else ""))
    return "; ".join(parts)


# --------------------------------------------------------------------------
# propulsion from the XML: the class of the stated cruise, and the engine types behind an
# unsupported thruster (ftma's check stops at one and never reads the engine file)
# --------------------------------------------------------------------------


def _component_tag(folder: str, f: str) -> str:
    """Root element of an engine or thruster file, looked up where JSBSim looks for it."""
    for d in ("Engines", "engine", "Engine", os.path.join("..", "..", "engine")):
        path = os.path.join(folder, d, f + ".xml")
        if os.path.isfile(path):
            try:
                return ET.parse(path).getroot().tag
            except (ET.ParseError, OSError):
                return "unreadable"
    return "not found"


def propulsion_parts(root: str, name: str) -> list[tuple[str, str | None]]:
    """(engine type, thruster type) of every <engine> of the aircraft, e.g.
    ('piston_engine', 'propeller'); the thruster is None when the engine names none."""
    folder = os.path.join(root, "aircraft", name)
    try:
        tree = ET.parse(os.path.join(folder, name + ".xml"))
    except (ET.ParseError, OSError):
        return []
    out = []
    for eng in tree.getroot().iter("engine"):
        f = eng.get("file")
        if not f:
            continue
        th = eng.find("thruster")
        tf = th.get("file") if th is not None else None
        out.append((_component_tag(folder, f), _component_tag(folder, tf) if tf else None))
    return out


def engine_types(root: str, name: str) -> list[str]:
    return [e for e, _ in propulsion_parts(root, name)]


def propulsion_class(parts: list[tuple[str, str | None]]) -> str:
    """glider (no engine), turboprop (a turboprop_engine, or a turbine_engine driving a
    propeller), propeller (any other engine driving a propeller: piston or electric), or jet
    (everything else: turbine_engine with a direct thruster, rockets, rotors)."""
    if not parts:
        return "glider"
    engines = {e for e, _ in parts}
    thrusters = {t for _, t in parts}
    if "turboprop_engine" in engines or ("turbine_engine" in engines and "propeller" in thrusters):
        return "turboprop"
    if "propeller" in thrusters:
        return "propeller"
    return "jet"


# --------------------------------------------------------------------------
# the aircraft's own condition
# --------------------------------------------------------------------------

# A stated cruise by propulsion class, for an aircraft without an airborne reset file.
STATED = {
    "propeller": {"altitude_ft": 4000.0, "mach": 0.15},   # ≈ 98 kt TAS: a light piston aircraft's cruise
    "turboprop": {"altitude_ft": 10000.0, "mach": 0.35},  # ≈ 223 kt TAS
    "jet": {"altitude_ft": 8000.0, "mach": 0.6},          # the paper's condition
    "glider": {"altitude_ft": 3000.0, "mach": 0.07, "gamma_deg": -3.0},  # ≈ 46 kt TAS, gliding
}
STATED_WHY = {
    "propeller": "piston or electric engines driving propellers",
    "turboprop": "a turboprop_engine, or a turbine_engine driving a propeller",
    "jet": "a turbine_engine with a direct thruster, and everything else (rockets, rotors)",
    "glider": "no engine; a 3° glide, as level flight needs thrust",
}

# Init props of a condition (`init_props`, passed as `--init-prop NAME=VALUE` to ftma, the
# oracle and compare_jsbsim.py).
GEAR_UP = {"gear/gear-cmd-norm": 0.0}

# Aircraft whose class rule is clearly wrong: (condition, one-line reason).
OVERRIDES = {
    "t6texan2": ({"altitude_ft": 10000.0, "mach": 0.35},
                 "a PT6A turboprop trainer modelled as a turbine_engine with a direct thruster: the turboprop cruise"),
    "F80C": ({"altitude_ft": 10000.0, "mach": 0.4},
             "a straight-wing jet whose model runs out of thrust at Mach 0.6; JSBSim's model trims at "
             "Mach 0.3-0.4 (a grid of 5,000-30,000 ft by Mach 0.3-0.9), so 10,000 ft / M 0.4"),
    "OV10": ({"altitude_ft": 5000.0, "mach": 0.2},
             "a T76 turboprop modelled as turbine_engine with direct thrusters; JSBSim's model trims "
             "only slow (a grid of 2,000-15,000 ft by Mach 0.2-0.5 trims at Mach 0.2 alone), so 5,000 ft / M 0.2"),
    "T37": ({"altitude_ft": 8000.0, "mach": 0.35},
            "a slow jet trainer (top speed ≈ 0.5 Mach here); JSBSim's model runs out of thrust at 0.6 and at 0.45, so a slow cruise"),
    "DHC6": ({"altitude_ft": 10000.0, "mach": 0.25},
             "the Twin Otter cruises at ≈ 160 kt TAS, well below the turboprop rule's ≈ 223 kt"),
    "L410": ({"altitude_ft": 10000.0, "mach": 0.25, "gamma_deg": -6.6523, "init_props": GEAR_UP},
             "a commuter turboprop (≈ 165 kt TAS cruise, below the turboprop rule's ≈ 223 kt) whose "
             "JSBSim engines do not run after propulsion/set-running (0 rpm, 0.5 lbf each at any "
             "throttle), so it cannot hold level flight: a gear-up glide at the angle where drag "
             "balances gravity (solved from JSBSim's accelerations; the full trim converges within "
             "±0.002° of it), α 1.97°"),
    "C130": ({"altitude_ft": 10000.0, "mach": 0.35, "gamma_deg": -5.798, "init_props": GEAR_UP},
             "a T56 turboprop modelled as turbine_engine driving a propeller: JSBSim hands the "
             "turbine's thrust to the propeller as power, so each propeller makes 6-28 lbf and "
             "level flight is out of reach at any condition (a grid of 5,000-20,000 ft by Mach "
             "0.25-0.5, gear up, fails); the turboprop cruise with gear up as a descent at the "
             "angle the trim's 88 lbf of throttle authority can balance, α 0.53°, throttle 0.68"),
    "p51d": ({"altitude_ft": 4000.0, "vc_kts": 130.0, "gamma_deg": -4.3789},
             "its throttle is an autothrottle manifold-pressure hold driven by FlightGear's lever "
             "(/controls/engines/engine/throttle, Systems/propulsion.xml), not by "
             "fcs/throttle-cmd-norm, so the trim's throttle has no authority, and after "
             "propulsion/set-running the Merlin stays at 0 rpm: a power-off glide at 130 kt CAS "
             "at the angle where drag balances gravity (solved from JSBSim's accelerations, as "
             "for the gliders), α 4.27°, pitch trim -0.59"),
    "fokker50": ({"altitude_ft": 10000.0, "vc_kts": 150.0, "gamma_deg": -8.9611},
                 "its EEC writes fcs/throttle-cmd-norm from FlightGear's throttle levers (host "
                 "properties, held at 0 here: idle), so the trim's throttle has no authority: a "
                 "descent at 150 kt CAS, propellers windmilling, at the angle where drag balances "
                 "gravity (solved with ftma's trim, u-dot against γ by the secant method; "
                 "JSBSim's full trim converges there), α 0.90°, pitch trim -0.33"),
    "pc7": ({"altitude_ft": 10000.0, "vc_kts": 120.0, "gamma_deg": -7.8302},
            "a PT6A modelled as a turbine_engine driving a propeller, as the C130's: JSBSim hands "
            "the turbine's thrust to the propeller as power, so in the trim the propeller makes "
            "about 5 lbf and the throttle has no authority; a descent at 120 kt CAS at the angle "
            "where drag balances gravity (solved with ftma's trim, u-dot against γ by the secant "
            "method; JSBSim's full trim converges there), α 1.32°, pitch trim -0.17"),
    "B17": ({"altitude_ft": 3500.0, "vc_kts": 120.0, "init_props": GEAR_UP},
            "propulsion/set-running sets full-rich mixture, at which the R-1820s make ≈ 530 of "
            "their 1,200 hp (≈ 140 hp at 10,000 ft), so the B-17's 150-160 kt cruise is out of "
            "reach; JSBSim's model trims gear up at 120 kt CAS from 3,000 to 4,500 ft (a grid of "
            "1,000-15,000 ft by 100-180 kt CAS; gear down never trims), α 6.24°, throttle 0.80"),
    "f104": ({"altitude_ft": 8000.0, "mach": 0.6, "init_props": GEAR_UP},
             "the jet rule's 8,000 ft / M 0.6 with the gear up: with the gear down JSBSim's model "
             "runs out of thrust (throttle 0.99), gear up it trims at α 5.14°, throttle 0.71"),
    "fokker100": ({"altitude_ft": 25000.0, "mach": 0.7, "init_props": GEAR_UP},
                  "an airliner cruising near Mach 0.72-0.75 at FL250-350; JSBSim's model does not "
                  "trim at 8,000 ft / M 0.6, and trims gear up at 25,000 ft / M 0.5-0.7 (a grid of "
                  "8,000-25,000 ft by M 0.5-0.7), α 0.49°, throttle 0.80"),
    # Gliders: no engine, so the full trim's throttle has no authority and JSBSim's trim
    # converges only where udot is already within 1e-3 ft/s², i.e. at the glide angle where
    # drag balances gravity (±0.002°). γ is that angle, solved from JSBSim's accelerations
    # (α, pitch trim and γ for udot = wdot = qdot = 0, as FGTrim evaluates them).
    "SGS": ({"altitude_ft": 3000.0, "mach": 0.07, "gamma_deg": -2.7274},
            "the glider rule's 3,000 ft / M 0.07 at the model's equilibrium glide angle, -2.73° "
            "(L/D ≈ 21), not the rule's -3°: α 4.22°, pitch trim -0.098"),
    "sgs126": ({"altitude_ft": 3000.0, "mach": 0.07, "gamma_deg": -2.2765},
               "the glider rule's 3,000 ft / M 0.07 at the model's equilibrium glide angle, -2.28° "
               "(L/D ≈ 25), not the rule's -3°: α 1.88°"),
    "sgs233": ({"altitude_ft": 3000.0, "vc_kts": 55.0, "gamma_deg": -4.7459},
               "the Schweizer 2-33 trainer; below 50 kt CAS the model's pitch trim saturates "
               "(-0.96 at 50 kt, no equilibrium at the rule's ≈ 44 kt), so 55 kt CAS at its "
               "equilibrium glide angle, -4.75°: α 2.53°, pitch trim -0.77"),
    "minisgs": ({"altitude_ft": 3000.0, "vc_kts": 12.0, "gamma_deg": -2.0567},
                "an 11-lb model glider (42 ft² wing): at the rule's ≈ 44 kt it would need α -8.7° "
                "and a -15° dive; 12 kt CAS at its equilibrium glide angle, -2.06°: α 0.71°"),
    "J3Cub": ({"altitude_ft": 4000.0, "vc_kts": 65.0},
              "tops out near 75 kt: the propeller rule's ≈ 92 kt CAS is beyond it; 65 kt is its cruise"),
    "Camel": ({"altitude_ft": 4000.0, "vc_kts": 75.0},
              "a WWI fighter with a top speed near 100 kt: a cruise below it"),
    "dr1": ({"altitude_ft": 4000.0, "vc_kts": 75.0},
            "a WWI fighter with a top speed near 100 kt: a cruise below it"),
    "wrightFlyer1903": ({"altitude_ft": 1000.0, "vc_kts": 30.0},
                        "flew at about 30 kt: the propeller rule is three times too fast"),
    "Submarine_Scout": ({"altitude_ft": 1000.0, "vc_kts": 35.0},
                        "an airship (top speed ≈ 40 kt) at its reset file's 1,000 ft"),
    "ZLT-NT": ({"altitude_ft": 1000.0, "vc_kts": 50.0},
               "an airship (Zeppelin NT, top speed ≈ 65 kt)"),
    "ah1s": ({"altitude_ft": 2000.0, "vc_kts": 100.0},
             "a helicopter (rotor thrusters): a 100 kt cruise, not the jet rule"),
    "Pterosaur": ({"altitude_ft": 1000.0, "vc_kts": 25.0},
                  "an animal (an electric 'engine' with a direct thruster), flying at tens of knots"),
    "F450": ({"altitude_ft": 1000.0, "vc_kts": 20.0},
             "a small quadcopter (four brushless DC motors driving propellers, in Propulsion.xml): "
             "a slow hover-like cruise, not the propeller rule's 98 kt"),
}

# Host properties: properties an aircraft reads that FlightGear provides and nothing in the
# aircraft defines, so JSBSim's run_ic throws ("The property ... does not exist") and ftma's
# check reports them unknown. The survey defines them, at every condition, as
# `--init-prop NAME=VALUE` to both programs (the oracle creates an init prop the model does not
# define; ftma's --init-prop defines it). Found by creating each property run_ic named until it
# ran (JSBSim 1.3.3). Values: what FlightGear holds in flight with the system idle.
HOST_PROPS: dict[str, tuple[dict[str, float], str]] = {
    "dr1": ({"/sim/model/pushback/position-norm": 0.0, "/gear/gear/wow": 0.0,
             "/sim/model/pushback/kp": 0.0, "/sim/model/pushback/ki": 0.0,
             "/sim/model/pushback/kd": 0.0},
            "the pushback system (Systems/pushback.xml): no tug (position 0), gear not on the "
            "ground, PID gains 0"),
    "fokker100": ({"/sim/model/pushback/position-norm": 0.0, "/gear/gear/wow": 0.0,
                   "/sim/model/pushback/kp": 0.0, "/sim/model/pushback/ki": 0.0,
                   "/sim/model/pushback/kd": 0.0},
                  "the pushback system: no tug (position 0), gear not on the ground, PID gains 0"),
    "f104": ({"systems/radar/range": 0.0}, "the radar range selector, 0"),
    "L17": ({"fcs/flaps-pos-deg": 0.0}, "the flap position FlightGear writes: flaps up"),
    "fokker50": ({"/controls/engines/engine/throttle": 0.0,
                  "/controls/engines/engine[1]/throttle": 0.0},
                 "FlightGear's throttle levers, which its EEC function multiplies into "
                 "fcs/throttle-cmd-norm (so JSBSim's trim has no throttle authority); 0"),
    "Pterosaur": ({"/controls/flight/wing-fold": 0.0}, "the wing-fold control: wings spread"),
}

# Rockets: JSBSim's FGRocket does not run while a trim suspends the integration (run_ic, every
# trim evaluation and its steady-state march), so a rocket's thrust cannot trim it, and JSBSim's
# full trim fails for every rocket at any condition. These are flown from their reset file's
# state untrimmed in both programs (compare_jsbsim.py --trim none), engine 0's throttle at
# `throttle` from 0 s (+0.1 at 15 s) and the same elevator doublet: (condition, reason).
UNTRIMMED = {
    "X15": ({"altitude_ft": 40000.0, "mach": 0.78, "heading_deg": 260.0, "throttle": 0.8,
             "init_props": {"propulsion/tank/contents-lbs": 9470.0, "propulsion/tank[1]/contents-lbs": 8236.0}},
            "reset01.xml's 40,000 ft and 756 ft/s (Mach 0.78), heading 260°, with its oxidizer and "
            "fuel tanks filled (the file starts them empty) and the XLR-99 at 0.8 throttle"),
    "x24b": ({"altitude_ft": 45000.0, "mach": 0.62, "heading_deg": 270.0, "throttle": 0.8},
             "reset00.xml's 45,000 ft and 600 ft/s (Mach 0.62), heading 270°, tanks as the file "
             "fills them, the rocket at 0.8 throttle"),
    # Not a rocket: a quadcopter whose four brushless motors JSBSim's full trim (one throttle,
    # pitch trim, aileron, rudder) cannot balance.
    "F450": ({"altitude_ft": 1000.0, "vc_kts": 20.0, "throttle": 0.6},
             "the quadcopter (four brushless DC motors; JSBSim's full trim cannot balance them) "
             "at its override's 1,000 ft / 20 kt CAS, motor 0 at 0.6 throttle, the others at the "
             "start's"),
}

FT_PER = {"FT": 1.0, "M": 3.280839895, "IN": 1.0 / 12.0, "KM": 3280.839895}
FPS_PER = {"FT/SEC": 1.0, "FT/S": 1.0, "KTS": 1.6878098571, "M/SEC": 3.280839895, "M/S": 3.280839895,
           "KM/H": 0.9113444153}
KTS_PER = {k: v / FPS_PER["KTS"] for k, v in FPS_PER.items()}
DEG_PER = {"DEG": 1.0, "RAD": 180.0 / math.pi}

# 1976 standard atmosphere as JSBSim tabulates it: (geopotential ft, Rankine), linear between.
STD_TEMP = [(0.0, 518.67), (36089.2388, 389.97), (65616.7979, 389.97), (104986.8766, 411.57),
            (154199.4751, 487.17), (167322.8346, 487.17), (232939.6325, 386.37),
            (278385.8268, 336.5028), (298556.4304, 336.5028)]
EARTH_RADIUS_FT = 20855531.5  # JSBSim's radius for geopotential altitude


def speed_of_sound_fps(h_ft: float) -> float:
    hg = h_ft * EARTH_RADIUS_FT / (EARTH_RADIUS_FT + h_ft)
    t = STD_TEMP[-1][1] if hg >= STD_TEMP[-1][0] else STD_TEMP[0][1]
    for (h0, t0), (h1, t1) in zip(STD_TEMP, STD_TEMP[1:]):
        if h0 <= hg < h1:
            t = t0 + (hg - h0) / (h1 - h0) * (t1 - t0)
            break
    return math.sqrt(1.4 * 1716.557 * t)


class ResetError(Exception):
    pass


def _value(el: ET.Element, per: dict | None, default: str | None) -> float:
    """An element's number in the target unit: `per` maps unit names to the target unit;
    no unit= attribute means `default` (JSBSim's reading)."""
    try:
        v = float((el.text or "").strip())
    except ValueError:
        raise ResetError(f"<{el.tag}> is not a number")
    if per is None:
        return v
    u = (el.get("unit") or default).upper()
    if u not in per:
        raise ResetError(f"<{el.tag}> has an unknown unit {u!r}")
    return v * per[u]


def read_reset(path: str) -> dict:
    """What a version-1 JSBSim initialisation file sets, as JSBSim 1.3.3 reads it (checked
    against its load_ic): <altitude>/<altitudeAGL> above <elevation> (ft), <altitudeMSL>;
    <vc>, <vt> in kt, <ubody>/<vbody>/<wbody> in ft/s, and <latitude>, <longitude>, <psi>
    in radians when there is no unit=; <gamma> in degrees. Of several speeds the last JSBSim
    sets wins: <mach> over <vt> over <vc> over the body velocities. <theta>, <phi> and the
    direction of the body velocities are a starting attitude that the trim replaces: not read."""
    try:
        doc = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise ResetError(f"unreadable: {e}")
    if doc.tag != "initialize":
        raise ResetError(f"root element <{doc.tag}>, not <initialize>")
    if doc.get("version") and float(doc.get("version")) >= 2.0:
        raise ResetError("a version-2 file (position/orientation/velocity frames), not read")

    def get(tag, per, default):
        el = doc.find(tag)
        return None if el is None else _value(el, per, default)

    r = {}
    elev = get("elevation", FT_PER, "FT") or 0.0
    agl = get("altitude", FT_PER, "FT")
    if agl is None:
        agl = get("altitudeAGL", FT_PER, "FT")
    msl = get("altitudeMSL", FT_PER, "FT")
    if agl is not None:
        r["agl_ft"], r["altitude_ft"] = agl, elev + agl
    elif msl is not None:
        r["agl_ft"], r["altitude_ft"] = msl - elev, msl
    uvw = [get(t, FPS_PER, "FT/SEC") for t in ("ubody", "vbody", "wbody")]
    r["ubody_fps"] = uvw[0]
    for k, tag, per, default in (("vc_kts", "vc", KTS_PER, "KTS"), ("vt_kts", "vt", KTS_PER, "KTS"),
                                 ("mach", "mach", None, None), ("gamma_deg", "gamma", DEG_PER, "DEG"),
                                 ("lat_deg", "latitude", DEG_PER, "RAD"),
                                 ("lon_deg", "longitude", DEG_PER, "RAD"),
                                 ("psi_deg", "psi", DEG_PER, "RAD")):
        r[k] = get(tag, per, default)
    r["uvw_fps"] = math.sqrt(sum((x or 0.0) ** 2 for x in uvw))
    return r


def airborne(r: dict) -> bool:
    fwd = any((r.get(k) or 0.0) > 0 for k in ("vc_kts", "vt_kts", "mach", "ubody_fps"))
    return fwd and (r.get("agl_ft") or 0.0) > 100.0


def _round(x: float, nd: int) -> float:
    x = round(x, nd)
    return 0.0 if x == 0 else x


def _ft(x: float) -> str:
    return f"{x:,.0f}" if abs(x - round(x)) < 0.05 else f"{x:,.1f}"


def _g(x: float) -> str:
    return f"{x:g}"


def speed_text(c: dict) -> str:
    return f"{_g(c['vc_kts'])} kt CAS" if c.get("vc_kts") is not None else f"M {_g(c['mach'])}"


def condition_text(c: dict) -> str:
    """'4,000 ft / M 0.15' or '2,000 ft / 90 kt CAS, γ 3°' (no position)."""
    s = f"{_ft(c['altitude_ft'])} ft / {speed_text(c)}"
    if c.get("gamma_deg"):
        s += f", γ {_g(c['gamma_deg'])}°"
    if c.get("init_props"):
        s += ", " + init_props_text(c["init_props"])
    return s


def init_props_text(props: dict) -> str:
    """'gear up' for GEAR_UP, else 'NAME=VALUE, ...'."""
    if props == GEAR_UP:
        return "gear up"
    return ", ".join(f"{k}={_g(v)}" for k, v in props.items())


def condition_from_reset(fname: str, r: dict) -> dict:
    c = {"altitude_ft": _round(r["altitude_ft"], 1)}
    if r.get("mach") is not None:
        c["mach"], how = _round(r["mach"], 4), "mach"
    elif r.get("vt_kts") is not None or r.get("vc_kts") is None:
        # ftma takes only --mach or --vc-kts: a true airspeed becomes the Mach number it is
        # in the standard atmosphere at that altitude (as JSBSim's ic/mach gives)
        if r.get("vt_kts") is not None:
            vt_fps, what = r["vt_kts"] * FPS_PER["KTS"], f"{_g(round(r['vt_kts'], 1))} kt TAS"
        else:
            vt_fps = r["uvw_fps"]
            what = f"{_g(round(vt_fps, 1))} ft/s TAS (body velocities)"
        c["mach"] = _round(vt_fps / speed_of_sound_fps(r["altitude_ft"]), 4)
        how = f"{what} = M {_g(c['mach'])}"
    else:
        c["vc_kts"], how = _round(r["vc_kts"], 2), "vc"
    c["gamma_deg"] = _round(r.get("gamma_deg") or 0.0, 2)  # level unless the file has <gamma>
    c["lat_deg"] = _round(r.get("lat_deg") or 0.0, 6)
    c["lon_deg"] = _round(r.get("lon_deg") or 0.0, 6)
    c["heading_deg"] = _round(r.get("psi_deg") or 0.0, 4)
    text = f"{_ft(c['altitude_ft'])} ft, "
    text += f"{speed_text(c)}" if how in ("mach", "vc") else how
    if c["gamma_deg"]:
        text += f", γ {_g(c['gamma_deg'])}°"
    if c["lat_deg"] or c["lon_deg"] or c["heading_deg"]:
        text += f"; lat {_g(c['lat_deg'])}°, lon {_g(c['lon_deg'])}°, heading {_g(c['heading_deg'])}°"
    c.update(source="reset", file=fname, text=f"{fname}: {text}")
    return c


def own_condition(root: str, name: str, parts: list) -> dict:
    """The first airborne reset*.xml (name order), else the override, else the stated cruise
    of the propulsion class. Also lists why the other reset files were not used."""
    folder = os.path.join(root, "aircraft", name)
    skipped = []
    for fname in sorted(f for f in os.listdir(folder) if f.startswith("reset") and f.endswith(".xml")):
        try:
            r = read_reset(os.path.join(folder, fname))
        except ResetError as e:
            skipped.append(f"{fname}: {e}")
            continue
        if airborne(r):
            c = condition_from_reset(fname, r)
            c["reset_files_skipped"] = skipped
            return c
        skipped.append(f"{fname}: not airborne")
    cls = propulsion_class(parts)
    if name in OVERRIDES:
        cond, why = OVERRIDES[name]
        c = {**cond, "source": "override", "reason": why, "class": cls}
        c["text"] = f"override: {condition_text(c)}"
    else:
        c = {**STATED[cls], "source": "stated", "class": cls}
        c["text"] = f"stated cruise ({cls}): {condition_text(c)}"
    c["reset_files_skipped"] = skipped
    return c


FIXED = {"altitude_ft": float(ALT_FT), "mach": float(MACH), "source": "fixed",
         "text": f"{int(ALT_FT):,} ft / M {MACH}"}


def num_arg(x: float) -> str:
    return f"{x:.10g}"


def init_prop_args(props: dict) -> list[str]:
    return [f"--init-prop={k}={num_arg(v)}" for k, v in props.items()]


def host_props(name: str) -> dict:
    return dict(HOST_PROPS[name][0]) if name in HOST_PROPS else {}


def ic_args(c: dict, name: str | None = None) -> list[str]:
    """The initial-condition options, the same for ftma, the oracle and compare_jsbsim.py
    (`--opt=value`, so a negative value is not read as an option): the condition's own init
    props, then the aircraft's host properties (HOST_PROPS) when `name` is given."""
    out = [f"--altitude-ft={num_arg(c['altitude_ft'])}"]
    out.append(f"--vc-kts={num_arg(c['vc_kts'])}" if c.get("vc_kts") is not None
               else f"--mach={num_arg(c['mach'])}")
    for k, opt in (("gamma_deg", "gamma-deg"), ("lat_deg", "lat-deg"), ("lon_deg", "lon-deg"),
                   ("heading_deg", "heading-deg")):
        if c.get(k):
            out.append(f"--{opt}={num_arg(c[k])}")
    out += init_prop_args(c.get("init_props") or {})
    if name is not None:
        out += init_prop_args(host_props(name))
    return out


# --------------------------------------------------------------------------
# one aircraft
# --------------------------------------------------------------------------


def trim_error(se: str, so: str) -> str:
    text = last_lines(se) or last_lines(so)
    for prefix in ("jsbsim_oracle: error: ", "error: "):
        if text.startswith(prefix):
            text = text[len(prefix):]
    return text


def new_group(cond: dict) -> dict:
    return {"condition": cond, "ftma_trims": None, "ftma_trim": None, "ftma_trim_error": None,
            "jsbsim_trims": None, "jsbsim_loads": None, "jsbsim_trim": None,
            "jsbsim_trim_error": None, "compared": False, "match": None, "compare": None,
            "compare_error": None, "max_diff": None, "failed_tolerances": [], "timeout": None}


def run_condition(name: str, a, env: dict, loads, g: dict, deadline: float) -> None:
    """Trims in JSBSim and ftma and, when both trim, the comparison, at g['condition']."""
    t0 = time.monotonic()
    icargs = ic_args(g["condition"], name)
    ic = ["--aircraft", name, *icargs]
    stage = "jsbsim trim"
    try:
        rc, so, se = run([a.python, ORACLE, "trim", *ic, "--json"], deadline, env)
        if rc == 0:
            g["jsbsim_loads"] = g["jsbsim_trims"] = True
            g["jsbsim_trim"] = json.loads(so)
        else:
            g["jsbsim_trims"] = False
            g["jsbsim_loads"] = rc != 4  # 4 = not found / failed to load or initialise
            g["jsbsim_trim_error"] = f"exit {rc}: {trim_error(se, so)}"

        if loads:
            stage = "ftma trim"
            rc, so, se = run([a.ftma, "trim", *ic, "--json"], deadline, env)
            if rc == 0:
                g["ftma_trims"] = True
                g["ftma_trim"] = json.loads(so)
            else:
                g["ftma_trims"] = False
                g["ftma_trim_error"] = f"exit {rc}: {trim_error(se, so)}"

        if g["ftma_trims"] and g["jsbsim_trims"]:
            stage = "compare"
            g["compared"] = True
            rc, so, se = run([a.python, COMPARE, "--aircraft", name, "--ftma", a.ftma,
                              "--python", a.python, *icargs], deadline, env)
            out = None
            for ln in so.splitlines():
                if ln.strip().startswith("{"):
                    out = json.loads(ln)
            g["compare"] = out
            if out is None or "fly" not in out or "pass" not in out:
                g["compare_error"] = (out or {}).get("error") or f"exit {rc}: {last_lines(se, 2)}"
            else:
                g["match"] = bool(out["pass"])
                fly, trim = out["fly"], out["trim"]["diff"]
                g["max_diff"] = {**{k: fly[k]["max_abs_diff"] for k in FLY_TOL},
                                 **{f"trim_{k}": trim[k] for k in TRIM_TOL}}
                failed = [f"trim_{k}" for k in TRIM_TOL if not trim[k] <= TRIM_TOL[k]]
                failed += [k for k in FLY_TOL if not fly[k]["max_abs_diff"] <= FLY_TOL[k]]
                if out["rows"][0] != out["rows"][1]:
                    failed.append("rows")
                g["failed_tolerances"] = failed
    except Timeout:
        g["timeout"] = f"timed out after {a.timeout:g} s in {stage}"
        if stage == "compare":
            g["compare_error"] = g["timeout"]
    except Exception as e:  # a bad JSON line, a missing binary: record it, go on
        g[{"jsbsim trim": "jsbsim_trim_error", "ftma trim": "ftma_trim_error",
           "compare": "compare_error"}[stage]] = f"survey error in {stage}: {type(e).__name__}: {e}"
    g["seconds"] = round(time.monotonic() - t0, 2)


def survey_one(name: str, a, root: str, env: dict) -> dict:
    t0 = time.monotonic()
    deadline = t0 + a.timeout
    parts = propulsion_parts(root, name)
    r: dict = {"aircraft": name, "loads": None, "check": None, "reason_load": None,
               "features": {}, "engine_types": [e for e, _ in parts],
               "propulsion": {"class": propulsion_class(parts), "parts": [list(p) for p in parts]},
               "timeout": None, "run_at": now_iso(),
               "host_props": host_props(name) or None}
    try:
        own = own_condition(root, name, parts)
    except OSError as e:
        own = {**FIXED, "source": "error", "text": f"no own condition ({e}): {FIXED['text']}"}
    try:
        rc, so, se = run([a.ftma, "aircraft", "check", name, *init_prop_args(host_props(name))],
                         deadline, env)
        chk = parse_check(rc, so, se)
        r["check"] = chk
        r["loads"] = chk["loads"]
        if not chk["loads"]:
            g = group_features(chk["problems"])
            r["features"] = {k: len(v) for k, v in g.items()}
            r["reason_load"] = reason_from_features(g) or chk["error_tail"]
    except Timeout:
        r["timeout"] = f"timed out after {a.timeout:g} s in check"
    except Exception as e:
        r["reason_load"] = f"survey error in check: {type(e).__name__}: {e}"

    # The own condition first (its budget includes the check), then the fixed one; where
    # they are the same condition the fixed run is reused.
    same = ic_args(own) == ic_args(FIXED)
    groups = {}
    if not same:
        groups["own"] = new_group(own)
        run_condition(name, a, env, r["loads"], groups["own"], deadline)
    groups["fixed"] = new_group(dict(FIXED))
    run_condition(name, a, env, r["loads"], groups["fixed"], time.monotonic() + a.timeout)
    if same:
        groups["own"] = {**json.loads(json.dumps(groups["fixed"])), "condition": own,
                         "same_as_fixed": True}
    for k in CONDITIONS:
        r[k] = groups[k]
    if name in UNTRIMMED and r["loads"]:
        r["untrimmed"] = run_untrimmed(name, a, env, time.monotonic() + a.timeout)
    r["seconds"] = round(time.monotonic() - t0, 2)
    return finite(r)


def run_untrimmed(name: str, a, env: dict, deadline: float) -> dict:
    """The untrimmed flight of a rocket (UNTRIMMED) in both programs, compared."""
    c, _ = UNTRIMMED[name]
    u = {"condition": c, "match": None, "max_diff": None, "failed_tolerances": [], "error": None}
    try:
        rc, so, se = run([a.python, COMPARE, "--aircraft", name, "--ftma", a.ftma, "--python", a.python,
                          *ic_args(c, name), "--trim=none", f"--throttle={num_arg(c['throttle'])}"],
                         deadline, env)
        out = next((json.loads(ln) for ln in so.splitlines() if ln.strip().startswith("{")), None)
        if out is None or "fly" not in out:
            u["error"] = (out or {}).get("error") or f"exit {rc}: {last_lines(se, 2)}"
        else:
            u["match"] = bool(out["pass"])
            u["max_diff"] = {k: out["fly"][k]["max_abs_diff"] for k in FLY_TOL}
            u["failed_tolerances"] = [k for k in FLY_TOL if not out["fly"][k]["max_abs_diff"] <= FLY_TOL[k]]
    except Timeout:
        u["error"] = f"timed out after {a.timeout:g} s"
    return u


# --------------------------------------------------------------------------
# report
# --------------------------------------------------------------------------


def now_iso() -> str:
    return _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


def yn(v) -> str:
    return "—" if v is None else ("yes" if v else "no")


def fmt_num(x, digits: int) -> str:
    if isinstance(x, str):
        return x
    if x is None:
        return "—"
    return f"{x:.{digits}f}" if abs(x) >= 10 ** -digits or x == 0 else f"{x:.1e}"


def md_escape(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def shorten(s: str, n: int = 260) -> str:
    return s if len(s) <= n else s[: n - 1] + "…"


def tol_text(k: str, v) -> str:
    if k == "rows":
        return "row counts differ"
    if k.startswith("trim_"):
        label, unit = TRIM_SHORT[k[5:]]
        tol = TRIM_TOL[k[5:]]
    else:
        label, unit = FLY_SHORT[k]
        tol = FLY_TOL[k]
    digits = 4 if "Mach" in label or "throttle" in label or "pitch" in label else 3
    return f"{label} {fmt_num(v, digits)}{(' ' + unit) if unit else ''} > {tol:g}"


def short_trim_error(e: str) -> str:
    """The gist of a trim error for the table (the JSON keeps it whole): no exit code, no
    'trim failed' preamble, no state dump in parentheses."""
    e = re.sub(r"^exit \d+: ", "", e or "")
    e = re.sub(r"^(full )?trim failed( for \S+ at [^:]*)?: ", "", e)
    e = e.replace("TrimFailureError: Trim Failed; ", "")
    e = re.sub(r" \(alpha = [^)]*\)$", "", e)
    return e


# Engine types ftma supports; behind an unsupported thruster, ftma's check never reads the
# engine file, so the others are listed from the XML.
SUPPORTED_ENGINES = {"turbine_engine", "piston_engine", "turboprop_engine", "rocket_engine", "electric_engine",
                     "brushless_dc_motor"}


def reason(r: dict, g: dict) -> str:
    """Why aircraft r does not load, trim or match at condition group g."""
    if r.get("timeout") and r.get("loads") is None:
        return r["timeout"]
    if r.get("loads") is False:
        s = r.get("reason_load") or "check failed"
        others = sorted(set(t for t in r.get("engine_types") or [] if t not in SUPPORTED_ENGINES))
        if others and not any(k.startswith("unsupported engine type") for k in r.get("features", {})):
            s += f" (engine: {', '.join('<' + t + '>' for t in others)}, not checked past the thruster)"
        return s
    parts = []
    if g.get("ftma_trims") is False:
        parts.append(f"ftma trim: {short_trim_error(g['ftma_trim_error'])}")
    if g.get("jsbsim_trims") is False:
        parts.append(f"JSBSim trim: {short_trim_error(g['jsbsim_trim_error'])}")
    if g.get("compare_error"):
        parts.append(f"compare: {g['compare_error']}")
    if g.get("match") is False:
        parts.append("; ".join(tol_text(k, (g["max_diff"] or {}).get(k)) for k in g["failed_tolerances"]))
    if g.get("timeout") and g["timeout"] not in " ".join(parts):
        parts.append(g["timeout"])
    return "; ".join(parts)


def match_cell(g: dict) -> str:
    if not g.get("compared"):
        return "—"
    if g.get("match") is None:
        return "error"
    return "**yes**" if g["match"] else "**NO**"


# Explanations of results that the numbers alone do not give (checked by hand), by condition.
NOTES = {
    "fixed": {
        "XB-70": "an unstable airframe at this condition: after the doublet both ftma and JSBSim "
        "pitch up and depart (α above 50°), ftma near 12 s and JSBSim near 15 s. Until 9 s the two "
        "agree to 1e-4° in α; from there the divergence grows with an e-folding time of about 0.3 s, "
        "so any f32/f64 rounding difference decides the departure time. The trims agree (Δα 1.6e-5°).",
    },
    "own": {
        "pc7": "its throttle has no effect in the trim (the turbine's thrust value drives the "
        "propeller: 5.428 lbf at any setting, in both programs), so each trim leaves it where its "
        "solver does: ftma where it starts, 0.5, JSBSim at its maximum, 1.0 (FGTrim tries the "
        "throttle axis before the other axes bring u-dot within tolerance). The trims otherwise "
        "agree (Δα 8.7e-5°, Δpitch trim 5.4e-6) and the 30 s flight, which starts from JSBSim's "
        "throttle in both, is within every tolerance; the throttle's difference alone fails it.",
    },
}

COND_TITLE = {"own": "each aircraft's own condition", "fixed": f"{int(ALT_FT):,} ft / Mach {MACH}"}


def summary_line(results: list[dict], c: str) -> str:
    n = len(results)
    loads = [r for r in results if r.get("loads")]
    gs = [(r, r.get(c) or {}) for r in results]
    ftrim = [r for r, g in gs if r.get("loads") and g.get("ftma_trims")]
    jtrim = [r for r, g in gs if g.get("jsbsim_trims")]
    jtrim_loaded = [r for r, g in gs if r.get("loads") and g.get("jsbsim_trims")]
    both = [g for _, g in gs if g.get("compared")]
    match = [g for g in both if g.get("match")]
    nomatch = [g for g in both if g.get("match") is False]
    err = [g for g in both if g.get("match") is None]
    fonly = [r for r, g in gs if r.get("loads") and g.get("jsbsim_trims") and g.get("ftma_trims") is False]
    tmo = [r for r, g in gs if g.get("timeout")]
    notrun = [r for r, g in gs if not g]
    return (f"At {COND_TITLE[c]}: ftma loads {len(loads)}; of those, ftma trims "
            f"{len(ftrim)} and JSBSim trims {len(jtrim_loaded)} (JSBSim trims {len(jtrim)} of "
            f"all {n}); both trim {len(both)}; {len(match)} match JSBSim, {len(nomatch)} do not"
            + (f", {len(err)} comparison errors" if err else "")
            + f"; ftma fails to trim where JSBSim trims: {len(fonly)}"
            + (f"; timeouts: {len(tmo)}" if tmo else "")
            + (f"; not run: {len(notrun)}" if notrun else "") + ".")


def table(L: list, results: list[dict], c: str) -> None:
    own = c == "own"
    L.append("| aircraft | loads | " + ("condition (source) | " if own else "")
             + "ftma trims | JSBSim trims | matches JSBSim | max Δh (ft) | max ΔMach | max Δα (deg) | "
             "max Δθ (deg) | reason when not |")
    L.append("|---" * (11 if own else 10) + "|")
    for r in results:
        g = r.get(c) or {}
        md = g.get("max_diff") or {}
        j = yn(g.get("jsbsim_trims"))
        if g.get("jsbsim_loads") is False:
            j = "no (fails to load)"
        cells = [f"`{r['aircraft']}`", yn(r.get("loads"))]
        if own:
            ct = (g.get("condition") or {}).get("text", "not run")
            if g.get("same_as_fixed"):
                ct += " (the fixed condition's run)"
            cells.append(md_escape(ct))
        cells += [yn(g.get("ftma_trims")) if r.get("loads") else "—", j, match_cell(g),
                  fmt_num(md.get("position/h-sl-ft"), 3), fmt_num(md.get("velocities/mach"), 5),
                  fmt_num(md.get("aero/alpha-deg"), 4), fmt_num(md.get("attitude/theta-deg"), 4),
                  md_escape(shorten(reason(r, g))) if g else "not run"]
        L.append("| " + " | ".join(cells) + " |")
    L.append("")
    names = {r["aircraft"] for r in results}
    notes = [(n, t) for n, t in NOTES[c].items() if n in names]
    if own:  # a fixed-condition note holds where the own condition is that run
        notes += [(r["aircraft"], f"its own condition is {COND_TITLE['fixed']}, the same run: see "
                   f"the note under {COND_TITLE['fixed']}.")
                  for r in results if (r.get("own") or {}).get("same_as_fixed")
                  and r["aircraft"] in NOTES["fixed"] and r["aircraft"] not in NOTES["own"]]
    for name, note in notes:
        L.append(f"- `{name}`: {note}")
    if notes:
        L.append("")


def write_md(path: str, meta: dict, results: list[dict]) -> None:
    L = []
    n = len(results)
    loads = [r for r in results if r.get("loads")]
    fixed = COND_TITLE["fixed"]

    L.append("# Aircraft support: ftma against JSBSim")
    L.append("")
    L.append(f"Every aircraft `NAME` with `aircraft/NAME/NAME.xml` under the JSBSim root "
             f"(`{meta['jsbsim_root']}`) was run through `ftma aircraft check NAME`. Each aircraft "
             "is then trimmed at two conditions: at **its own condition**, one it can fly (below), "
             f"and at the fixed **{fixed}**. At each, an aircraft ftma loads gets a full trim "
             "(`ftma trim --json`), and the same trim, from the same initial condition, runs in "
             "JSBSim for every aircraft (`scripts/jsbsim_oracle.py trim --json`). Where both trim, "
             "`scripts/compare_jsbsim.py` flies 30 s in both from that condition, with an elevator "
             "doublet (−0.05/+0.05 at 5–7 s) and a throttle step (+0.1 at 15 s, from JSBSim's trimmed "
             "throttle) on engine 0: the controls file sets the bare `fcs/throttle-cmd-norm`, which "
             "in JSBSim (and in ftma) is engine 0's throttle only, so a multi-engine aircraft flies "
             "the last 15 s with throttles that differ. It then checks the tolerances: trim α "
             f"{TRIM_TOL['alpha_deg']:g}°, throttle {TRIM_TOL['throttle']:g} and pitch trim "
             f"{TRIM_TOL['pitch_trim']:g}; in flight, altitude {FLY_TOL['position/h-sl-ft']:g} ft, "
             f"Mach {FLY_TOL['velocities/mach']:g}, α {FLY_TOL['aero/alpha-deg']:g}° and θ "
             f"{FLY_TOL['attitude/theta-deg']:g}°. Each aircraft has a {meta['timeout_s']:g} s "
             f"budget per condition, and at most {meta['jobs']} run at once. The Δ columns give the "
             "largest absolute difference over the 30 s flight.")
    L.append("")
    L.append("**Its own condition** is, in this order:")
    L.append("")
    L.append("1. The first `aircraft/NAME/reset*.xml` (in name order) that is airborne: a forward "
             "speed above 0 (`<vc>`, `<vt>`, `<mach>` or `<ubody>`) and more than 100 ft above the "
             "ground. The file is read as JSBSim 1.3.3 reads a version-1 initialisation file "
             "(checked against its `load_ic`): `<altitude>` is above `<elevation>` (default 0) and in "
             "ft unless `unit=` says otherwise; `<vc>` and `<vt>` are in kt, `<ubody>`/`<vbody>`/"
             "`<wbody>` in ft/s, and `<latitude>`, `<longitude>` and `<psi>` in **radians** when "
             "there is no `unit=`, but `<gamma>` in degrees (every airborne file here gives its "
             "angles a unit). Of several speeds the last one JSBSim sets wins (`<mach>` over `<vt>` "
             "over `<vc>` over the body velocities). ftma takes `--mach` or `--vc-kts`, so a "
             "`<vc>` is passed as `--vc-kts` and a true airspeed (`<vt>`, or the magnitude of the "
             "body velocities) as the Mach number it is in the standard atmosphere at that "
             "altitude (what JSBSim's `ic/mach` then reads). γ is the file's `<gamma>`, else 0 "
             "(level): the file's `<theta>`, `<phi>` and the direction of its body velocities are "
             "a starting attitude that the trim replaces. Latitude, longitude and heading (`<psi>`) "
             "are used, as `--lat-deg`, `--lon-deg` and `--heading-deg` in both programs; JSBSim "
             "reads a reset file's latitude as geocentric and both `--lat-deg` are geodetic, so "
             "the latitude flown is up to 0.2° off the file's.")
    L.append("2. Otherwise an override, for the aircraft whose class rule (3.) is clearly wrong:")
    for name, (cond, why) in sorted(OVERRIDES.items(), key=lambda kv: kv[0].lower()):
        L.append(f"   - `{name}`: {condition_text(cond)}: {why}.")
    L.append("3. Otherwise a stated cruise by the propulsion, from the aircraft's `<engine>` and "
             "`<thruster>` files:")
    for cls in ("propeller", "turboprop", "jet", "glider"):
        L.append(f"   - {cls} — {STATED_WHY[cls]}: {condition_text(STATED[cls])}.")
    L.append("")
    L.append(f"Where the own condition is {fixed} itself (a jet without an airborne reset file), "
             "the own-condition row repeats the fixed condition's run.")
    L.append("")
    L.append("**Host properties.** Some aircraft read properties that FlightGear provides and "
             "nothing in the aircraft defines, so JSBSim's `run_ic` stops (\"The property ... "
             "does not exist\"). At both conditions these are defined, with `--init-prop "
             "NAME=VALUE`, in ftma (its check and trim) and in JSBSim (the oracle creates them "
             "before `run_ic`):")
    L.append("")
    for name, (props, why) in sorted(HOST_PROPS.items(), key=lambda kv: kv[0].lower()):
        L.append(f"- `{name}`: " + ", ".join(f"`{k}`={_g(v)}" for k, v in props.items())
                 + f": {why}.")
    L.append("")
    L.append(f"Regenerate with `{REGEN}` (it writes this file and `docs/aircraft-support.json`, "
             "which holds the raw results; `--only A,B` re-runs a few aircraft and merges them in).")
    L.append("")
    L.append(f"- ftma: `{meta['ftma_version']}` (binary `{meta['ftma']}`, repository at "
             f"`{meta['git_head']}`)")
    L.append(f"- JSBSim: {meta['jsbsim_version']} (Python package, `{meta['python']}`)")
    L.append(f"- Date: {meta['date']}")
    for rr in meta.get("reruns", []):
        L.append(f"- Re-run with `--only` on {rr['date']}: {', '.join(rr['aircraft'])}")
    L.append("")
    L.append(f"**Summary:** {n} aircraft; ftma loads {len(loads)}.")
    L.append("")
    for c in CONDITIONS:
        L.append(f"- {summary_line(results, c)}")
    un = [r for r in results if r.get("untrimmed")]
    if un:
        L.append(f"- Flown untrimmed (rockets, which JSBSim cannot trim, and the F450 quadcopter): "
                 f"{len(un)} compared, {sum(1 for r in un if r['untrimmed'].get('match'))} match JSBSim.")
    L.append("")
    for c in CONDITIONS:
        L.append(f"## At {COND_TITLE[c]}")
        L.append("")
        table(L, results, c)
    if un:
        L.append("## Flown untrimmed: rockets and the quadcopter")
        L.append("")
        L.append("JSBSim's rocket engine (FGRocket) does not run while the integration is suspended, "
                 "which it is in `run_ic` and in every trim evaluation (the steady-state march "
                 "included): its thrust stays at its last value, zero on a fresh start, so the trim's "
                 "throttle has no effect and JSBSim's full trim of a rocket fails at any condition "
                 "(ftma models the same). Each rocket is therefore flown from its reset file's state, "
                 "untrimmed, in both programs (`compare_jsbsim.py --trim none`): engine 0's throttle "
                 "from 0 s (+0.1 at 15 s), the same elevator doublet, the same tolerances. The F450 "
                 "quadcopter, which the full trim cannot balance either, is flown the same way.")
        L.append("")
        L.append("| aircraft | condition | matches JSBSim | max Δh (ft) | max ΔMach | max Δα (deg) | max Δθ (deg) | reason when not |")
        L.append("|---|---|---|---|---|---|---|---|")
        for r in un:
            u = r["untrimmed"]
            c, why = UNTRIMMED[r["aircraft"]]
            d = u.get("max_diff") or {}
            cells = [fmt_num(d.get(k), 3) if k in d else "—" for k in FLY_TOL]
            reason = u.get("error") or ", ".join(u.get("failed_tolerances") or [])
            L.append(f"| `{r['aircraft']}` | {why} | {'**yes**' if u.get('match') else 'NO'} | "
                     + " | ".join(cells) + f" | {reason} |")
        L.append("")

    # most common unsupported features, counted once per aircraft
    feat = Counter()
    props = Counter()
    for r in results:
        if r.get("loads") is False:
            feat.update(r.get("features", {}).keys())
            fs = [feature_of(p["message"]) for p in (r.get("check") or {}).get("problems", [])]
            props.update(sorted(set(d for k, d in fs if k == "unknown property")))  # ties: name order
    eng = Counter()
    for r in results:
        if r.get("loads") is False and not any(k.startswith("unsupported engine type") for k in r.get("features", {})):
            eng.update(sorted(set(t for t in r.get("engine_types") or [] if t not in SUPPORTED_ENGINES)))
    nfail = sum(1 for r in results if r.get("loads") is False)
    L.append(f"## Most common reasons ftma does not load an aircraft ({nfail} aircraft)")
    L.append("")
    L.append("Each reason is counted once per aircraft. An aircraft can have several, so a count "
             "is how many aircraft that reason blocks, not necessarily on its own.")
    L.append("")
    for k, c in feat.most_common():
        if c < 2 and len(feat) > 12:
            continue
        extra = ""
        if k == "unknown property":
            top = ", ".join(f"`{p}` ({c2})" for p, c2 in props.most_common(5))
            extra = f"; the most frequent: {top}"
        L.append(f"- {k}: {c} aircraft{extra}")
    singles = [k for k, c in feat.items() if c < 2] if len(feat) > 12 else []
    if singles:
        L.append(f"- one aircraft each: {'; '.join(singles)}")
    if eng:
        L.append("- ftma's check stops at an unsupported thruster and never reads the engine file. "
                 "Behind those thrusters, the aircraft XML names these engine types, which ftma "
                 "does not support either (ftma supports "
                 + ", ".join(sorted(SUPPORTED_ENGINES)) + "): "
                 + ", ".join(f"<{t}> {c} aircraft" for t, c in eng.most_common()))
    L.append("")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(L))


# --------------------------------------------------------------------------
# main
# --------------------------------------------------------------------------


def portable(v, root: str, python: str, ftma: str | None = None):
    """`v` with the JSBSim root written as `$JSBSIM_ROOT`, the Python and ftma paths as their
    file names and compare_jsbsim.py's temporary folders as `$TMPDIR/...`, in every string
    (recursively through lists and dicts)."""
    if isinstance(v, str):
        if v == python:
            return os.path.basename(python)
        if root:
            v = v.replace(root.rstrip(os.sep), "$JSBSIM_ROOT")
        if ftma:
            v = v.replace(ftma, os.path.basename(ftma))
        if os.sep in python:
            v = v.replace(python, os.path.basename(python))
        return re.sub(r"\S*/ftma-cmp-[^/\s]+", "$TMPDIR/ftma-cmp-…", v)
    if isinstance(v, list):
        return [portable(x, root, python, ftma) for x in v]
    if isinstance(v, dict):
        return {k: portable(x, root, python, ftma) for k, x in v.items()}
    return v


def upgrade_row(r: dict) -> dict:
    """A row of the survey before it had two conditions: its results are the fixed
    condition's; its own condition was not run."""
    if "fixed" in r:
        return r
    keys = set(new_group({})) | {"seconds"}
    g = {k: r.pop(k) for k in list(r) if k in keys}
    g["condition"] = dict(FIXED)
    r["timeout"] = g.get("timeout") if r.get("loads") is None else None
    r["fixed"], r["own"] = g, None
    return r


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ftma", default=os.path.join(REPO, "target", "release", "ftma"))
    ap.add_argument("--python", default=sys.executable, help="Python with jsbsim installed")
    ap.add_argument("--jobs", type=int, default=2, help="aircraft run at once (default 2)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per aircraft and condition, all stages (default 60)")
    ap.add_argument("--out-md", default=os.path.join(REPO, "docs", "aircraft-support.md"))
    ap.add_argument("--out-json", default=os.path.join(REPO, "docs", "aircraft-support.json"))
    ap.add_argument("--only", help="comma-separated aircraft names (merged into an existing --out-json)")
    a = ap.parse_args()
    a.ftma = os.path.abspath(a.ftma)
    a.python = os.path.abspath(a.python) if os.sep in a.python else a.python
    if not os.access(a.ftma, os.X_OK):
        print(f"survey: ftma binary {a.ftma!r} not found or not executable", file=sys.stderr)
        return 2
    env = dict(os.environ)
    env.setdefault("FTMA_PYTHON", a.python)

    p = subprocess.run([a.python, "-c", "import jsbsim,os; print(jsbsim.__version__); "
                        "print(os.environ.get('JSBSIM_ROOT') or jsbsim.get_default_root_dir())"],
                       capture_output=True, text=True, env=env)
    if p.returncode != 0:
        print(f"survey: {a.python} cannot import jsbsim: {p.stderr.strip()}", file=sys.stderr)
        return 2
    jsbsim_version, root = p.stdout.split("\n")[:2]
    root = os.path.abspath(root)
    base = os.path.join(root, "aircraft")
    names = sorted((n for n in os.listdir(base) if os.path.isfile(os.path.join(base, n, n + ".xml"))),
                   key=str.lower)
    if a.only:
        want = [x.strip() for x in a.only.split(",") if x.strip()]
        bad = [x for x in want if x not in names]
        if bad:
            print(f"survey: unknown aircraft {', '.join(bad)} (known: {', '.join(names)})", file=sys.stderr)
            return 2
        names = [n for n in names if n in want]
    fv = subprocess.run([a.ftma, "--version"], capture_output=True, text=True).stdout.strip()
    gh = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    # a binary outside the repository is named by its file name only (no path of this machine)
    meta = {"date": now_iso(), "ftma": os.path.relpath(a.ftma, REPO) if a.ftma.startswith(REPO + os.sep)
            else os.path.basename(a.ftma),
            "ftma_version": fv, "git_head": (gh.stdout.strip() or "unknown") + (" + local changes" if dirty else ""),
            "jsbsim_version": jsbsim_version.strip(), "jsbsim_root": root, "python": a.python,
            "altitude_ft": float(ALT_FT), "mach": float(MACH), "timeout_s": a.timeout,
            "jobs": max(1, a.jobs), "trim_tol": TRIM_TOL, "fly_tol": FLY_TOL,
            "conditions": {"fixed": FIXED, "stated": STATED,
                           "overrides": {k: {**c, "reason": why} for k, (c, why) in OVERRIDES.items()},
                           "host_props": {k: {"props": p, "reason": why}
                                          for k, (p, why) in HOST_PROPS.items()}},
            "reruns": []}

    print(f"survey: {len(names)} aircraft, {meta['jobs']} jobs, {a.timeout:g} s each per condition",
          file=sys.stderr)

    def one(n):
        r = survey_one(n, a, root, env)
        print(f"survey: {n}: loads={yn(r['loads'])} " + " ".join(
              f"{c}[{r[c]['condition']['text']}]: ftma_trims={yn(r[c]['ftma_trims'])} "
              f"jsbsim_trims={yn(r[c]['jsbsim_trims'])} match={match_cell(r[c]).strip('*')}"
              for c in CONDITIONS) + f" ({r['seconds']} s)", file=sys.stderr, flush=True)
        return r

    with ThreadPoolExecutor(max_workers=meta["jobs"]) as pool:
        results = list(pool.map(one, names))

    if a.only and os.path.isfile(a.out_json):
        with open(a.out_json, encoding="utf-8") as f:
            old = json.load(f)
        byname = {r["aircraft"]: upgrade_row(r) for r in old.get("results", [])}
        byname.update({r["aircraft"]: r for r in results})
        results = sorted(byname.values(), key=lambda r: r["aircraft"].lower())
        reruns = old.get("meta", {}).get("reruns", []) + [{"date": meta["date"], "aircraft": names,
                                                           "ftma_version": fv, "git_head": meta["git_head"]}]
        meta = {**meta, **old.get("meta", {}), "conditions": meta["conditions"], "reruns": reruns}

    # Committed files hold no path of this machine: the JSBSim root and the Python that
    # found it are written as placeholders.
    meta, results = portable(meta, root, a.python, a.ftma), portable(results, root, a.python, a.ftma)
    os.makedirs(os.path.dirname(os.path.abspath(a.out_json)), exist_ok=True)
    with open(a.out_json, "w", encoding="utf-8") as f:
        json.dump({"meta": meta, "results": results}, f, indent=1, ensure_ascii=False, allow_nan=False)
        f.write("\n")
    write_md(a.out_md, meta, results)
    print(f"survey: wrote {a.out_md} and {a.out_json}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
