"""ftma.Fleet against `ftma fly` (bit for bit on the CPU) and its handling of bad input.

The JSBSim aircraft come from $JSBSIM_ROOT (scripts/test.sh sets it from the oracle venv's
jsbsim package); the `ftma` binary is conftest.py's.
"""

import csv
import subprocess

import numpy as np
import pytest

import ftma
from conftest import FTMA_BIN, needs_binary, needs_jsbsim

RECORD = ["position/h-sl-ft", "velocities/mach", "aero/alpha-deg", "attitude/theta-deg",
          "velocities/q-rad_sec", "propulsion/engine/engine-rpm", "propulsion/engine/thrust-lbs"]
# (t in s, elevator, throttle): a doublet and a throttle step, at multiples of 1/120 s.
CONTROLS = [(0.0, 0.0, 0.6), (0.5, -0.05, 0.6), (1.0, 0.05, 0.6), (1.5, 0.0, 0.7)]
DURATION_S = 3.0



@needs_jsbsim
@needs_binary
def test_a_fleet_flies_bit_for_bit_as_ftma_fly(tmp_path):
    controls = tmp_path / "controls.csv"
    with open(controls, "w") as f:
        f.write("t,fcs/elevator-cmd-norm,fcs/throttle-cmd-norm\n")
        for t, e, th in CONTROLS:
            f.write(f"{t},{e},{th}\n")
    out = tmp_path / "fly.csv"
    subprocess.run([FTMA_BIN, "fly", "--aircraft", "c172p", "--altitude-ft", "2000", "--mach", "0.141",
                    "--backend", "cpu", "--duration", str(DURATION_S), "--controls", str(controls),
                    "--record", ",".join(RECORD), "--every", "12", "--out", str(out)], check=True,
                   capture_output=True)
    with open(out) as f:
        rows = list(csv.reader(f))
    assert rows[0][1:] == RECORD
    want = np.array([[float(x) for x in r[1:]] for r in rows[1:]], dtype=np.float32)

    fleet = ftma.Fleet("c172p", 3)
    fleet.trim(altitude_ft=2000, mach=0.141)
    got = [[fleet.get(p)[0] for p in RECORD]]
    frames = round(DURATION_S * 120)
    changes = {round(t * 120): (e, th) for t, e, th in CONTROLS}
    for k in range(frames):
        if k in changes:
            e, th = changes[k]
            fleet.set("fcs/elevator-cmd-norm", e)
            fleet.set("fcs/throttle-cmd-norm", th)
        fleet.step(1)
        if (k + 1) % 12 == 0:
            got.append([fleet.get(p)[0] for p in RECORD])
    got = np.array(got, dtype=np.float32)
    assert got.shape == want.shape
    differ = np.argwhere(got != want)
    assert differ.size == 0, f"first difference at row, column {differ[0]}: {got[tuple(differ[0])]} vs {want[tuple(differ[0])]}"
    # Every instance flew the same flight.
    for p in RECORD:
        v = fleet.get(p)
        assert np.all(v == v[0]), p


@needs_jsbsim
def test_a_bare_indexed_name_is_index_0_and_star_is_every_index():
    fleet = ftma.Fleet("global5000", 2)
    fleet.set("fcs/throttle-cmd-norm", 0.9)
    assert fleet.get("fcs/throttle-cmd-norm[0]").tolist() == pytest.approx([0.9, 0.9])
    assert fleet.get("fcs/throttle-cmd-norm[1]").tolist() != pytest.approx([0.9, 0.9])
    fleet.set("fcs/throttle-cmd-norm[*]", np.array([0.2, 0.3]))
    assert fleet.get("fcs/throttle-cmd-norm[1]").tolist() == pytest.approx([0.2, 0.3])


@needs_jsbsim
def test_bad_input_raises_and_leaves_the_fleet_usable():
    fleet = ftma.Fleet("c172p", 4)
    fleet.trim(altitude_ft=2000, mach=0.141)
    before = fleet.get("fcs/elevator-cmd-norm").copy()
    with pytest.raises(KeyError, match="no/such-property"):
        fleet.get("no/such-property")
    with pytest.raises(KeyError, match="no/such-property"):
        fleet.set("no/such-property", 1.0)
    with pytest.raises(ValueError, match="3 values for 4 instances"):
        fleet.set("fcs/elevator-cmd-norm", np.zeros(3))
    with pytest.raises(ValueError, match="not finite"):
        fleet.set("fcs/elevator-cmd-norm", np.array([0.0, np.nan, 0.0, 0.0]))
    with pytest.raises(TypeError, match="float32/float64"):
        fleet.set("fcs/elevator-cmd-norm", np.zeros(4, dtype=np.int64))
    with pytest.raises(ValueError, match="mode"):
        fleet.trim(mode="sideways")
    assert np.array_equal(fleet.get("fcs/elevator-cmd-norm"), before)
    fleet.step(12)
    assert fleet.diverged() == []
    assert np.all(np.isfinite(fleet.get("position/h-sl-ft")))


def test_a_missing_aircraft_raises_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="no-such-aircraft"):
        ftma.Fleet(str(tmp_path / "no-such-aircraft.xml"), 2)


def test_an_unknown_backend_or_an_empty_fleet_raises():
    with pytest.raises(ValueError, match="backend"):
        ftma.Fleet("c172p", 2, backend="tpu")
    with pytest.raises(ValueError, match="at least 1"):
        ftma.Fleet("c172p", 0)


@needs_jsbsim
def test_properties_and_shape():
    fleet = ftma.Fleet("c172p", 5)
    props = fleet.properties()
    assert "position/h-sl-ft" in props and "fcs/elevator-cmd-norm" in props
    assert len(fleet) == fleet.n == 5
    assert fleet.dt == pytest.approx(1 / 120)
    v = fleet.get("position/h-sl-ft")
    assert v.dtype == np.float64 and v.shape == (5,)


@needs_jsbsim
def test_a_restored_snapshot_flies_again_bit_for_bit():
    fleet = ftma.Fleet("c172p", 4)
    fleet.trim(altitude_ft=2000, mach=0.141)
    fleet.set("fcs/elevator-cmd-norm", np.array([-0.04, -0.02, 0.02, 0.04]))
    snap = fleet.snapshot()
    assert snap.dtype == np.float32 and snap.shape == (4, len(snap[0]))
    fleet.step(120)
    first = fleet.snapshot()
    assert not np.array_equal(first, snap)
    fleet.restore(snap)
    assert np.array_equal(fleet.snapshot(), snap)
    fleet.step(120)
    assert np.array_equal(fleet.snapshot(), first), "a restored fleet flies as before, bit for bit"
    # A mask restores some instances only.
    fleet.restore(snap, mask=np.array([False, True, False, False]))
    now = fleet.snapshot()
    assert np.array_equal(now[1], snap[1]) and np.array_equal(now[0], first[0])


@needs_jsbsim
def test_a_bad_snapshot_or_mask_raises_and_changes_nothing():
    fleet = ftma.Fleet("c172p", 3)
    snap = fleet.snapshot()
    fleet.step(12)
    after = fleet.snapshot()
    with pytest.raises(ValueError, match="shape"):
        fleet.restore(snap[:2])
    with pytest.raises(TypeError, match="float32"):
        fleet.restore(snap.astype(np.float64))
    with pytest.raises(ValueError, match="2 values for a fleet of 3"):
        fleet.restore(snap, mask=np.array([True, False]))
    with pytest.raises(TypeError, match="boolean"):
        fleet.restore(snap, mask=np.array([1, 0, 1]))
    assert np.array_equal(fleet.snapshot(), after)
