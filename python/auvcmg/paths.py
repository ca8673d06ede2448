"""Where the checkout and its build outputs are (the package is installed editable, so
this file stays inside the checkout)."""

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# CARGO_TARGET_DIR when set and not empty (relative to the checkout), else target/.
TARGET = Path(os.environ.get("CARGO_TARGET_DIR") or ROOT / "target")
if not TARGET.is_absolute():
    TARGET = ROOT / TARGET
FMU_DIR = TARGET / "fmu"
# The FMI 3.0 editions of the two FMUs (same file names), written by packaging beside them.
FMU3_DIR = FMU_DIR / "fmi3"
