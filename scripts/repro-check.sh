#!/usr/bin/env bash
# Reproducible archives, the long proof: clones the committed HEAD into two checkout
# directories of different path lengths, one under /tmp and one under /var/tmp (they sort
# before and after /usr, where mingw-w64's import libraries are: the case that reordered
# the win64/win32 import directory), each with its own venv (ziglang, cargo-zigbuild
# copied from .venv) and its own cold target directory, runs the full packaging in each,
# one after the other, and compares the four release archives and every library in them
# byte for byte. Exits 1 on any difference. About 2 x 6-9 minutes on 2 cores: not in the
# suite (scripts/test.sh), whose proof is the check of every library on every packaging
# build (packaging/src/inspect.rs, check_reproducible; tests in packaging/tests/reproducible.rs).
#
#   KEEP=1   keep the two clones (printed) instead of removing them
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
source scripts/cargo-env.sh
unset CARGO_TARGET_DIR
venv="$root/.venv"
site="$(echo "$venv"/lib/python3*/site-packages)"
if [ ! -x "$venv/bin/cargo-zigbuild" ] || [ ! -d "$site/ziglang" ]; then
    echo "repro-check: no cargo-zigbuild and ziglang in .venv; run bash scripts/setup.sh" >&2
    exit 1
fi
python="$(readlink -f "$venv/bin/python")"
one="$(mktemp -d /tmp/repro-XXXXXX)/a"
two="$(mktemp -d /var/tmp/repro-XXXXXX)/checkout-with-a-longer-name"
cleanup() {
    if [ "${KEEP:-0}" = 1 ]; then
        echo "repro-check: kept $one and $two"
    else
        rm -rf "$(dirname "$one")" "$(dirname "$two")"
    fi
}
trap cleanup EXIT

for dir in "$one" "$two"; do
    git clone -q "$root" "$dir"
    "$python" -m venv --without-pip "$dir/.venv"
    dsite="$(echo "$dir"/.venv/lib/python3*/site-packages)"
    cp -a "$site"/ziglang "$site"/ziglang-*.dist-info "$site"/cargo_zigbuild-*.dist-info "$dsite"/
    cp -a "$venv/bin/cargo-zigbuild" "$dir/.venv/bin/"
done
echo "repro-check: HEAD $(git rev-parse --short HEAD) in $one and $two"

for dir in "$one" "$two"; do
    start=$SECONDS
    (cd "$dir" && cargo run --release -q -p packaging >"$dir/packaging.log" 2>&1) || {
        tail -30 "$dir/packaging.log" >&2
        echo "repro-check: packaging failed in $dir" >&2
        exit 1
    }
    echo "repro-check: full packaging in $dir: $((SECONDS - start)) s"
done

status=0
for fmu in AuvCmgPlant.fmu FtcesoSmcController.fmu fmi3/AuvCmgPlant.fmu fmi3/FtcesoSmcController.fmu; do
    a="$one/target/fmu/$fmu"
    b="$two/target/fmu/$fmu"
    if cmp -s "$a" "$b"; then
        echo "repro-check: identical  $(sha256sum "$a" | cut -d' ' -f1)  $fmu"
    else
        echo "repro-check: DIFFERENT  $fmu"
        status=1
    fi
    mkdir -p "$one/unzip/$fmu" "$two/unzip/$fmu"
    (cd "$one/unzip/$fmu" && unzip -q -o "$a")
    (cd "$two/unzip/$fmu" && unzip -q -o "$b")
    while IFS= read -r lib; do
        n="$(cmp -l "$one/unzip/$fmu/$lib" "$two/unzip/$fmu/$lib" 2>/dev/null | wc -l || true)"
        size_a="$(stat -c %s "$one/unzip/$fmu/$lib")"
        size_b="$(stat -c %s "$two/unzip/$fmu/$lib" 2>/dev/null || echo missing)"
        echo "repro-check:   $lib: $n bytes differ ($size_a / $size_b bytes)"
        if [ "$n" != 0 ] || [ "$size_a" != "$size_b" ]; then status=1; fi
    done < <(cd "$one/unzip/$fmu" && find binaries -type f | sort)
done
if [ "$status" = 0 ]; then
    echo "repro-check: the two checkouts give the same archives, byte for byte"
    (cd "$one/target/fmu" && cat SHA256SUMS)
fi
exit "$status"
