#!/usr/bin/env bash
# Run the Rust test suite for 64-bit ARM (aarch64-unknown-linux-gnu: a Raspberry Pi 4 or 5, a
# Jetson, most robot computers that are not x86) under qemu's user-mode emulation, built with
# Debian's cross linker. Only correctness is checked this way (emulated time means nothing).
#
# Needs: qemu-user, gcc-aarch64-linux-gnu and libc6-dev-arm64-cross (installed here when run
# as root on Debian), and Rust's standard library for the target (`rustup target add`).
# With --if-possible, a machine where that set-up cannot be made gets a message and exit 0
# (CI uses it so); otherwise exit 1. Once set up, the exit status is the tests'.
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET=aarch64-unknown-linux-gnu
lenient=0
[ "${1:-}" = "--if-possible" ] && lenient=1

unavailable() {
    echo "test-aarch64: $1: the aarch64 tests did not run" >&2
    if [ "$lenient" -eq 1 ]; then exit 0; else exit 1; fi
}

PACKAGES=(qemu-user gcc-aarch64-linux-gnu libc6-dev-arm64-cross)
if ! command -v qemu-aarch64 >/dev/null 2>&1 || ! command -v aarch64-linux-gnu-gcc >/dev/null 2>&1
then
    if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
        apt-get install -y -q "${PACKAGES[@]}" >/dev/null 2>&1 \
            || { apt-get update -q >/dev/null 2>&1 \
                 && apt-get install -y -q "${PACKAGES[@]}" >/dev/null 2>&1; } \
            || unavailable "could not install ${PACKAGES[*]}"
    else
        unavailable "install ${PACKAGES[*]} (not root on a Debian machine)"
    fi
fi
if ! rustup target list --installed 2>/dev/null | grep -qx "$TARGET"; then
    rustup target add "$TARGET" >/dev/null 2>&1 || unavailable "rustup could not add $TARGET"
fi

export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER="qemu-aarch64 -L /usr/aarch64-linux-gnu"
# (a target directory of its own: the host build stays as it is)
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}/aarch64-emulated"
echo "test-aarch64: cargo test --release --target $TARGET --all-targets (under qemu-aarch64)"
cargo test --release --target "$TARGET" --all-targets
