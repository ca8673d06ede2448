"""fmi-sim 0.7.0 (crates.io, the rust-fmi project's simulator, on fmi 0.8), installed by
`bash scripts/fmi-sim.sh` into <target>/tools/fmi-sim; a missing binary fails every test here.
Not collected by the suite (the name does not start with test_): building fmi-sim takes
about 20 minutes of CI's 90. Run: `bash scripts/fmi-sim.sh && .venv/bin/python -m pytest
tests/python/fmi_sim_check.py`.

FMI 3.0 editions: fmi-sim cannot run them, for two reasons in fmi-sim's own stack, pinned by
`test_fmi3_archives_are_refused` (it fails once a release runs them, and is then to become a
comparison like the FMI 2.0 ones below):

1. the model description does not parse: fmi-schema 0.8.0 (the newest) reads `<Float64>`
   variables strictly and its `FmiFloat64` has no `unit`, `displayUnit`, `nominal` fields
   (`impl_float_type!` in fmi-schema-0.8.0/src/fmi3/variable/mod.rs; its `Float64Type`
   in fmi3/type.rs has them), attributes FMI 3.0 allows on variables
   (fmi3Variable.xsd, fmi3RealVariableAttributes) and fmpy's schema validation accepts:
   `unknown field "unit" in element "FmiFloat64"`;
2. on a diagnostic copy of the archive with those three attributes removed, fmi-sim reads
   every output with a one-value buffer (`impl_recorder!` in
   fmi-sim-0.7.0/src/sim/fmi3/io.rs: `get_float64(&[vr], &mut [value])`), which the FMU
   refuses for an array (`fmi3GetFloat64: nValues = 1, but the 1 value references name 3
   values`), so no FMU with array outputs runs in it.

FMI 2.0 editions, compared with the FMI 3.0 editions in fmpy (which tests/python/
test_fmi3_masters.py shows equal to the FMI 2.0 ones to the bit) and with a hand-written
FMU2Slave loop making fmi-sim's calls:

- the plant in Co-Simulation on the gimbal-rate profile (inputs.py, quantized to multiples of
  2^-30 so that fmi-sim's linear interpolation, `v0 + 1.0 * (v1 - v0)` at a row's time, is
  exact and it applies the CSV's values), 20 s at h = 10 ms: equal to the bit to the
  FMU2Slave loop with `doStep(t_i, h)` (fmi-sim's step: `output_interval`), and to fmpy's
  `simulate_fmu` of the FMI 3.0 edition within 1e-12 of each column's max(1, max |value|)
  (the bound of test_simulate_fmu_inputs.py; measured 1.7e-13): fmpy passes
  `(i+1) h - i h`, an ulp off h at most steps (test_simulate_fmu_inputs.py);
- the controller in Co-Simulation on the FMI 2.0 plant's measurement (quantized the same
  way), 20 s at h = 10 ms: equal to the bit to the FMU2Slave loop;
- the plant in Model Exchange with fmi-sim's forward Euler (its step is the output interval,
  1 ms), started with rates nu2_0 = (0.05, -0.03, 0.02), 5 s: on the output grid equal to the
  bit to fmpy's forward Euler of the FMI 3.0 edition (the same update `x + h dx`). fmi-sim
  starts its event detection from z = 0 and so reports one spurious state event at the first
  step (one extra row at t = 1 ms); the event iteration changes nothing with the Case 1
  parameters (the latched signs enter only through c_sig = 0).
"""

import os
import re
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

import fmu_helpers as fh
from inputs import gimbal_profile
from auvcmg import editions, loop

SCRIPT = fh.REPO_ROOT / "scripts" / "fmi-sim.sh"
H, STOP = 0.01, 20.0
ME_H, ME_STOP = 0.001, 5.0
ME_START = {"nu2_0[1]": 0.05, "nu2_0[2]": -0.03, "nu2_0[3]": 0.02}
QUANTUM = 2.0 ** -30
TOL = 1e-12
UNIT_ERROR = 'unknown field "unit" in element "FmiFloat64"'
ARRAY_ERROR = "fmi3GetFloat64: nValues = 1, but the 1 value references name"


def _target():
    t = Path(os.environ.get("CARGO_TARGET_DIR") or fh.REPO_ROOT / "target")
    return t if t.is_absolute() else fh.REPO_ROOT / t


@pytest.fixture(scope="module")
def fmi_sim():
    """The installed binary; fails (never skips) when scripts/fmi-sim.sh has not installed it."""
    path = _target() / "tools" / "fmi-sim" / "bin" / "fmi-sim"
    if not path.is_file():
        pytest.fail(f"{path} not found: install it with `bash {SCRIPT.relative_to(fh.REPO_ROOT)}` "
                    "(scripts/test.sh does before pytest)", pytrace=False)
    listed = subprocess.run(["cargo", "install", "--list", "--root", str(path.parents[1])],
                            capture_output=True, text=True)
    assert "fmi-sim v0.7.0:" in listed.stdout, f"not fmi-sim 0.7.0: {listed.stdout}{listed.stderr}"
    return str(path)


def _run(fmi_sim, model, out, interface, *args, inputs=None, init=None):
    cmd = [fmi_sim, "--model", str(model), "-o", str(out)]
    if inputs is not None:
        cmd += ["-i", str(inputs)]
    cmd += [interface, *args]
    for k, v in (init or {}).items():
        cmd += ["--init-values", f"{k}={v!r}"]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=dict(os.environ, RUST_BACKTRACE="0"))


def _read(path):
    return np.genfromtxt(path, delimiter=",", names=True, deletechars="", dtype=np.float64)


def _write_csv(path, table: np.ndarray):
    with open(path, "w", newline="\n") as f:
        f.write(",".join(table.dtype.names) + "\n")
        for row in table:
            f.write(",".join(repr(float(x)) for x in row) + "\n")


def _quantized(table: np.ndarray) -> np.ndarray:
    out = table.copy()
    for n in out.dtype.names[1:]:
        out[n] = np.round(out[n] / QUANTUM) * QUANTUM
    return out


def _assert_bits(fs, ref, names, what):
    bad = [n for n in names if not np.array_equal(np.asarray(fs[n]).view(np.uint64),
                                                  np.ascontiguousarray(ref[n], dtype=np.float64).view(np.uint64))]
    assert not bad, f"{what}: {len(bad)} of {len(names)} columns differ: {bad[:8]}"
    return len(names) * len(fs)


def _diagnostic_copy(src: Path, dst: Path):
    """The archive with `unit`, `displayUnit`, `nominal` removed from its Float64 variables
    (blocker 1 of the module doc), to show blocker 2; never a result."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == "modelDescription.xml":
                xml = data.decode("utf-8")
                xml = re.sub(r"<Float64\b[^>]*>",
                             lambda m: re.sub(r'\s(?:unit|displayUnit|nominal)="[^"]*"', "", m.group(0)), xml)
                data = xml.encode("utf-8")
            zout.writestr(item, data)


@pytest.mark.parametrize("name, interface", [("AuvCmgPlant", "co-simulation"), ("AuvCmgPlant", "model-exchange"),
                                             ("FtcesoSmcController", "co-simulation")])
def test_fmi3_archives_are_refused(fmi_sim, tmp_path, name, interface):
    fmu3 = fh.require_fmu(fh.FMU3_DIR / f"{name}.fmu")
    r = _run(fmi_sim, fmu3, tmp_path / "out.csv", interface, "--output-interval", "0.01", "-s", "0", "-f", "0.1")
    assert r.returncode != 0 and UNIT_ERROR in r.stderr, (
        f"fmi-sim on {fmu3.name} ({interface}) no longer fails with {UNIT_ERROR!r}: rc {r.returncode}\n{r.stderr[-2000:]}"
        "\nIf it ran, replace this test by a comparison with fmpy (module doc).")
    copy = tmp_path / f"{name}.fmu"
    _diagnostic_copy(fmu3, copy)
    # fmi-sim logs the FMU's messages through flexi_logger, filtered by RUST_LOG
    r = subprocess.run([fmi_sim, "--model", str(copy), "-o", str(tmp_path / "out2.csv"), interface,
                        "--output-interval", "0.01", "-s", "0", "-f", "0.1"],
                       capture_output=True, text=True, timeout=600,
                       env=dict(os.environ, RUST_BACKTRACE="0", RUST_LOG="error"))
    assert r.returncode != 0 and ARRAY_ERROR in r.stdout + r.stderr, (
        f"fmi-sim on the diagnostic copy of {fmu3.name} ({interface}) no longer fails reading an array output: "
        f"rc {r.returncode}\n{(r.stdout + r.stderr)[-2000:]}")


def _slave_loop(fmu, n, table, outputs):
    names = list(table.dtype.names[1:])
    rows = np.stack([table[c] for c in names], axis=1)
    return fh.run_slave_loop(fmu, H, n, names, rows, outputs=outputs, step_sizes="fixed")


def test_fmi2_plant_cs_equals_slave_loop_and_fmpy_fmi3(fmi_sim, tmp_path):
    p2 = fh.require_fmu(fh.PLANT_FMU)
    p3 = fh.require_fmu(fh.FMU3_DIR / p2.name)
    n = int(round(STOP / H))
    prof = _quantized(gimbal_profile(H, STOP))
    csv = tmp_path / "profile.csv"
    _write_csv(csv, prof)
    r = _run(fmi_sim, p2, tmp_path / "fs.csv", "co-simulation", "--output-interval", repr(H), "-s", "0", "-f", repr(STOP),
             inputs=csv)
    assert r.returncode == 0, r.stderr[-2000:]
    fs = _read(tmp_path / "fs.csv")
    names = [c for c in fs.dtype.names if c != "time"]
    assert len(fs) == n + 1 and np.array_equal(fs["time"], H * np.arange(n + 1))
    loop_ = _slave_loop(p2, n, prof, names)
    count = _assert_bits(fs, loop_.values, names, "fmi-sim FMI 2.0 plant vs the FMU2Slave loop")
    sim = editions.simulate_fmu(str(p3), fmi_type="CoSimulation", start_time=0.0, stop_time=STOP, output_interval=H,
                                input=prof, output=names)
    # test_simulate_fmu_inputs.py's bound: TOL times the column's scale, max(1, max |value|)
    worst = max(float(np.max(np.abs(fs[c] - sim[c]))) / max(1.0, float(np.max(np.abs(sim[c])))) for c in names)
    print(f"\nfmi-sim FMI 2.0 plant CS: {count} values equal to the bit to the FMU2Slave loop; "
          f"against fmpy's FMI 3.0 run: max difference {worst:.2e} of the column's scale")
    assert worst <= TOL
    assert np.ptp(fs["delta[1]"]) > 0


def test_fmi2_controller_cs_equals_slave_loop(fmi_sim, tmp_path):
    c2 = fh.require_fmu(fh.CONTROLLER_FMU)
    n = int(round(STOP / H))
    meas = editions.simulate_fmu(str(fh.require_fmu(fh.PLANT_FMU)), fmi_type="CoSimulation", start_time=0.0,
                                 stop_time=STOP, output_interval=H, input=gimbal_profile(H, STOP),
                                 output=loop.PLANT_TO_CTRL)
    table = np.zeros(len(meas), dtype=[("time", np.float64)] + [(c, np.float64) for c in loop.PLANT_TO_CTRL])
    for c in table.dtype.names:
        table[c] = meas[c]
    table = _quantized(table)
    csv = tmp_path / "measurement.csv"
    _write_csv(csv, table)
    r = _run(fmi_sim, c2, tmp_path / "fs.csv", "co-simulation", "--output-interval", repr(H), "-s", "0", "-f",
             repr(STOP), inputs=csv)
    assert r.returncode == 0, r.stderr[-2000:]
    fs = _read(tmp_path / "fs.csv")
    names = editions.description(c2)[1].real_outputs  # `singular`, a Boolean, is written true/false
    assert len(fs) == n + 1
    loop_ = _slave_loop(c2, n, table, names)
    count = _assert_bits(fs, loop_.values, names, "fmi-sim FMI 2.0 controller vs the FMU2Slave loop")
    print(f"\nfmi-sim FMI 2.0 controller CS: {count} values (the Real outputs) equal to the bit to the FMU2Slave loop")
    assert np.ptp(fs["tau_d[1]"]) > 0


def test_fmi2_plant_me_euler_equals_fmpy_fmi3(fmi_sim, tmp_path):
    p2 = fh.require_fmu(fh.PLANT_FMU)
    p3 = fh.require_fmu(fh.FMU3_DIR / p2.name)
    r = _run(fmi_sim, p2, tmp_path / "fs.csv", "model-exchange", "--output-interval", repr(ME_H), "-s", "0", "-f",
             repr(ME_STOP), init=ME_START)
    assert r.returncode == 0, r.stderr[-2000:]
    fs = _read(tmp_path / "fs.csv")
    t = fs["time"]
    twice = t[1:][t[1:] == t[:-1]]
    assert list(twice) == [ME_H], f"fmi-sim's events: {twice} (expected its one spurious event at the first step)"
    fs = fs[np.concatenate([[True], t[1:] != t[:-1]])]
    names = [c for c in fs.dtype.names if c != "time"]
    n = int(round(ME_STOP / ME_H))
    res = editions.simulate_fmu(str(p3), fmi_type="ModelExchange", solver="Euler", step_size=ME_H,
                                output_interval=ME_H, start_time=0.0, stop_time=ME_STOP, start_values=ME_START,
                                output=names)
    assert len(fs) == len(res) == n + 1 and np.array_equal(fs["time"], res["time"])
    count = _assert_bits(fs, res, names, "fmi-sim FMI 2.0 ME Euler vs fmpy FMI 3.0 ME Euler")
    print(f"\nfmi-sim FMI 2.0 plant ME Euler: {count} values equal to the bit to fmpy's Euler on the FMI 3.0 edition")
    assert np.ptp(fs["q[2]"]) > 0
