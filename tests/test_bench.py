"""`mcrt-render bench --quick`: the speed benchmark runs and its table is self-consistent. It
times nothing against a limit (speed is shown by the numbers it prints, README "Speed")."""

import re
import subprocess

from conftest import SCENES


def test_bench_prints_a_consistent_row_per_thread_count(renderer):
    completed = subprocess.run([renderer, "bench", "--quick", "--scene", SCENES / "cornell-box.gltf"],
                               capture_output=True, text=True, timeout=300, check=True)
    rows = {int(fields[0]): [float(f.rstrip("%")) for f in fields[1:]]
            for fields in (line.split() for line in completed.stdout.splitlines())
            if len(fields) == 7 and fields[0].isdigit()}
    assert sorted(rows) == [1, 2], completed.stdout
    mix = re.search(r"ray mix: (\d+) camera, (\d+) bounce, (\d+) shadow", completed.stdout)
    camera, bounce, shadow = map(int, mix.groups())
    assert camera == 256 * 256   # --quick: 1 spp at 256x256
    for paths_per_s, mrays_per_s, bare, fraction, bare_x16, bound in rows.values():
        # The path tracer's rays per path are the recorded mix's: the same job, deterministic.
        rays_per_path = mrays_per_s * 1e6 / paths_per_s
        assert abs(rays_per_path / ((camera + bounce + shadow) / camera) - 1) < 0.01
        assert 0 < fraction <= 150 and bare > 0 and bare_x16 > 0
        # The bound is the faster bare replay's rate over the same rays per path.
        assert abs(bound / (max(bare, bare_x16) * 1e6 / rays_per_path) - 1) < 0.05
