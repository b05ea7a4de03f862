#!/usr/bin/env bash
# The style checks: rustfmt, clippy (with and without the Python binding), ruff (lint and
# format), and mypy's stubtest of the extension against python/fuzzyavoid/_core.pyi. Uses the
# virtual environment that scripts/test.sh makes (.venv), adding the lint tools to it.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -d .venv ] || { echo "lint.sh: no .venv: run bash scripts/test.sh first" >&2; exit 2; }
. .venv/bin/activate
python -m pip install -q 'ruff>=0.5' 'mypy>=1.10'
cargo fmt --all --check
cargo clippy --all-targets -- -D warnings
cargo clippy --features python -- -D warnings
ruff check python tests benches examples scripts
ruff format --check python tests benches examples scripts
python -m mypy.stubtest fuzzyavoid._core
