#!/usr/bin/env bash
# Build the release artefacts and check them:
#
# 1. the sdist, and one abi3 wheel (every CPython >= 3.9) for each of manylinux2014 x86-64 and
#    manylinux2014 aarch64 (glibc >= 2.17: a Raspberry Pi 4 or 5, a Jetson, most robot
#    computers), both cross-built with zig (`maturin build --zig`), whatever this machine is;
# 2. `auditwheel show` (each wheel consistent with its manylinux tag), `twine check` (the
#    metadata PyPI reads), `cargo package --list` (the crate's files: no build output, no
#    virtual environment, no data);
# 3. the wheel of this machine's architecture installed in a fresh venv whose PATH has no
#    cargo or rustc, and `fuzzyavoid --version` and `fuzzyavoid demo --plot` run from it.
#
#   bash scripts/build-wheels.sh [--out DIR] [--if-possible]
#
# The tools (maturin, ziglang, auditwheel, twine) go into a venv of the script's own under
# target/wheel-tools; the artefacts into DIR (default target/wheels). Rust's standard library
# for aarch64 is added with rustup when it is missing. With --if-possible, a tool that cannot
# be installed (no network) gets a message and the build is left out (CI runs it so);
# otherwise that is a failure. A failing build or check always fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
out="target/wheels"
lenient=0
while [ $# -gt 0 ]; do
    case "$1" in
        --out) out="$2"; shift 2 ;;
        --if-possible) lenient=1; shift ;;
        *) echo "build-wheels: unknown argument $1 (--out DIR, --if-possible)" >&2; exit 2 ;;
    esac
done

unavailable() {
    echo "build-wheels: $1: left out" >&2
    [ "$lenient" -eq 1 ] && exit 0
    exit 1
}

tools="target/wheel-tools"
if [ ! -x "$tools/bin/maturin" ] || [ ! -x "$tools/bin/auditwheel" ]; then
    python3 -m venv "$tools"
    "$tools/bin/python" -m pip install -q maturin ziglang auditwheel twine \
        || unavailable "maturin, ziglang, auditwheel and twine could not be installed"
fi
if ! rustup target list --installed 2>/dev/null | grep -qx aarch64-unknown-linux-gnu; then
    rustup target add aarch64-unknown-linux-gnu >/dev/null 2>&1 \
        || unavailable "Rust's standard library for aarch64 could not be added"
fi
export PATH="$PWD/$tools/bin:$PATH"

rm -rf "$out"
mkdir -p "$out"
maturin sdist --out "$out"
for target in x86_64-unknown-linux-gnu aarch64-unknown-linux-gnu; do
    maturin build --release --zig --compatibility manylinux2014 --target "$target" --out "$out"
done

status=0
for arch in x86_64 aarch64; do
    wheels=("$out"/fuzzyavoid-*-cp39-abi3-manylinux*_"$arch".whl)
    if [ ! -f "${wheels[0]}" ]; then
        echo "build-wheels: no abi3 manylinux wheel for $arch in $out" >&2
        status=1
        continue
    fi
    report=$(auditwheel show "${wheels[0]}")
    if ! grep -q "manylinux_2_17_$arch" <<<"$report"; then
        echo "build-wheels: ${wheels[0]} is not manylinux_2_17_$arch:" >&2
        echo "$report" >&2
        status=1
    fi
done
twine check --strict "$out"/* || status=1

# the crate's files: the sources, the tests, the docs; nothing built, installed or downloaded
listing=$(cargo package --allow-dirty --list --quiet)
if grep -E '^(target|\.venv|build|dist)/|(^|/)shared/|\.so$|\.whl$' <<<"$listing"; then
    echo "build-wheels: cargo package would ship the files above" >&2
    status=1
fi

# the wheel of this machine, in a venv that cannot reach a Rust toolchain
host=$(uname -m)
wheel=("$out"/fuzzyavoid-*-cp39-abi3-manylinux*_"$host".whl)
if [ -f "${wheel[0]}" ]; then
    venv="target/wheel-check"
    rm -rf "$venv"
    python3 -m venv "$venv"
    (
        export PATH="$PWD/$venv/bin:/usr/bin:/bin"
        if command -v cargo >/dev/null 2>&1 || command -v rustc >/dev/null 2>&1; then
            echo "build-wheels: a Rust toolchain is on the check's PATH" >&2
            exit 1
        fi
        pip install -q "${wheel[0]}[plot]"
        cd "$venv"
        fuzzyavoid --version
        fuzzyavoid demo --plot demo.png
        test -s demo.png
    ) || status=1
else
    echo "build-wheels: no wheel for this machine ($host): the install check is left out" >&2
fi
ls -l "$out"
exit "$status"
