"""Helpers shared by the Python FMU tests: where the FMUs are, the REQUIRE_FMUS rule,
and two ways of running the plant FMU with fmpy 0.3.32.

Paths are always derived from this file's location (tests/python/ -> repo root); no
absolute path of any machine is written anywhere.

REQUIRE_FMUS rule: if the environment variable REQUIRE_FMUS is set (to anything except
"" or "0"), a missing FMU is a test failure (that is what CI does, REQUIRE_FMUS=1);
otherwise tests that need an FMU are skipped.
"""

import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, Optional, Sequence, Union

import numpy as np
import pytest

TESTS_PY_DIR = Path(__file__).resolve().parent
REPO_ROOT = TESTS_PY_DIR.parents[1]
# AUVCMG_FMU_DIR (relative to the repo root, or absolute) names another folder of archives, as
# for the Rust side (host/src/paths.rs): target/fmu-host for the host-only archives.
FMU_DIR = REPO_ROOT / (os.environ.get("AUVCMG_FMU_DIR") or "target/fmu")
PLANT_FMU = FMU_DIR / "AuvCmgPlant.fmu"
CONTROLLER_FMU = FMU_DIR / "FtcesoSmcController.fmu"
EXPECTED_FMUS = (PLANT_FMU, CONTROLLER_FMU)
# The FMI 3.0 editions: the same file names in target/fmu/fmi3/.
FMU3_DIR = FMU_DIR / "fmi3"
EXPECTED_FMUS3 = tuple(FMU3_DIR / p.name for p in EXPECTED_FMUS)

# If the FMU ever renames a variable, map oracle name -> FMU name here (and tell the team).
NAME_MAP: Dict[str, str] = {}


def fmus_required() -> bool:
    return os.environ.get("REQUIRE_FMUS", "") not in ("", "0")


def require_fmu(path: Path) -> Path:
    """Return `path` if the FMU exists; otherwise skip (or fail when REQUIRE_FMUS is set)."""
    path = Path(path)
    if path.is_file():
        return path
    rel = path.relative_to(REPO_ROOT) if path.is_relative_to(REPO_ROOT) else path
    msg = f"{rel} not found (build and package the FMUs first)"
    if fmus_required():
        pytest.fail(msg + "; REQUIRE_FMUS is set, so this is a failure", pytrace=False)
    pytest.skip(msg + "; set REQUIRE_FMUS=1 to make this a failure")


def fmus_to_check():
    """Every .fmu in target/fmu plus the two the project must ship (so that under
    REQUIRE_FMUS a missing one fails instead of silently not being checked)."""
    found = set(FMU_DIR.glob("*.fmu")) if FMU_DIR.is_dir() else set()
    return sorted(found | set(EXPECTED_FMUS))


# ---------------------------------------------------------------------------------------
# Running the FMU
# ---------------------------------------------------------------------------------------

@dataclass
class RunResult:
    time: np.ndarray                 # (n+1,) communication points, t[0] = start
    values: Dict[str, np.ndarray]    # oracle name -> (n+1,) samples

    def __getitem__(self, name):
        return self.values[name]


def fmu_name(name: str) -> str:
    return NAME_MAP.get(name, name)


def _variables(md):
    return {v.name: v for v in md.modelVariables}


def check_names(md, names, what):
    vs = _variables(md)
    missing = [n for n in names if fmu_name(n) not in vs]
    if missing:
        pytest.fail(f"{what} not in the FMU's modelDescription: {missing} "
                    f"(adapt fmu_helpers.NAME_MAP and tell the team)", pytrace=False)
    return [vs[fmu_name(n)] for n in names]


def _real_vrs(md, names, what):
    vars_ = check_names(md, names, what)
    bad = [v.name for v in vars_ if v.type not in ("Real", "Float64")]
    if bad:
        pytest.fail(f"{what}: only Real variables are supported by this helper: {bad}", pytrace=False)
    return [v.valueReference for v in vars_]


def output_names_of(md):
    return [v.name for v in md.modelVariables if v.causality == "output"]


def run_slave_loop(fmu_path: Union[str, Path], h: float, n_steps: int,
                   input_names: Sequence[str] = (),
                   inputs: Optional[Union[np.ndarray, Callable[[int], Sequence[float]]]] = None,
                   start_values: Optional[Dict[str, float]] = None,
                   outputs: Optional[Sequence[str]] = None,
                   step_sizes: str = "fixed",
                   t0: float = 0.0,
                   instance_name: str = "plant") -> RunResult:
    """Drive a CS FMU with fmpy's FMU2Slave and a hand-written loop.

    Start values (parameters) are set after instantiate/setupExperiment, before
    enterInitializationMode; input row 0 is set in initialization mode; outputs are
    read after exitInitializationMode (t0) and after every doStep. Step i sets input row
    i, calls doStep(t0 + i*h, H) and reads the outputs, which then describe t0+(i+1)h.

    step_sizes: "fixed" -> H = h every step;
                "fmpy"  -> H = (i+1)*h - i*h, exactly what fmpy.simulate_fmu passes.
    """
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    fmu_path = str(fmu_path)
    md = read_model_description(fmu_path)
    outputs = list(outputs) if outputs is not None else output_names_of(md)
    out_vrs = _real_vrs(md, outputs, "outputs")
    in_vrs = _real_vrs(md, list(input_names), "inputs")
    start_values = dict(start_values or {})
    sv_vrs = _real_vrs(md, list(start_values), "start values")
    sv_vals = [float(v) for v in start_values.values()]
    get_in = inputs if callable(inputs) else (lambda i: inputs[i])

    unzip = extract(fmu_path)
    fmu = None
    try:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance_name)
        fmu.instantiate()
        fmu.setupExperiment(startTime=t0, stopTime=t0 + n_steps * h)
        if sv_vrs:
            fmu.setReal(sv_vrs, sv_vals)
        fmu.enterInitializationMode()
        if in_vrs:
            fmu.setReal(in_vrs, [float(a) for a in get_in(0)])
        fmu.exitInitializationMode()
        rows = np.empty((n_steps + 1, len(out_vrs)))
        rows[0] = fmu.getReal(out_vrs)
        for i in range(n_steps):
            if in_vrs:
                fmu.setReal(in_vrs, [float(a) for a in get_in(i)])
            H = h if step_sizes == "fixed" else (i + 1) * h - i * h
            fmu.doStep(currentCommunicationPoint=t0 + i * h, communicationStepSize=H)
            rows[i + 1] = fmu.getReal(out_vrs)
        fmu.terminate()
        fmu.freeInstance()
    finally:
        if fmu is not None:
            try:
                fmu.freeLibrary()
            except Exception:
                pass
        shutil.rmtree(unzip, ignore_errors=True)
    t = t0 + h * np.arange(n_steps + 1)
    return RunResult(t, {n: rows[:, k].copy() for k, n in enumerate(outputs)})


def structured_input(time: np.ndarray, columns: Dict[str, np.ndarray]) -> np.ndarray:
    """Structured array for fmpy's `input=` (first field 'time')."""
    dtype = [("time", np.float64)] + [(fmu_name(n), np.float64) for n in columns]
    arr = np.zeros(len(time), dtype=dtype)
    arr["time"] = time
    for n, col in columns.items():
        arr[fmu_name(n)] = col
    return arr


def run_simulate_fmu(fmu_path: Union[str, Path], h: float, stop_time: float,
                     input: Optional[np.ndarray] = None,
                     start_values: Optional[Dict[str, float]] = None,
                     outputs: Optional[Sequence[str]] = None) -> RunResult:
    """fmpy.simulate_fmu in co-simulation with the communication step output_interval=h."""
    from fmpy import read_model_description, simulate_fmu

    fmu_path = str(fmu_path)
    md = read_model_description(fmu_path)
    outputs = list(outputs) if outputs is not None else output_names_of(md)
    check_names(md, outputs, "outputs")
    res = simulate_fmu(fmu_path, fmi_type="CoSimulation", start_time=0.0, stop_time=stop_time,
                       output_interval=h, input=input,
                       start_values={fmu_name(k): v for k, v in (start_values or {}).items()},
                       output=[fmu_name(n) for n in outputs])
    return RunResult(np.asarray(res["time"]), {n: np.asarray(res[fmu_name(n)], dtype=float) for n in outputs})


# ---------------------------------------------------------------------------------------
# Reporting
# ---------------------------------------------------------------------------------------

def group_of(name: str) -> str:
    return name.split("[", 1)[0]


def max_abs_diff_by_group(a: Dict[str, np.ndarray], b: Dict[str, np.ndarray], names):
    """group -> (max |a-b|, variable where it occurs, max |b| of the group)."""
    out = {}
    for n in names:
        g = group_of(n)
        d = float(np.max(np.abs(np.asarray(a[n]) - np.asarray(b[n]))))
        scale = float(np.max(np.abs(b[n])))
        if g not in out or d > out[g][0]:
            out[g] = (d, n, max(scale, out.get(g, (0, "", 0))[2]))
        else:
            out[g] = (out[g][0], out[g][1], max(scale, out[g][2]))
    return out


def format_report(title, table):
    lines = [title, f"  {'group':<14}{'max |diff|':>12}  {'at':<16}{'max |value|':>12}"]
    for g, (d, n, s) in table.items():
        lines.append(f"  {g:<14}{d:12.3e}  {n:<16}{s:12.4g}")
    return "\n".join(lines)
