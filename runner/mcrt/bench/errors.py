"""A benchmark's converged reference and its images' errors, through the runner's own model.

- The reference is rendered as a study's is: the job's converged-image key and a recipe give its
  identity (references.plan_reference), its chunks are independent renders with seeds of their
  own, merged by sample count with their spread as the reference's own noise and their
  emitter_fraction as its mask data (references.merge_reference). It is cached under its
  identity, so a reference rendered differently (another job, recipe or renderer) is another
  file.
- An image's errors are `mcrt-render compare`'s (renderer/image/metrics.cpp: the RMSE over all
  pixels and the emitter-masked one, docs/job.md), squared, less the reference's own noise
  (references.noise_corrected_mse), as a study's corrected errors are.

Images from other renderers (Mitsuba) are compared as EXR files like ours."""

import json
import subprocess
from dataclasses import asdict, dataclass
from pathlib import Path

from .. import exr
from ..canonical import JsonObject
from ..config import ReferenceRecipe
from ..paths import publish_bytes, renderer_version
from ..references import merge_reference, noise_corrected_mse, plan_reference
from ..scene_bundle import load_scene_bundle


@dataclass(frozen=True)
class BenchReference:
    path: str
    identity: str
    spp: int
    noise_variance: float                # mean over pixels and channels of the merged Var x
    noise_variance_masked: float | None  # the same over the pixels the emitter mask leaves


def run_renderer(renderer: Path, job: JsonObject) -> JsonObject:
    """Runs one job; its result line, or RuntimeError with mcrt-render's own message."""
    completed = subprocess.run([str(renderer), "render", "-"], input=json.dumps(job),
                               capture_output=True, text=True, check=False)
    lines = completed.stdout.strip().splitlines()
    line = json.loads(lines[-1]) if lines else {}
    if completed.returncode != 0 or line.get("status") != "ok":
        raise RuntimeError(f"mcrt-render failed (exit {completed.returncode}): "
                           f"{line.get('message') or completed.stderr.strip()}")
    return line


def reference(renderer: Path, job: JsonObject, recipe: ReferenceRecipe, folder: Path,
              threads: int = 0) -> BenchReference:
    """The converged reference of `job` (its scene a path) by `recipe`, from `folder` when there,
    else rendered into it; `threads` only changes how fast (images are bit-identical)."""
    scene = Path(job["scene"]).resolve()
    job = dict(job, scene=str(scene))
    plan = plan_reference(job, load_scene_bundle(scene).digest, recipe,
                          renderer_version(renderer))
    path = folder / f"{scene.stem}-{plan.identity[:16]}.exr"
    sidecar = path.with_suffix(".json")
    if path.is_file() and sidecar.is_file():
        return BenchReference(**json.loads(sidecar.read_text()))
    folder.mkdir(parents=True, exist_ok=True)
    images, fractions, counts = [], [], []
    for index in range(recipe.chunks):
        chunk = folder / f"{path.stem}.chunk{index}.exr"
        run_renderer(renderer, {**plan.chunk_job(index), "threads": threads,
                                "output": {"exr": str(chunk)}})
        images.append(exr.read_rgb(chunk))
        fractions.append(exr.read_channel(chunk, "emitter_fraction"))
        counts.append(plan.chunk_spp(index))
        chunk.unlink()
    merged = merge_reference(images, fractions, counts)
    extra = {} if merged.emitter_fraction is None else {
        "emitter_fraction": merged.emitter_fraction}
    publish_bytes(exr.encode_rgb(merged.image, extra), path)
    result = BenchReference(str(path), plan.identity, recipe.spp, merged.noise_variance,
                            merged.noise_variance_masked)
    sidecar.write_text(json.dumps(asdict(result), indent=1) + "\n")
    return result


def image_errors(renderer: Path, image: Path, bench_reference: BenchReference) -> JsonObject:
    """mcrt-render compare's metrics of `image` against the reference, and the MSEs: whole
    image and emitter-masked, raw and less the reference's own noise."""
    completed = subprocess.run([str(renderer), "compare", str(image), bench_reference.path],
                               capture_output=True, text=True, check=False)
    if completed.returncode != 0:
        raise RuntimeError(f"mcrt-render compare {image} failed (exit {completed.returncode}): "
                           f"{completed.stderr.strip()}")
    metrics = json.loads(completed.stdout)
    mse = metrics["rmse"] ** 2
    masked = None if metrics.get("rmse_masked") is None else metrics["rmse_masked"] ** 2
    return {
        "image": str(image),
        "metrics": metrics,
        "mse": mse,
        "corrected_mse": noise_corrected_mse(mse, bench_reference.noise_variance),
        "mse_masked": masked,
        "corrected_mse_masked": None if masked is None else noise_corrected_mse(
            masked, bench_reference.noise_variance_masked),
    }
