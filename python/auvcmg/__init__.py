"""Python side of the AUV/CMG co-simulation FMUs (installed editable into .venv by
scripts/setup.sh):

- `auvcmg.loop`: the one fmpy closed loop of the two packaged FMUs (Gauss-Seidel master);
- `auvcmg.metrics`: the one module of run metrics (claims figures, chattering, campaign row);
- `auvcmg.claims`: docs/CLAIMS.md and docs/claims.json;
- `auvcmg.crosstool`: the cross-tool masters, their comparison, the step study, the re-baseline
  and the figures of docs/CROSS-TOOL.md;
- `auvcmg.model_exchange`: the plant FMU as Model Exchange in fmpy (CVode, Euler), the same input on
  its Co-Simulation interface, one ME instance for evaluating the right-hand side and directional derivatives;
- `auvcmg.campaign`: robustness campaigns on dask (`python -m auvcmg.campaign`);
- `auvcmg.plots`: the ten figures of a closed-loop run (run_case), with `auvcmg.attitude`, the
  plant's Euler angles of a quaternion and the unwrapping of actual and desired angles;
- `auvcmg.run_case`, `auvcmg.momentum_doc`, `auvcmg.bench_table`, `auvcmg.docblock`: the
  code behind the command lines of scripts/.

The numpy oracle (tests/python/oracle/) is an independent witness and does not use this
package.
"""
