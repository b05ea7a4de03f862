#!/usr/bin/env bash
# Run every test: Rust (cargo test, without the Python feature) and Python (pytest against the
# package built into a local virtual environment, .venv).
#
#   bash scripts/test.sh              installs nothing on the machine: it writes .venv and target/
#                                     in the project (and fills cargo's and pip's download caches);
#                                     without ROS 1 its tests skip with their reason (under
#                                     CI=true they fail instead)
#   bash scripts/test.sh --with-ros   first installs the system packages of the ROS 1 tests
#                                     (scripts/ci-setup.sh: apt-get, as root or with sudo), as CI
#                                     does; FUZZYAVOID_WITH_ROS=1 is the same
set -euo pipefail
cd "$(dirname "$0")/.."
with_ros="${FUZZYAVOID_WITH_ROS:-0}"
for arg in "$@"; do
    case "$arg" in
        --with-ros) with_ros=1 ;;
        -h | --help)
            awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
            exit 0
            ;;
        *)
            echo "test.sh: unknown argument '$arg' (known: --with-ros, --help)" >&2
            exit 2
            ;;
    esac
done
case "$with_ros" in
    1) bash scripts/ci-setup.sh ;;
    0 | "")
        echo "test.sh: ROS 1 packages not installed (--with-ros installs them)" >&2
        ;;
    *)
        echo "test.sh: FUZZYAVOID_WITH_ROS must be 0 or 1, got '$with_ros'" >&2
        exit 2
        ;;
esac
# the property and fuzz tests (proptest) draw the same cases on every run, so that a result
# can be reproduced; set PROPTEST_RNG_SEED to another number for other cases (CONTRIBUTING.md)
export PROPTEST_RNG_SEED="${PROPTEST_RNG_SEED:-20261220}"
python3 -m venv .venv
. .venv/bin/activate
python -m pip install -q --upgrade pip
# ray: the sweep's Ray backend is tested against a real local Ray (tests/python/test_sweep.py)
python -m pip install -q '.[test,irsim,ray]'
cargo test --all-targets
# the golden outputs once more with the plain loops forced (src/simd.rs): the same bits
FUZZYAVOID_SIMD=plain cargo test --test golden
cargo test --doc
# the API documentation builds without warnings (broken links included)
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --quiet
# pytest exits 5 when it collects no test: that is a failure too
python -m pytest -q
