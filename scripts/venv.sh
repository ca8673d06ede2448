#!/usr/bin/env bash
# The Python venv's decisions and its making (sourced by scripts/setup.sh and
# scripts/setup-run.sh; the decisions are tested on fake venvs by
# tests/python/test_setup_venv.py).
#
# A venv is made at one of two levels:
#   run   requirements-run.txt: what the main job needs (fmpy, numpy, matplotlib), made by
#         scripts/setup-run.sh for scripts/run-case.sh;
#   full  requirements.txt (which includes requirements-run.txt): everything the test suite,
#         the campaigns and the platform builds need, made by scripts/setup.sh.
# Both install the auvcmg package (python/, editable). A full venv serves the main job too.
#
# venv_stamp ROOT [LEVEL]: what a venv of LEVEL (default full) is made from, one line: the
#   level and the SHA-256 of each requirements file of that level and of
#   python/pyproject.toml ("none" for a missing file).
# venv_needs_install VENV ROOT [LEVEL]: true (0) when VENV must be (re)made for LEVEL
#   (default full): no VENV/bin/python, a stamp (VENV/.requirements.sha) that is neither
#   LEVEL's nor, for the run level, the full level's, or an auvcmg that VENV's Python does
#   not import from ROOT/python (a venv made for another checkout, or one that lacks the
#   package).
# venv_make VENV ROOT LEVEL: (re)makes VENV for LEVEL when venv_needs_install says so.

venv_sha() {
    if [ -f "$1" ]; then sha256sum "$1" | cut -d' ' -f1; else echo none; fi
}

venv_stamp() {
    local root="$1" level="${2:-full}"
    case "$level" in
    run) echo "run $(venv_sha "$root/requirements-run.txt") $(venv_sha "$root/python/pyproject.toml")" ;;
    full) echo "full $(venv_sha "$root/requirements-run.txt") $(venv_sha "$root/requirements.txt") $(venv_sha "$root/python/pyproject.toml")" ;;
    *)
        echo "venv_stamp: unknown level $level (run or full)" >&2
        return 2
        ;;
    esac
}

venv_needs_install() {
    local venv="$1" root="$2" level="${3:-full}" where stamp
    venv="$(cd "$venv" 2>/dev/null && pwd -P)" || return 0
    [ -x "$venv/bin/python" ] || return 0
    stamp="$(cat "$venv/.requirements.sha" 2>/dev/null)" || return 0
    if [ "$stamp" != "$(venv_stamp "$root" "$level")" ]; then
        [ "$level" = run ] && [ "$stamp" = "$(venv_stamp "$root" full)" ] || return 0
    fi
    where="$(cd / && "$venv/bin/python" -c 'import auvcmg, os; print(os.path.dirname(os.path.dirname(os.path.realpath(auvcmg.__file__))))' 2>/dev/null)" || return 0
    [ "$where" = "$(cd "$root/python" && pwd -P)" ] || return 0
    return 1
}

venv_make() {
    local venv="$1" root="$2" level="$3" req
    venv_needs_install "$venv" "$root" "$level" || return 0
    case "$level" in
    run) req="$root/requirements-run.txt" ;;
    *) req="$root/requirements.txt" ;;
    esac
    echo "setup: making the Python venv in .venv ($level: $(basename "$req"))"
    if ! python3 -m venv "$venv"; then
        echo "setup: python3 -m venv failed; on Debian or Ubuntu install it with: apt-get install python3-venv" >&2
        return 1
    fi
    "$venv/bin/pip" install -q --disable-pip-version-check -r "$req"
    # The auvcmg package (python/): the fmpy loop, the metrics, the cross-tool masters, the
    # claims and the campaign; editable, so a change to its code needs no re-install.
    "$venv/bin/pip" install -q --disable-pip-version-check -e "$root/python"
    venv_stamp "$root" "$level" > "$venv/.requirements.sha"
    if venv_needs_install "$venv" "$root" "$level"; then
        echo "setup: .venv does not import auvcmg from python/ after the install" >&2
        return 1
    fi
}
