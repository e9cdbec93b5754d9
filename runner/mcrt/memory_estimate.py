"""An early warning for a job whose film alone cannot fit in this machine's memory: the
renderer refuses such a job itself before allocating, but `mcrt plan` should say so before
anything is queued."""

import psutil

from .canonical import JsonObject

# renderer/image/film.h PixelSums: a sum and a sum of squares (two dvec3) and an int64 count.
FILM_BYTES_PER_PIXEL = 56
DEFAULT_RESOLUTION = (256, 256)   # docs/job.md


def film_bytes(job: JsonObject) -> int:
    width, height = job.get("resolution", DEFAULT_RESOLUTION)
    return int(width) * int(height) * FILM_BYTES_PER_PIXEL


def memory_warnings(jobs: list[JsonObject], workers: int) -> list[str]:
    """One warning per resolution whose films, `workers` of them at once, exceed the memory."""
    total = psutil.virtual_memory().total
    at_once = max(1, min(workers, len(jobs)))
    warnings: dict[tuple[int, int], str] = {}   # (width, height) -> its warning
    for job in jobs:
        needed = film_bytes(job) * at_once
        if needed > total:
            width, height = job.get("resolution", DEFAULT_RESOLUTION)
            warnings.setdefault((width, height), (
                f"warning: a {width}x{height} film needs {film_bytes(job) / 1e9:.1f} GB per job, "
                f"{needed / 1e9:.1f} GB for {at_once} jobs at once; this machine has "
                f"{total / 1e9:.1f} GB, so these jobs will fail (lower the resolution or --jobs)"))
    return list(warnings.values())
