#!/usr/bin/env bash
# Runs the chapter's studies (docs/studies.md) and writes each up into results/<study>/
# (report.md with its verdict, PNG plots, summary.json), then results/README.md, the index.
#
#   scripts/run-studies.sh                    # every study: configs/default.json, configs/studies/*
#   scripts/run-studies.sh branching adaptive # only these
#   MCRT_RENDER=build-studies/bin/mcrt-render JOBS=2 scripts/run-studies.sh
#   MCRT_DB=/tmp/try/mcrt.sqlite scripts/run-studies.sh default   # write-ups go to /tmp/try/
#
# A study already in results/mcrt.sqlite renders only what is missing. A study whose jobs
# fail is still written up (its report lists the failures); the script then exits 1.
set -uo pipefail
cd "$(dirname "$0")/.."

export MCRT_RENDER="${MCRT_RENDER:-build/bin/mcrt-render}"
JOBS="${JOBS:-2}"
DB="${MCRT_DB:-results/mcrt.sqlite}"
MCRT=.venv/bin/mcrt

config_of() {
  if [ "$1" = default ]; then echo configs/default.json; else echo "configs/studies/$1.json"; fi
}

if [ $# -eq 0 ]; then
  set -- default $(for path in configs/studies/*.json; do basename "$path" .json; done)
fi
for study in "$@"; do
  if [ ! -f "$(config_of "$study")" ]; then
    echo "run-studies: no config $(config_of "$study") for study '$study'" >&2
    exit 2
  fi
done

status=0
for study in "$@"; do
  start=$SECONDS
  echo "== $study"
  # --replace: the committed config owns its study's name, so an edited one replaces it.
  "$MCRT" run "$(config_of "$study")" --jobs "$JOBS" --db "$DB" --quiet --no-plots \
    --no-html --replace > /dev/null
  code=$?
  if [ "$code" -eq 2 ]; then exit 2; fi       # a bad config: nothing ran, nothing to write up
  [ "$code" -eq 0 ] || status=1
  "$MCRT" write-up "$study" --db "$DB" --results "$(dirname "$DB")" || status=1
  echo "== $study: $((SECONDS - start)) s"
done
exit "$status"
