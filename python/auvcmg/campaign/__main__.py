"""Command line: python -m auvcmg.campaign {run,sizing,plot,summary} ... (the auvcmg package is installed in .venv by scripts/setup.sh)."""

import argparse
import os
import sys

from .sampling import FMU_DIR, Config


def _floats(text):
    """'20,40,60' -> [20, 40, 60]; '40:400:10' -> 40, 50, ..., 400 (inclusive)."""
    out = []
    for part in str(text).split(","):
        part = part.strip()
        if not part:
            continue
        if part.count(":") == 2:
            lo, hi, st = (float(x) for x in part.split(":"))
            k = 0
            while lo + k * st <= hi + 1e-9 * st:
                out.append(round(lo + k * st, 10))
                k += 1
        else:
            out.append(float(part))
    return out


def _common(p):
    p.add_argument("--out", required=True, help="Parquet file (resumed when it exists)")
    p.add_argument("--scheduler", default=None, help="address of a dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster worker processes (default: CPU count)")
    p.add_argument("--step", type=float, default=0.001, help="communication step (s), default 1 ms")
    p.add_argument("--record-dt", type=float, default=0.01, help="sampling of the metrics' signals (s)")
    p.add_argument("--fmu-dir", default=FMU_DIR, help="folder with the two FMUs, cases/ and parameters/ (default target/fmu)")
    p.add_argument("--checkpoint-every", type=int, default=25, help="rewrite the output every N finished runs")
    p.add_argument("--overwrite", action="store_true", help="start afresh instead of resuming")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--master", choices=("fmpy", "compiled"), default="fmpy",
                   help="who steps the FMUs: FMPy (default) or the compiled master (host crate's campaign-master, "
                        "the same rows bit for bit, several times faster)")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m auvcmg.campaign", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)

    r = sub.add_parser("run", help="N closed-loop runs with sampled settings")
    r.add_argument("--n", type=int, required=True, help="number of runs (indices 0..N-1)")
    r.add_argument("--seed", type=int, required=True)
    _common(r)
    r.add_argument("--case", type=int, choices=(1, 2), default=1, help="base case (reference, disturbance shape)")
    r.add_argument("--stop", type=float, default=60.0, help="run length (s)")
    r.add_argument("--presets", default="A", help="A, B or A,B (paired: runs 2k, 2k+1 share their draws)")
    r.add_argument("--spread", default="0", help="plant scatter s, or lo:hi drawn per run (default 0)")
    r.add_argument("--dist", choices=("lognormal", "uniform"), default="lognormal",
                   help="plant factors exp(s z), z~N(0,1), or 1 + s u, u~U(-1,1)")
    r.add_argument("--j0", default="300", help="J0 (N m s), or lo:hi uniform; plant and controller alike")
    r.add_argument("--dist-amp", default="1", help="disturbance amplitude factor per axis, or lo:hi uniform")
    r.add_argument("--dist-freq", default="1", help="disturbance frequency factor per axis, or lo:hi log-uniform")
    r.add_argument("--attitude", choices=("case", "uniform"), default="case",
                   help="desired initial attitude: the case's, or uniform over all rotations (Shoemake)")
    r.add_argument("--gain-spread", default="0", help="gain scatter (lognormal), or lo:hi per run")
    r.add_argument("--nominal", choices=("A", "preset"), default="A",
                   help="controller's nominal model: A (0.8 x preset A, the FMU default) or preset (0.8 x the run's preset)")
    r.add_argument("--hold", default="", help="plant parameters not scattered, e.g. m,h_meta (the restoring moment)")
    r.add_argument("--scatter-only", default="", help="scatter only these plant parameters (the others are held)")
    r.add_argument("--settle-by", type=float, default=20.0, help="||xi_e|| must stay below 0.01 from this time")
    r.add_argument("--horizons", default="20,40,60,80", help="T for the min |det(C Theta)| over [0, T] columns")

    s = sub.add_parser("sizing", help="the J0 sizing sweep: nominal cases over a J0 grid")
    _common(s)
    s.add_argument("--cases", default="1,2")
    s.add_argument("--presets", default="A")
    s.add_argument("--j0s", default="40:400:10", help="grid: list and/or lo:hi:step (inclusive)")
    s.add_argument("--stops", default="20,40,60,80", help="run lengths T; one run of max(T) per grid point")

    pl = sub.add_parser("plot", help="figures of results/sizing tables")
    pl.add_argument("files", nargs="+")
    pl.add_argument("--out", required=True, help="folder for the PNGs")

    sm = sub.add_parser("summary", help="the study's numbers as Markdown")
    sm.add_argument("files", nargs="+")
    sm.add_argument("--preset", default=None, help="only the runs of this preset")

    cp = sub.add_parser("compare", help="two campaigns' runs paired on (seed, sample), e.g. preset A against B")
    cp.add_argument("left")
    cp.add_argument("right")
    cp.add_argument("--left-preset", default=None)
    cp.add_argument("--right-preset", default=None)

    vf = sub.add_parser("verify", help="re-run a few rows with the current FMUs and compare bit for bit")
    vf.add_argument("files", nargs="+")
    vf.add_argument("--k", type=int, default=2, help="rows per file")
    vf.add_argument("--fmu-dir", default=FMU_DIR)
    vf.add_argument("--master", choices=("fmpy", "compiled"), default="fmpy")

    args = ap.parse_args(argv)
    log = (lambda *a: print(*a, file=sys.stderr))

    if args.cmd in ("run", "sizing"):
        from .runner import ResumeMismatch, run_campaign

        if args.cmd == "run":
            from .sampling import SCATTERED

            hold = [x.strip() for x in args.hold.split(",") if x.strip()]
            only = [x.strip() for x in args.scatter_only.split(",") if x.strip()]
            if only:
                unknown = [x for x in only if x not in SCATTERED]
                if unknown:
                    ap.error(f"--scatter-only: {unknown} are not scattered parameters")
                hold += [x for x in SCATTERED if x not in only]
            cfg = Config(case=args.case, hold=tuple(hold), nominal=args.nominal, stop=args.stop, step=args.step, record_dt=args.record_dt,
                         presets=tuple(x.strip() for x in args.presets.split(",") if x.strip()),
                         spread=args.spread, dist=args.dist, j0=args.j0, dist_amp=args.dist_amp,
                         dist_freq=args.dist_freq, attitude=args.attitude, gain_spread=args.gain_spread,
                         settle_by=args.settle_by, horizons=tuple(_floats(args.horizons)))
            n, seed = args.n, args.seed
        else:
            stops = _floats(args.stops)
            cases = [int(c) for c in _floats(args.cases)]
            presets = [x.strip().upper() for x in args.presets.split(",") if x.strip()]
            cfg = Config(case=cases[0], stop=max(stops), step=args.step, record_dt=args.record_dt,
                         presets=tuple(presets), horizons=tuple(stops), kind="grid",
                         grid={"cases": cases, "presets": presets, "j0s": _floats(args.j0s)})
            n, seed = None, 0
        try:
            run_campaign(cfg, n, seed, args.out, scheduler=args.scheduler, workers=args.workers,
                                 progress=not args.no_progress, fmu_dir=args.fmu_dir,
                                 checkpoint_every=args.checkpoint_every, overwrite=args.overwrite, log=log,
                                 master=args.master)
        except ResumeMismatch as e:
            log(f"error: {e}")
            return 2
        if args.cmd == "sizing":
            from .report import summarize
            from .runner import read_table

            df, info = read_table(args.out)
            print(summarize(df, info))
        return 0

    from .runner import read_table

    if args.cmd == "summary":
        from .report import summarize

        for f in args.files:
            df, info = read_table(f)
            if args.preset:
                df = df[df["preset"] == args.preset.upper()].reset_index(drop=True)
            print(f"## {os.path.basename(f)}" + (f" (preset {args.preset.upper()})" if args.preset else "") + "\n")
            print(summarize(df, info))
        return 0

    if args.cmd == "verify":
        from .runner import verify

        bad = 0
        for f in args.files:
            _, info = read_table(f)
            for r in verify(f, args.k, args.fmu_dir, master=args.master):
                bad += not r["identical"]
                print(f"{os.path.basename(f)}: seed {r['seed']} run {r['run']}: "
                      + ("identical" if r["identical"] else f"DIFFERS in {', '.join(r['differing'])}")
                      + f" (made with plant {info['plant_sha256'][:12]}, controller {info['controller_sha256'][:12]})")
        return 1 if bad else 0

    if args.cmd == "compare":
        from .report import compare

        dl, _ = read_table(args.left)
        dr, _ = read_table(args.right)
        if args.left_preset:
            dl = dl[dl["preset"] == args.left_preset.upper()]
        if args.right_preset:
            dr = dr[dr["preset"] == args.right_preset.upper()]
        ll = os.path.splitext(os.path.basename(args.left))[0] + (f" [{args.left_preset}]" if args.left_preset else "")
        lr = os.path.splitext(os.path.basename(args.right))[0] + (f" [{args.right_preset}]" if args.right_preset else "")
        print(compare(dl, dr, ll, lr))
        return 0

    if args.cmd == "plot":
        from .plots import plot_file

        for f in args.files:
            df, info = read_table(f)
            tag = "" if len(args.files) == 1 else os.path.splitext(os.path.basename(f))[0] + "_"
            for path in plot_file(df, info, args.out, tag):
                print(path)
        return 0
    return 1


if __name__ == "__main__":
    sys.exit(main())
