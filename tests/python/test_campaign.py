"""The campaign tool (auvcmg.campaign, docs/CAMPAIGN.md): a small campaign through dask's local
cluster with 2 worker processes; the same seed gives the same table with another worker
count and with the compiled master (its failed runs too); resuming skips finished runs; a
row equals a direct run of its settings; the per-process FMU cache; the sampling's
reproducibility and uniform attitudes.

Run from the repository root:  python -m pytest tests/python/test_campaign.py -q
"""

import math

import numpy as np
import pandas as pd  # requirements.txt pins pandas, pyarrow, dask, distributed, tqdm
import pytest

from auvcmg.campaign import sampling
from auvcmg.campaign.runner import (ResumeMismatch, execute, load_base, load_fmus, make_spec, read_table,
                                    run_campaign, spec_from_row, verify)
from auvcmg.campaign.sampling import Config, shoemake
from auvcmg.metrics import run_metrics

SEED = 11
N = 4
# Everything sampled at once: plant scatter, J0, disturbance, uniform attitudes, gains, A and B.
CFG = Config(case=1, stop=3.0, step=0.001, presets=("A", "B"), spread=(0.0, 0.3), j0=(150.0, 400.0),
             dist_amp=(0.5, 2.0), dist_freq=(0.5, 2.0), attitude="uniform", gain_spread=0.1,
             horizons=(1.0, 3.0, 5.0))
NOT_METRICS = {"wall_s", "master"}  # the only columns that may differ between two executions


@pytest.fixture(scope="module")
def fmu_dir(plant_fmu, controller_fmu):
    assert plant_fmu.parent == controller_fmu.parent
    return str(plant_fmu.parent)


@pytest.fixture(scope="module")
def two_workers(fmu_dir, tmp_path_factory):
    """The 4-run campaign through a LocalCluster of 2 worker processes."""
    out = tmp_path_factory.mktemp("c2") / "results.parquet"
    stats = run_campaign(CFG, N, SEED, str(out), workers=2, progress=False, fmu_dir=fmu_dir)
    df, info = read_table(out)
    return stats, df, info, out


def _comparable(df):
    return df.drop(columns=sorted(NOT_METRICS)).sort_values(["seed", "run"]).reset_index(drop=True)


def test_small_campaign_on_two_workers(two_workers):
    stats, df, info, _ = two_workers
    assert stats["executed"] == N and stats["skipped"] == 0
    assert list(df["run"]) == list(range(N)) and set(df["seed"]) == {SEED}
    assert list(df["preset"]) == ["A", "B", "A", "B"]
    assert list(df["sample"]) == [0, 0, 1, 1]
    # Paired presets: runs 2k and 2k+1 share every sampled value but the preset's coefficients.
    for k in (0, 1):
        a, b = df.iloc[2 * k], df.iloc[2 * k + 1]
        for col in ("J0", "ctrl.q_d0[1]", "ctrl.k1", "plant.w_d[2]", "plant.Ix", "spread"):
            assert a[col] == b[col], col
        assert a["plant.M_qq"] / b["plant.M_qq"] == pytest.approx(-188.0 / -9.4, rel=1e-12)
    # The plant's and the controller's J0 are equal in every run.
    assert (df["plant.J0"] == df["ctrl.J0"]).all() and (df["J0"] == df["plant.J0"]).all()
    assert df["J0"].between(150.0, 400.0).all()
    q = df[[f"ctrl.q_d0[{i}]" for i in range(1, 5)]].to_numpy()
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    for col in ("settle_time", "steady_err", "sat_time", "min_det", "h_frac_max", "failed", "fail_reason",
                "min_det_T1", "min_det_T3", "min_det_T5", "fmu_error"):
        assert col in df.columns, col
    assert df["t_end"].eq(3.0).all() and (df["fmu_error"] == "").all()
    assert df["min_det_T5"].isna().all() and df["min_det_T3"].eq(df["min_det"]).all()
    # 3 s runs cannot have settled by 20 s: every run fails with at least not_settled.
    assert df["fail_reasons"].str.contains("not_settled").all()
    assert info["config"] == __import__("json").loads(CFG.to_json())
    assert len(info["plant_sha256"]) == 64 and len(info["controller_sha256"]) == 64


def test_same_seed_same_table_with_another_worker_count(two_workers, fmu_dir, tmp_path):
    _, df2, _, _ = two_workers
    out = tmp_path / "one.parquet"
    run_campaign(CFG, N, SEED, str(out), workers=1, progress=False, fmu_dir=fmu_dir)
    df1, _ = read_table(out)
    pd.testing.assert_frame_equal(_comparable(df1), _comparable(df2), check_exact=True)


def test_resume_skips_finished_runs(two_workers, fmu_dir, tmp_path):
    _, full, _, _ = two_workers
    out = tmp_path / "resume.parquet"
    s1 = run_campaign(CFG, 2, SEED, str(out), workers=2, progress=False, fmu_dir=fmu_dir)
    first, _ = read_table(out)
    assert s1["executed"] == 2 and list(first["run"]) == [0, 1]
    s2 = run_campaign(CFG, N, SEED, str(out), workers=2, progress=False, fmu_dir=fmu_dir)
    assert s2["skipped"] == 2 and s2["executed"] == 2
    both, _ = read_table(out)
    assert list(both["run"]) == list(range(N))
    # The finished runs were not redone: their rows, wall time included, are untouched.
    pd.testing.assert_frame_equal(both.iloc[:2].reset_index(drop=True), first, check_exact=True)
    pd.testing.assert_frame_equal(_comparable(both), _comparable(full), check_exact=True)
    s3 = run_campaign(CFG, N, SEED, str(out), workers=2, progress=False, fmu_dir=fmu_dir)
    assert s3["executed"] == 0 and s3["skipped"] == N
    # `verify` re-runs rows in-process with the FMUs: bit-identical.
    assert all(r["identical"] for r in verify(str(out), 2, fmu_dir)), verify(str(out), 2, fmu_dir)
    # Another configuration into the same file is refused.
    other = Config(**{**CFG.__dict__, "stop": 2.0})
    with pytest.raises(ResumeMismatch):
        run_campaign(other, N, SEED, str(out), workers=1, progress=False, fmu_dir=fmu_dir)


def test_row_equals_a_direct_run(two_workers, fmu_dir):
    """Rebuild the case from a row's settings columns, run it with the repo's own master
    (auvcmg.loop.run_closed_loop): the same metrics, bit for bit."""
    from auvcmg.loop import run_closed_loop
    from auvcmg.metrics import claims_metrics

    _, df, _, _ = two_workers
    for idx in (1, 2):  # a preset-B and a preset-A run
        row = df.iloc[idx].to_dict()
        case = spec_from_row(row)
        assert case["plant"]["J0"] == case["controller"]["J0"]
        res = run_closed_loop(case, CFG.stop, CFG.step, record_every=CFG.record_every, fmu_dir=fmu_dir)
        m = run_metrics(res, J0=case["controller"]["J0"], tau_max=100.0, settle=CFG.settle, settle_by=CFG.settle_by,
                        horizons=CFG.horizons, stop=CFG.stop)
        for k, v in m.items():
            got = row[k]
            if isinstance(v, float) and math.isnan(v):
                assert isinstance(got, float) and math.isnan(got), k
            else:
                assert got == v, (k, got, v)
        c = claims_metrics(res)
        assert row["settle_time"] == c["settle_time"]
        assert row["min_det"] == c["min_det_C_theta"]
        assert [row[f"max_abs_h[{i}]"] for i in (1, 2, 3)] == c["max_abs_h"]
        assert [row[f"max_abs_tau_d[{i}]"] for i in (1, 2, 3)] == c["max_abs_tau_d"]


def test_distributed_scheduler_and_one_extraction_per_process(fmu_dir, tmp_path, two_workers):
    """--scheduler ADDRESS: the same runs on an existing cluster; each worker process
    extracts each FMU once however many runs (and campaigns) it executes."""
    from distributed import Client, LocalCluster

    _, full, _, _ = two_workers
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        out = tmp_path / "remote.parquet"
        run_campaign(CFG, N, SEED, str(out), scheduler=cluster.scheduler_address, progress=False, fmu_dir=fmu_dir)
        run_campaign(CFG, 2, SEED + 1, str(out), scheduler=cluster.scheduler_address, progress=False, fmu_dir=fmu_dir)
        with Client(cluster) as client:
            counts = client.run(lambda: __import__("auvcmg.loop", fromlist=["x"]).EXTRACTIONS["count"])
    df, _ = read_table(out)
    assert len(df) == N + 2 and set(df["seed"]) == {SEED, SEED + 1}
    pd.testing.assert_frame_equal(_comparable(df[df["seed"] == SEED].reset_index(drop=True)), _comparable(full),
                                  check_exact=True)
    assert sum(counts.values()) <= 2 * len(counts), counts  # two FMUs, once per worker process
    assert all(c in (0, 2) for c in counts.values()), counts


def test_fmu_error_is_a_row_not_a_crash(fmu_dir):
    plant, ctrl = load_fmus(fmu_dir)
    base = load_base(fmu_dir, plant, ctrl)
    cfg = Config(stop=0.5)
    spec = make_spec(cfg, base, 0, 0)
    spec["plant"]["h_max"] = -1.0  # refused by the plant's fmi2SetReal (below its min)
    row = execute(spec, cfg.to_json(), plant, ctrl)
    assert row["failed"] and row["fail_reason"] == "fmu_error" and "fmi2SetReal" in row["fmu_error"]
    assert row["t_end"] == 0.0 and math.isinf(row["settle_time"])


def test_compiled_master_writes_the_fmpy_masters_rows(two_workers, fmu_dir, tmp_path):
    """--master compiled (host crate's campaign-master through the C ABI): the same table
    as FMPy's master, every column but `master` and `wall_s` bit for bit; `verify` with
    either master finds the rows of the other identical."""
    _, fmpy_rows, _, fmpy_out = two_workers
    out = tmp_path / "compiled.parquet"
    stats = run_campaign(CFG, N, SEED, str(out), workers=2, progress=False, fmu_dir=fmu_dir, master="compiled")
    assert stats["executed"] == N
    df, _ = read_table(out)
    assert set(df["master"]) == {"compiled"} and set(fmpy_rows["master"]) == {"fmpy"}
    assert list(df.columns) == list(fmpy_rows.columns)
    pd.testing.assert_frame_equal(_comparable(df), _comparable(fmpy_rows), check_exact=True)
    assert all(r["identical"] for r in verify(str(out), 2, fmu_dir, master="fmpy"))
    assert all(r["identical"] for r in verify(str(fmpy_out), 2, fmu_dir, master="compiled"))


@pytest.mark.parametrize("change, fails_in, at", [
    ({"a_d[1]": 1e8}, "fmi2DoStep", 0.162),           # the plant refuses a step mid-run
    ({"a_d[1]": 1e60}, "fmi2GetReal", 0.0),           # a read after initialization is refused
    ({"h_max": -1.0}, "fmi2SetReal", 0.0),            # a start value below its min
    ({"no_such_parameter": 1.0}, "KeyError", 0.0),    # a name the FMU does not have
])
def test_compiled_master_fails_where_fmpy_fails(fmu_dir, change, fails_in, at):
    """A run that ends in a failed call: the same error text, failure time, records and fine
    records from both masters, bit for bit."""
    from auvcmg import compiled
    from auvcmg.loop import simulate

    plant, ctrl = load_fmus(fmu_dir)
    base = load_base(fmu_dir, plant, ctrl)
    spec = make_spec(Config(stop=0.5), base, 0, 0)
    p = dict(spec["plant"], **change)
    a = simulate(plant, ctrl, p, spec["controller"], 0.5, 0.001, 10)
    b = compiled.simulate(compiled.load_master(), plant, ctrl, p, spec["controller"], 0.5, 0.001, 10)
    assert fails_in in a.error and a.error == b.error, (a.error, b.error)
    assert a.t_fail == b.t_fail == at
    for x, y in ((a.res, b.res), (a.fine, b.fine)):
        assert x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()


def test_throughput_benchmark_compares_equal_tables(fmu_dir):
    """The machinery of `bench_table.py campaign` (auvcmg.campaign.throughput) on 2 runs of
    0.2 s: both masters, serial, LocalCluster of 1 and 2 workers, and a `dask scheduler` with
    two `dask worker` processes on loopback all give the serial table; no figure is checked."""
    from auvcmg.campaign.throughput import measure

    d = measure(n=2, fmu_dir=fmu_dir, log=lambda *a: None, stop=0.2)
    assert d["masters_same_rows"] is True
    for name, m in d["masters"].items():
        assert set(m["dask"]) == {"local_1", "local_2", "distributed_2"}, name
        assert all(r["same_rows"] is True for r in m["dask"].values()), (name, m["dask"])
        assert m["serial"]["run_s"] > 0


# ---------------------------------------------------------------------------------------
# Sampling (no FMU needed)
# ---------------------------------------------------------------------------------------

def _toy_base():
    plant = {k: 1.0 for k in sampling.SCATTERED}
    plant.update({f"a_I[{i}]": 0.0 for i in (1, 2, 3)}, J0=300.0)
    plant.update({f"a_d[{i}]": 1.0 for i in (1, 2, 3)})
    plant.update({f"c_sig[{i}]": 0.0 for i in (1, 2, 3)})
    plant.update({f"w_d[{i}]": 0.1 * i for i in (1, 2, 3)})
    plant.update({"q_0[1]": 0.0, "q_0[2]": 0.0, "q_0[3]": 0.0, "q_0[4]": 1.0})
    ctrl = {k: 2.0 for k in sampling.GAINS}
    ctrl.update({"G_M": 0.5, "J0": 300.0, "q_d0[1]": 0.3, "q_d0[2]": 0.2, "q_d0[3]": 0.5, "q_d0[4]": -0.7874})
    cases = {1: {"plant": {}, "controller": {}}, 2: {"plant": {}, "controller": {}}}
    return sampling.Base(plant, ctrl, cases, {"M_qq": 0.05})


def test_shoemake_is_uniform_on_the_sphere():
    r = np.random.default_rng(0)
    q = np.array([shoemake(r.random(3)) for _ in range(20000)])
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert np.all(np.abs(q.mean(axis=0)) < 0.02)
    assert np.allclose((q ** 2).mean(axis=0), 0.25, atol=0.01)  # E[q_i^2] = 1/4 on S^3
    # The rotation angle 2 acos|w| of a uniform rotation has density (1 - cos a)/pi on [0, pi].
    ang = 2 * np.arccos(np.clip(np.abs(q[:, 3]), 0, 1))
    assert abs(np.mean(ang) - (np.pi / 2 + 2 / np.pi)) < 0.02


def test_run_settings_depend_on_seed_and_index_only():
    base = _toy_base()
    cfg = Config(presets=("A", "B"), spread=(0.0, 0.5), j0=(100, 400), attitude="uniform", gain_spread=0.2,
                 dist_amp=(0.5, 2), dist_freq=(0.5, 2))
    a = [sampling.run_spec(cfg, base, 5, i) for i in range(6)]
    b = [sampling.run_spec(cfg, base, 5, i) for i in reversed(range(6))][::-1]
    assert a == b
    # The streams are those of SeedSequence(seed).spawn(): sample k, group g.
    ss = np.random.SeedSequence(5).spawn(3)[2].spawn(sampling.G_J0 + 1)[sampling.G_J0]
    assert a[4]["plant"]["J0"] == 100 + 300 * np.random.default_rng(ss).random()
    assert sampling.run_spec(cfg, base, 6, 0) != a[0]
    # Switching a group's spread off leaves the other groups' draws unchanged.
    cfg2 = Config(**{**cfg.__dict__, "spread": (0.0, 0.0), "gain_spread": (0.0, 0.0)})
    c = sampling.run_spec(cfg2, base, 5, 2)
    assert c["controller"]["q_d0[2]"] == a[2]["controller"]["q_d0[2]"] and c["plant"]["J0"] == a[2]["plant"]["J0"]
    assert all(c["plant"][k] == 1.0 for k in sampling.SCATTERED)
    assert c["controller"]["k1"] == 2.0
    # k2 and G_M share their factor (the proof's k2 >= G_M is kept).
    assert a[1]["controller"]["k2"] / a[1]["controller"]["G_M"] == pytest.approx(4.0, rel=1e-12)


def test_nominal_can_follow_the_preset(fmu_dir):
    """--nominal preset: a preset-B run's controller nominal is 0.8 x preset B (the FMU's
    default nominal is 0.8 x preset A); preset-A runs and the default are unchanged."""
    plant, ctrl = load_fmus(fmu_dir)
    base = load_base(fmu_dir, plant, ctrl)
    cfg = Config(presets=("A", "B"), nominal="preset")
    a, b = sampling.run_spec(cfg, base, 0, 0), sampling.run_spec(cfg, base, 0, 1)
    assert "nom.M_qq" not in a["controller"]
    assert b["controller"]["nom.M_qq"] == pytest.approx(0.8 * base.preset_b["M_qq"], rel=1e-12)
    assert b["controller"]["nom.N_rr"] == pytest.approx(0.8 * base.preset_b["N_rr"], rel=1e-12)
    assert b["controller"]["nom.K_pp"] == pytest.approx(0.8 * base.preset_b["K_pp"], rel=1e-12)
    assert b["plant"]["M_qq"] == base.preset_b["M_qq"]
    d = sampling.run_spec(Config(presets=("A", "B")), base, 0, 1)
    assert "nom.M_qq" not in d["controller"]


def test_chattering_metric_against_a_hand_computed_signal():
    """A 1 ms record with a known total variation: tau_d[2] a square wave of amplitude A and
    period 2 ms from 10 s on (|jump| = 2A every step) inside 40-44 s and a ramp elsewhere,
    ||xi_e|| settling at 5 s. The campaign's and the claims' chattering figures (both
    auvcmg.metrics, with their rules for a non-finite ||xi_e||) must both give the
    hand-computed rates."""
    from auvcmg.metrics import chatter_metrics
    from auvcmg.metrics import claims_chatter as chatter

    h, A, slope = 1e-3, 3.0, 0.5
    t = np.round(np.arange(0, 60001) * h, 12)
    names = ["time"] + [f"ctrl.tau_d[{i}]" for i in (1, 2, 3)] + [f"ctrl.delta_dot_cmd[{i}]" for i in (1, 2, 3, 4)] \
        + [f"ctrl.q_e[{i}]" for i in (1, 2, 3)]
    rec = np.zeros(len(t), dtype=[(n, "f8") for n in names])
    rec["time"] = t
    rec["ctrl.q_e[1]"] = np.where(t < 5.0, 0.5, 1e-3)
    k = np.arange(len(t))
    burst = (t >= 40.0) & (t <= 44.0)
    rec["ctrl.tau_d[2]"] = np.where(burst, A * (-1.0) ** k, 0.0)
    rec["ctrl.tau_d[1]"] = slope * t  # TV rate = slope everywhere
    rec["ctrl.delta_dot_cmd[3]"] = 0.01 * (-1.0) ** k  # 0.02 per step everywhere
    # settled from 5 s: 55 s; the burst has 4000 jumps of 2A inside plus the jumps A in and out
    mean_tau = slope + (4000 * 2 * A + 2 * A) / 55.0
    worst_tau = slope + 4000 * 2 * A / 4.0  # [40, 44]: the 4000 jumps inside, not the edges
    for m in (chatter_metrics(rec), chatter(rec)):
        assert m["tv_tau_d"] == pytest.approx(mean_tau, rel=1e-9)
        assert m["tv_tau_d_worst4"] == pytest.approx(worst_tau, rel=1e-9)
        assert m["tv_dd_cmd"] == pytest.approx(20.0, rel=1e-9)
        assert m["tv_dd_cmd_worst4"] == pytest.approx(20.0, rel=1e-9)
    # a run that never settles has no chattering figures
    rec["ctrl.q_e[1]"] = 0.5
    assert all(math.isnan(v) for v in chatter_metrics(rec).values())
