"""`mcrt recommend`'s statistics and budget accounting without renders: the MSE from pairs of
seeds is unbiased, its efficiency intervals claim a difference between two equal candidates at
no more than the stated rate and find a real one, and the race never starts a job it predicts
to end after its deadline (a simulated clock: no timing of this machine is involved)."""

import math

import numpy as np
from mcrt.intervals import CLAIMED, log_ratio_of_means
from mcrt.race import BudgetClock, CostModel, JobRequest, run_within_budget
from mcrt.recommend import ALPHA, spp_levels
from mcrt.seed_variance import Cell, efficiency_ratio
from mcrt.worker import RenderOutcome, RenderTask


def _cell(rng, sigma, pairs, render_s=1.0, heavy=False):
    """Renders of an image of true value 0 with per-pixel noise sigma (heavy: Student t, 3 dof,
    the shape of fireflies), as a race's Cell."""
    cell = Cell()
    for pair in range(pairs):
        draws = rng.standard_t(3, size=(2, *sigma.shape, 3)) / math.sqrt(3) if heavy \
            else rng.standard_normal((2, *sigma.shape, 3))
        images = draws * sigma[None, :, :, None]
        cell.pair_maps[pair] = ((images[0] - images[1]) ** 2).mean(axis=-1) / 2
        cell.render_s += [render_s * math.exp(0.05 * rng.standard_normal()) for _ in range(2)]
    return cell


def test_the_mse_of_pairs_is_the_mean_per_pixel_variance():
    rng = np.random.default_rng(1)
    sigma = np.linspace(0.1, 2.0, 32 * 32).reshape(32, 32)
    kept = np.ones((32, 32), dtype=bool)
    kept[:4] = False
    estimates = [_cell(rng, sigma, 4).mse(kept)[0] for _ in range(200)]
    truth = float((sigma[kept] ** 2).mean())
    assert abs(np.mean(estimates) / truth - 1) < 0.01
    cell = _cell(rng, sigma, 4)
    mean, variance, dof = cell.mse(kept)
    assert variance > 0 and dof > 4


def test_equal_candidates_are_called_different_at_most_at_the_stated_rate():
    rng = np.random.default_rng(2)
    sigma = rng.uniform(0.05, 1.0, (16, 16))
    for heavy in (False, True):
        claims = 0
        trials = 400
        for _ in range(trials):
            a, b = _cell(rng, sigma, 2, heavy=heavy), _cell(rng, sigma, 2, heavy=heavy)
            ratio = efficiency_ratio(a, b, None)
            claims += ratio.p <= ALPHA
        # ALPHA plus three binomial standard errors
        assert claims / trials <= ALPHA + 3 * math.sqrt(ALPHA * (1 - ALPHA) / trials), heavy


def test_a_real_difference_is_found():
    rng = np.random.default_rng(3)
    sigma = rng.uniform(0.05, 1.0, (32, 32))
    a, b = _cell(rng, sigma * 0.8, 2), _cell(rng, sigma, 2)   # MSE 0.64x at equal time
    ratio = efficiency_ratio(a, b, None)
    assert ratio.side(ALPHA, claimed_lower=False) == CLAIMED
    low, high = ratio.interval(ALPHA)
    assert low < 1 / 0.64 < high


def test_log_ratio_of_means_refuses_what_has_no_log():
    assert log_ratio_of_means((0.0, 1.0, 3.0), (1.0, 1.0, 3.0), 4) is None
    assert log_ratio_of_means((1.0, 1.0, 0.5), (1.0, 1.0, 3.0), 4) is None
    same = log_ratio_of_means((2.0, 0.01, 10.0), (2.0, 0.01, 10.0), 4)
    assert same.estimate == 0 and same.dof == 20


def test_spp_levels_step_by_four_and_end_at_the_top():
    assert spp_levels(16, 256) == [16, 64, 256]
    assert spp_levels(4, 100) == [4, 16, 64, 100]
    assert spp_levels(8, 8) == [8]


class _SimulatedExecutor:
    """Runs each task at once, one at a time, advancing a simulated clock by its wall time."""

    workers = 1

    def __init__(self, clock_box):
        self.clock_box = clock_box

    def submit(self, function, *args):
        outcome = function(*args)
        self.clock_box[0] += outcome.wall_s

        class Done:
            def result(self):
                return outcome
        return Done()

    def as_completed(self, futures):
        return iter(futures)

    def close(self):
        pass


def test_the_race_starts_no_job_it_predicts_to_end_after_the_deadline():
    now = [0.0]
    clock = BudgetClock(10.0, 9.0, 9.5, began=0.0, monotonic=lambda: now[0])
    cost_per_sample = {0: 0.01, 1: 0.03}   # candidate 1 is three times slower

    def render(task: RenderTask) -> RenderOutcome:
        render_s = cost_per_sample[task.job["candidate"]] * task.job["spp"]
        return RenderOutcome(task.job_id, 0, {"status": "ok", "timings": {"render_s": render_s}},
                             "", b"exr", render_s + 0.05)

    def make_task(request: JobRequest, timeout_s: float) -> RenderTask:
        return RenderTask(request.pair, {"candidate": request.candidate, "spp": request.spp},
                          None, None, "mcrt-render", timeout_s)

    requests = [JobRequest(c, 16, seed, seed // 2) for seed in range(400) for c in (0, 1)]
    done = run_within_budget(requests, clock, _SimulatedExecutor(now), make_task, CostModel(),
                             render)
    assert 10 < len(done) < len(requests)
    assert clock.stopped_at is not None
    for started, predicted in clock.starts[1:]:   # the first job has nothing to predict from
        assert started + predicted <= clock.work_s
    # The predictions are exact here after each candidate's first job, so the work ends
    # before the deadline, and within one job of it.
    assert clock.work_s - 0.6 <= now[0] <= clock.work_s + 0.6
