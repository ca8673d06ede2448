"""Runs one of the paper's cases in closed loop through the packaged FMUs in fmpy and
writes CSV results and PNG plots (the paper's Figs. 3-12 for Case 1, 13-22 for Case 2).

Master: fmpy's FMU2Slave driven by hand, Gauss-Seidel without delay (at each communication
point the controller reads the plant's outputs, then the plant reads the controller's
command, then both step). The case's parameters come from `target/fmu/cases/CaseN.json`,
written by `cargo run --release -p packaging` from the Rust presets (the one source of
truth for both cases).

Usage: run_case.py [--case 1|2] [--stop T] [--step H] [--out DIR] [--no-plots]
"""

import argparse
import csv
import json
import os
import sys
import time

import numpy as np

from .loop import FMU_DIR, run_closed_loop
from .paths import ROOT
from .plots import plots

ROOT = str(ROOT)


def progress(done, total, started, _last=[-1]):
    """A progress bar on a terminal; a line every 10 % otherwise (CI logs)."""
    pct = int(100 * done / total) if total else 100
    tty = sys.stderr.isatty()
    if pct == _last[0] or (not tty and pct % 10 and done < total):
        return
    _last[0] = pct
    width = 40
    filled = width * pct // 100
    elapsed = time.time() - started
    eta = elapsed * (total - done) / done if done else float("nan")
    line = f"[{'#' * filled}{'.' * (width - filled)}] {pct:3d}%  {elapsed:6.1f} s elapsed, {eta:6.1f} s left"
    sys.stderr.write(("\r" + line) if tty else (line + "\n"))
    if tty and done >= total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def write_csv(path, res):
    names = list(res.dtype.names)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in res:
            w.writerow([repr(float(x)) for x in row])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", type=int, choices=(1, 2), default=1)
    ap.add_argument("--stop", type=float, default=None, help="run length in s (default: the case file's)")
    ap.add_argument("--step", type=float, default=None, help="communication step in s (default: the case file's)")
    ap.add_argument("--out", default=None, help="results folder (default results/caseN)")
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--fmu-dir", default=FMU_DIR,
                    help="folder with the two FMUs and cases/ (default the release archives' target/fmu; "
                         "scripts/run-case.sh passes target/fmu-host, its host-only archives)")
    args = ap.parse_args()

    with open(os.path.join(args.fmu_dir, "cases", f"Case{args.case}.json")) as f:
        case = json.load(f)
    stop = args.stop if args.stop is not None else case["stop_time"]
    step = args.step if args.step is not None else case["step_size"]
    out = args.out or os.path.join(ROOT, "results", f"case{args.case}")
    os.makedirs(out, exist_ok=True)

    started = time.time()
    res = run_closed_loop(case, stop, step, record_every=max(1, int(round(0.01 / step))), fmu_dir=args.fmu_dir,
                          progress=lambda d, n: progress(d, n, started))
    wall = time.time() - started
    write_csv(os.path.join(out, f"case{args.case}.csv"), res)
    files = [] if args.no_plots else plots(res, out, args.case)
    finite = all(np.all(np.isfinite(res[n])) for n in res.dtype.names)
    print(f"Case {args.case}: {stop} s at h = {step} s in {wall:.1f} s wall; all values finite: {finite}")
    print(f"results in {os.path.relpath(out, ROOT)}: case{args.case}.csv" + (", " + ", ".join(files) if files else ""))
    return 0 if finite else 1


if __name__ == "__main__":
    sys.exit(main())
