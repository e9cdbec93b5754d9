#!/usr/bin/env bash
# Whether two renderer builds make bit-identical images, a developer's command for changes that
# must not change a bit (docs/performance.md): every scene in configs/scenes/ (the .gltf ones at
# 32x32, 8 spp; heavy-1m.glb at 24x24, 2 spp) with the independent, Owen-scrambled Sobol,
# stratified, multijitter and padded-sobol samplers (with Owen-Sobol, the ones the comparison
# with Mitsuba uses) at 1 and 2 threads, rendered by both, the EXRs compared with `cmp`.
#
#   bash scripts/bit_identity.sh OLD_MCRT_RENDER NEW_MCRT_RENDER [WORK_DIR]
#
# Build the old one from the base commit in a worktree of its own, e.g.
#   git worktree add --detach /tmp/base-src main
#   cmake -S /tmp/base-src -B /tmp/base -G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/base --target mcrt-render
# Prints one line per job (same / DIFF / DIFF-RC when the exit codes differ); exits 1 on any difference.
set -uo pipefail
old=$1 new=$2
scenes="$(cd "$(dirname "$0")/.." && pwd)/configs/scenes"
work=${3:-$(mktemp -d)}
mkdir -p "$work"
failed=0 jobs=0
for scene in "$scenes"/*.gltf "$scenes"/heavy-1m.glb; do
  name=$(basename "${scene%.*}")
  size=32 spp=8
  [ "$name" = heavy-1m ] && size=24 spp=2
  for sampler in '{"type":"independent"}' '{"type":"sobol","randomize":"owen"}' '{"type":"stratified"}' \
    '{"type":"multijitter"}' '{"type":"padded-sobol"}'; do
    type=$(sed 's/.*"type":"\([a-z-]*\)".*/\1/' <<< "$sampler")
    for threads in 1 2; do
      tag=$name-$type-t$threads
      for build in old new; do
        binary=$old
        [ $build = new ] && binary=$new
        printf '{"scene":"%s","resolution":[%d,%d],"spp":%d,"seed":7,"threads":%d,"sampler":%s,"output":{"exr":"%s"}}' \
          "$scene" $size $size $spp $threads "$sampler" "$work/$tag-$build.exr" > "$work/$tag-$build.json"
        "$binary" render "$work/$tag-$build.json" > "$work/$tag-$build.log" 2>&1
        echo "exit $?" >> "$work/$tag-$build.log"
      done
      jobs=$((jobs + 1))
      old_exit=$(tail -1 "$work/$tag-old.log") new_exit=$(tail -1 "$work/$tag-new.log")
      if [ "$old_exit" != "$new_exit" ]; then
        echo "DIFF-RC $tag ($old_exit, $new_exit)"
        failed=1
      elif [ ! -f "$work/$tag-old.exr" ]; then
        echo "no image $tag ($old_exit in both)"
      elif cmp -s "$work/$tag-old.exr" "$work/$tag-new.exr"; then
        echo "same $tag"
      else
        echo "DIFF $tag"
        failed=1
      fi
    done
  done
done
echo "$jobs jobs, $([ $failed = 0 ] && echo 'all bit-identical' || echo 'SOME DIFFER')"
exit $failed
