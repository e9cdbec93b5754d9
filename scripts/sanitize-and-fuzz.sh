#!/usr/bin/env bash
# Builds everything with clang, AddressSanitizer and UndefinedBehaviorSanitizer, runs the C++
# unit tests under them, then runs the libFuzzer harnesses side by side (one per core) for a
# bounded time each (default 30 s, FUZZ_SECONDS to change) from their committed seed corpora.
# New inputs go to a scratch folder, never into the committed corpus. Exits non-zero on any
# test failure, crash, leak or hang.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-30}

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
harnesses=(renderer/render/fuzz_job_parser renderer/scene/fuzz_gltf_loader)
echo "== fuzzing ${harnesses[*]##*/} side by side for ${seconds} s each"
pids=()
for harness in "${harnesses[@]}"; do
  name=$(basename "$harness")
  mkdir -p "$scratch/$name"
  # -timeout: an input taking over 10 s is a hang; -rss_limit_mb: a runaway allocation is a bug.
  build-sanitize/bin/$name -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
    -dict="$harness.dict" -print_final_stats=1 "$scratch/$name" "$(dirname "$harness")/fuzz_corpus" \
    >"$scratch/$name.log" 2>&1 &
  pids+=($!)
done
failed=0
for i in "${!harnesses[@]}"; do
  name=$(basename "${harnesses[$i]}")
  if wait "${pids[$i]}"; then
    echo "$name:"
    grep -E "^stat::(number_of_executed_units|peak_rss_mb|new_units_added)" "$scratch/$name.log"
  else
    tail -n 60 "$scratch/$name.log"
    echo "fuzz: $name failed (crash, leak, timeout or out-of-memory above)"
    failed=1
  fi
done
exit "$failed"
