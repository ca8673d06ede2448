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

Both FMI editions of the FMUs (`target/fmu/*.fmu`, FMI 2.0, and `target/fmu/fmi3/*.fmu`, FMI
3.0) run through the same `_gauss_seidel`: the edition is read from the model description
(`Extracted.edition`) and only the calls differ, in one adapter per edition (`Instance2`:
`fmi2SetupExperiment`, scalars through `fmi2GetReal`/`fmi2SetReal`; `Instance3`: the start and
stop time in `fmi3EnterInitializationMode`, the arrays `q`, `nu1`, `nu2`, `delta`,
`delta_dot_cmd` through one `fmi3GetFloat64`/`fmi3SetFloat64` of all their values). Names stay
the FMI 2 element names (`q[1]`, `a_d[2]`) on both: an FMI 3 array is read whole and its
elements picked, and a start value of one element sets the array with the other elements at
their start values. So the records of the two editions have the same fields and, the numerics
being the same code, the same bits (tests/python/test_fmi3_masters.py).
"""

import atexit
import hashlib
import os
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from functools import partial
from typing import Dict, List, Tuple

import numpy as np

from .paths import FMU3_DIR as _FMU3_DIR
from .paths import FMU_DIR as _FMU_DIR

FMU_DIR = str(_FMU_DIR)
FMU3_DIR = str(_FMU3_DIR)  # the FMI 3.0 editions, same file names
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


REAL_TYPES = ("Real", "Float64")  # FMI 2, FMI 3


def edition_of(md) -> int:
    """2 or 3: the FMI edition of a model description (fmpy's)."""
    return 3 if str(md.fmiVersion).startswith("3") else 2


def element_names(v):
    """The names of a variable's values: its own for a scalar, `name[1]`..`name[n]` for an FMI 3
    array of one dimension (the names of the FMI 2 edition's scalars)."""
    shape = tuple(getattr(v, "shape", ()) or ())
    if not shape:
        return [v.name]
    if len(shape) != 1:
        raise NotImplementedError(f"{v.name}: arrays of {len(shape)} dimensions")
    return [f"{v.name}[{k}]" for k in range(1, shape[0] + 1)]


def start_of(v) -> list:
    """A variable's start values as a list (one per element; FMI 3 writes an array's as a
    space-separated list), parsed by its type."""
    text = str(v.start).split()
    if v.type == "Boolean":
        return [t in ("true", "1") for t in text]
    if v.type in REAL_TYPES:
        return [float(t) for t in text]
    return [int(t) for t in text]


@dataclass
class Extracted:
    """One FMU extracted in this process, with its model description parsed."""

    digest: str
    unzip_dir: str
    md: object
    edition: int = 2
    vars: Dict[str, object] = field(default_factory=dict)
    vr: Dict[str, int] = field(default_factory=dict)
    # element name (q[1] or J0) -> (variable name, position in the variable's values)
    elements: Dict[str, Tuple[str, int]] = field(default_factory=dict)
    real_outputs: List[str] = field(default_factory=list)   # element names
    bool_outputs: List[str] = field(default_factory=list)

    @classmethod
    def of(cls, md, unzip_dir, digest=""):
        ex = cls(digest, str(unzip_dir), md, edition_of(md))
        ex.vars = {v.name: v for v in md.modelVariables}
        ex.vr = {v.name: v.valueReference for v in md.modelVariables}
        ex.elements = {e: (v.name, k) for v in md.modelVariables for k, e in enumerate(element_names(v))}
        outs = [v for v in md.modelVariables if v.causality == "output"]
        ex.real_outputs = [e for v in outs if v.type in REAL_TYPES for e in element_names(v)]
        ex.bool_outputs = [e for v in outs if v.type == "Boolean" for e in element_names(v)]
        return ex

    def type_of(self, name: str) -> str:
        """The type of the variable that holds the element `name` (`Real` for FMI 2 and FMI 3)."""
        t = self.vars[self.elements[name][0]].type
        return "Real" if t in REAL_TYPES else t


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


def _unknown(ex: Extracted, values):
    unknown = [k for k in values if k not in ex.elements]
    if unknown:
        raise KeyError(f"{ex.md.modelName}: no variables {unknown}")


def start_lists(ex: Extracted, values):
    """Start values by type, in the order given: `(reals, bools, ints)`, each a list of
    `(value reference, value)`; a KeyError names the unknown variables. One rule for both
    masters (`Instance2.set_start`, `auvcmg.compiled`); FMI 2 (scalars), `start_arrays` for FMI 3."""
    if ex.edition != 2:
        raise ValueError(f"{ex.md.modelName}: FMI {ex.edition}: start_lists is FMI 2's, use start_arrays")
    _unknown(ex, values)
    reals = [(ex.vr[k], float(v)) for k, v in values.items() if ex.vars[k].type == "Real"]
    bools = [(ex.vr[k], bool(v)) for k, v in values.items() if ex.vars[k].type == "Boolean"]
    ints = [(ex.vr[k], int(v)) for k, v in values.items() if ex.vars[k].type == "Integer"]
    return reals, bools, ints


def full_arrays(ex: Extracted, values) -> Dict[str, list]:
    """Start values by element name (`a_d[2]`, `J0`) as whole variables: `{variable name: all
    its values}`, each variable named by an element of `values` once, in the order of first
    mention, the given elements over its start values (FMI 3 sets an array whole). A KeyError
    names the unknown variables."""
    _unknown(ex, values)
    full: Dict[str, list] = {}
    for k, v in values.items():
        name, pos = ex.elements[k]
        var = ex.vars[name]
        if name not in full:
            full[name] = start_of(var)
        conv = bool if var.type == "Boolean" else float if var.type in REAL_TYPES else int
        full[name][pos] = conv(v)
    return full


def start_arrays(ex: Extracted, values):
    """`start_lists` for FMI 3: `{type: (value references, values)}` of `full_arrays`."""
    out: Dict[str, tuple] = {}
    for name, vals in full_arrays(ex, values).items():
        vrs, flat = out.setdefault(ex.vars[name].type, ([], []))
        vrs.append(ex.vr[name])
        flat.extend(vals)
    return out


class Instance:
    """One Co-Simulation instance of an extracted FMU, with the calls of `_gauss_seidel` in the
    FMU's edition (`Instance2`, `Instance3`; `Instance.open` picks it). `get_reals(names)`,
    `set_reals(names)` and `get_bools(names)` return the call of the exchange or the record
    for those element names, made once (no lookup per step)."""

    @staticmethod
    def slave():
        """The fmpy class of the edition (imported on first use, like all of fmpy here)."""
        raise NotImplementedError

    def __init__(self, ex: Extracted, name: str):
        self.ex = ex
        self.fmu = self.slave()(
            guid=ex.md.guid,
            unzipDirectory=ex.unzip_dir,
            modelIdentifier=ex.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.instantiated = False

    @staticmethod
    def open(ex: Extracted, name: str) -> "Instance":
        return (Instance3 if ex.edition == 3 else Instance2)(ex, name)

    def instantiate(self):
        self.fmu.instantiate()
        self.instantiated = True

    def enter_initialization_mode(self):
        raise NotImplementedError

    def exit_initialization_mode(self):
        self.fmu.exitInitializationMode()

    def close(self, terminate=True):
        """Terminate (when the run went well), free the instance and the library; never raises."""
        if self.instantiated:
            if terminate:
                try:
                    self.fmu.terminate()
                except Exception:
                    pass
            try:
                self._free_instance()
            except Exception:
                pass
        try:
            self.fmu.freeLibrary()
        except Exception:
            pass


class Instance2(Instance):
    """FMI 2.0: an `FMU2Slave`, every element a scalar."""

    @staticmethod
    def slave():
        from fmpy.fmi2 import FMU2Slave

        return FMU2Slave

    def setup(self, t0, stop):
        self.fmu.setupExperiment(startTime=t0, stopTime=stop)

    def set_start(self, values):
        reals, bools, ints = start_lists(self.ex, values)
        if reals:
            self.fmu.setReal([r for r, _ in reals], [v for _, v in reals])
        if bools:
            self.fmu.setBoolean([r for r, _ in bools], [v for _, v in bools])
        if ints:
            self.fmu.setInteger([r for r, _ in ints], [v for _, v in ints])

    def enter_initialization_mode(self):
        self.fmu.enterInitializationMode()

    def get_reals(self, names):
        return partial(self.fmu.getReal, [self.ex.vr[n] for n in names])

    def set_reals(self, names):
        return partial(self.fmu.setReal, [self.ex.vr[n] for n in names])

    def get_bools(self, names):
        return partial(self.fmu.getBoolean, [self.ex.vr[n] for n in names])

    def do_step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def _free_instance(self):
        self.fmu.fmi2FreeInstance(self.fmu.component)


class Instance3(Instance):
    """FMI 3.0: an `FMU3Slave` (no event mode, no early return), arrays whole."""

    @staticmethod
    def slave():
        from fmpy.fmi3 import FMU3Slave

        return FMU3Slave

    def setup(self, t0, stop):
        self._times = (t0, stop)  # passed to fmi3EnterInitializationMode

    def set_start(self, values):
        setters = {"Float64": self.fmu.setFloat64, "Boolean": self.fmu.setBoolean}
        for ty, (vrs, flat) in start_arrays(self.ex, values).items():
            if ty not in setters:
                raise NotImplementedError(f"{self.ex.md.modelName}: start values of type {ty}")
            setters[ty](vrs, flat)

    def enter_initialization_mode(self):
        t0, stop = self._times
        self.fmu.enterInitializationMode(startTime=t0, stopTime=stop)

    def _plan(self, names):
        """The variables holding the elements `names` (each once, in the order of first
        mention), their number of values, and where each name's value is in them (None when
        `names` are exactly all their values in order)."""
        order, pos = [], {}
        for n in names:
            var = self.ex.elements[n][0]
            if var not in pos:
                pos[var] = None
                order.append(var)
        start = 0
        for var in order:
            pos[var] = start
            start += len(element_names(self.ex.vars[var]))
        picks = [pos[self.ex.elements[n][0]] + self.ex.elements[n][1] for n in names]
        return [self.ex.vr[v] for v in order], start, (None if picks == list(range(start)) else picks)

    def _getter(self, get, names):
        vrs, n, picks = self._plan(names)
        if picks is None:
            return partial(get, vrs, n)
        return lambda: (lambda v: [v[i] for i in picks])(get(vrs, n))

    def get_reals(self, names):
        return self._getter(self.fmu.getFloat64, names)

    def get_bools(self, names):
        return self._getter(self.fmu.getBoolean, names)

    def set_reals(self, names):
        vrs, _, picks = self._plan(names)
        if picks is not None:
            raise ValueError(f"{self.ex.md.modelName}: {names} are not whole arrays in order (FMI 3 sets arrays whole)")
        return partial(self.fmu.setFloat64, vrs)

    def do_step(self, t, h):
        _, terminate, early, _ = self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        if terminate or early:
            raise RuntimeError(f"{self.ex.md.modelName}: fmi3DoStep({t}, {h}) returned terminateSimulation={terminate}, "
                               f"earlyReturn={early}")

    def _free_instance(self):
        self.fmu.fmi3FreeInstance(self.fmu.component)


def _names(pe: Extracted, ce: Extracted):
    return (["time"] + ["plant." + n for n in pe.real_outputs] + ["ctrl." + n for n in ce.real_outputs]
            + ["ctrl." + n for n in ce.bool_outputs])


def steps_of(stop, step):
    """The number of communication steps of a run from t0 = 0 to `stop` (both masters)."""
    return int(round((stop - 0.0) / step))


def _gauss_seidel(plant: Instance, ctrl: Instance, plant_params, ctrl_params, stop, step, record_every,
                  rows, fine_rows=None, progress=None, at=None):
    """The master, for either edition (the `Instance` adapters make its calls). Appends the
    recorded rows to `rows` (and, when `fine_rows` is a list, time + ctrl.<FINE> at every step to
    it); `at["t"]` follows the communication point (for the error report of `simulate`). Raises
    what fmpy raises."""
    pe, ce = plant.ex, ctrl.ex
    t0 = 0.0
    n_steps = steps_of(stop, step)
    for s, params in ((plant, plant_params), (ctrl, ctrl_params)):
        s.instantiate()
        s.setup(t0, t0 + n_steps * step)
        s.set_start(params)
        s.enter_initialization_mode()

    get_p_out, set_c_in = plant.get_reals(PLANT_TO_CTRL), ctrl.set_reals(PLANT_TO_CTRL)
    get_c_out, set_p_in = ctrl.get_reals(CTRL_TO_PLANT), plant.set_reals(CTRL_TO_PLANT)

    def exchange():
        set_c_in(get_p_out())
        set_p_in(get_c_out())

    exchange()
    plant.exit_initialization_mode()
    ctrl.exit_initialization_mode()
    exchange()

    get_p_rec, get_c_rec = plant.get_reals(pe.real_outputs), ctrl.get_reals(ce.real_outputs)
    get_c_brec = ctrl.get_bools(ce.bool_outputs) if ce.bool_outputs else None

    def record(tr):
        row = [tr] + list(get_p_rec()) + list(get_c_rec())
        if get_c_brec is not None:
            row += [float(b) for b in get_c_brec()]
        rows.append(row)

    get_fine = ctrl.get_reals(FINE)

    def record_fine(tr):
        if fine_rows is not None:
            fine_rows.append([tr] + list(get_fine()))

    record(t0)
    record_fine(t0)
    report = max(1, n_steps // 200)
    p_step, c_step = plant.do_step, ctrl.do_step
    for i in range(n_steps):
        t = t0 + i * step
        if at is not None:
            at["t"] = t
        p_step(t, step)
        c_step(t, step)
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
    plant, ctrl = Instance.open(pe, "plant"), Instance.open(ce, "controller")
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
        plant = Instance.open(pe, "plant")
        ctrl = Instance.open(ce, "controller")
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
    """Start values of the Real parameters of an FMU (element name -> float), from its model
    description."""
    ex = extracted(ex_or_blob) if isinstance(ex_or_blob, FmuBlob) else ex_or_blob
    out = {}
    for v in ex.md.modelVariables:
        if v.causality == "parameter" and v.type in REAL_TYPES and v.start is not None:
            out.update(zip(element_names(v), start_of(v)))
    return out
