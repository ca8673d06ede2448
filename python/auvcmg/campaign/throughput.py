"""Campaign throughput: the same campaign with both masters, and its scaling on dask
(docs/PERFORMANCE.md, "Campaigns"; `python scripts/bench_table.py campaign`, run by
`scripts/bench.sh`). It measures, it asserts nothing.

One campaign (`CAMPAIGN`: Case 1, 60 s at 1 ms, presets A and B, plant scatter
U(0, 0.3), J0 U(150, 400), seed 15) is run

1. serially in this process, without dask, run by run, timing separately the run
   (`SimResult`: stepping and recording, the FMUs' extraction is cached before) and the
   row (`row_of`: the metrics): the cost per run of each master, and its runs per second
   on one core;
2. through `run_campaign` on a LocalCluster of 1 and of 2 worker processes;
3. through `run_campaign` on a distributed scheduler (`dask scheduler`) with two
   single-threaded workers (`dask worker --nthreads 1`), all on loopback, started as
   separate processes the way a cluster is.

The rows of every execution of one master are compared with the serial ones (all
columns but `wall_s`, `master`), and the rows of the two masters with each other: a
figure of a run that did not give the same table is not reported as a figure of it.

For the dask runs, `startup_s` is the cluster's start and the FMUs' broadcast (what a
campaign pays once) and `compute_s` the rest (first submit to the last row written), from
`run_campaign`'s statistics. Each row's `wall_s` is its run as the worker timed it (the
first run of a worker process includes extracting the FMUs); what dask adds per run is
`compute_s * workers / n - mean(wall_s) - (serial metrics cost per run)`: scheduling,
moving specs and rows, and the client's bookkeeping.
"""

import os
import signal
import subprocess
import sys
import tempfile
import time

from .runner import MASTERS, load_base, load_fmus, load_master, make_spec, read_table, row_of, run_campaign
from .runner import simulate_with
from .sampling import FMU_DIR, Config

CAMPAIGN = dict(case=1, stop=60.0, step=0.001, presets=("A", "B"), spread=(0.0, 0.3), j0=(150.0, 400.0))
SEED = 15


def _comparable(df):
    return df.drop(columns=["wall_s", "master"]).sort_values(["seed", "run"]).reset_index(drop=True)


def _same(a, b):
    import pandas as pd

    try:
        pd.testing.assert_frame_equal(_comparable(a), _comparable(b), check_exact=True)
        return True
    except AssertionError:
        return False


def serial(cfg: Config, n: int, master: str, fmu_dir=FMU_DIR):
    """Runs 0..n-1 in this process: the rows, seconds per run simulating and making rows."""
    import pandas as pd

    blob = load_master(master)
    plant, ctrl = load_fmus(fmu_dir)
    base = load_base(fmu_dir, plant, ctrl)
    specs = [make_spec(cfg, base, SEED, i) for i in range(n)]
    # Extract the FMUs (and write the binary) before timing: a worker does it once.
    simulate_with(blob, plant, ctrl, specs[0]["plant"], specs[0]["controller"], Config(**{**cfg.__dict__, "stop": 0.01}))
    rows, t_sim, t_row = [], 0.0, 0.0
    for spec in specs:
        t0 = time.perf_counter()
        res = simulate_with(blob, plant, ctrl, spec["plant"], spec["controller"], cfg)
        t1 = time.perf_counter()
        row = row_of(spec, cfg, res.res, res.error, res.t_fail, res.wall_s, res.fine)
        row["master"] = master
        t2 = time.perf_counter()
        rows.append(row)
        t_sim += t1 - t0
        t_row += t2 - t1
    return pd.DataFrame(rows), t_sim / n, t_row / n


def _dask_run(cfg, n, master, out, fmu_dir, **where):
    t0 = time.perf_counter()
    stats = run_campaign(cfg, n, SEED, out, progress=False, fmu_dir=fmu_dir, master=master, overwrite=True,
                         checkpoint_every=10 ** 9, **where)
    wall = time.perf_counter() - t0
    df, _ = read_table(out)
    return df, {"wall_s": wall, "startup_s": stats["startup_s"], "compute_s": stats["compute_s"],
                "run_wall_mean_s": float(df["wall_s"].mean()), "run_wall_max_s": float(df["wall_s"].max())}


class LoopbackCluster:
    """`dask scheduler` and `workers` x `dask worker --nthreads 1` on 127.0.0.1, as separate
    processes (a cluster as one is started by hand), stopped on exit."""

    def __init__(self, workers=2):
        self.workers = workers
        self.procs = []

    def __enter__(self):
        bindir = os.path.dirname(sys.executable)
        dask = os.path.join(bindir, "dask")
        self.dir = tempfile.TemporaryDirectory(prefix="campaign-cluster-")
        sf = os.path.join(self.dir.name, "scheduler.json")
        quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        self.procs.append(subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                            "--no-dashboard", "--scheduler-file", sf], **quiet))
        for _ in range(self.workers):
            self.procs.append(subprocess.Popen([dask, "worker", "--scheduler-file", sf, "--nthreads", "1",
                                                "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1",
                                                "--local-directory", self.dir.name], **quiet))
        from distributed import Client

        deadline = time.time() + 120
        while not os.path.exists(sf):
            if time.time() > deadline:
                raise RuntimeError("dask scheduler did not start")
            time.sleep(0.2)
        with Client(scheduler_file=sf) as c:
            c.wait_for_workers(self.workers, timeout=120)
            self.address = c.scheduler.address
        return self

    def __exit__(self, *exc):
        for p in reversed(self.procs):
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for p in self.procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
        self.dir.cleanup()


def measure(n: int = 8, masters=MASTERS, fmu_dir=FMU_DIR, log=print, stop=None):
    """Every measurement of the module doc, as one JSON-able dict (`stop` shortens the runs,
    for a test of the machinery)."""
    campaign = dict(CAMPAIGN, stop=CAMPAIGN["stop"] if stop is None else stop)
    cfg = Config(**campaign)
    out = {"campaign": {**campaign, "seed": SEED, "n": n, "presets": list(campaign["presets"]),
                        "spread": list(campaign["spread"]), "j0": list(campaign["j0"])},
           "cpus": os.cpu_count(), "masters": {}}
    tables = {}
    with tempfile.TemporaryDirectory(prefix="campaign-bench-") as d:
        for master in masters:
            log(f"campaign bench: {master}: serial, {n} runs")
            ref, sim, row = serial(cfg, n, master, fmu_dir)
            tables[master] = ref
            m = {"serial": {"sim_s": sim, "row_s": row, "run_s": sim + row}, "dask": {}}
            for label, where in (("local_1", {"workers": 1}), ("local_2", {"workers": 2})):
                log(f"campaign bench: {master}: {label}")
                df, t = _dask_run(cfg, n, master, os.path.join(d, f"{master}-{label}.parquet"), fmu_dir, **where)
                m["dask"][label] = dict(t, workers=where["workers"], same_rows=_same(df, ref))
            log(f"campaign bench: {master}: dask scheduler + 2 dask workers on loopback")
            with LoopbackCluster(2) as cl:
                df, t = _dask_run(cfg, n, master, os.path.join(d, f"{master}-dist.parquet"), fmu_dir,
                                  scheduler=cl.address)
            m["dask"]["distributed_2"] = dict(t, workers=2, same_rows=_same(df, ref))
            out["masters"][master] = m
        if len(tables) == 2:
            out["masters_same_rows"] = _same(tables["fmpy"], tables["compiled"])
        # What a checkpoint costs as a table grows (run_campaign rewrites the whole file).
        big = tables[masters[0]]
        import pandas as pd

        reps = max(1, 2000 // len(big))
        wide = pd.concat([big] * reps, ignore_index=True)
        wide["run"] = range(len(wide))
        from .runner import write_table

        t0 = time.perf_counter()
        write_table(os.path.join(d, "checkpoint.parquet"), wide, {"bench": True})
        out["checkpoint"] = {"rows": len(wide), "write_s": time.perf_counter() - t0}
    out["load_avg"] = list(os.getloadavg())
    return out
