# Everyday commands; CI runs `.ci/run` (test, then lint, then the emulated targets).
.PHONY: fmt lint test bench

fmt:
	cargo fmt --all
	. .venv/bin/activate && ruff format python tests benches examples scripts

lint:
	bash scripts/lint.sh

test:
	bash scripts/test.sh

bench:
	cargo bench --bench step
	. .venv/bin/activate && python benches/bench.py
