"""Running a campaign on dask: the local scheduler (a LocalCluster of worker processes) by
default, a distributed cluster when a scheduler address is given; results in Parquet,
resumable, reproducible.

- Every run is identified by (seed, run index); its settings follow from (seed, index) and
  the configuration alone (sampling.py), so the table does not depend on scheduling or on
  the number of workers. Rows are written sorted by (seed, run).
- Resuming: when the output exists, its configuration and FMU digests (Parquet metadata)
  must match, and the runs it holds are skipped; the file is rewritten atomically every
  `checkpoint_every` finished runs, so an interrupted campaign loses at most that many.
- The FMUs travel as bytes (scattered to every worker once) and each worker process
  extracts them once (auvcmg.loop); a remote cluster needs numpy, fmpy and the auvcmg package,
  which is uploaded to it (`Client.upload_file`), but no access to this checkout.
"""

import contextlib
import json
import logging
import os
import tempfile
import time
import uuid
import zipfile
from typing import Dict, List, Optional

import numpy as np

from . import __version__
from ..metrics import run_metrics
from .sampling import FMU_DIR, Base, Config, n_grid, run_spec
from ..loop import CONTROLLER, PLANT, FmuBlob, simulate, start_values

META_KEY = b"campaign"
ID_COLUMNS = ["seed", "run"]


def load_fmus(fmu_dir: str = FMU_DIR):
    plant = FmuBlob.read(os.path.join(fmu_dir, PLANT + ".fmu"), PLANT)
    ctrl = FmuBlob.read(os.path.join(fmu_dir, CONTROLLER + ".fmu"), CONTROLLER)
    return plant, ctrl


def load_base(fmu_dir: str, plant: FmuBlob, ctrl: FmuBlob) -> Base:
    return Base.load(fmu_dir, start_values(plant), start_values(ctrl))


MASTERS = ("fmpy", "compiled")


def simulate_with(master: Optional[FmuBlob], plant: FmuBlob, ctrl: FmuBlob, plant_params: dict, ctrl_params: dict,
                  cfg: Config):
    """One run of `cfg`'s experiment: FMPy's master (`master` None) or the compiled one (the
    `campaign-master` binary's blob, `auvcmg.compiled`); the same `SimResult` to the bit."""
    if master is None:
        return simulate(plant, ctrl, plant_params, ctrl_params, cfg.stop, cfg.step, cfg.record_every)
    from .. import compiled

    return compiled.simulate(master, plant, ctrl, plant_params, ctrl_params, cfg.stop, cfg.step, cfg.record_every)


def execute(spec: dict, cfg_json: str, plant: FmuBlob, ctrl: FmuBlob, master: Optional[FmuBlob] = None) -> dict:
    """One run (on a worker): simulate the spec with FMPy's master, or with the compiled
    master when its blob is given; return its row."""
    cfg = Config.from_json(cfg_json)
    res = simulate_with(master, plant, ctrl, spec["plant"], spec["controller"], cfg)
    row = row_of(spec, cfg, res.res, res.error, res.t_fail, res.wall_s, res.fine)
    row["master"] = MASTERS[master is not None]
    return row


def load_master(name: str, path=None) -> Optional[FmuBlob]:
    """The blob `execute` takes for master `name` (None for FMPy's)."""
    if name not in MASTERS:
        raise ValueError(f"master {name!r}: one of {', '.join(MASTERS)}")
    if name == "fmpy":
        return None
    from .. import compiled

    return compiled.load_master(path)


def row_of(spec: dict, cfg: Config, res, error="", t_fail=float("nan"), wall_s=float("nan"), fine=None) -> dict:
    """The table row of a run: identity, sampled settings, metrics, every start value set."""
    ctrl = spec["controller"]
    m = run_metrics(res, J0=float(ctrl["J0"]), tau_max=float(ctrl.get("tau_max", spec["ctrl_defaults"]["tau_max"])),
                    sing_eps=float(ctrl.get("sing_eps", spec["ctrl_defaults"]["sing_eps"])),
                    settle=cfg.settle, settle_by=cfg.settle_by, horizons=cfg.horizons, stop=cfg.stop,
                    error=error, t_fail=t_fail, fine=fine)
    row = {"seed": spec["seed"], "run": spec["run"]}
    row.update(spec["settings"])
    row["stop"] = cfg.stop
    row["step"] = cfg.step
    row.update(m)
    row["wall_s"] = float(wall_s)
    for k in sorted(spec["plant"]):
        row["plant." + k] = float(spec["plant"][k])
    for k in sorted(spec["controller"]):
        row["ctrl." + k] = float(spec["controller"][k])
    return row


def make_spec(cfg: Config, base: Base, seed: int, index: int) -> dict:
    spec = run_spec(cfg, base, seed, index)
    spec["seed"] = int(seed)
    spec["run"] = int(index)
    spec["ctrl_defaults"] = {"tau_max": base.ctrl["tau_max"], "sing_eps": base.ctrl["sing_eps"]}
    return spec


def spec_from_row(row) -> dict:
    """The case dict ({"plant": ..., "controller": ...}) a row was run with, for
    `auvcmg.loop.run_closed_loop` or `auvcmg.loop.simulate`."""
    plant = {k[len("plant."):]: float(v) for k, v in row.items() if k.startswith("plant.")}
    ctrl = {k[len("ctrl."):]: float(v) for k, v in row.items() if k.startswith("ctrl.")}
    return {"plant": plant, "controller": ctrl}


# ---------------------------------------------------------------------------------------
# Parquet
# ---------------------------------------------------------------------------------------

def read_table(path):
    """(DataFrame, metadata dict or None)."""
    import pyarrow.parquet as pq

    t = pq.read_table(path)
    meta = t.schema.metadata or {}
    info = json.loads(meta[META_KEY]) if META_KEY in meta else None
    return t.to_pandas(), info


def write_table(path, df, info: dict):
    import pyarrow as pa
    import pyarrow.parquet as pq

    df = df.sort_values(ID_COLUMNS, kind="stable").reset_index(drop=True)
    t = pa.Table.from_pandas(df, preserve_index=False)
    meta = dict(t.schema.metadata or {})
    meta[META_KEY] = json.dumps(info, sort_keys=True).encode()
    t = t.replace_schema_metadata(meta)
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".campaign-", suffix=".parquet", dir=d)
    os.close(fd)
    try:
        pq.write_table(t, tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise


def _rows_to_df(rows: List[dict], like=None):
    import pandas as pd

    df = pd.DataFrame(rows)
    if like is not None and len(like):
        df = pd.concat([like, df], ignore_index=True) if len(df) else like
    return df


# ---------------------------------------------------------------------------------------
# dask
# ---------------------------------------------------------------------------------------

def _package_zip(dirpath) -> str:
    """The auvcmg package (its *.py files) zipped, for Client.upload_file on a remote cluster."""
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    path = os.path.join(dirpath, "auvcmg.zip")
    with zipfile.ZipFile(path, "w") as z:
        for folder, dirs, files in os.walk(here):
            dirs[:] = sorted(d for d in dirs if d != "__pycache__")
            for name in sorted(files):
                if name.endswith(".py"):
                    full = os.path.join(folder, name)
                    z.write(full, os.path.join("auvcmg", os.path.relpath(full, here)))
    return path


@contextlib.contextmanager
def dask_client(scheduler: Optional[str] = None, workers: Optional[int] = None):
    """A dask Client: connected to `scheduler` when given, else to a new LocalCluster of
    `workers` single-threaded worker processes (one FMU run at a time per process)."""
    from distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler)
        try:
            with tempfile.TemporaryDirectory() as d:
                client.upload_file(_package_zip(d))
            yield client
        finally:
            client.close()
    else:
        n = workers or os.cpu_count() or 1
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR)
        try:
            client = Client(cluster)
            try:
                yield client
            finally:
                client.close()
        finally:
            cluster.close()


def _info(cfg: Config, plant: FmuBlob, ctrl: FmuBlob) -> dict:
    return {"config": json.loads(cfg.to_json()), "plant_sha256": plant.digest, "controller_sha256": ctrl.digest,
            "version": __version__}


class ResumeMismatch(RuntimeError):
    pass


def run_campaign(cfg: Config, n: Optional[int], seed: int, out: str, *, scheduler: Optional[str] = None,
                 workers: Optional[int] = None, progress: bool = True, fmu_dir: str = FMU_DIR,
                 checkpoint_every: int = 25, overwrite: bool = False, log=None, master: str = "fmpy",
                 master_path=None) -> Dict[str, object]:
    """Runs the runs 0..n-1 of seed `seed` that `out` does not already hold; returns counts.
    For a grid configuration (`cfg.kind == "grid"`), n defaults to the grid's size.
    `master`: "fmpy" (`auvcmg.loop`) or "compiled" (`auvcmg.compiled`, the binary at
    `master_path`, default this checkout's build); the rows are the same but for `master`
    and `wall_s`, so one table may hold runs of both."""
    log = log or (lambda *a: None)
    master_blob = load_master(master, master_path)
    plant, ctrl = load_fmus(fmu_dir)
    base = load_base(fmu_dir, plant, ctrl)
    if cfg.kind == "grid":
        n = n_grid(cfg) if n is None else min(n, n_grid(cfg))
    if n is None:
        raise ValueError("n: the number of runs")
    info = _info(cfg, plant, ctrl)
    existing = None
    if os.path.exists(out) and not overwrite:
        existing, old = read_table(out)
        if old is None:
            raise ResumeMismatch(f"{out} is not a campaign table (no metadata); use another --out or --overwrite")
        try:  # normalise: options added later take their defaults
            old = dict(old, config=json.loads(Config.from_json(json.dumps(old.get("config"))).to_json()))
        except (TypeError, ValueError):
            pass
        for key in ("config", "plant_sha256", "controller_sha256"):
            if old.get(key) != info[key]:
                raise ResumeMismatch(
                    f"{out} was made with a different {key.replace('_', ' ')}; use another --out or --overwrite\n"
                    f"  file:  {json.dumps(old.get(key), sort_keys=True)}\n  now:   {json.dumps(info[key], sort_keys=True)}")
    done = set()
    if existing is not None and len(existing):
        done = {(int(s), int(r)) for s, r in zip(existing["seed"], existing["run"])}
    todo = [i for i in range(n) if (int(seed), i) not in done]
    stats = {"requested": n, "skipped": n - len(todo), "executed": 0, "rows": 0, "out": out}
    log(f"campaign: {n} runs of seed {seed}: {stats['skipped']} already in {out}, {len(todo)} to run")
    if not todo:
        stats["rows"] = 0 if existing is None else len(existing)
        return stats

    specs = [make_spec(cfg, base, seed, i) for i in todo]
    cfg_json = cfg.to_json()
    rows: List[dict] = []
    started = time.time()

    def save():
        df = _rows_to_df(rows, existing)
        write_table(out, df, info)
        return len(df)

    from distributed import as_completed

    with dask_client(scheduler, workers) as client:
        fut_plant, fut_ctrl = client.scatter([plant, ctrl], broadcast=True, hash=False)
        fut_master = None if master_blob is None else client.scatter(master_blob, broadcast=True, hash=False)
        ready = time.time()
        stats["startup_s"] = ready - started  # the cluster's start (or connection) and the broadcast
        futures = [client.submit(execute, spec, cfg_json, fut_plant, fut_ctrl, fut_master, pure=False,
                                 key=f"run-{seed}-{spec['run']}-{uuid.uuid4().hex[:12]}") for spec in specs]
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=len(futures), desc=f"seed {seed}", unit="run", smoothing=0.1)
        pending = 0
        try:
            for fut in as_completed(futures):
                rows.append(fut.result())
                pending += 1
                if bar is not None:
                    bar.update(1)
                if pending >= checkpoint_every:
                    save()
                    pending = 0
        finally:
            if bar is not None:
                bar.close()
            for f in futures:
                if not f.done():
                    f.cancel()
            if rows:
                stats["rows"] = save()
            stats["compute_s"] = time.time() - ready  # first submit to the last row written
    stats["executed"] = len(rows)
    stats["wall_s"] = time.time() - started  # with the cluster's start and its shutdown
    log(f"campaign: {len(rows)} runs in {stats['wall_s']:.1f} s; {stats['rows']} rows in {out}")
    return stats


def run_serial(cfg: Config, seed: int, index: int, fmu_dir: str = FMU_DIR, master: str = "fmpy") -> dict:
    """Run (seed, index) in this process, without dask: the row the campaign would write."""
    plant, ctrl = load_fmus(fmu_dir)
    base = load_base(fmu_dir, plant, ctrl)
    return execute(make_spec(cfg, base, seed, index), cfg.to_json(), plant, ctrl, load_master(master))


def verify(path: str, k: int = 2, fmu_dir: str = FMU_DIR, seed: int = 0, master: str = "fmpy") -> List[dict]:
    """Re-run k rows of a results table (chosen with `seed`) in this process with the FMUs of
    `fmu_dir` (and `master`) and compare every metric bit for bit: a check that a table still
    describes the FMUs as they are now (the digests in its metadata name the FMUs it was made
    with)."""
    from ..metrics import run_metrics

    df, info = read_table(path)
    cfg = Config.from_json(json.dumps(info["config"]))
    master_blob = load_master(master)
    plant, ctrl = load_fmus(fmu_dir)
    base = load_base(fmu_dir, plant, ctrl)
    pick = np.random.default_rng(seed).choice(len(df), size=min(k, len(df)), replace=False)
    out = []
    for i in sorted(int(x) for x in pick):
        row = df.iloc[i].to_dict()
        case = spec_from_row(row)
        res = simulate_with(master_blob, plant, ctrl, case["plant"], case["controller"], cfg)
        m = run_metrics(res.res, J0=float(case["controller"]["J0"]),
                        tau_max=float(case["controller"].get("tau_max", base.ctrl["tau_max"])),
                        sing_eps=float(case["controller"].get("sing_eps", base.ctrl["sing_eps"])),
                        settle=cfg.settle, settle_by=cfg.settle_by, horizons=cfg.horizons, stop=cfg.stop,
                        error=res.error, t_fail=res.t_fail, fine=res.fine)
        diff = []
        for key, v in m.items():
            w = row[key]
            same = (v == w) or (isinstance(v, float) and isinstance(w, float) and np.isnan(v) and np.isnan(w))
            if not same:
                diff.append(key)
        out.append({"seed": int(row["seed"]), "run": int(row["run"]), "identical": not diff, "differing": diff})
    return out
