"""References: which converged image a job estimates, how it is rendered in chunks, merged and
how noisy it still is.

Two jobs share a reference when they estimate the same converged image. Everything in a job
changes that image except the keys below, which only change how the same integral is estimated:
the sampler, spp, seed and adaptive sampling (how sample points are chosen), the hemisphere pdf,
the light sampling strategy (area or solid angle: another pdf for the same light), branching
and Russian roulette (unbiased by construction, Eq. 15.2/15.3), and next-event estimation.
NEE is excluded too: with MIS (Veach 1997, ch. 9) light and BSDF sampling estimate the same
direct-lighting integral, so the limit is unchanged. If an implementation made them differ,
the noise-corrected error of one of the two would stop falling with spp, which the study reports
rather than hides. max_depth, resolution, camera, background and the scene stay in the key.
"""

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .canonical import JsonObject, digest, flatten, set_path
from .config import ReferenceRecipe

IMAGE_INVARIANT_KEYS = ("sampler", "spp", "seed", "adaptive", "integrator.nee",
                        "integrator.hemisphere", "integrator.light_sampling",
                        "integrator.branching", "integrator.roulette")


def converged_image_key(job: JsonObject) -> JsonObject:
    """The job's keys that change the converged image, as a flat {dotted path: value}."""
    return {path: value for path, value in flatten(job).items()
            if not any(path == key or path.startswith(key + ".") for key in IMAGE_INVARIANT_KEYS)}


@dataclass(frozen=True)
class ReferencePlan:
    identity: str
    image_key: JsonObject               # flat converged-image key, scene as an absolute path
    recipe: ReferenceRecipe

    def chunk_spp(self, chunk_index: int) -> int:
        """spp split as evenly as integers allow; the merge weights by these counts."""
        base, extra = divmod(self.recipe.spp, self.recipe.chunks)
        return base + (1 if chunk_index < extra else 0)

    def chunk_job(self, chunk_index: int) -> JsonObject:
        """Each chunk is an independent estimate: its own seed, far from the study's seeds."""
        job: JsonObject = {}
        for path, value in self.image_key.items():
            set_path(job, path, value)
        job.update(sampler=self.recipe.sampler, spp=self.chunk_spp(chunk_index),
                   seed=self.recipe.seed_base + chunk_index)
        return job


def plan_reference(job: JsonObject, scene_digest: str, recipe: ReferenceRecipe,
                   renderer_version: str) -> ReferencePlan:
    """`scene_digest` is the digest of the scene the reference renders: the job's own, or the
    recipe's `scene` (a transformed scene measured against the untransformed one)."""
    image_key = converged_image_key(job)
    if recipe.scene:
        image_key["scene"] = recipe.scene
    identity = digest({"image": dict(image_key, scene=f"sha256:{scene_digest}"),
                       "recipe": recipe.as_json(), "renderer_version": renderer_version})
    return ReferencePlan(identity, image_key, recipe)


def merge_chunks(chunks: list[np.ndarray], counts: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Merges chunk means by sample count in double precision and estimates the merged image's
    own noise: with chunk means x_i of n_i samples each (Var x_i = s^2 / n_i), the unbiased
    per-pixel estimate is s^2 = sum n_i (x_i - x)^2 / (K - 1), and Var x = s^2 / N.
    Returns (merged image, Var x per pixel and channel)."""
    weights = np.asarray(counts, dtype=np.float64)
    stack = np.stack([chunk.astype(np.float64) for chunk in chunks])
    total = weights.sum()
    merged = np.tensordot(weights, stack, axes=1) / total
    spread = np.tensordot(weights, (stack - merged) ** 2, axes=1) / (len(chunks) - 1)
    return merged, spread / total


def merge_emitter_fractions(fractions: list[np.ndarray | None],
                            counts: list[int]) -> np.ndarray | None:
    """The merged reference's emitter mask data (docs/job.md): each chunk's per-pixel fraction
    of camera samples that saw an emitter, weighted by its sample count like the image. None
    when a chunk has no such channel (a renderer before 0.3.0): then there is no mask."""
    present = [fraction for fraction in fractions if fraction is not None]
    if len(present) != len(fractions):
        return None
    return np.average(np.stack(present).astype(np.float64), axis=0,
                      weights=np.asarray(counts, dtype=np.float64))


def unmarked_pixels(emitter_fraction: np.ndarray) -> np.ndarray:
    """The pixels the renderer's masked RMSE is over (docs/job.md, "The emitter mask"): those
    whose emitter_fraction and whose 8 neighbours' are all 0."""
    return ndimage.maximum_filter(emitter_fraction, size=3, mode="constant") <= 0


def noise_corrected_mse(mse: float, noise_variance: float | None) -> float | None:
    """A measured MSE less the reference's own noise: with the render x and the reference r
    independent estimates of the image I, E[(x - r)^2] = E[(x - I)^2] + Var r per pixel, so the
    mean of Var r over the same pixels (MergedReference.noise_variance, or its masked form for
    a masked MSE) comes off. None when the reference's noise is unknown. May be negative where
    the render's own error is below the reference's noise: then raise the reference's spp."""
    return None if noise_variance is None else mse - noise_variance


@dataclass(frozen=True)
class MergedReference:
    image: np.ndarray                       # (height, width, 3), float64
    emitter_fraction: np.ndarray | None     # (height, width); None: a chunk had none
    noise_variance: float                   # mean over pixels and channels of Var x
    # The same over the unmarked pixels only, the noise in rmse_masked: the light's outline is
    # also the reference's noisiest part, so the whole-image mean overstates it there.
    noise_variance_masked: float | None


def merge_reference(images: list[np.ndarray], fractions: list[np.ndarray | None],
                    counts: list[int]) -> MergedReference:
    merged, variance = merge_chunks(images, counts)
    emitter_fraction = merge_emitter_fractions(fractions, counts)
    masked = None
    if emitter_fraction is not None:
        unmarked = unmarked_pixels(emitter_fraction)
        masked = float(variance[unmarked].mean()) if unmarked.any() else None
    return MergedReference(merged, emitter_fraction, float(variance.mean()), masked)
