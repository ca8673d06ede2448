"""The main job as a newcomer runs it: `bash scripts/run-case.sh` without FMUS_PACKAGED, so it
makes (or keeps) the venv at its run level and builds the host's libraries itself
(`cargo run --release -p packaging -- --host-only`).

Checked: the archives go to target/fmu-host/, carry this machine's platform alone, sit beside
the note that they are not the release archives, and the command says so; the release
archives in target/fmu/ are not touched; and the closed loop of the host-only libraries
(plain cargo, this machine's glibc) is bit for bit that of the release archives' linux64
libraries (cargo-zigbuild, glibc 2.17), run through the same command with FMUS_PACKAGED=1.

Speed is not asserted here (docs/PERFORMANCE.md "First result",
scripts/bench-first-result.sh)."""

import csv
import os
import platform
import subprocess
import zipfile

import pytest

import fmu_helpers

ROOT = fmu_helpers.REPO_ROOT
HOST_DIR = ROOT / "target" / "fmu-host"
STOP = "0.5"


def run_case(out, **env):
    cmd = ["bash", "scripts/run-case.sh", "--case", "1", "--stop", STOP, "--no-plots", "--out", str(out)]
    e = {k: v for k, v in os.environ.items() if k not in ("FMUS_PACKAGED", "PYTHON", "CARGO_TARGET_DIR")}
    e.update(env)
    p = subprocess.run(cmd, cwd=ROOT, env=e, capture_output=True, text=True, timeout=1800)
    assert p.returncode == 0, f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}"
    return p


def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def binaries(fmu):
    with zipfile.ZipFile(fmu) as z:
        return sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") >= 2})


@pytest.fixture(scope="module")
def main_job(tmp_path_factory, plant_fmu, controller_fmu):
    if (platform.system(), platform.machine()) != ("Linux", "x86_64"):
        pytest.skip("the host-only archives are checked against the release archives' linux64 library")
    release = {p: p.read_bytes() for p in (plant_fmu, controller_fmu)}
    out = tmp_path_factory.mktemp("main-job")
    p = run_case(out / "host")
    after = {p_: p_.read_bytes() for p_ in release}
    return p, out, release, after


def test_the_command_says_its_archives_are_not_the_release_archives(main_job):
    p = main_job[0]
    assert "into target/fmu-host/: not the release archives" in p.stdout, p.stdout
    assert "cargo run --release -p packaging" in p.stdout
    note = (HOST_DIR / "NOT-THE-RELEASE-ARCHIVES.txt").read_text()
    assert "linux64" in note and "not the release archives" in note, note


def test_host_only_archives_carry_this_platform_alone(main_job):
    for name in ("AuvCmgPlant.fmu", "FtcesoSmcController.fmu"):
        assert binaries(HOST_DIR / name) == ["linux64"], name
        assert binaries(HOST_DIR / "fmi3" / name) == ["x86_64-linux"], name
    assert (HOST_DIR / "cases" / "Case1.json").is_file()


def test_the_release_archives_are_left_alone(main_job):
    _, _, before, after = main_job
    for path in before:
        assert before[path] == after[path], f"the main job rewrote the release archive {path}"
        assert binaries(path) != ["linux64"], f"{path} holds one platform: not a release archive"


def test_host_only_libraries_give_the_release_archives_results_bit_for_bit(main_job):
    out = main_job[1]
    run_case(out / "release", FMUS_PACKAGED="1")
    host, rel = rows(out / "host" / "case1.csv"), rows(out / "release" / "case1.csv")
    assert host[0] == rel[0]
    assert len(host) == len(rel) > 10
    assert host == rel, "the host-only build's closed loop differs from the release archives'"
