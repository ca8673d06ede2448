#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine, idempotently:
# - libclang (the rust-fmi crates used by the Rust tests run bindgen), via apt-get when root;
# - the cross toolchains of the platform builds (packaging builds every .fmu for linux64,
#   aarch64-linux, win64, win32 and darwin64): the rustup targets, Debian's mingw-w64
#   (both gcc), wine (64- and 32-bit: the i386 architecture and wine32), llvm (llvm-lipo),
#   via apt-get when root; debootstrap (the older userland of scripts/old-userland.sh),
#   via apt-get when root; for the aarch64-linux closed loop under qemu-user, Debian's
#   aarch64 cross gcc and C library (gcc-aarch64-linux-gnu, libc6-dev-arm64-cross: the C
#   master and the sysroot qemu runs it in) and qemu-user (qemu-aarch64), via apt-get when
#   root;
# - a Python venv in .venv with requirements.txt (requirements-run.txt and the rest: the
#   test tools, the campaign's, ziglang and cargo-zigbuild) and the auvcmg package
#   (python/, editable); re-made when one of these files changes (scripts/venv.sh).
# The main job needs none of this but the venv's run level: scripts/setup-run.sh.
# Run by the test suite, the docs' and the benchmarks' commands; safe to run again.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# shellcheck source=scripts/libclang.sh
source "$root/scripts/libclang.sh"
need_libclang() {
    ! find_libclang >/dev/null
}
if need_libclang; then
    if [ "$(id -u)" = 0 ]; then
        echo "setup: installing libclang-dev with apt-get"
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libclang-dev >/dev/null
        if need_libclang; then
            echo "setup: libclang-dev is installed but bindgen's search finds no libclang" >&2
            exit 1
        fi
    else
        echo "setup: libclang is missing; install libclang-dev (needed by the fmi crates' bindgen)" >&2
        exit 1
    fi
fi

# --- Cross toolchains of the platform builds (packaging/src/platforms.rs) ---------------
# (The functions between "decisions:" and "end of decisions" are tested on fake PATHs by
# packaging/tests/platforms.rs.)
# decisions:
rust_targets="aarch64-unknown-linux-gnu x86_64-pc-windows-gnu i686-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin"
missing_rust_targets() {
    local installed t
    installed="$(rustup target list --installed 2>/dev/null || true)"
    for t in $rust_targets; do
        grep -qx "$t" <<<"$installed" || echo "$t"
    done
}
# llvm-lipo, or llvm-lipo-<N> as Debian's llvm-<N> installs it (the same search as packaging).
find_lipo() {
    command -v llvm-lipo && return 0
    local n
    for ((n = 30; n >= 10; n--)); do
        command -v "llvm-lipo-$n" && return 0
    done
    return 1
}
# Debian packages whose status is not "installed" (arch-qualified names such as wine32:i386
# are asked for as such).
missing_debs() {
    local p
    for p in "$@"; do
        [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" = "install ok installed" ] || echo "$p"
    done
}
# qemu-user's aarch64 emulator: qemu-aarch64 (Debian's qemu-user) or qemu-aarch64-static
# (qemu-user-static); tests/tests/platforms.rs looks for the same two names.
find_qemu_aarch64() {
    command -v qemu-aarch64 || command -v qemu-aarch64-static
}
# The Debian packages the aarch64-linux closed loop lacks: the cross gcc (by its command),
# qemu-user (by either emulator name) and the cross C library (by its package status: it
# has no command).
missing_aarch64_debs() {
    command -v aarch64-linux-gnu-gcc >/dev/null || echo gcc-aarch64-linux-gnu
    find_qemu_aarch64 >/dev/null || echo qemu-user
    missing_debs libc6-dev-arm64-cross
}
# end of decisions
need_debs=()
command -v x86_64-w64-mingw32-gcc >/dev/null || need_debs+=(gcc-mingw-w64-x86-64)
command -v i686-w64-mingw32-gcc >/dev/null || need_debs+=(gcc-mingw-w64-i686)
find_lipo >/dev/null || need_debs+=(llvm)
command -v wine >/dev/null || need_debs+=(wine)
command -v debootstrap >/dev/null || need_debs+=(debootstrap)
mapfile -t -O "${#need_debs[@]}" need_debs < <(missing_debs wine64 wine32:i386)
mapfile -t -O "${#need_debs[@]}" need_debs < <(missing_aarch64_debs)
# SUNDIALS CVODE (C headers and libraries) for the C Model Exchange masters of
# tests/python/test_me_event_masters.py (fmusim's CVODE scheme).
mapfile -t -O "${#need_debs[@]}" need_debs < <(missing_debs libsundials-dev)
if [ "${#need_debs[@]}" -gt 0 ]; then
    if [ "$(id -u)" = 0 ]; then
        echo "setup: installing ${need_debs[*]} with apt-get"
        if printf '%s\n' "${need_debs[@]}" | grep -q ':i386$' && ! dpkg --print-foreign-architectures | grep -qx i386; then
            dpkg --add-architecture i386
        fi
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_debs[@]}" >/dev/null
        still="$(missing_aarch64_debs | tr '\n' ' ')"
        if [ -n "$still" ]; then
            echo "setup: installed, yet the aarch64-linux tools are still missing: $still" >&2
            exit 1
        fi
    else
        echo "setup: missing ${need_debs[*]} (cross builds, Wine and qemu runs of the FMUs); install them as root" >&2
        exit 1
    fi
fi
mapfile -t need_targets < <(missing_rust_targets)
if [ "${#need_targets[@]}" -gt 0 ]; then
    echo "setup: rustup target add ${need_targets[*]}"
    rustup target add "${need_targets[@]}"
fi

# shellcheck source=scripts/venv.sh
source "$root/scripts/venv.sh"
venv_make "$root/.venv" "$root" full
