"""Cross-tool regression (docs/CROSS-TOOL.md): the reference results in reference/ and the
agreement between the co-simulation masters of auvcmg.crosstool (scripts/cross_check.py).

Every tolerance is stated where it is checked, with why. Everything is regenerated on purpose
with `python scripts/cross_check.py --rebaseline` (then review the diff of reference/).

- The fmi-cross-check references of each FMU alone (reference/fmus/2.0/cs/linux64/auv-cmg-fmu/
  <version>/<Model>/): the files follow the rules, the packaged FMU reproduces <Model>_ref.csv
  from <Model>_in.csv and <Model>_ref.opt, and carries them as FMI-LS-REF.
- The closed-loop references (reference/closed_loop/<Case>_ref.csv): auvcmg.loop (python/auvcmg/loop.py)
  reproduces them.
- The masters, over a short horizon (SHORT_STOP): the pairs with the same exchange scheme agree
  to the bit, the others stay within the budget of reference/cross_check.json, and the
  Jacobi/Gauss-Seidel difference halves with h.
- reference/masters.json names the versions installed from requirements.txt.
- The OSP-IS model descriptions are beside the FMUs and name existing variables.

libcosim runs in a pinned child process (scripts/cross_check.py does that).
"""

import importlib.metadata
import json
import zipfile
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

import fmu_helpers

from auvcmg import crosstool as cc

ROOT = fmu_helpers.REPO_ROOT

MODELS = cc.MODELS
CASES = cc.CASES
REBASELINE = "python scripts/cross_check.py --rebaseline"

# The FMU alone, same binary, same input: bit-identical in practice (0 measured). The open
# loop is stable (damped vehicle, observer), so a rounding-level change of the numerics stays
# near 1e-15; 1e-9 relative to (1 + |ref|) accepts that and nothing a model change does.
STANDALONE_REL_TOL = 1e-9
# The closed loop with the same master: bit-identical (0 measured); the closed loop amplifies
# any change over the run (docs/CROSS-TOOL.md, Sensitivity), so only bit-level slack makes sense.
CLOSED_LOOP_REL_TOL = 1e-12
# Halving h divides the Jacobi/Gauss-Seidel difference by about 2 (first order).
RATIO_RANGE = (1.4, 3.0)


def fmu_file(model):
    return fmu_helpers.require_fmu(fmu_helpers.FMU_DIR / f"{model}.fmu")


def case_file(case):
    return fmu_helpers.require_fmu(fmu_helpers.FMU_DIR / "cases" / f"{case}.json")


def reference_file(path):
    path = Path(path)
    if not path.is_file():
        pytest.fail(f"{path.relative_to(ROOT)} is missing: write the references with {REBASELINE}", pytrace=False)
    return path


@lru_cache(maxsize=None)
def cross_check_json():
    return json.loads(reference_file(ROOT / "reference" / "cross_check.json").read_text())


def model_dir(model):
    from fmpy import read_model_description
    version = read_model_description(str(fmu_file(model))).version
    return ROOT / "reference" / "fmus" / "2.0" / "cs" / "linux64" / cc.XC_TOOL / version / model


def within(got, ref, rel_tol):
    """(ok, worst relative excess, where) for |got - ref| <= rel_tol (1 + |ref|), column-wise."""
    d = np.abs(got - ref) / (rel_tol * (1.0 + np.abs(ref)))
    i = np.unravel_index(np.argmax(d), d.shape)
    return float(d[i]) <= 1.0, float(d[i]), i


# ---------------------------------------------------------------------------------------------
# the fmi-cross-check references of each FMU alone

def header(path):
    return Path(path).read_text().splitlines()[0].split(",")


@pytest.mark.parametrize("model", MODELS)
def test_model_reference_files_follow_the_cross_check_rules(model):
    from fmpy import read_model_description
    d = model_dir(model)
    ref, inp, opt = (reference_file(d / f"{model}_{s}") for s in ("ref.csv", "in.csv", "ref.opt"))
    reference_file(d / "README.md")
    md = {v.name: v for v in read_model_description(str(fmu_file(model))).modelVariables}
    o = cc.read_opt(opt)
    assert set(o) == {"StartTime", "StopTime", "StepSize", "RelTol", "OutputIntervalLength"}
    for path, causality, limit in ((ref, "output", 10), (inp, "input", None)):
        names = header(path)
        assert names[0] == '"time"', f"{path.name}: first column time, quoted"
        assert all(n.startswith('"') and n.endswith('"') for n in names), f"{path.name}: quoted names"
        names = [n.strip('"') for n in names[1:]]
        assert limit is None or len(names) <= limit, f"{path.name}: at most {limit} variables"
        for n in names:
            assert n in md and md[n].causality == causality, f"{path.name}: {n} is an {causality} of {model}"
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        assert data[0, 0] == o["StartTime"] and abs(data[-1, 0] - o["StopTime"]) < 1e-9, f"{path.name}: start, stop"
        assert np.all(np.diff(data[:, 0]) > 0) and np.all(np.isfinite(data))
    assert ref.stat().st_size <= 1_000_000, f"{ref.name}: at most 1 MB"
    case1 = json.loads(case_file("Case1").read_text())
    assert (o["StopTime"], o["StepSize"]) == (case1["stop_time"], case1["step_size"]), \
        f"the reference is for another Case 1 run length or step: {REBASELINE}"


@pytest.mark.parametrize("model", MODELS)
def test_fmu_alone_reproduces_its_reference(model):
    d = model_dir(model)
    opt = cc.read_opt(reference_file(d / f"{model}_ref.opt"))
    ref = cc.Table.read_csv(reference_file(d / f"{model}_ref.csv"), opt["StepSize"])
    got = cc.run_standalone(model, d / f"{model}_in.csv", opt, fmu=fmu_file(model))
    assert got.columns == ref.columns and np.array_equal(got.index, ref.index)
    ok, worst, (i, k) = within(got.values, ref.values, STANDALONE_REL_TOL)
    diff = float(np.max(np.abs(got.values - ref.values)))
    print(f"\n{model} alone vs {model}_ref.csv: max |diff| = {diff:.3e}")
    assert ok, (f"{model}: {ref.columns[k]} at t = {ref.time[i]} is {got.values[i, k]!r}, reference "
                f"{ref.values[i, k]!r} ({worst:.3g} x the tolerance {STANDALONE_REL_TOL:g} (1 + |ref|)). "
                f"If the change is intended: {REBASELINE}")


@pytest.mark.parametrize("model", MODELS)
def test_fmu_embeds_the_reference_as_fmi_ls_ref(model):
    from lxml import etree
    import fmpy
    d = model_dir(model)
    ls = "extra/org.fmi-standard.fmi-ls-ref"
    with zipfile.ZipFile(fmu_file(model)) as z:
        names = set(z.namelist())
        for s in ("ref.csv", "in.csv", "ref.opt"):
            assert z.read(f"{ls}/{model}_{s}") == reference_file(d / f"{model}_{s}").read_bytes(), \
                f"the FMU holds another {model}_{s}: package again (cargo run --release -p packaging)"
        manifest = z.read(f"{ls}/fmi-ls-manifest.xml")
        assert "documentation/result.svg" in names
        html = z.read("documentation/index.html").decode()
    root = etree.fromstring(manifest)
    # The three required attributes of a layered-standard manifest, in the namespace of FMPy's
    # schema/fmi3/fmi3LayeredStandardManifest.xsd (attributeFormDefault="qualified").
    xsd = etree.parse(str(Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3LayeredStandardManifest.xsd"))
    ns = xsd.getroot().get("targetNamespace")
    assert ns == "http://fmi-standard.org/fmi-ls-manifest"
    assert root.get(f"{{{ns}}}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    for k in ("fmi-ls-version", "fmi-ls-description"):
        assert root.get(f"{{{ns}}}{k}"), k
    related = [(r.get("type"), r.get("source"), r.get("role")) for r in root if r.tag == "Related"]
    assert ("text/csv", f"{model}_ref.csv", "result") in related
    for _, src, _ in related:
        assert f"{ls}/{src}" in names, src
    assert 'src="result.svg"' in html and 'id="tested-with"' in html and 'id="limits"' in html


# ---------------------------------------------------------------------------------------------
# the closed-loop references

@pytest.mark.parametrize("case", CASES)
def test_closed_loop_reproduces_its_reference(case):
    c = json.loads(case_file(case).read_text())
    h = c["step_size"]
    ref = cc.Table.read_csv(reference_file(ROOT / "reference" / "closed_loop" / f"{case}_ref.csv"), h)
    assert ref.index[0] == 0 and abs(ref.time[-1] - c["stop_time"]) < 1e-9, \
        f"{case}: the reference ends at {ref.time[-1]} s, the case at {c['stop_time']} s: {REBASELINE}"
    every = int(ref.index[1] - ref.index[0])
    got = cc.run_fmpy_gs(c, c["stop_time"], h, every)
    assert np.array_equal(got.index, ref.index)
    values = np.stack([got.col(n) for n in ref.columns], axis=1)
    ok, worst, (i, k) = within(values, ref.values, CLOSED_LOOP_REL_TOL)
    print(f"\n{case} closed loop vs reference: max |diff| = {float(np.max(np.abs(values - ref.values))):.3e}")
    assert ok, (f"{case}: {ref.columns[k]} at t = {ref.time[i]} is {values[i, k]!r}, reference {ref.values[i, k]!r} "
                f"({worst:.3g} x the tolerance). If the change is intended: {REBASELINE}")


# ---------------------------------------------------------------------------------------------
# the masters over a short horizon

@lru_cache(maxsize=None)
def short_runs(case, tmp):
    c = json.loads(case_file(case).read_text())
    stop, h = cc.SHORT_STOP, c["step_size"]
    every = cc.output_every(stop, h)
    return {m: cc.run_master(m, c, stop, h, every, tmp) for m in cc.MASTERS}


@pytest.fixture(scope="module")
def tmp_out(tmp_path_factory):
    return str(tmp_path_factory.mktemp("cross_check"))


@pytest.mark.parametrize("case", CASES)
def test_masters_with_the_same_scheme_agree_to_the_bit(case, tmp_out):
    runs = short_runs(case, tmp_out)
    for a, b in cc.SAME_SCHEME:
        ta, tb = runs[a], runs[b]
        common = np.intersect1d(ta.index, tb.index)
        assert len(common) >= len(ta.index) - 1, f"{a} and {b} share their rows"
        cols = [c for c in ta.columns if c in tb.columns]
        d = cc.compare(ta, tb, cols)
        print(f"\n{case} {a} vs {b}: max |diff| over {len(cols)} columns = {d}")
        assert d == 0.0, f"{case}: {a} and {b} use the same exchange scheme but differ by {d}"


@pytest.mark.parametrize("case", CASES)
def test_scheme_differences_stay_within_the_budget(case, tmp_out):
    b = cross_check_json()["budget"][case]
    assert b["stop_time"] == cc.SHORT_STOP
    runs = short_runs(case, tmp_out)
    for pair, v in b["pairs"].items():
        x, y = pair.split("|")
        d = cc.compare(runs[x], runs[y], cc.Q)
        print(f"\n{case} {pair}: max |dq| over {cc.SHORT_STOP} s = {d:.3e} (baseline {v['measured_max_abs_dq']:.3e}, "
              f"bound {v['bound']:.3e})")
        # The bound is 2x the baselined value: a doubling means the loop reacts differently to the
        # one-step delay of the Jacobi masters (or to fmpy's zero start), worth a look.
        assert d <= v["bound"], f"{case} {pair}: {d:.3e} > {v['bound']:.3e}; if intended: {REBASELINE}"
        assert d > 0.0, f"{case} {pair}: different schemes should not agree to the bit"


@pytest.mark.parametrize("case", CASES)
def test_jacobi_against_gauss_seidel_halves_with_h(case, tmp_out):
    c = json.loads(case_file(case).read_text())
    steps = (0.002, 0.001, 0.0005)      # see docs/CROSS-TOOL.md for why not smaller
    diffs = []
    for h in steps:
        every = int(round(0.02 / h))
        gs = cc.run_master("fmpy-gs", c, cc.SHORT_STOP, h, every, tmp_out)
        jac = cc.run_master("libcosim-ssp", c, cc.SHORT_STOP, h, every, tmp_out)
        diffs.append(cc.compare(gs, jac, cc.Q))
    ratios = [diffs[i] / diffs[i + 1] for i in range(len(diffs) - 1)]
    print(f"\n{case}: max |q_fmpy-gs - q_libcosim| over {cc.SHORT_STOP} s at h = {steps}: "
          f"{['%.3e' % d for d in diffs]}, ratios {['%.2f' % r for r in ratios]}")
    for r in ratios:
        assert RATIO_RANGE[0] <= r <= RATIO_RANGE[1], f"{case}: ratio {r:.2f} is not about 2 (first order in h)"


# ---------------------------------------------------------------------------------------------
# masters.json, OSP-IS

def test_masters_json_names_the_installed_versions():
    doc = json.loads(reference_file(ROOT / "reference" / "masters.json").read_text())
    assert {m["id"] for m in doc["masters"]} == set(cc.MASTERS)
    for dist, key in (("fmpy", "fmpy"), ("libcosimpy", "libcosimpy"),
                      ("fmu-manipulation-toolbox", "fmu-manipulation-toolbox")):
        assert doc["versions"][key] == importlib.metadata.version(dist), \
            f"{dist} {importlib.metadata.version(dist)} is installed, the references name {doc['versions'][key]}: " \
            f"{REBASELINE}"
    req = requirements_text(ROOT / "requirements.txt")
    for dist in ("fmpy", "libcosimpy", "fmu-manipulation-toolbox"):
        assert f"{dist}=={doc['versions'][dist]}".lower() in req.lower(), \
            f"{dist} pinned in requirements.txt or a file it includes"


def requirements_text(path):
    """A requirements file with the files it includes (`-r other.txt`, relative to it), as
    pip reads it: fmpy is pinned in requirements-run.txt, which requirements.txt includes."""
    lines = []
    for line in path.read_text().splitlines():
        if line.startswith("-r "):
            lines.append(requirements_text(path.parent / line[3:].strip()))
        else:
            lines.append(line)
    return "\n".join(lines)


@pytest.mark.parametrize("model", MODELS)
def test_osp_model_description_is_beside_the_fmu(model):
    from fmpy import read_model_description
    from lxml import etree
    md = read_model_description(str(fmu_file(model)))
    path = fmu_helpers.require_fmu(fmu_helpers.FMU_DIR / f"{md.modelName}_OspModelDescription.xml")
    root = etree.parse(str(path)).getroot()
    ns = "{https://open-simulation-platform.com/OspModelDescription/1.0.1}"
    assert root.tag == ns + "OspModelDescription" and root.get("version") == "1.0"
    names = {v.name: v for v in md.modelVariables}
    groups = root.find(ns + "VariableGroups")
    kinds = [g.tag[len(ns):] for g in groups]
    assert "AngularVelocity" in kinds and "Torque" in kinds and "Generic" in kinds
    for g in groups:
        causalities = set()
        for v in g:
            ref = v.get("ref")
            assert ref in names, f"{g.get('name')}: {ref}"
            assert v.get("unit") == names[ref].unit
            causalities.add(names[ref].causality)
        assert len(causalities) == 1, f"{g.get('name')}: one causality"
