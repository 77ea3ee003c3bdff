#!/usr/bin/env python3
"""Survey every JSBSim aircraft: does ftma load it, trim it, and fly it like JSBSim?

For each ROOT/aircraft/NAME/NAME.xml (ROOT = the jsbsim package's data, or $JSBSIM_ROOT):

1. `ftma aircraft check NAME`: loads yes/no; the problems it lists are grouped into reasons.
2. The full trim at 8,000 ft / Mach 0.6 in ftma (`ftma trim --json`, only when it loads) and in
   JSBSim (`jsbsim_oracle.py trim --json`, for every aircraft).
3. When both trim: `compare_jsbsim.py` (30 s with an elevator doublet and a throttle step) and
   its pass/fail against the flight-dynamics tolerances, with the largest differences.

Each aircraft has one time budget (--timeout, shared by its stages); at most --jobs aircraft
run at once. Writes docs/aircraft-support.md (a table) and docs/aircraft-support.json (raw).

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
# engine types from the XML (ftma's check stops at an unsupported thruster, so a piston
# engine behind a <propeller> is never reported by it)
# --------------------------------------------------------------------------


def engine_types(root: str, name: str) -> list[str]:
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
        for d in ("Engines", "engine", "Engine", os.path.join("..", "..", "engine")):
            path = os.path.join(folder, d, f + ".xml")
            if os.path.isfile(path):
                try:
                    out.append(ET.parse(path).getroot().tag)
                except (ET.ParseError, OSError):
                    out.append("unreadable")
                break
        else:
            out.append("not found")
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


def survey_one(name: str, a, root: str, env: dict) -> dict:
    t0 = time.monotonic()
    deadline = t0 + a.timeout
    ic = ["--aircraft", name, "--altitude-ft", ALT_FT, "--mach", MACH]
    r: dict = {"aircraft": name, "loads": None, "check": None, "reason_load": None,
               "features": {}, "engine_types": engine_types(root, name),
               "ftma_trims": None, "ftma_trim": None, "ftma_trim_error": None,
               "jsbsim_trims": None, "jsbsim_loads": None, "jsbsim_trim": None,
               "jsbsim_trim_error": None, "compared": False, "match": None, "compare": None,
               "compare_error": None, "max_diff": None, "failed_tolerances": [],
               "timeout": None, "run_at": now_iso()}
    stage = "check"
    try:
        rc, so, se = run([a.ftma, "aircraft", "check", name], deadline, env)
        chk = parse_check(rc, so, se)
        r["check"] = chk
        r["loads"] = chk["loads"]
        if not chk["loads"]:
            g = group_features(chk["problems"])
            r["features"] = {k: len(v) for k, v in g.items()}
            r["reason_load"] = reason_from_features(g) or chk["error_tail"]

        stage = "jsbsim trim"
        rc, so, se = run([a.python, ORACLE, "trim", *ic, "--json"], deadline, env)
        if rc == 0:
            r["jsbsim_loads"] = r["jsbsim_trims"] = True
            r["jsbsim_trim"] = json.loads(so)
        else:
            r["jsbsim_trims"] = False
            r["jsbsim_loads"] = rc != 4  # 4 = not found / failed to load or initialise
            r["jsbsim_trim_error"] = f"exit {rc}: {trim_error(se, so)}"

        if r["loads"]:
            stage = "ftma trim"
            rc, so, se = run([a.ftma, "trim", *ic, "--json"], deadline, env)
            if rc == 0:
                r["ftma_trims"] = True
                r["ftma_trim"] = json.loads(so)
            else:
                r["ftma_trims"] = False
                r["ftma_trim_error"] = f"exit {rc}: {trim_error(se, so)}"

        if r["ftma_trims"] and r["jsbsim_trims"]:
            stage = "compare"
            r["compared"] = True
            rc, so, se = run([a.python, COMPARE, "--aircraft", name, "--ftma", a.ftma,
                              "--python", a.python, "--altitude-ft", ALT_FT, "--mach", MACH],
                             deadline, env)
            out = None
            for ln in so.splitlines():
                if ln.strip().startswith("{"):
                    out = json.loads(ln)
            r["compare"] = out
            if out is None or "fly" not in out or "pass" not in out:
                r["compare_error"] = (out or {}).get("error") or f"exit {rc}: {last_lines(se, 2)}"
            else:
                r["match"] = bool(out["pass"])
                fly, trim = out["fly"], out["trim"]["diff"]
                r["max_diff"] = {**{k: fly[k]["max_abs_diff"] for k in FLY_TOL},
                                 **{f"trim_{k}": trim[k] for k in TRIM_TOL}}
                failed = [f"trim_{k}" for k in TRIM_TOL if not trim[k] <= TRIM_TOL[k]]
                failed += [k for k in FLY_TOL if not fly[k]["max_abs_diff"] <= FLY_TOL[k]]
                if out["rows"][0] != out["rows"][1]:
                    failed.append("rows")
                r["failed_tolerances"] = failed
    except Timeout:
        r["timeout"] = f"timed out after {a.timeout:g} s in {stage}"
        if stage == "compare":
            r["compare_error"] = r["timeout"]
    except Exception as e:  # a bad JSON line, a missing binary: record it, go on
        r["timeout"] = None
        r[{"check": "reason_load", "jsbsim trim": "jsbsim_trim_error", "ftma trim": "ftma_trim_error",
           "compare": "compare_error"}[stage]] = f"survey error in {stage}: {type(e).__name__}: {e}"
    r["seconds"] = round(time.monotonic() - t0, 2)
    return finite(r)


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


def reason(r: dict) -> str:
    if r.get("timeout") and r.get("loads") is None:
        return r["timeout"]
    if r.get("loads") is False:
        s = r.get("reason_load") or "check failed"
        others = sorted(set(t for t in r.get("engine_types") or [] if t != "turbine_engine"))
        if others and not any(k.startswith("unsupported engine type") for k in r.get("features", {})):
            s += f" (engine: {', '.join('<' + t + '>' for t in others)}, not checked past the thruster)"
        return s
    parts = []
    if r.get("ftma_trims") is False:
        parts.append(f"ftma trim: {short_trim_error(r['ftma_trim_error'])}")
    if r.get("jsbsim_trims") is False:
        parts.append(f"JSBSim trim: {short_trim_error(r['jsbsim_trim_error'])}")
    if r.get("compare_error"):
        parts.append(f"compare: {r['compare_error']}")
    if r.get("match") is False:
        parts.append("; ".join(tol_text(k, (r["max_diff"] or {}).get(k)) for k in r["failed_tolerances"]))
    if r.get("timeout") and r["timeout"] not in " ".join(parts):
        parts.append(r["timeout"])
    return "; ".join(parts)


def match_cell(r: dict) -> str:
    if not r.get("compared"):
        return "—"
    if r.get("match") is None:
        return "error"
    return "**yes**" if r["match"] else "**NO**"


# Explanations of results that the numbers alone do not give (checked by hand).
NOTES = {
    "XB-70": "an unstable airframe at this condition: after the doublet both ftma and JSBSim "
    "pitch up and depart (α above 50°), ftma near 12 s and JSBSim near 15 s. Until 9 s the two "
    "agree to 1e-4° in α; from there the divergence grows with an e-folding time of about 0.3 s, "
    "so any f32/f64 rounding difference decides the departure time. The trims agree (Δα 1.6e-5°).",
}


def write_md(path: str, meta: dict, results: list[dict]) -> None:
    L = []
    n = len(results)
    loads = [r for r in results if r.get("loads")]
    ftrim = [r for r in loads if r.get("ftma_trims")]
    jtrim = [r for r in results if r.get("jsbsim_trims")]
    jtrim_loaded = [r for r in loads if r.get("jsbsim_trims")]
    both = [r for r in results if r.get("compared")]
    match = [r for r in both if r.get("match")]
    nomatch = [r for r in both if r.get("match") is False]
    err = [r for r in both if r.get("match") is None]
    fonly = [r for r in loads if r.get("jsbsim_trims") and r.get("ftma_trims") is False]
    tmo = [r for r in results if r.get("timeout")]

    L.append("# Aircraft support: ftma against JSBSim")
    L.append("")
    L.append(f"Every aircraft `NAME` with `aircraft/NAME/NAME.xml` under the JSBSim root "
             f"(`{meta['jsbsim_root']}`) was run through `ftma aircraft check NAME`. An aircraft "
             f"ftma loads then gets a full trim at {int(ALT_FT):,} ft / Mach {MACH} "
             "(`ftma trim --json`). The same trim runs in JSBSim for every aircraft "
             "(`scripts/jsbsim_oracle.py trim --json`). Where both trim, "
             "`scripts/compare_jsbsim.py` flies 30 s in both, with an elevator doublet "
             "(−0.05/+0.05 at 5–7 s) and a throttle step (+0.1 at 15 s), and checks the "
             "tolerances: trim α "
             f"{TRIM_TOL['alpha_deg']:g}°, throttle {TRIM_TOL['throttle']:g} and pitch trim "
             f"{TRIM_TOL['pitch_trim']:g}; in flight, altitude {FLY_TOL['position/h-sl-ft']:g} ft, "
             f"Mach {FLY_TOL['velocities/mach']:g}, α {FLY_TOL['aero/alpha-deg']:g}° and θ "
             f"{FLY_TOL['attitude/theta-deg']:g}°. Each aircraft has a {meta['timeout_s']:g} s "
             f"budget, and at most {meta['jobs']} run at once. The Δ columns give the largest "
             "absolute difference over the 30 s flight.")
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
    L.append("| aircraft | loads | ftma trims | JSBSim trims | matches JSBSim | max Δh (ft) | "
             "max ΔMach | max Δα (deg) | max Δθ (deg) | reason when not |")
    L.append("|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        md = r.get("max_diff") or {}
        j = yn(r.get("jsbsim_trims"))
        if r.get("jsbsim_loads") is False:
            j = "no (fails to load)"
        L.append("| " + " | ".join([
            f"`{r['aircraft']}`", yn(r.get("loads")), yn(r.get("ftma_trims")), j, match_cell(r),
            fmt_num(md.get("position/h-sl-ft"), 3), fmt_num(md.get("velocities/mach"), 5),
            fmt_num(md.get("aero/alpha-deg"), 4), fmt_num(md.get("attitude/theta-deg"), 4),
            md_escape(shorten(reason(r))),
        ]) + " |")
    L.append("")
    L.append(f"**Summary:** {n} aircraft; ftma loads {len(loads)}; of those, ftma trims "
             f"{len(ftrim)} and JSBSim trims {len(jtrim_loaded)} (JSBSim trims {len(jtrim)} of "
             f"all {n}); both trim {len(both)}; {len(match)} match JSBSim, {len(nomatch)} do not"
             + (f", {len(err)} comparison errors" if err else "")
             + f"; ftma fails to trim where JSBSim trims: {len(fonly)}"
             + (f"; timeouts: {len(tmo)}" if tmo else "") + ".")
    L.append("")
    for name, note in NOTES.items():
        if any(r.get("name") == name or r.get("aircraft") == name for r in results):
            L.append(f"- `{name}`: {note}")
    if NOTES:
        L.append("")

    # most common unsupported features, counted once per aircraft
    feat = Counter()
    props = Counter()
    for r in results:
        if r.get("loads") is False:
            feat.update(r.get("features", {}).keys())
            fs = [feature_of(p["message"]) for p in (r.get("check") or {}).get("problems", [])]
            props.update(set(d for k, d in fs if k == "unknown property"))
    eng = Counter()
    for r in results:
        if r.get("loads") is False and not any(k.startswith("unsupported engine type") for k in r.get("features", {})):
            eng.update(set(t for t in r.get("engine_types") or [] if t != "turbine_engine"))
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
                 "does not support either (ftma supports only turbine_engine): "
                 + ", ".join(f"<{t}> {c} aircraft" for t, c in eng.most_common()))
    L.append("")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(L))


# --------------------------------------------------------------------------
# main
# --------------------------------------------------------------------------


def portable(v, root: str, python: str):
    """`v` with the JSBSim root written as `$JSBSIM_ROOT` and the Python path as its file name,
    in every string (recursively through lists and dicts)."""
    if isinstance(v, str):
        if v == python:
            return os.path.basename(python)
        return v.replace(root.rstrip(os.sep), "$JSBSIM_ROOT") if root else v
    if isinstance(v, list):
        return [portable(x, root, python) for x in v]
    if isinstance(v, dict):
        return {k: portable(x, root, python) for k, x in v.items()}
    return v


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ftma", default=os.path.join(REPO, "target", "release", "ftma"))
    ap.add_argument("--python", default=sys.executable, help="Python with jsbsim installed")
    ap.add_argument("--jobs", type=int, default=2, help="aircraft run at once (default 2)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per aircraft, all stages (default 60)")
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
    meta = {"date": now_iso(), "ftma": a.ftma if not a.ftma.startswith(REPO + os.sep) else os.path.relpath(a.ftma, REPO),
            "ftma_version": fv, "git_head": (gh.stdout.strip() or "unknown") + (" + local changes" if dirty else ""),
            "jsbsim_version": jsbsim_version.strip(), "jsbsim_root": root, "python": a.python,
            "altitude_ft": float(ALT_FT), "mach": float(MACH), "timeout_s": a.timeout,
            "jobs": max(1, a.jobs), "trim_tol": TRIM_TOL, "fly_tol": FLY_TOL, "reruns": []}

    print(f"survey: {len(names)} aircraft, {meta['jobs']} jobs, {a.timeout:g} s each", file=sys.stderr)

    def one(n):
        r = survey_one(n, a, root, env)
        print(f"survey: {n}: loads={yn(r['loads'])} ftma_trims={yn(r['ftma_trims'])} "
              f"jsbsim_trims={yn(r['jsbsim_trims'])} match={match_cell(r).strip('*')} ({r['seconds']} s)",
              file=sys.stderr, flush=True)
        return r

    with ThreadPoolExecutor(max_workers=meta["jobs"]) as pool:
        results = list(pool.map(one, names))

    if a.only and os.path.isfile(a.out_json):
        with open(a.out_json, encoding="utf-8") as f:
            old = json.load(f)
        byname = {r["aircraft"]: r for r in old.get("results", [])}
        byname.update({r["aircraft"]: r for r in results})
        results = sorted(byname.values(), key=lambda r: r["aircraft"].lower())
        reruns = old.get("meta", {}).get("reruns", []) + [{"date": meta["date"], "aircraft": names,
                                                           "ftma_version": fv, "git_head": meta["git_head"]}]
        meta = {**old.get("meta", meta), "reruns": reruns}

    # Committed files hold no path of this machine: the JSBSim root and the Python that
    # found it are written as placeholders.
    meta, results = portable(meta, root, a.python), portable(results, root, a.python)
    os.makedirs(os.path.dirname(os.path.abspath(a.out_json)), exist_ok=True)
    with open(a.out_json, "w", encoding="utf-8") as f:
        json.dump({"meta": meta, "results": results}, f, indent=1, ensure_ascii=False, allow_nan=False)
        f.write("\n")
    write_md(a.out_md, meta, results)
    print(f"survey: wrote {a.out_md} and {a.out_json}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
