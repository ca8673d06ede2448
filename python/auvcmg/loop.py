"""The closed loop of the two packaged FMUs in fmpy, with a hand-written Gauss-Seidel master:
the only one in Python (the claims, run_case, the cross-tool master `fmpy-gs` and the
campaign all run this one).

At each communication point t_i = t0 + i*h (computed, never accumulated): the controller
reads the plant's q, nu1, nu2, delta; the plant reads the controller's delta_dot_cmd;
then both step from t_i to t_i + h (zero-order hold, no delay). Initial values are
exchanged in Initialization Mode.

Two front ends:

- `run_closed_loop(case, stop, step, ...)`: the FMUs from a folder, an FMI error raises;
- `simulate(plant_blob, ctrl_blob, ...)` (used by the campaign): the FMUs arrive as bytes (so
  that a remote worker needs no access to this checkout) and are extracted once per process,
  keyed by their SHA-256 (`extracted`); an fmpy exception (a refused step, a failed
  initialisation) does not propagate: the run returns what it recorded up to the failure,
  the error text and the time it happened, and both instances are freed.

Both call `_gauss_seidel`, so the two are bit-identical call for call.
"""

import atexit
import hashlib
import os
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from typing import Dict, List

import numpy as np

from .paths import FMU_DIR as _FMU_DIR

FMU_DIR = str(_FMU_DIR)
PLANT = "AuvCmgPlant"
CONTROLLER = "FtcesoSmcController"

PLANT_TO_CTRL = (
    [f"q[{i}]" for i in range(1, 5)]
    + [f"nu1[{i}]" for i in range(1, 4)]
    + [f"nu2[{i}]" for i in range(1, 4)]
    + [f"delta[{i}]" for i in range(1, 5)]
)
CTRL_TO_PLANT = [f"delta_dot_cmd[{i}]" for i in range(1, 5)]
# Controller outputs recorded at EVERY communication step by `simulate` (whatever
# record_every is), for the chattering metrics of auvcmg.metrics: the commands and the
# attitude error (settling).
FINE = ([f"tau_d[{i}]" for i in range(1, 4)] + [f"delta_dot_cmd[{i}]" for i in range(1, 5)]
        + [f"q_e[{i}]" for i in range(1, 4)])


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


@dataclass
class FmuBlob:
    """An FMU's bytes and digest: what travels to the campaign's workers."""

    name: str
    data: bytes
    digest: str

    @classmethod
    def read(cls, path, name):
        with open(path, "rb") as f:
            data = f.read()
        return cls(name, data, sha256(data))


@dataclass
class Extracted:
    """One FMU extracted in this process, with its model description parsed."""

    digest: str
    unzip_dir: str
    md: object
    vars: Dict[str, object] = field(default_factory=dict)
    vr: Dict[str, int] = field(default_factory=dict)
    real_outputs: List[str] = field(default_factory=list)
    bool_outputs: List[str] = field(default_factory=list)

    @classmethod
    def of(cls, md, unzip_dir, digest=""):
        ex = cls(digest, str(unzip_dir), md)
        ex.vars = {v.name: v for v in md.modelVariables}
        ex.vr = {v.name: v.valueReference for v in md.modelVariables}
        outs = [v.name for v in md.modelVariables if v.causality == "output"]
        ex.real_outputs = [n for n in outs if ex.vars[n].type == "Real"]
        ex.bool_outputs = [n for n in outs if ex.vars[n].type == "Boolean"]
        return ex


def extract_path(path) -> Extracted:
    """An FMU file extracted by fmpy into a temporary folder (fmpy's default)."""
    from fmpy import extract, read_model_description

    md = read_model_description(path)
    return Extracted.of(md, extract(path))


# digest -> Extracted; one per process (a dask worker process extracts each FMU once). Kept
# across a reload of this module (Client.upload_file reloads the package on the workers).
_CACHE: Dict[str, Extracted] = globals().get("_CACHE", {})
EXTRACTIONS = globals().get("EXTRACTIONS", {"count": 0})  # extractions made by this process


def _cleanup(path):
    shutil.rmtree(path, ignore_errors=True)


def extracted(blob: FmuBlob) -> Extracted:
    """The extraction of `blob` in this process, made on first use."""
    hit = _CACHE.get(blob.digest)
    if hit is not None and os.path.isdir(hit.unzip_dir):
        return hit
    from fmpy import extract, read_model_description

    root = tempfile.mkdtemp(prefix=f"campaign-{blob.name}-")
    atexit.register(_cleanup, root)
    zpath = os.path.join(root, blob.name + ".fmu")
    with open(zpath, "wb") as f:
        f.write(blob.data)
    md = read_model_description(zpath)
    unzip = extract(zpath, unzipdir=os.path.join(root, "x"))
    os.remove(zpath)
    ex = Extracted.of(md, unzip, blob.digest)
    _CACHE[blob.digest] = ex
    EXTRACTIONS["count"] += 1
    return ex


def start_lists(ex: Extracted, values):
    """Start values by type, in the order given: `(reals, bools, ints)`, each a list of
    `(value reference, value)`; a KeyError names the unknown variables. One rule for both
    masters (`Instance.set_start`, `auvcmg.compiled`)."""
    unknown = [k for k in values if k not in ex.vars]
    if unknown:
        raise KeyError(f"{ex.md.modelName}: no variables {unknown}")
    reals = [(ex.vr[k], float(v)) for k, v in values.items() if ex.vars[k].type == "Real"]
    bools = [(ex.vr[k], bool(v)) for k, v in values.items() if ex.vars[k].type == "Boolean"]
    ints = [(ex.vr[k], int(v)) for k, v in values.items() if ex.vars[k].type == "Integer"]
    return reals, bools, ints


class Instance:
    """One FMU2Slave of an extracted FMU."""

    def __init__(self, ex: Extracted, name: str):
        from fmpy.fmi2 import FMU2Slave

        self.ex = ex
        self.fmu = FMU2Slave(
            guid=ex.md.guid,
            unzipDirectory=ex.unzip_dir,
            modelIdentifier=ex.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.instantiated = False

    def set_start(self, values):
        reals, bools, ints = start_lists(self.ex, values)
        if reals:
            self.fmu.setReal([r for r, _ in reals], [v for _, v in reals])
        if bools:
            self.fmu.setBoolean([r for r, _ in bools], [v for _, v in bools])
        if ints:
            self.fmu.setInteger([r for r, _ in ints], [v for _, v in ints])

    def close(self, terminate=True):
        """Terminate (when the run went well), free the instance and the library; never raises."""
        if self.instantiated:
            if terminate:
                try:
                    self.fmu.terminate()
                except Exception:
                    pass
            try:
                self.fmu.fmi2FreeInstance(self.fmu.component)
            except Exception:
                pass
        try:
            self.fmu.freeLibrary()
        except Exception:
            pass


def _names(pe: Extracted, ce: Extracted):
    return (["time"] + ["plant." + n for n in pe.real_outputs] + ["ctrl." + n for n in ce.real_outputs]
            + ["ctrl." + n for n in ce.bool_outputs])


def steps_of(stop, step):
    """The number of communication steps of a run from t0 = 0 to `stop` (both masters)."""
    return int(round((stop - 0.0) / step))


def _gauss_seidel(plant: Instance, ctrl: Instance, plant_params, ctrl_params, stop, step, record_every,
                  rows, fine_rows=None, progress=None, at=None):
    """The master. Appends the recorded rows to `rows` (and, when `fine_rows` is a list, time +
    ctrl.<FINE> at every step to it); `at["t"]` follows the communication point (for the
    error report of `simulate`). Raises what fmpy raises."""
    pe, ce = plant.ex, ctrl.ex
    t0 = 0.0
    n_steps = steps_of(stop, step)
    for s, params in ((plant, plant_params), (ctrl, ctrl_params)):
        s.fmu.instantiate()
        s.instantiated = True
        s.fmu.setupExperiment(startTime=t0, stopTime=t0 + n_steps * step)
        s.set_start(params)
        s.fmu.enterInitializationMode()

    p_out = [pe.vr[n] for n in PLANT_TO_CTRL]
    c_in = [ce.vr[n] for n in PLANT_TO_CTRL]
    c_out = [ce.vr[n] for n in CTRL_TO_PLANT]
    p_in = [pe.vr[n] for n in CTRL_TO_PLANT]
    pf, cf = plant.fmu, ctrl.fmu

    def exchange():
        cf.setReal(c_in, pf.getReal(p_out))
        pf.setReal(p_in, cf.getReal(c_out))

    exchange()
    pf.exitInitializationMode()
    cf.exitInitializationMode()
    exchange()

    p_rec = [pe.vr[n] for n in pe.real_outputs]
    c_rec = [ce.vr[n] for n in ce.real_outputs]
    c_brec = [ce.vr[n] for n in ce.bool_outputs]

    def record(tr):
        row = [tr] + list(pf.getReal(p_rec)) + list(cf.getReal(c_rec))
        if c_brec:
            row += [float(b) for b in cf.getBoolean(c_brec)]
        rows.append(row)

    f_rec = [ce.vr[n] for n in FINE]

    def record_fine(tr):
        if fine_rows is not None:
            fine_rows.append([tr] + list(cf.getReal(f_rec)))

    record(t0)
    record_fine(t0)
    report = max(1, n_steps // 200)
    for i in range(n_steps):
        t = t0 + i * step
        if at is not None:
            at["t"] = t
        pf.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        cf.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        exchange()
        record_fine(t0 + (i + 1) * step)
        if (i + 1) % record_every == 0 or i + 1 == n_steps:
            record(t0 + (i + 1) * step)
        if progress and ((i + 1) % report == 0 or i + 1 == n_steps):
            progress(i + 1, n_steps)


def table_names(pe: Extracted, ce: Extracted):
    """The field names of a record (`SimResult.res`) and of the fine record (`SimResult.fine`)."""
    return _names(pe, ce), ["time"] + ["ctrl." + n for n in FINE]


def _table(rows, names):
    return np.array([tuple(r) for r in rows], dtype=[(n, "f8") for n in names])


def run_closed_loop(case, stop, step, record_every=1, progress=None, fmu_dir=FMU_DIR):
    """Runs the case (a target/fmu/cases/CaseN.json dict: `plant` and `controller` start
    values); returns a numpy structured array with `time`, `plant.<output>` and
    `ctrl.<output>` sampled every `record_every` communication steps (and at the end)."""
    pe = extract_path(os.path.join(fmu_dir, PLANT + ".fmu"))
    ce = extract_path(os.path.join(fmu_dir, CONTROLLER + ".fmu"))
    plant, ctrl = Instance(pe, "plant"), Instance(ce, "controller")
    rows = []
    _gauss_seidel(plant, ctrl, case.get("plant", {}), case.get("controller", {}), stop, step, record_every,
                  rows, progress=progress)
    plant.close()
    ctrl.close()
    return _table(rows, _names(pe, ce))


@dataclass
class SimResult:
    res: np.ndarray            # structured array as run_closed_loop's (time, plant.*, ctrl.*)
    error: str = ""            # fmpy exception text, "" when the run completed
    t_fail: float = float("nan")  # communication point at which the failing call was made
    wall_s: float = 0.0
    fine: np.ndarray = None    # time + ctrl.<FINE> at every communication step (chattering metrics)


def simulate(plant_blob: FmuBlob, ctrl_blob: FmuBlob, plant_params: dict, ctrl_params: dict,
             stop: float, step: float, record_every: int = 1) -> SimResult:
    """Runs the closed loop from t0 = 0 to round(stop/step) steps; records as run_closed_loop,
    plus the `fine` record; an FMI error ends the run (module doc)."""
    started = time.perf_counter()
    pe, ce = extracted(plant_blob), extracted(ctrl_blob)
    rows, fine_rows = [], []
    error, t_fail = "", float("nan")
    plant = ctrl = None
    at = {"t": 0.0}
    try:
        plant = Instance(pe, "plant")
        ctrl = Instance(ce, "controller")
        _gauss_seidel(plant, ctrl, plant_params, ctrl_params, stop, step, record_every, rows, fine_rows, at=at)
    except Exception as e:  # fmpy raises FMICallException (and plain Exception) on a failed call
        error = f"{type(e).__name__}: {e}"
        t_fail = float(at["t"])
    finally:
        ok = not error
        for s in (ctrl, plant):
            if s is not None:
                s.close(terminate=ok)
    names, fine_names = table_names(pe, ce)
    res = _table(rows, names)
    fine = _table(fine_rows, fine_names)
    return SimResult(res, error, t_fail, time.perf_counter() - started, fine)


def start_values(ex_or_blob) -> Dict[str, float]:
    """Start values of the parameters of an FMU (name -> float), from its model description."""
    ex = extracted(ex_or_blob) if isinstance(ex_or_blob, FmuBlob) else ex_or_blob
    out = {}
    for v in ex.md.modelVariables:
        if v.causality == "parameter" and v.type == "Real" and v.start is not None:
            out[v.name] = float(v.start)
    return out
