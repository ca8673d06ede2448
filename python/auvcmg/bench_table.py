"""Timings that `scripts/bench.sh` collects, and the one table it prints.

    python scripts/bench_table.py fmpy  [--stop 60] [--repeats 2]   # real vs null FMUs in fmpy
    python scripts/bench_table.py numpy [--stop 2]                   # numpy closed loop (oracle)
    python scripts/bench_table.py campaign [--n 8]                   # one campaign, both masters, dask
    python scripts/bench_table.py table                               # criterion + the two above
    python scripts/bench_table.py table --doc [MD]                    # ... also into docs/PERFORMANCE.md

`fmpy` runs the Case 1 closed loop with `auvcmg.loop.run_closed_loop`
(recording every 10 ms, as `scripts/run_case.py` does) on the packaged FMUs
(`target/fmu`) and on the do-nothing FMUs with the same variables built with the same
runtime (`target/bench/fmu-null`, `cargo run --release -p fmu-bench --bin package-null`);
the models' share of the fmpy run is (t_real - t_null) / t_real. `numpy` times the
independent numpy implementation of the closed loop (`tests/python/oracle/closed_loop.py`)
on Case 1 at the same 1 ms step. `table` reads criterion's estimates from
`target/criterion/` and the two JSON files written to `target/bench/`, and prints the
table and the goals of docs/PERFORMANCE.md (with `--doc`, also into its generated block).
`campaign` runs one campaign with FMPy's and the compiled master, serially and on dask
(`auvcmg.campaign.throughput`), into `target/bench/campaign.json`.
Only wall-clock medians/minima are reported;
nothing here asserts a duration.
"""

import argparse
import json
import os
import sys
import time
from pathlib import Path

from .paths import FMU_DIR, ROOT, TARGET

NULL_DIR = TARGET / "bench" / "fmu-null"
OUT_DIR = TARGET / "bench"
CRITERION = TARGET / "criterion"
H = 0.001


def _case1():
    return json.loads((FMU_DIR / "cases" / "Case1.json").read_text())


def cmd_fmpy(args):
    from .loop import run_closed_loop

    case = _case1()
    record_every = max(1, int(round(0.01 / H)))
    res = {"stop": args.stop, "step": H, "record_every": record_every, "runs": {}}
    for label, d in (("real", FMU_DIR), ("null", NULL_DIR)):
        for name in ("AuvCmgPlant.fmu", "FtcesoSmcController.fmu"):
            if not (d / name).is_file():
                sys.exit(f"bench_table: {d / name} is missing (scripts/bench.sh packages it)")
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            run_closed_loop(case, args.stop, H, record_every=record_every, fmu_dir=str(d))
            times.append(time.perf_counter() - t0)
        res["runs"][label] = times
        print(f"fmpy {label}: {min(times):.3f} s for {args.stop:g} s ({', '.join(f'{t:.3f}' for t in times)})")
    _write("fmpy.json", res)


def _oracle_closed_loop():
    """tests/python/oracle/closed_loop.py, the independent numpy witness (it stays out of this
    package), loaded from its file as the package `oracle`."""
    import importlib.util

    init = ROOT / "tests" / "python" / "oracle" / "__init__.py"
    if "oracle" not in sys.modules:
        spec = importlib.util.spec_from_file_location("oracle", init, submodule_search_locations=[str(init.parent)])
        mod = importlib.util.module_from_spec(spec)
        sys.modules["oracle"] = mod
        spec.loader.exec_module(mod)
    import importlib

    return importlib.import_module("oracle.closed_loop")


def cmd_numpy(args):
    ocl = _oracle_closed_loop()

    case = _case1()
    pp = ocl.fmu_start_values(FMU_DIR / "AuvCmgPlant.fmu")
    pp.update(case.get("plant", {}))
    cp = ocl.fmu_start_values(FMU_DIR / "FtcesoSmcController.fmu")
    cp.update(case.get("controller", {}))
    t0 = time.perf_counter()
    ocl.run_closed_loop(pp, cp, args.stop, H, record=False)
    dt = time.perf_counter() - t0
    n = int(round(args.stop / H))
    print(f"numpy closed loop: {dt:.2f} s for {n} steps = {dt / n * 1e6:.0f} us per step")
    _write("numpy.json", {"stop": args.stop, "step": H, "steps": n, "seconds": dt})


def cmd_campaign(args):
    """The campaign of auvcmg.campaign.throughput with both masters, serial and on dask."""
    from .campaign.throughput import measure

    _write("campaign.json", measure(n=args.n))


def _write(name, obj):
    OUT_DIR.mkdir(parents=True, exist_ok=True)
    (OUT_DIR / name).write_text(json.dumps(obj, indent=2))


def _criterion(group, bench):
    """(seconds per communication step, 95 % CI low, high) of a criterion benchmark."""
    d = CRITERION / group / bench / "new"
    est = json.loads((d / "estimates.json").read_text())
    meta = json.loads((d / "benchmark.json").read_text())
    thr = meta.get("throughput") or {}
    per = float(thr.get("Elements", 1))
    m = est["median"]
    ci = m["confidence_interval"]
    return m["point_estimate"] * 1e-9 / per, ci["lower_bound"] * 1e-9 / per, ci["upper_bound"] * 1e-9 / per


def _us(s):
    return f"{s * 1e6:8.3f}"


def cmd_table(_args):
    rows = []
    goals = []
    for group, label in (("plant_step", "plant fmi2DoStep, h = 1 ms"),
                         ("controller_step", "controller fmi2DoStep, h = 1 ms"),
                         ("case1_closed_loop_60s", "Case 1 closed loop, 60 s at 1 ms")):
        try:
            c, clo, chi = _criterion(group, "c_abi")
            n, nlo, nhi = _criterion(group, "native")
        except FileNotFoundError:
            print(f"(no criterion results for {group}: run scripts/bench.sh)")
            continue
        over = c / n - 1.0
        rows.append((label, c, n, over))
        goals.append((f"FMI overhead <= 10 % ({label})", over <= 0.10, f"{over * 100:+.1f} %"))
        if group == "case1_closed_loop_60s":
            rt = H / c
            goals.append(("closed loop >= 1000x real time through the C ABI", rt >= 1000, f"{rt:,.0f}x"))
            closed_c = c
    print()
    print("| what | C ABI (us/step) | native (us/step) | FMI overhead |")
    print("|---|---:|---:|---:|")
    for label, c, n, over in rows:
        print(f"| {label} | {_us(c)} | {_us(n)} | {over * 100:+.1f} % |")
    extra = []
    for group, name in (("breakdown", "exchange_36_values"), ("breakdown", "plant_outputs"),
                        ("breakdown", "plant_params_from"), ("breakdown", "plant_index_of_runtime_x44"),
                        ("breakdown", "controller_params_from"), ("breakdown", "controller_check_values"),
                        ("breakdown", "plant_model_clone"), ("runtime", "null_plant_do_step"),
                        ("runtime", "null_controller_do_step")):
        try:
            extra.append((f"{group}/{name}", _criterion(group, name)[0]))
        except FileNotFoundError:
            pass
    if extra:
        print()
        print("| breakdown (criterion groups `breakdown`, `runtime`) | us per call |")
        print("|---|---:|")
        for name, s in extra:
            print(f"| {name} | {_us(s)} |")
    npy = OUT_DIR / "numpy.json"
    if npy.is_file() and rows:
        d = json.loads(npy.read_text())
        per = d["seconds"] / d["steps"]
        print()
        print("| Case 1 closed loop, 1 ms | us/step | ratio to the C ABI loop |")
        print("|---|---:|---:|")
        print(f"| numpy implementation (tests/python/oracle) | {_us(per)} | {per / closed_c:,.0f}x slower |")
        print(f"| two FMUs through the C ABI (criterion) | {_us(closed_c)} | 1x |")
        goals.append(("C ABI closed loop >= 500x faster than numpy", per / closed_c >= 500, f"{per / closed_c:,.0f}x"))
    fm = OUT_DIR / "fmpy.json"
    if fm.is_file():
        d = json.loads(fm.read_text())
        n = int(round(d["stop"] / d["step"]))
        real, null = min(d["runs"]["real"]), min(d["runs"]["null"])
        share = (real - null) / real
        print()
        print(f"| fmpy loop (auvcmg.loop, Case 1, {d['stop']:g} s, record every {d['record_every']} steps) "
              "| s | us/step |")
        print("|---|---:|---:|")
        print(f"| real FMUs | {real:.3f} | {_us(real / n)} |")
        print(f"| do-nothing FMUs, same variables, same runtime | {null:.3f} | {_us(null / n)} |")
        print(f"| our share (t_real - t_null) / t_real | {share * 100:.1f} % | {_us((real - null) / n)} |")
        goals.append(("our share of an fmpy run < 20 %", share < 0.20, f"{share * 100:.1f} %"))
    cj = OUT_DIR / "campaign.json"
    if cj.is_file():
        goals += _campaign_tables(json.loads(cj.read_text()))
    print()
    print("| goal | met | measured |")
    print("|---|---|---:|")
    for g, ok, v in goals:
        print(f"| {g} | {'yes' if ok else 'NO'} | {v} |")


def _campaign_tables(d):
    """The campaign tables (auvcmg.campaign.throughput) and their goal rows."""
    c, ms = d["campaign"], d["masters"]
    print()
    print(f"Campaign: Case {c['case']}, {c['n']} runs of {c['stop']:g} s at {c['step'] * 1e3:g} ms, presets "
          f"{','.join(c['presets'])}, spread U({c['spread'][0]:g}, {c['spread'][1]:g}), seed {c['seed']}. "
          f"Rows of the two masters identical (all columns but `master`, `wall_s`): "
          f"{'yes' if d.get('masters_same_rows') else 'NO'}.")
    print()
    print("| master, one core, no dask | run: stepping and recording (s) | row: metrics (s) | s per run "
          "| runs/s per core | against fmpy |")
    print("|---|---:|---:|---:|---:|---:|")
    base = ms["fmpy"]["serial"]["run_s"] if "fmpy" in ms else None
    for name, m in ms.items():
        sr = m["serial"]
        ratio = f"{base / sr['run_s']:.2f}x" if base else ""
        print(f"| {name} | {sr['sim_s']:.3f} | {sr['row_s']:.4f} | {sr['run_s']:.3f} | {1 / sr['run_s']:.3f} | {ratio} |")
    print()
    print("| master | where | workers | start-up (s) | compute (s) | runs/s | efficiency | dask per run (s) "
          "| rows as serial |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---|")
    where = {"local_1": "LocalCluster", "local_2": "LocalCluster",
             "distributed_2": "`dask scheduler` + 2 `dask worker`, loopback"}
    est = {}
    for name, m in ms.items():
        run_s = m["serial"]["run_s"]
        for key, r in m["dask"].items():
            rate = c["n"] / r["compute_s"]
            eff = rate * run_s / r["workers"]
            over = r["compute_s"] * r["workers"] / c["n"] - r["run_wall_mean_s"] - m["serial"]["row_s"]
            print(f"| {name} | {where[key]} | {r['workers']} | {r['startup_s']:.2f} | {r['compute_s']:.2f} | "
                  f"{rate:.3f} | {eff * 100:.0f} % | {over:+.3f} | {'yes' if r['same_rows'] else 'NO'} |")
            if key == "local_1":
                est[name] = (run_s, over)
    ck = d.get("checkpoint")
    if est:
        print()
        print("| 64 cores, estimated | s per run and core | runs/s | runs/hour |")
        print("|---|---:|---:|---:|")
        for name, (run_s, over) in est.items():
            per = run_s + max(over, 0.0)
            print(f"| {name} | {per:.3f} | {64 / per:.1f} | {64 / per * 3600:,.0f} |")
        if ck:
            w = ck["write_s"] / ck["rows"]
            print()
            print(f"A checkpoint rewrites the whole table: {ck['rows']} rows took {ck['write_s']:.3f} s "
                  f"({w * 1e6:.1f} us per row).")
    goals = []
    if "fmpy" in ms and "compiled" in ms:
        r = ms["fmpy"]["serial"]["run_s"] / ms["compiled"]["serial"]["run_s"]
        goals.append(("compiled campaign master >= 5x the fmpy master (runs/s per core)", r >= 5, f"{r:.2f}x"))
    return goals


DOC_BLOCK = "scripts/bench_table.py table --doc"


def cmd_table_doc(args):
    """`table`, printed and written into the generated block of docs/PERFORMANCE.md, with
    the date and the machine's load (the figures depend on both)."""
    import contextlib
    import datetime
    import io
    import platform

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        cmd_table(args)
    body = buf.getvalue()
    print(body, end="")
    if "(no criterion results" in body:
        sys.exit("bench_table: criterion results are missing; not writing the document (run scripts/bench.sh)")
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    head = (f"Measured {datetime.date.today().isoformat()} by `bash scripts/bench.sh` on {platform.machine()} with "
            f"{os.cpu_count()} CPUs (load average at the end: {load}); us per communication step of 1 ms.")
    from .docblock import write_block

    write_block(args.doc, DOC_BLOCK, head + "\n" + body)
    print(f"wrote the tables of {Path(args.doc).name}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("fmpy")
    f.add_argument("--stop", type=float, default=60.0)
    f.add_argument("--repeats", type=int, default=2)
    c = sub.add_parser("campaign")
    c.add_argument("--n", type=int, default=8, help="runs of the campaign (60 s each)")
    n = sub.add_parser("numpy")
    n.add_argument("--stop", type=float, default=2.0)
    t = sub.add_parser("table")
    t.add_argument("--doc", nargs="?", const=str(ROOT / "docs" / "PERFORMANCE.md"), default=None, metavar="MD",
                   help="also write the tables into the generated block of docs/PERFORMANCE.md (or MD)")
    args = ap.parse_args()
    if args.cmd == "table" and args.doc:
        cmd_table_doc(args)
        return
    {"fmpy": cmd_fmpy, "numpy": cmd_numpy, "campaign": cmd_campaign, "table": cmd_table}[args.cmd](args)


if __name__ == "__main__":
    main()
