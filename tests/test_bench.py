"""`mcrt-render bench --quick`: the speed benchmark runs and its table is self-consistent. It
times nothing against a limit (speed is shown by the numbers it prints, docs/performance.md)."""

import re
import subprocess

from conftest import SCENES


def test_bench_prints_a_consistent_row_per_thread_count(renderer):
    completed = subprocess.run([renderer, "bench", "--quick", "--scene",
                                SCENES / "cornell-box.gltf"],
                               capture_output=True, text=True, timeout=300, check=True)

    def numeric_rows(width):
        return {int(fields[0]): [float(f.rstrip("%x")) for f in fields[1:]]
                for fields in (line.split() for line in completed.stdout.splitlines())
                if len(fields) == width and fields[0].isdigit()}

    rows = numeric_rows(10)
    assert sorted(rows) == [1, 2], completed.stdout
    mix = re.search(r"ray mix: (\d+) camera, (\d+) bounce, (\d+) shadow", completed.stdout)
    camera, bounce, shadow = map(int, mix.groups())
    assert camera == 256 * 256   # --quick: 1 spp at 256x256

    def bound_of(camera_x16, bounce_x1, bounce_x16, shadow_x1, shadow_x16):
        """Each kind's rays at its best query's rate (bounce and shadow: the faster of x1 and
        x16), added up per camera path (one camera ray per path)."""
        assert min(camera_x16, bounce_x1, bounce_x16, shadow_x1, shadow_x16) > 0
        seconds_per_frame = (camera / camera_x16 + bounce / max(bounce_x1, bounce_x16)
                             + shadow / max(shadow_x1, shadow_x16)) * 1e-6
        return camera / seconds_per_frame

    for row in rows.values():
        paths_per_s, mrays_per_s, *rates, bound, fraction = row
        # The path tracer's rays per path are the recorded mix's: the same job, deterministic.
        rays_per_path = mrays_per_s * 1e6 / paths_per_s
        assert abs(rays_per_path / ((camera + bounce + shadow) / camera) - 1) < 0.01
        assert abs(bound / bound_of(*rates) - 1) < 0.01
        # --quick renders and bounds once, so the paired fraction is the row's own ratio
        # (printed to the whole percent).
        assert abs(fraction - 100 * paths_per_s / bound) <= 0.51
        assert 0 < fraction <= 150
