"""fmpy's `simulate_fmu` on either FMI edition of an FMU, by the FMI 2 element names.

The FMI 3.0 editions (`target/fmu/fmi3/`) declare arrays (`q` of 4 values) where the FMI 2.0
editions declare scalars (`q[1]`..`q[4]`), and fmpy's results and inputs follow: a field `q` of
shape (4,) instead of four fields. `simulate_fmu` here takes and returns the FMI 2 shapes for
both: an input table with fields `delta_dot_cmd[1]`.. becomes one array field, start values of
single elements (`a_d[2]`) become whole arrays (the other elements at their start values, as
`auvcmg.loop.full_arrays`), output names of elements become their arrays, and the result's
array fields are split back into element fields, in the order fmpy gives the FMI 2 edition's
(`fmpy_order`). For an FMI 2.0 FMU
it is fmpy's `simulate_fmu` itself. The element names are `auvcmg.loop`'s (`element_names`).
"""

from typing import Dict, Optional, Sequence

import numpy as np

from .loop import Extracted, element_names, full_arrays


def description(path):
    """`(fmpy model description, Extracted)` of an FMU file (nothing extracted)."""
    from fmpy import read_model_description

    md = read_model_description(str(path))
    return md, Extracted.of(md, "")


def array_signals(signals: np.ndarray, ex: Extracted) -> np.ndarray:
    """An input table by element names as fmpy's FMI 3 input: each array whose elements are
    all columns of `signals` one field of its shape (a partial array is refused: fmpy sets
    an input array whole), other columns as they are; `time` first."""
    names = [n for n in signals.dtype.names if n != "time"]
    groups: Dict[str, list] = {}
    for n in names:
        var = ex.elements[n][0] if n in ex.elements else n
        groups.setdefault(var, []).append(n)
    fields, columns = [("time", np.float64)], {"time": signals["time"]}
    for var, els in groups.items():
        if var not in ex.vars or not ex.vars[var].shape:
            fields.append((var, signals.dtype[els[0]]))
            columns[var] = signals[els[0]]
            continue
        want = element_names(ex.vars[var])
        if els != want:
            raise ValueError(f"input {var}: columns {els}, expected all of {want} in order")
        fields.append((var, np.float64, (len(want),)))
        columns[var] = np.stack([signals[e] for e in els], axis=1)
    out = np.zeros(len(signals), dtype=fields)
    for k, v in columns.items():
        out[k] = v
    return out


def fmpy_order(ex: Extracted, names: Sequence[str]) -> list:
    """`names` (elements) in the order of fmpy's result fields for the FMI 2 edition: the
    Real ones, then Integer, then Boolean, each in the order of the model description."""
    rank = {"Real": 0, "Boolean": 2}
    position = {v.name: k for k, v in enumerate(ex.md.modelVariables)}
    return sorted(dict.fromkeys(names), key=lambda n: (rank.get(ex.type_of(n), 1), position[ex.elements[n][0]],
                                                        ex.elements[n][1]))


def element_result(res: np.ndarray, ex: Extracted, outputs: Sequence[str]) -> np.ndarray:
    """fmpy's FMI 3 result as fields `time` + `outputs` (element names) in `fmpy_order`, each
    element the value of its array at its position."""
    outputs = fmpy_order(ex, outputs)
    fields = [("time", np.float64)] + [(n, res.dtype[ex.elements[n][0]].base) for n in outputs]
    out = np.zeros(len(res), dtype=fields)
    out["time"] = res["time"]
    for n in outputs:
        var, pos = ex.elements[n]
        col = res[var]
        out[n] = col[:, pos] if col.ndim == 2 else col
    return out


def simulate_fmu(path, input: Optional[np.ndarray] = None, start_values: Optional[dict] = None,
                 output: Optional[Sequence[str]] = None, **kwargs) -> np.ndarray:
    """fmpy's `simulate_fmu(path, ...)` for either edition, by element names (module doc);
    `output` defaults to every output's elements."""
    import fmpy

    md, ex = description(path)
    if ex.edition == 2:
        return fmpy.simulate_fmu(str(path), input=input, start_values=dict(start_values or {}),
                                 output=None if output is None else list(output), **kwargs)
    outputs = list(output) if output is not None else [
        e for v in md.modelVariables if v.causality == "output" for e in element_names(v)]
    arrays = list(dict.fromkeys(ex.elements[n][0] for n in outputs))
    starts = {k: (v if ex.vars[k].shape else v[0]) for k, v in full_arrays(ex, dict(start_values or {})).items()}
    res = fmpy.simulate_fmu(str(path), input=None if input is None else array_signals(input, ex),
                            start_values=starts, output=arrays, **kwargs)
    return element_result(res, ex, outputs)
