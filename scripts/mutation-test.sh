#!/usr/bin/env bash
# Mutation testing, a developer's command (not part of scripts/test.sh): how many small
# deliberate bugs the tests catch. docs/testing.md has the last score and the survivors.
#
#   bash scripts/mutation-test.sh            # both parts, ~40 min on 2 cores
#   bash scripts/mutation-test.sh python     # mutmut over runner/mcrt (config: runner/pyproject.toml)
#   bash scripts/mutation-test.sh cpp [args] # universalmutator over every renderer source (scripts/mutation_cpp.py)
#
# Needs the dev extras (pip install -e 'runner[dev]': mutmut, universalmutator) and a configured
# build/ (scripts/setup.sh). The C++ part mutates files in place and restores them; do not edit
# the renderer while it runs.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV_BIN=${VENV_BIN:-$PWD/.venv/bin}
part=${1:-all}
[ $# -gt 0 ] && shift

if [ "$part" = all ] || [ "$part" = python ]; then
  echo "== mutmut: runner/mcrt (canonical, references, jobs)"
  # mutmut works in runner/mutants/, a copy it makes; the score is in `mutmut results`.
  (cd runner && rm -rf mutants && "$VENV_BIN/mutmut" run --max-children 2 >/dev/null &&
     "$VENV_BIN/mutmut" results --all true | awk '{print $NF}' | sort | uniq -c)
fi
if [ "$part" = all ] || [ "$part" = cpp ]; then
  echo "== universalmutator: every renderer source file"
  MUTATE="$VENV_BIN/mutate" "$VENV_BIN/python" scripts/mutation_cpp.py "$@"
fi
