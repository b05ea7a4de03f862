#!/usr/bin/env bash
# Run every test: Rust (cargo test, without the Python feature) and Python (pytest against the
# package built into a local virtual environment). As root on a Debian machine it first installs
# the system packages of the ROS 1 tests (scripts/ci-setup.sh); elsewhere those tests skip with
# their reason (under CI=true they fail instead).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
    bash scripts/ci-setup.sh
else
    echo "test.sh: not root on a Debian machine: ROS 1 packages not installed" >&2
fi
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
