#!/usr/bin/env bash
# Sets up, builds and runs every test: the C++ unit tests (CTest), the same under ASan+UBSan
# with a bounded libFuzzer run of each harness, ruff over the runner, the tests and the
# scripts, mypy --strict over the runner's package, then the runner's and the end-to-end tests
# (pytest).
# Exits non-zero if anything fails.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh

echo "== C++ unit tests (ctest)"
ctest --test-dir build --output-on-failure -j2

bash scripts/sanitize-and-fuzz.sh

echo "== lint of the runner, the tests and the scripts (ruff, rules in runner/pyproject.toml)"
.venv/bin/ruff check --config runner/pyproject.toml runner tests scripts

echo "== type check of the runner (mypy --strict, files and settings in runner/pyproject.toml)"
.venv/bin/mypy --config-file runner/pyproject.toml

echo "== runner and end-to-end tests (pytest, two workers: most tests wait on subprocesses)"
.venv/bin/pytest -q -n 2 runner/tests tests
