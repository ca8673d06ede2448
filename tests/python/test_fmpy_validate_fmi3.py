"""Static checks of the FMI 3.0 editions target/fmu/fmi3/<ModelIdentifier>.fmu with fmpy
0.3.32 and lxml, against facts that do not come from the project's code: the FMI 3.0
schemas bundled with fmpy and the FMI 2.0 edition of the same FMU as fmpy reads it.

- fmpy.validate_fmu finds no problem and the `fmpy validate` CLI agrees;
- the model description and terminalsAndIcons/terminalsAndIcons.xml are valid against
  fmpy's copies of fmi3ModelDescription.xsd and fmi3TerminalsAndIcons.xsd;
- every FMI 2.0 scalar is exactly one element of one FMI 3.0 variable (array `q` of shape
  (4,) = `q[1]`..`q[4]`), with the value reference of the first element, the same
  causality, variability and unit; the number of continuous states and event indicators
  fmpy counts is that of the FMI 2.0 edition;
- every terminal member names an FMI 3.0 variable, and the plant's terminals connect to
  the controller's member for member (output to input, the same shape).
"""

import os
import subprocess
import sys
import zipfile

import numpy as np
import pytest

import fmu_helpers as fh

FMUS3 = fh.EXPECTED_FMUS3
IDS = [p.stem for p in FMUS3]
TERMINALS = "terminalsAndIcons/terminalsAndIcons.xml"


@pytest.fixture(params=FMUS3, ids=IDS)
def fmu3(request):
    return fh.require_fmu(request.param)


def _schema(name):
    import fmpy
    from lxml import etree
    return etree.XMLSchema(file=os.path.join(os.path.dirname(fmpy.__file__), "schema", "fmi3", name))


def _read(fmu, name):
    with zipfile.ZipFile(fmu) as z:
        return z.read(name)


def _md(path):
    from fmpy import read_model_description
    return read_model_description(str(path), validate=False)


def test_validate_fmu_no_problems(fmu3):
    from fmpy.validation import validate_fmu
    problems = validate_fmu(str(fmu3))
    assert problems == [], "\n".join(problems)


def test_validate_cli(fmu3):
    r = subprocess.run([sys.executable, "-m", "fmpy.cli", "validate", str(fmu3)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "No problems found" in r.stdout


@pytest.mark.parametrize("entry, xsd", [("modelDescription.xml", "fmi3ModelDescription.xsd"),
                                        (TERMINALS, "fmi3TerminalsAndIcons.xsd")])
def test_schema_valid(fmu3, entry, xsd):
    from lxml import etree
    schema = _schema(xsd)
    ok = schema.validate(etree.fromstring(_read(fmu3, entry)))
    assert ok, "\n".join(str(e) for e in schema.error_log)


def test_same_scalars_as_the_fmi2_edition(fmu3):
    fmu2 = fh.require_fmu(fh.FMU_DIR / fmu3.name)
    md2, md3 = _md(fmu2), _md(fmu3)
    assert (md2.fmiVersion, md3.fmiVersion) == ("2.0", "3.0")
    assert (md2.modelExchange is None) == (md3.modelExchange is None)
    assert md3.coSimulation.modelIdentifier == fmu3.stem
    v2 = {v.name: v for v in md2.modelVariables}
    seen = []
    for v in md3.modelVariables:
        if v.causality == "independent":
            assert (v.name, v.unit) == ("time", "s")
            continue
        if v.name == "z":  # the event indicators, a function in FMI 2.0
            continue
        n = int(np.prod(v.shape)) if v.shape else 1
        names = [v.name] if not v.dimensions else [
            f"der({v.name[4:-1]}[{k}])" if v.name.startswith("der(") else f"{v.name}[{k}]"
            for k in range(1, n + 1)]
        for k, name in enumerate(names):
            assert name in v2, f"{v.name}: {name} is no FMI 2.0 variable"
            s = v2[name]
            assert s.valueReference == v.valueReference + k, name
            assert (s.causality, s.variability, s.unit) == (v.causality, v.variability, v.unit), name
        seen += names
    assert sorted(seen) == sorted(v2), "each FMI 2.0 scalar once"
    assert md3.numberOfContinuousStates == md2.numberOfContinuousStates
    assert md3.numberOfEventIndicators == md2.numberOfEventIndicators


def _terminals(fmu):
    from lxml import etree
    root = etree.fromstring(_read(fmu, TERMINALS))
    out = {}
    for t in root.iter("Terminal"):
        members = {m.get("memberName"): m.get("variableName") for m in t.iter("TerminalMemberVariable")}
        out[t.get("name")] = (t.get("terminalKind"), t.get("matchingRule"), members)
    return out


def test_terminal_members_are_variables(fmu3):
    names = {v.name for v in _md(fmu3).modelVariables}
    for name, (_, rule, members) in _terminals(fmu3).items():
        assert rule == "bus", name
        assert members, name
        missing = [v for v in members.values() if v not in names]
        assert not missing, f"terminal {name}: {missing}"


def test_plant_and_controller_terminals_connect():
    plant, ctrl = (fh.require_fmu(p) for p in fh.EXPECTED_FMUS3)
    tp, tc = _terminals(plant), _terminals(ctrl)
    assert sorted(tp) == sorted(tc) == ["command", "measurement"]
    vp = {v.name: v for v in _md(plant).modelVariables}
    vc = {v.name: v for v in _md(ctrl).modelVariables}
    for name in tp:
        kind, _, mp = tp[name]
        kind_c, _, mc = tc[name]
        assert kind == kind_c, name
        assert sorted(mp) == sorted(mc), name
        for member in mp:
            a, b = vp[mp[member]], vc[mc[member]]
            assert {a.causality, b.causality} == {"input", "output"}, f"{name}.{member}"
            assert (a.shape, a.unit, a.type) == (b.shape, b.unit, b.type), f"{name}.{member}"
    # The plant's measured states go out, the command comes in (ARCHITECTURE.md).
    assert {vp[v].causality for v in tp["measurement"][2].values()} == {"output"}
    assert {vp[v].causality for v in tp["command"][2].values()} == {"input"}
