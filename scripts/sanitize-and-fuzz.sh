#!/usr/bin/env bash
# Builds everything with clang, AddressSanitizer and UndefinedBehaviorSanitizer, runs the C++
# unit tests under them, then runs each libFuzzer harness for a bounded time (default 60 s,
# FUZZ_SECONDS to change) from its committed seed corpus. New inputs go to a scratch folder,
# never into the committed corpus. Exits non-zero on any test failure, crash, leak or hang.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}

# -O1 with line tables only: quick to build, fast enough to run, and stack traces keep their lines.
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DMCRT_SANITIZE=ON -DMCRT_FUZZ=ON >/dev/null
cmake --build build-sanitize

echo "== C++ unit tests under ASan+UBSan"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j2 -E generated_scenes

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# Each harness with its seed corpus (the attacks of issue 11 among them) and its dictionary
# (keys, nesting runs, data: and path forms of URIs), beside it in the harness's folder.
for harness in renderer/render/fuzz_job_parser renderer/scene/fuzz_gltf_loader; do
  name=$(basename "$harness")
  seeds=$(dirname "$harness")/fuzz_corpus
  mkdir -p "$scratch/$name"
  echo "== fuzzing $name for ${seconds} s"
  # -timeout: an input taking over 10 s is a hang; -rss_limit_mb: a runaway allocation is a bug.
  if ! build-sanitize/bin/$name -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      -dict="$harness.dict" -print_final_stats=1 "$scratch/$name" "$seeds" >"$scratch/$name.log" 2>&1; then
    tail -n 60 "$scratch/$name.log"
    echo "fuzz: $name failed (crash, leak, timeout or out-of-memory above)"
    exit 1
  fi
  grep -E "^stat::(number_of_executed_units|peak_rss_mb|new_units_added)" "$scratch/$name.log"
done
