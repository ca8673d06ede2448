"""scripts/venv.sh: the setup scripts' "must the venv be (re)made?" decision, against fake
checkouts and venvs: a venv without the auvcmg package, a stale stamp (requirements.txt,
requirements-run.txt or python/pyproject.toml changed), a venv whose auvcmg is another
checkout's, the two levels (the main job's run level is served by a full venv, the test
suite's full level is not served by a run venv), and the venv of this checkout after
setup."""

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts" / "venv.sh"


def bash(fn, *args):
    r = subprocess.run(["bash", "-c", f'source "{SCRIPT}"; {fn} "$@"', fn, *map(str, args)],
                       capture_output=True, text=True)
    return r.returncode, r.stdout.strip()


def needs(venv, root, level="full"):
    return bash("venv_needs_install", venv, root, level)[0] == 0


def checkout(tmp_path, name="repo"):
    root = tmp_path / name
    (root / "python" / "auvcmg").mkdir(parents=True)
    (root / "requirements-run.txt").write_text("numpy\n")
    (root / "requirements.txt").write_text("-r requirements-run.txt\npytest\n")
    (root / "python" / "pyproject.toml").write_text("[project]\nname = 'auvcmg'\n")
    (root / "python" / "auvcmg" / "__init__.py").write_text("")
    return root


def fake_venv(tmp_path, root, package_root=None, stamp=True, level="full"):
    """A venv whose bin/python is this interpreter, with auvcmg importable from
    `package_root`/python when given (a .pth-like PYTHONPATH in a wrapper script)."""
    venv = tmp_path / f"venv-{len(list(tmp_path.iterdir()))}"
    (venv / "bin").mkdir(parents=True)
    path = f'PYTHONPATH="{package_root / "python"}" ' if package_root else "PYTHONPATH= "
    py = venv / "bin" / "python"
    py.write_text(f'#!/bin/sh\n{path}exec "{sys.executable}" -S "$@"\n')
    py.chmod(0o755)
    if stamp:
        (venv / ".requirements.sha").write_text(bash("venv_stamp", root, level)[1] + "\n")
    return venv


def test_no_venv_needs_install(tmp_path):
    root = checkout(tmp_path)
    assert needs(tmp_path / "nothing", root)


def test_venv_with_stamp_and_package_needs_nothing(tmp_path):
    root = checkout(tmp_path)
    assert not needs(fake_venv(tmp_path, root, package_root=root), root)


def test_venv_lacking_the_package_needs_install(tmp_path):
    """The stamp matches (requirements installed) but auvcmg does not import."""
    root = checkout(tmp_path)
    assert needs(fake_venv(tmp_path, root, package_root=None), root)


def test_package_of_another_checkout_needs_install(tmp_path):
    root, other = checkout(tmp_path), checkout(tmp_path, "other")
    assert needs(fake_venv(tmp_path, root, package_root=other), root)


def test_changed_pyproject_or_requirements_needs_install(tmp_path):
    root = checkout(tmp_path)
    venv = fake_venv(tmp_path, root, package_root=root)
    assert not needs(venv, root)
    (root / "python" / "pyproject.toml").write_text("[project]\nname = 'auvcmg'\nversion = '2'\n")
    assert needs(venv, root)
    (venv / ".requirements.sha").write_text(bash("venv_stamp", root)[1] + "\n")
    assert not needs(venv, root)
    (root / "requirements.txt").write_text("-r requirements-run.txt\npytest\nfmpy\n")
    assert needs(venv, root)
    (venv / ".requirements.sha").write_text(bash("venv_stamp", root)[1] + "\n")
    assert not needs(venv, root)
    (root / "requirements-run.txt").write_text("numpy\nmatplotlib\n")
    assert needs(venv, root), "the full level includes requirements-run.txt"


def test_missing_stamp_needs_install(tmp_path):
    root = checkout(tmp_path)
    assert needs(fake_venv(tmp_path, root, package_root=root, stamp=False), root)


def test_run_level_is_served_by_a_full_venv(tmp_path):
    root = checkout(tmp_path)
    full = fake_venv(tmp_path, root, package_root=root, level="full")
    assert not needs(full, root, "run")


def test_full_level_is_not_served_by_a_run_venv(tmp_path):
    root = checkout(tmp_path)
    run = fake_venv(tmp_path, root, package_root=root, level="run")
    assert not needs(run, root, "run")
    assert needs(run, root, "full")


def test_run_venv_is_stale_when_requirements_run_changes(tmp_path):
    root = checkout(tmp_path)
    run = fake_venv(tmp_path, root, package_root=root, level="run")
    (root / "requirements.txt").write_text("-r requirements-run.txt\npytest\nfmpy\n")
    assert not needs(run, root, "run"), "the run level does not read requirements.txt"
    (root / "requirements-run.txt").write_text("numpy\nmatplotlib\n")
    assert needs(run, root, "run")


def test_stamps_name_their_level(tmp_path):
    root = checkout(tmp_path)
    assert bash("venv_stamp", root, "run")[1].split()[0] == "run"
    assert bash("venv_stamp", root)[1].split()[0] == "full"
    assert bash("venv_stamp", root, "nonsense")[0] == 2


def test_this_checkout_after_setup():
    # setup.sh has run before the tests (scripts/test.sh): this checkout's venv is complete.
    assert not needs(REPO / ".venv", REPO)
