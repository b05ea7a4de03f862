#!/usr/bin/env bash
# Run the Rust test suite on CPUs this machine is not, under qemu's user-mode emulation (only
# correctness is checked this way: emulated time means nothing):
#
# 1. x86-64 without AVX2 and FMA (`qemu-x86_64 -cpu Nehalem`: SSE4.2 but no AVX, as the Atom
#    and Celeron chips of many small robot computers): every loop takes its plain form instead
#    of its AVX2 one. Besides the suite, the golden outputs must be bit-identical to those of
#    this machine's own CPU, with glibc kept to its baseline variants on both
#    (`GLIBC_TUNABLES`): the AVX2 loops promise the plain loops' values, and libm's FMA
#    variants differ from its baseline ones in last bits.
# 2. 64-bit ARM (`aarch64-unknown-linux-gnu`, a Raspberry Pi 4 or 5, a Jetson), cross-linked
#    with Debian's aarch64 gcc.
#
# Needs qemu-user (both), gcc-aarch64-linux-gnu and libc6-dev-arm64-cross (ARM), installed here
# when run as root on Debian, and Rust's standard library for aarch64 (`rustup target add`).
# With --if-possible, a part whose set-up cannot be made gets a message and is left out (CI
# uses it so); otherwise that is a failure. Once set up, any failing test fails the script.
set -euo pipefail
# the property and fuzz tests (proptest) draw the same cases on every run, so that a result
# can be reproduced; set PROPTEST_RNG_SEED to another number for other cases (CONTRIBUTING.md)
export PROPTEST_RNG_SEED="${PROPTEST_RNG_SEED:-20261220}"
cd "$(dirname "$0")/.."
lenient=0
[ "${1:-}" = "--if-possible" ] && lenient=1
status=0
TARGET_DIR="${CARGO_TARGET_DIR:-target}"

unavailable() {
    echo "test-emulated: $1: left out" >&2
    [ "$lenient" -eq 1 ] || status=1
}

install() {
    if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
        apt-get install -y -q "$@" >/dev/null 2>&1 \
            || { apt-get update -q >/dev/null 2>&1 && apt-get install -y -q "$@" >/dev/null 2>&1; }
    else
        return 1
    fi
}

# ---- 1. x86-64 without AVX2
if [ "$(uname -m)" = x86_64 ]; then
    if command -v qemu-x86_64 >/dev/null 2>&1 || install qemu-user; then
        cpu="qemu-x86_64 -cpu Nehalem"
        baseline=glibc.cpu.hwcaps=-AVX2,-FMA
        golden="$(mktemp -d)"
        echo "test-emulated: x86-64 without AVX2 ($cpu)"
        # this CPU (its AVX2 loops), glibc's baseline variants: the reference
        GLIBC_TUNABLES=$baseline GOLDEN_BLESS=1 GOLDEN_FILE="$golden/expected.txt" \
            cargo test --release --quiet --test golden
        export CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER="$cpu"
        export CARGO_TARGET_DIR="$TARGET_DIR/x86-64-emulated"
        GLIBC_TUNABLES=$baseline GOLDEN_STRICT=1 GOLDEN_FILE="$golden/expected.txt" \
            cargo test --release --test golden
        cargo test --release --all-targets
        unset CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER CARGO_TARGET_DIR
        rm -rf "$golden"
    else
        unavailable "x86-64 without AVX2: qemu-user is not installed (not root on Debian)"
    fi
fi

# ---- 2. aarch64
TARGET=aarch64-unknown-linux-gnu
ready=1
if ! command -v qemu-aarch64 >/dev/null 2>&1 || ! command -v aarch64-linux-gnu-gcc >/dev/null 2>&1
then
    install qemu-user gcc-aarch64-linux-gnu libc6-dev-arm64-cross || {
        unavailable "aarch64: qemu-user / gcc-aarch64-linux-gnu / libc6-dev-arm64-cross missing"
        ready=0
    }
fi
if [ "$ready" -eq 1 ] && ! rustup target list --installed 2>/dev/null | grep -qx "$TARGET"; then
    rustup target add "$TARGET" >/dev/null 2>&1 || {
        unavailable "aarch64: rustup could not add $TARGET"
        ready=0
    }
fi
if [ "$ready" -eq 1 ]; then
    echo "test-emulated: $TARGET (qemu-aarch64)"
    export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
    export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER="qemu-aarch64 -L /usr/aarch64-linux-gnu"
    CARGO_TARGET_DIR="$TARGET_DIR/aarch64-emulated" \
        cargo test --release --target "$TARGET" --all-targets
fi
exit $status
