#!/usr/bin/env bash
# Sets up and builds everything, then runs the default study end to end (references included):
# it ends by printing the comparison table and where the plots and the study page are.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
.venv/bin/mcrt run configs/default.json --replace   # the committed config owns its name
