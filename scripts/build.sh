#!/usr/bin/env bash
# Builds the renderer and its tests in build/ with GCC's profile-guided optimization, 3-5 %
# faster renders (docs/performance.md). An instrumented mcrt-render, built in build-pgo/,
# renders the small training jobs below. build/ is then compiled with their profile.
#
# The profile changes code layout, inlining and branch order, never a result: without
# -ffast-math GCC keeps IEEE semantics, and scripts/bit_identity.sh finds every image
# bit-identical to a plain build's. The training runs on one thread, so its counts are the
# same on every run in one checkout. A checkout at another path differs only in the code that
# handles the scene's path string, so it gets a slightly different binary, with the same
# images.
#
# The profile's folder is named by its hash. So when an edit changes the instrumented build,
# the profile is retrained, and build/ is compiled again with the new one.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
trained=$root/build-pgo/profile

cmake -S . -B build-pgo -G Ninja -DCMAKE_BUILD_TYPE=Release "-DMCRT_PROFILE_GENERATE=$trained" >/dev/null
cmake --build build-pgo --target mcrt-render
if [ ! -f "$trained/done" ] || [ build-pgo/bin/mcrt-render -nt "$trained/done" ]; then
  rm -rf "$trained"
  scenes=$root/configs/scenes
  # What the studies and the comparison with Mitsuba run: the bench's integrator (NEE + MIS,
  # no roulette) and the default (roulette), the samplers they use most, diffuse and specular.
  bench='"integrator": {"max_depth": 5, "nee": true, "mis": true, "roulette": {"mode": "off"}}'
  for sampler in '{"type": "independent"}' '{"type": "sobol", "randomize": "owen"}' \
      '{"type": "multijitter"}' '{"type": "padded-sobol"}' '{"type": "stratified"}'; do
    for integrator in "$bench" '"integrator": {}'; do
      for scene in cornell-box.gltf cornell-spheres.gltf; do
        build-pgo/bin/mcrt-render render - >/dev/null <<< "{\"scene\": \"$scenes/$scene\",
          \"resolution\": [64, 64], \"spp\": 16, \"threads\": 1, \"sampler\": $sampler, $integrator}"
      done
    done
  done
  touch "$trained/done"
fi
hash=$(cd "$trained" && find . -name '*.gcda' | LC_ALL=C sort | xargs cat | sha256sum | cut -c1-12)
profile=$root/build-pgo/profile-$hash
if [ ! -d "$profile" ]; then
  rm -rf "$root"/build-pgo/profile-*
  cp -r "$trained" "$profile"
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMCRT_PROFILE_GENERATE= "-DMCRT_PROFILE_USE=$profile" >/dev/null
cmake --build build
