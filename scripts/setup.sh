#!/usr/bin/env bash
# Installs what is missing (Debian packages, the runner's venv), then builds the renderer
# (scripts/build.sh: profile-guided).
# Idempotent: a second run installs nothing and rebuilds only what changed. Run as root.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake ninja-build g++ pkg-config
  libembree-dev libtbb-dev libopenimageio-dev libopenexr-dev
  libtinygltf-dev libglm-dev nlohmann-json3-dev libgtest-dev libpng-dev
  clang-14 libclang-rt-14-dev   # libFuzzer and the sanitizer runtimes
  chromium                      # the study page's browser test (Playwright drives /usr/bin/chromium)
)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
if ! .venv/bin/python -c 'import mcrt' 2>/dev/null || [ runner/pyproject.toml -nt .venv/.installed ]; then
  .venv/bin/pip install -q --upgrade pip
  .venv/bin/pip install -q -e 'runner[dev]'
  touch .venv/.installed
fi

# The heavy scene (>= 1 M triangles) is generated, not committed.
[ -f configs/scenes/heavy-1m.glb ] || python3 scripts/generate_scenes.py --heavy

bash scripts/build.sh
