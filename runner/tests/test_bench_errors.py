"""`mcrt bench reference` and `mcrt bench errors`: a benchmark's reference is merged from chunks
as a study's is and cached under its identity, and an image's errors are mcrt-render compare's
(its emitter mask) less the reference's own noise, the runner's correction."""

import json
import math
import subprocess
from pathlib import Path

from mcrt.bench.errors import BenchReference
from mcrt.cli import main
from study_configs import SCENES

JOB = {"scene": str(SCENES / "cornell-box.gltf"), "resolution": [16, 16],
       "integrator": {"max_depth": 5, "nee": True}}


def bench_reference(renderer, tmp_path, capsys) -> BenchReference:
    job_file = tmp_path / "job.json"
    job_file.write_text(json.dumps(JOB))
    assert main(["bench", "reference", str(job_file), "--spp", "64", "--chunks", "4",
                 "--folder", str(tmp_path / "references"), "--renderer", renderer]) == 0
    return BenchReference(**json.loads(capsys.readouterr().out))


def test_the_reference_is_merged_from_chunks_and_cached(renderer, tmp_path, capsys):
    made = bench_reference(renderer, tmp_path, capsys)
    path = Path(made.path)
    assert path.is_file() and path.with_suffix(".json").is_file()
    assert made.spp == 64 and made.noise_variance > 0 and made.noise_variance_masked is not None
    assert made.noise_variance_masked < made.noise_variance, "the light's outline is the noisiest"
    assert sorted(p.name for p in path.parent.iterdir()) == [path.name, f"{path.stem}.json"]
    written = path.stat().st_mtime_ns
    assert bench_reference(renderer, tmp_path, capsys) == made
    assert path.stat().st_mtime_ns == written, "a cached reference is not rendered again"


def test_errors_are_compares_less_the_references_noise(renderer, tmp_path, capsys):
    made = bench_reference(renderer, tmp_path, capsys)
    image = tmp_path / "render.exr"
    subprocess.run([renderer, "render", "-"], check=True, capture_output=True, text=True,
                   input=json.dumps({**JOB, "spp": 4, "seed": 3, "output": {"exr": str(image)}}))
    compared = json.loads(subprocess.run([renderer, "compare", str(image), made.path],
                                         check=True, capture_output=True, text=True).stdout)
    assert main(["bench", "errors", str(Path(made.path).with_suffix(".json")), str(image),
                 "--renderer", renderer]) == 0
    (line,) = [json.loads(text) for text in capsys.readouterr().out.splitlines()]
    assert math.isclose(line["mse"], compared["rmse"] ** 2)
    assert math.isclose(line["corrected_mse"], compared["rmse"] ** 2 - made.noise_variance)
    assert math.isclose(line["corrected_mse_masked"],
                        compared["rmse_masked"] ** 2 - made.noise_variance_masked)
