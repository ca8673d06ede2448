"""The plant's latched sign at state events in two C masters of the FMI 3.0 edition
(tests/c/fmi3_me_master.c, built here with the system C compiler against SUNDIALS CVODE,
Debian's libsundials-dev, which scripts/setup.sh installs), against FMPy's CVode on the FMI
2.0 edition (the same library bytes).

The case: the plant as Model Exchange from rest with the Case 2 disturbance (c_sig 0.1 on each
axis, a_d 1/2/3, a_I 0.1/0.2/0.3) and the constant command delta_dot_cmd = (0.05, -0.03, 0.02,
-0.01), 20 s. After the zero crossing of nu2[1] at 8.6118 s the roll rate oscillates about zero
with a growing amplitude: 376 sign changes, each a state event.

- "cvode" is fmusim's scheme (the Reference FMUs' simulator, fmusim/FMICVode.c and the Model
  Exchange loop of fmusim/fmusim_fmi3_me.c): it restarts CVODE after an event only when the
  FMU reports valuesOfContinuousStatesChanged or nominalsOfContinuousStatesChanged. The plant
  reports neither (no state jumps; FMI 2.0.4 and 3.0 require false then), so CVODE goes on
  from its internal time tn past the root with the history of the old right-hand side: the
  solution on (t_root, tn] keeps the old sign, and the next step fails its error test seven
  times (fmusim's "the error test failed repeatedly or with |h| = hmin"). That is fmusim's
  fault, not the latch's: the latch is right at that event (d[1] jumps by -2 c_sig there),
  and the toy model (two states, one latched sign, same scheme) fails the same way.
  "cvode-reinit" (the same master restarting CVODE after every event, as FMPy does) runs to
  20 s and agrees with FMPy.
- "left" is a fixed-step RK4 whose root finder returns the left end of the bracket (the state
  before the crossing, the indicator still on its old side) and treats a crossing in the first
  1e-12 s after an event as the one just handled. The latch must be decided from that state:
  with the look-ahead latch (fmu-plant physics::event_sign) every event that changes a sign
  changes it to the side the crossing goes to, and the run agrees with FMPy; with the latch of
  before (sign0(nu2) at the event state) it never changed a sign after the start, and nu2 at
  20 s was off by 0.13 rad/s.

Tolerances at 20 s (nu2 and q, max-norm per group), against FMPy at rtol 1e-10:
  CVODE masters at rtol 1e-8: 10 * e_F, e_F = |FMPy(1e-8) - FMPy(1e-10)| (an estimate of the
  1e-8 run's error, which dominates both);
  the RK4 master at h: 10 * (16/15 |L(h) - L(h/2)| + e_F) (RK4's Richardson estimate plus the
  reference's error bounded by the 1e-8 one's).
"""

import math
import shutil
import subprocess
import zipfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import fmu_helpers

MASTER_C = fmu_helpers.TESTS_PY_DIR.parent / "c" / "fmi3_me_master.c"
STOP, INTERVAL = 20.0, 0.01
C_SIG = [0.1, 0.1, 0.1]
STARTS = {"c_sig": C_SIG, "a_d": [1.0, 2.0, 3.0], "a_I": [0.1, 0.2, 0.3],
          "delta_dot_cmd": [0.05, -0.03, 0.02, -0.01]}
I_Q, I_NU2 = slice(3, 7), slice(10, 13)


@pytest.fixture(scope="module")
def master(tmp_path_factory):
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None or not Path("/usr/include/cvode/cvode.h").is_file():
        pytest.skip("needs a C compiler and SUNDIALS CVODE (libsundials-dev; scripts/setup.sh installs it)")
    exe = tmp_path_factory.mktemp("me_master") / "fmi3_me_master"
    cmd = [cc, "-O2", "-std=c11", "-D_DEFAULT_SOURCE", "-Wall", "-Wextra", "-Werror", "-o", str(exe), str(MASTER_C),
           "-lsundials_cvode", "-lsundials_nvecserial", "-lsundials_sunlinsoldense", "-lsundials_sunmatrixdense",
           "-ldl", "-lm"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, f"building the master failed:\n{r.stderr}"
    return exe


@pytest.fixture(scope="module")
def plant3(tmp_path_factory):
    """The unpacked FMI 3.0 plant: (library, instantiation token, start arguments, vr of d)."""
    fmu = fmu_helpers.require_fmu(fmu_helpers.FMU3_DIR / "AuvCmgPlant.fmu")
    d = tmp_path_factory.mktemp("plant3")
    with zipfile.ZipFile(fmu) as z:
        z.extractall(d)
    root = ET.parse(d / "modelDescription.xml").getroot()
    vr = {v.get("name"): v.get("valueReference") for v in root.find("ModelVariables")}
    starts = [f"{vr[n]}=" + ",".join(repr(x) for x in vals) for n, vals in STARTS.items()]
    lib = d / "binaries" / "x86_64-linux" / "AuvCmgPlant.so"
    if not lib.is_file():
        pytest.skip("the masters run the x86_64-linux library")
    return str(lib), root.get("instantiationToken"), starts, vr["d"]


def run(master, plant3, solver, tol_or_h):
    lib, token, starts, vr_d = plant3
    r = subprocess.run([str(master), lib, token, solver, repr(tol_or_h), repr(STOP), repr(INTERVAL), vr_d, *starts],
                       capture_output=True, text=True, timeout=600)
    return parse(r)


def parse(r):
    events = [list(map(float, l.split()[1:])) for l in r.stdout.splitlines() if l.startswith("E ")]
    x = [list(map(float, l.split()[1:])) for l in r.stdout.splitlines() if l.startswith("X ")]
    return {"rc": r.returncode, "stderr": r.stderr, "events": events,
            "t": x[0][0] if x else math.nan, "x": np.array(x[0][1:]) if x else None}


@pytest.fixture(scope="module")
def fmpy_ref():
    """FMPy's CVode on the FMI 2.0 edition: final nu2 and q at rtol 1e-8 and 1e-10, and the
    number of state events (samples recorded twice; the inputs are constant)."""
    fmpy = pytest.importorskip("fmpy")
    fmu = fmu_helpers.require_fmu(fmu_helpers.PLANT_FMU)
    sv = {f"{n}[{i + 1}]": v for n, vals in STARTS.items() for i, v in enumerate(vals)}
    names = [f"q[{k}]" for k in range(1, 5)] + [f"nu2[{k}]" for k in range(1, 4)]
    out = {}
    for rtol in (1e-8, 1e-10):
        r = fmpy.simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol,
                              stop_time=STOP, output_interval=INTERVAL, start_values=sv, output=names,
                              record_events=True)
        t = np.asarray(r["time"])
        assert t[-1] == STOP
        out[rtol] = {"q": np.array([r[n][-1] for n in names[:4]]), "nu2": np.array([r[n][-1] for n in names[4:]]),
                     "events": int(np.sum(t[1:] == t[:-1]))}
    out["e"] = {g: float(np.max(np.abs(out[1e-8][g] - out[1e-10][g]))) for g in ("q", "nu2")}
    return out


def groups(x):
    return {"q": x[I_Q], "nu2": x[I_NU2]}


def deviation(x, ref):
    return {g: float(np.max(np.abs(v - ref[g]))) for g, v in groups(x).items()}


def latch_changes(events, nz=3):
    """Per event line (t, z[nz], d before[nz], d after[nz]): the axes whose d changed, with the
    indicator at the event state and the jump."""
    out = []
    for e in events:
        t, z, before, after = e[0], e[1:1 + nz], e[1 + nz:1 + 2 * nz], e[1 + 2 * nz:1 + 3 * nz]
        out.append((t, [(k, z[k], after[k] - before[k]) for k in range(nz) if after[k] != before[k]]))
    return out


def test_fmusim_scheme_stops_after_a_right_latch(master, plant3):
    """fmusim's scheme stops at 8.63 s as fmusim does, at rtol 1e-8 and 1e-10, and the latch
    at the event before (nu2[1] crossing from + to - at 8.6118 s) went to the new side."""
    for rtol in (1e-8, 1e-10):
        r = run(master, plant3, "cvode", rtol)
        print(f"\nfmusim's scheme, rtol {rtol:g}: stopped at t = {r['t']:.6f} after {len(r['events'])} events")
        assert r["rc"] == 1 and "error test failed repeatedly" in r["stderr"], r["stderr"]
        assert 8.61 < r["t"] < 8.64
        t_last, moved = latch_changes(r["events"])[-1]
        assert abs(t_last - 8.6118) < 1e-3 and [k for k, _, _ in moved] == [0]
        _, z, jump = moved[0]
        assert z <= 0.0 and abs(jump + 2 * C_SIG[0]) < 1e-12, (z, jump)


def test_toy_model_fails_the_same_way(master):
    """The toy model (x1' = x2, x2' = -x1 + 0.5 s, s the latched sign of x2): fmusim's scheme
    stops after its first event at rtol 1e-8 and 1e-10 with the same CVODE error; restarting
    CVODE after every event, it runs to 20 s, and its two tolerances agree."""
    def toy(solver, rtol):
        return parse(subprocess.run([str(master), "toy", "-", solver, repr(rtol), repr(STOP), repr(INTERVAL), "0"],
                                    capture_output=True, text=True, timeout=60))
    for rtol in (1e-8, 1e-10):
        r = toy("cvode", rtol)
        assert r["rc"] == 1 and "error test failed repeatedly" in r["stderr"], r["stderr"]
        assert len(r["events"]) == 1 and 2.0 < r["t"] < 2.1
    a, b = toy("cvode-reinit", 1e-8), toy("cvode-reinit", 1e-10)
    assert a["rc"] == b["rc"] == 0 and a["t"] == b["t"] == STOP
    assert len(a["events"]) == len(b["events"]) == 6
    assert np.max(np.abs(a["x"] - b["x"])) < 1e-5, a["x"] - b["x"]


def test_fmusim_scheme_restarted_after_every_event_agrees_with_fmpy(master, plant3, fmpy_ref):
    r = run(master, plant3, "cvode-reinit", 1e-8)
    assert r["rc"] == 0 and r["t"] == STOP, r["stderr"]
    dev = deviation(r["x"], fmpy_ref[1e-10])
    tol = {g: 10 * fmpy_ref["e"][g] for g in dev}
    print(f"\nCVODE restarted at events, rtol 1e-8: {len(r['events'])} events (FMPy "
          f"{fmpy_ref[1e-8]['events']}); |x - FMPy(1e-10)| {dev}, tolerance {tol}")
    assert len(r["events"]) == fmpy_ref[1e-8]["events"]
    assert all(dev[g] <= tol[g] for g in dev), (dev, tol)


def test_left_end_root_finder_gets_the_right_latch(master, plant3, fmpy_ref):
    """Every event of the left-end master is at a state before the crossing (the indicator of
    the axis still on its old side, |nu2| <= 1e-9), and every latch change there goes to the
    other side (d jumps by 2 c_sig against the indicator's sign); the further events (a crossing
    seen again more than 1e-12 s after its event) change nothing: no chattering. At 20 s it
    agrees with FMPy."""
    runs = {h: run(master, plant3, "left", h) for h in (1e-3, 5e-4)}
    for h, r in runs.items():
        assert r["rc"] == 0 and r["t"] == STOP, r["stderr"]
        changes = latch_changes(r["events"])
        changed = [c for c in changes if c[1]]
        print(f"\nleft-end RK4 h = {h:g}: {len(changes)} events, {len(changed)} changed a sign")
        assert len(changed) == fmpy_ref[1e-8]["events"]
        assert len(changed) < len(changes), "no event at a state before the crossing was seen twice"
        for t, moved in changed:
            for k, z, jump in moved:
                assert abs(z) <= 1e-9 and z != 0.0, (t, k, z)
                assert abs(abs(jump) - 2 * C_SIG[k]) < 1e-12 and jump * z < 0, (t, k, z, jump)
    e_l = {g: 16 / 15 * v for g, v in deviation(runs[1e-3]["x"], groups(runs[5e-4]["x"])).items()}
    dev = deviation(runs[1e-3]["x"], fmpy_ref[1e-10])
    tol = {g: 10 * (e_l[g] + fmpy_ref["e"][g]) for g in dev}
    print(f"  |L(1e-3) - FMPy(1e-10)| {dev}, RK4 estimate {e_l}, tolerance {tol}")
    assert all(dev[g] <= tol[g] for g in dev), (dev, tol)
