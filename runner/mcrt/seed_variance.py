"""A candidate's error without a reference (docs/recommend.md): every candidate of a race
estimates the same image, so a render's MSE is its variance, measured from pairs of renders with
independent seeds. Two renders x1 and x2 at one spp give one unbiased estimate, the mean over
the kept pixels and channels of (x1 - x2)^2 / 2 (a pair); the variance of a candidate's mean
over its pairs is estimated from blocks of pixels, so two pairs already give an interval.

Efficiency is 1 / (MSE x render_s); the log ratio of two candidates' efficiencies is the log
ratio of their MSEs (intervals.log_ratio_of_means: delta method, Welch's dof) plus the log
ratio of their geometric-mean render times, whose variance over the renders is added, as the
equal-time verdict carries the cost's spread."""

import math
import statistics
from dataclasses import dataclass, field

import numpy as np

from . import exr
from .intervals import LogRatio, log_ratio_of_means
from .race import JobRequest
from .references import unmarked_pixels
from .worker import RenderOutcome

PILOT_PAIRS = 2   # the fewest pairs an MSE's variance can be estimated from
BLOCK = 2         # pixels per side of the blocks an MSE's variance is summed over
METRICS = ("rmse_masked", "rmse", "rmse_display")


def display_encoded(rgb: np.ndarray) -> np.ndarray:
    """sRGB (IEC 61966-2-1) of the image clamped to [0, 1], as rmse_display (docs/job.md)."""
    linear = np.clip(rgb, 0.0, 1.0)
    encoded: np.ndarray = np.where(linear <= 0.0031308, 12.92 * linear,
                                   1.055 * np.power(linear, 1 / 2.4) - 0.055)
    return encoded


@dataclass
class Cell:
    """One candidate at one spp: each pair's per-pixel (x1 - x2)^2 / 2, mean over channels,
    and every render's render_s."""

    pair_maps: dict[int, np.ndarray] = field(default_factory=dict)
    render_s: list[float] = field(default_factory=list)

    def mse(self, kept: np.ndarray | None) -> tuple[float, float, float] | None:
        """(MSE, the variance of that estimate, its dof) over the kept pixels; None below 2
        pairs. The variance is summed over blocks of BLOCK x BLOCK pixels, each the spread of
        its pairs' sums: pixels of different blocks are independent estimates (their
        randomizations are keyed per pixel), so the interval needs no more pairs than two,
        and a correlation within a block (ZSobol's shared sequence) is kept in its block.
        Satterthwaite's dof: few, when a few blocks (a firefly) carry the variance."""
        if len(self.pair_maps) < PILOT_PAIRS:
            return None
        maps = np.stack([self.pair_maps[pair] for pair in sorted(self.pair_maps)])
        pairs, height, width = maps.shape
        weights = np.ones((height, width)) if kept is None else kept.astype(np.float64)
        padded = np.pad(maps * weights, ((0, 0), (0, -height % BLOCK), (0, -width % BLOCK)))
        blocks = padded.reshape(pairs, padded.shape[1] // BLOCK, BLOCK,
                                padded.shape[2] // BLOCK, BLOCK).sum(axis=(2, 4))
        blocks = blocks.reshape(pairs, -1)
        pixels = float(weights.sum())
        spread = blocks.var(axis=0, ddof=1)
        total, squares = float(spread.sum()), float((spread ** 2).sum())
        dof = total ** 2 / (squares / (pairs - 1)) if squares > 0 else float(pairs - 1)
        return float(blocks.sum(axis=1).mean()) / pixels, total / pairs / pixels ** 2, dof

    def log_cost(self) -> tuple[float, float]:
        """Mean of log render_s and that mean's variance."""
        logs = [math.log(max(t, 1e-9)) for t in self.render_s]
        variance = statistics.variance(logs) / len(logs) if len(logs) > 1 else 0.0
        return statistics.fmean(logs), variance


def efficiency_ratio(mine: Cell, theirs: Cell, kept: np.ndarray | None) -> LogRatio | None:
    """log(efficiency mine / efficiency theirs) = -(log MSE ratio + log cost ratio); the
    cost's variance is added to the MSE's, as for the equal-time verdict."""
    my_mse, their_mse = mine.mse(kept), theirs.mse(kept)
    if my_mse is None or their_mse is None:
        return None
    mse = log_ratio_of_means(my_mse, their_mse, 2 * min(len(mine.pair_maps),
                                                         len(theirs.pair_maps)))
    if mse is None:
        return None
    (my_cost, my_var), (their_cost, their_var) = mine.log_cost(), theirs.log_cost()
    return LogRatio(-(mse.estimate + my_cost - their_cost),
                    math.sqrt(mse.standard_error ** 2 + my_var + their_var), mse.dof, mse.seeds,
                    False)


def log_efficiency(cell: Cell, kept: np.ndarray | None) -> float:
    estimate = cell.mse(kept)
    if estimate is None or estimate[0] <= 0:
        return -math.inf
    return -math.log(estimate[0]) - cell.log_cost()[0]


@dataclass
class Measurements:
    """Everything the race measured, and the emitter mask from all its renders' samples."""

    metric: str
    levels: list[int]
    cells: dict[tuple[int, int], Cell] = field(default_factory=dict)   # (candidate, spp)
    halves: dict[int, np.ndarray] = field(default_factory=dict)   # a pair's first image
    fraction_sum: np.ndarray | None = None
    samples: int = 0
    renders: int = 0
    failures: list[str] = field(default_factory=list)

    def add(self, request: JobRequest, outcome: RenderOutcome, name: str) -> None:
        if not outcome.succeeded or outcome.exr is None or outcome.result is None:
            self.failures.append(f"{name} spp={request.spp} seed={request.seed}: "
                                 f"{outcome.failure_message()}")
            return
        self.renders += 1
        image = exr.read_rgb(outcome.exr).astype(np.float64)
        fraction = exr.read_channel(outcome.exr, "emitter_fraction")
        if fraction is not None:
            weighted = fraction.astype(np.float64) * request.spp
            self.fraction_sum = weighted if self.fraction_sum is None else \
                self.fraction_sum + weighted
            self.samples += request.spp
        if self.metric == "rmse_display":
            image = display_encoded(image)
        cell = self.cells.setdefault((request.candidate, request.spp), Cell())
        cell.render_s.append(float(outcome.result["timings"]["render_s"]))
        first = self.halves.pop(request.pair, None)
        if first is None:
            self.halves[request.pair] = image
        else:
            cell.pair_maps[request.pair] = ((image - first) ** 2).mean(axis=-1) / 2

    def kept_pixels(self) -> np.ndarray | None:
        """The pixels the metric is over: for rmse_masked the project's one mask rule
        (references.unmarked_pixels) on the fraction of all the race's samples; None: all."""
        if self.metric != "rmse_masked" or self.fraction_sum is None:
            return None
        kept = unmarked_pixels(self.fraction_sum / max(self.samples, 1))
        return kept if kept.any() else None

    def pairs(self, candidate: int, spp: int) -> int:
        cell = self.cells.get((candidate, spp))
        return len(cell.pair_maps) if cell else 0


# ---- the race -------------------------------------------------------------------------------
