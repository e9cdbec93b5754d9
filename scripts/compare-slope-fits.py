"""Per-seed against pooled convergence slopes on one render study's stored results
(docs/studies.md, "Slopes"): the slope and standard error both ways, and how far pooled fits of
disjoint groups of 4 seeds actually scatter against the standard error each claims.

    python scripts/compare-slope-fits.py results/mcrt.sqlite spp-convergence
"""

import statistics
import sys

import numpy as np
from mcrt.measurements import study_measurements
from mcrt.store import Store
from scipy import stats

GROUP_SEEDS = 4


def pooled_fit(results):
    return stats.linregress(np.log([r.spp for r in results]),
                            np.log([r.metrics["rmse"] for r in results]))


def main(database: str, study: str) -> None:
    measurements = study_measurements(Store(database, read_only=True), study)
    for algorithm in measurements.algorithms:
        mine = [r for r in measurements.seed_results
                if r.algorithm == algorithm and r.metrics["rmse"] > 0]
        per_seed, pooled = measurements.slopes[(algorithm, "rmse")], pooled_fit(mine)
        groups = [[r for r in mine if r.seed // GROUP_SEEDS == g]
                  for g in sorted({r.seed // GROUP_SEEDS for r in mine})]
        fits = [pooled_fit(group) for group in groups if len(group) > 2]
        print(f"{algorithm}: per-seed {per_seed.slope:.4f} ± {per_seed.standard_error:.4f} "
              f"({per_seed.seeds} seeds); pooled {pooled.slope:.4f} ± {pooled.stderr:.4f} "
              f"({len(mine)} points); pooled fits of {len(fits)} groups of {GROUP_SEEDS} seeds "
              f"scatter {statistics.stdev(f.slope for f in fits):.4f}, claim "
              f"{statistics.fmean(f.stderr for f in fits):.4f}")


if __name__ == "__main__":
    main(*sys.argv[1:])
