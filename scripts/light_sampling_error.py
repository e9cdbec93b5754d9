#!/usr/bin/env python3
"""MSE of area against solid-angle light sampling at equal spp (docs/performance.md).

Renders the Cornell box at 64x64 for each sampler, spp and `integrator.light_sampling` with 8
seeds, and prints the mean MSE against a converged reference of the same max_depth over the
pixels whose reference is below 1 in every channel (the light seen directly has the same edge in
both modes and would otherwise dominate the MSE). Run from the repository root with the venv:

    echo '{"scene": "configs/scenes/cornell-box.gltf", "resolution": [64, 64], "spp": 4096,
           "seed": 1000, "sampler": {"type": "sobol", "randomize": "owen"},
           "integrator": {"max_depth": 5}, "output": {"exr": "/tmp/ref-5.exr"}}' \\
        | build-release/bin/mcrt-render render -
    PYTHONPATH=runner .venv/bin/python scripts/light_sampling_error.py \\
        build-release/bin/mcrt-render /tmp/ref-5.exr 5
"""

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from mcrt import exr

SCENE = "configs/scenes/cornell-box.gltf"
SAMPLERS = [{"type": "independent"}, {"type": "sobol", "randomize": "owen"}]
SEEDS = range(8)


def mse_over_unlit_pixels(renderer, job, reference, mask, output: Path) -> float:
    job = dict(job, output={"exr": str(output)})
    subprocess.run([renderer, "render", "-"], input=json.dumps(job), capture_output=True,
                   text=True, check=True)
    return float(((exr.read_rgb(str(output)) - reference)[mask] ** 2).mean())


def main():
    renderer, reference_path, max_depth = sys.argv[1], sys.argv[2], int(sys.argv[3])
    reference = exr.read_rgb(reference_path)
    mask = (reference < 1.0).all(axis=2)
    with tempfile.TemporaryDirectory() as folder:
        output = Path(folder) / "render.exr"
        for sampler in SAMPLERS:
            for spp in (16, 64):
                mse = {}
                for mode in ("area", "solid_angle"):
                    values = [mse_over_unlit_pixels(
                        renderer, {"scene": SCENE, "resolution": [64, 64], "spp": spp, "seed": seed,
                                   "sampler": sampler, "threads": 1,
                                   "integrator": {"max_depth": max_depth, "light_sampling": mode}},
                        reference, mask, output) for seed in SEEDS]
                    mse[mode] = np.mean(values)
                ratio = mse["area"] / mse["solid_angle"]
                print(f"{sampler['type']:12s} spp {spp:3d} max_depth {max_depth}: MSE over "
                      f"{mask.sum()} of {mask.size} pixels: area {mse['area']:.4g}, solid_angle "
                      f"{mse['solid_angle']:.4g}, area / solid_angle {ratio:.2f}")


if __name__ == "__main__":
    main()
