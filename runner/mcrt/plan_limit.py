"""The bound on a plan's size: a study's job count, counted from its config before any job is
built (variants x axis values x seeds, or integrands x samplers x counts x seeds), against a
limit. A config of 10^7 jobs otherwise spends half a minute and gigabytes on planning before it
fails; the limit refuses it in one line. Set MCRT_MAX_JOBS to plan more (docs/config.md)."""

import math
import os

from .config import IntegrationStudy, Study

MAX_JOBS_VARIABLE = "MCRT_MAX_JOBS"
# 23x the largest shipped study (qmc-dimension: 4,320 integration jobs), planned in seconds.
DEFAULT_MAX_JOBS = 100_000


def job_count(study: Study | IntegrationStudy) -> int:
    """How many jobs the study expands to (before duplicates are merged), from list lengths."""
    if isinstance(study, IntegrationStudy):
        return len(study.integrands) * len(study.samplers) * len(study.counts) * len(study.seeds)
    points = math.prod(len(values) for values in study.axes.values())
    return len(study.variants or [None]) * points * len(study.seeds)


def max_jobs(environment: dict[str, str] | None = None) -> int:
    """The limit: MCRT_MAX_JOBS when set (an integer >= 1), else DEFAULT_MAX_JOBS."""
    text = (os.environ if environment is None else environment).get(MAX_JOBS_VARIABLE)
    if text is None:
        return DEFAULT_MAX_JOBS
    try:
        limit = int(text)
    except ValueError:
        limit = 0
    if limit < 1:
        raise ValueError(f"{MAX_JOBS_VARIABLE}: expected an integer >= 1, got {text!r}")
    return limit


def plan_size_error(study: Study | IntegrationStudy) -> str | None:
    """The one line that refuses a study past the limit, or None."""
    limit = max_jobs()
    count = job_count(study)
    if count <= limit:
        return None
    return (f"{count:,} jobs ({len(study.seeds):,} seeds each), more than the limit of "
            f"{limit:,} jobs a plan may have; set {MAX_JOBS_VARIABLE} to plan more "
            f"(docs/config.md); nothing was run")
