"""The compiled master: `auvcmg.loop.simulate`'s run made by the Rust binary
`campaign-master` (`host/src/campaign.rs`) through the FMUs' C ABI instead of FMPy, call for
call the same (that module's doc), so its `SimResult` is bit-identical to FMPy's master's
and a campaign's rows are too (`python -m auvcmg.campaign run --master compiled`).

What stays in Python is what does not step the FMUs: the start values by name (the same
`start_lists` as FMPy's master, so an unknown name is the same KeyError row), the
extraction of the FMUs (the same per-process cache, `auvcmg.loop.extracted`), the
structured arrays, and the error text of a failed call, which is FMPy's own
`FMICallException` built from the function and status the binary reports. The binary
travels to the workers as bytes like the FMUs (an `FmuBlob`, `load_master`) and is written
once per process (`executable`).

An unknown start-value name is found before any call, where FMPy's master finds it after
the plant's set-up: a run whose plant start values are refused by the FMU and whose
controller start values name an unknown variable reports the KeyError here, and FMPy's
master the refused `fmi2SetReal`. Every other run gives the same outcome.
"""

import os
import stat
import struct
import subprocess
import tempfile
import time
from typing import Dict

import numpy as np

from .loop import FINE, FmuBlob, SimResult, extracted, start_lists, steps_of, table_names
from .paths import TARGET

NAME = "campaign-master"
BUILD = "cargo build --release -p fmu-host --bin campaign-master"


def default_path():
    """The binary of this checkout's build (`target/release/campaign-master`)."""
    return TARGET / "release" / (NAME + (".exe" if os.name == "nt" else ""))


def load_master(path=None) -> FmuBlob:
    """The binary's bytes and digest (it travels to the workers like the FMUs)."""
    path = default_path() if path is None else path
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: the compiled master is not built; run `{BUILD}`")
    return FmuBlob.read(path, NAME)


_EXES: Dict[str, str] = globals().get("_EXES", {})  # digest -> path, per process (kept across reloads)


def executable(blob: FmuBlob) -> str:
    """The binary written once in this process, executable."""
    hit = _EXES.get(blob.digest)
    if hit is not None and os.path.isfile(hit):
        return hit
    d = tempfile.mkdtemp(prefix="campaign-master-")
    path = os.path.join(d, NAME)
    with open(path, "wb") as f:
        f.write(blob.data)
    os.chmod(path, stat.S_IRWXU)
    import atexit
    import shutil

    atexit.register(shutil.rmtree, d, True)
    _EXES[blob.digest] = path
    return path


def _bits(x: float) -> str:
    return "%016x" % struct.unpack("<Q", struct.pack("<d", float(x)))[0]


def _start_lines(side, ex, values):
    reals, bools, ints = start_lists(ex, values)
    out = []
    if reals:
        out.append(f"{side}.real " + " ".join(f"{vr}:{_bits(v)}" for vr, v in reals))
    if bools:
        out.append(f"{side}.boolean " + " ".join(f"{vr}:{int(v)}" for vr, v in bools))
    if ints:
        out.append(f"{side}.integer " + " ".join(f"{vr}:{v}" for vr, v in ints))
    return out


def request(pe, ce, plant_params, ctrl_params, stop, step, record_every) -> str:
    """The binary's request (`fmu_host::campaign::Request::parse`)."""
    lines = [f"plant_dir {pe.unzip_dir}", f"controller_dir {ce.unzip_dir}", f"steps {steps_of(stop, step)}",
             f"h {_bits(step)}", f"record_every {int(record_every)}"]
    lines += _start_lines("plant", pe, plant_params)
    lines += _start_lines("controller", ce, ctrl_params)
    lines.append("record.plant " + " ".join(str(pe.vr[n]) for n in pe.real_outputs))
    lines.append("record.controller " + " ".join(str(ce.vr[n]) for n in ce.real_outputs))
    lines.append("record.controller_boolean " + " ".join(str(ce.vr[n]) for n in ce.bool_outputs))
    lines.append("record.fine " + " ".join(str(ce.vr[n]) for n in FINE))
    return "\n".join(lines) + "\n"


def _structured(flat, n, names):
    a = np.ascontiguousarray(flat.reshape(n, len(names)))
    return a.view(np.dtype([(x, "f8") for x in names])).reshape(n)


def parse_outcome(data: bytes, names, fine_names):
    """(records, fine records, function or None, status, t_fail) of the binary's stdout."""
    nl = data.index(b"\n")
    w = data[:nl].decode().split()
    if len(w) != 15 or w[0] != "outcome":
        raise RuntimeError(f"{NAME}: unexpected header {data[:nl]!r}")
    h = dict(zip(w[1::2], w[2::2]))
    n, c, m, f = (int(h[k]) for k in ("rows", "cols", "fine_rows", "fine_cols"))
    if c != len(names) or f != len(fine_names):
        raise RuntimeError(f"{NAME}: {c} and {f} columns, expected {len(names)} and {len(fine_names)}")
    body = np.frombuffer(data, dtype="<f8", offset=nl + 1)
    if len(body) != n * c + m * f:
        raise RuntimeError(f"{NAME}: {len(body)} values, expected {n * c + m * f}")
    res = _structured(body[:n * c], n, names)
    fine = _structured(body[n * c:], m, fine_names)
    if h["failure"] == "-":
        return res, fine, None, None, float("nan")
    t = struct.unpack("<d", struct.pack("<Q", int(h["t_fail"], 16)))[0]
    return res, fine, h["failure"], int(h["status"]), t


def simulate(master: FmuBlob, plant_blob: FmuBlob, ctrl_blob: FmuBlob, plant_params: dict, ctrl_params: dict,
             stop: float, step: float, record_every: int = 1) -> SimResult:
    """`auvcmg.loop.simulate`, made by the compiled master (module doc)."""
    from fmpy.fmi1 import FMICallException

    started = time.perf_counter()
    pe, ce = extracted(plant_blob), extracted(ctrl_blob)
    names, fine_names = table_names(pe, ce)
    try:
        req = request(pe, ce, plant_params, ctrl_params, stop, step, record_every)
    except Exception as e:  # an unknown start value: FMPy's master fails before its first call too
        empty = np.zeros(0, dtype=[(x, "f8") for x in names])
        fine = np.zeros(0, dtype=[(x, "f8") for x in fine_names])
        return SimResult(empty, f"{type(e).__name__}: {e}", 0.0, time.perf_counter() - started, fine)
    p = subprocess.run([executable(master)], input=req.encode(), capture_output=True, check=False)
    if p.returncode != 0:
        raise RuntimeError(f"{NAME} exited with {p.returncode}: {p.stderr.decode(errors='replace').strip()}")
    res, fine, function, status, t_fail = parse_outcome(p.stdout, names, fine_names)
    error = ""
    if function is not None:
        e = FMICallException(function=function, status=status)
        error = f"{type(e).__name__}: {e}"
    return SimResult(res, error, t_fail, time.perf_counter() - started, fine)
