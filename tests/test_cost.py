"""Cost for equal-time comparisons against the real renderer: each algorithm's cost job timed
repeatedly, interleaved with the others', pinned to one CPU; the equal-time table and the
efficiency read the fastest of those timings, not the study's own render times."""

import json
import math
import os
import statistics

import numpy as np
from conftest import tiny_study
from mcrt.measurements import EQUAL_TIME_POINTS

COST = {"spp": 4, "repeats": 3}


def test_cost_timings_interleave_and_the_equal_time_table_uses_the_fastest(mcrt):
    config = mcrt.write_config(tiny_study(cost=COST))
    mcrt.run("run", config, "--no-plots", "--no-html")
    rows = mcrt.rows("SELECT algorithm, repeat, cpu, render_s, spp FROM cost_timings "
                     "ORDER BY started_at")
    algorithms = [row[0] for row in rows]
    first_round = algorithms[:2]   # A B A B A B: each round renders every algorithm once
    assert len(set(first_round)) == 2 and algorithms == first_round * 3
    assert [row[1] for row in rows] == [0, 0, 1, 1, 2, 2]
    assert {row[2] for row in rows} == {max(os.sched_getaffinity(0))}
    assert {row[4] for row in rows} == {COST["spp"]}
    median = {a: statistics.median(r[3] for r in rows if r[0] == a) for a in set(algorithms)}
    fastest = {a: min(r[3] for r in rows if r[0] == a) for a in set(algorithms)}

    report = json.loads(mcrt.run("report", "tiny", "--format", "json").stdout)
    assert {c["algorithm"]: c["median_s"] for c in report["cost"]} == median
    assert {c["algorithm"]: c["low_s"] for c in report["cost"]} == fastest
    cells = {(r["algorithm"], r["spp"]): r for r in report["rows"]}
    lines = {}
    for algorithm in fastest:
        spps = sorted(spp for a, spp in cells if a == algorithm)
        times = [fastest[algorithm] * spp / COST["spp"] for spp in spps]
        for spp, time_s in zip(spps, times, strict=True):
            assert math.isclose(cells[(algorithm, spp)]["cost_s"], time_s, rel_tol=1e-12)
        # The equal-time table fits the ranking metric (default: emitter-masked RMSE), noise-
        # corrected.
        errors = [cells[(algorithm, spp)]["corrected_rmse_masked_mean"] for spp in spps]
        slope, intercept = np.polyfit(np.log(times), np.log(errors), 1)
        lines[algorithm] = (slope, intercept, min(times), max(times))
    low = max(line[2] for line in lines.values())
    high = min(line[3] for line in lines.values())
    common = np.exp(np.linspace(math.log(low), math.log(high), EQUAL_TIME_POINTS))
    for row in report["equal_time"]:
        slope, intercept, _, _ = lines[row["algorithm"]]
        values = [v for k, v in row.items() if k.startswith("at_")]
        assert np.allclose(values, np.exp(intercept + slope * np.log(common)), rtol=1e-9)
    assert "## Cost" in mcrt.run("report", "tiny").stdout

    # A rerun keeps the stored timings: nothing is timed again.
    ids = mcrt.rows("SELECT id FROM cost_timings ORDER BY id")
    mcrt.run("run", config, "--no-plots", "--no-html")
    assert mcrt.rows("SELECT id FROM cost_timings ORDER BY id") == ids


def test_cost_config_errors_name_their_key(mcrt):
    bad = mcrt.write_config(tiny_study(cost={"spp": 0, "repeats": 2, "cpu": 4096, "x": 1}))
    errors = mcrt.run("plan", bad, check=False)
    assert errors.returncode == 2
    for expected in ("cost.x: unknown key", "cost.spp: expected an integer in 1..",
                     "cost.repeats: expected an integer in 3..1000, got 2",
                     "cost.cpu: expected one of the CPUs this process may run on"):
        assert expected in errors.stderr, (expected, errors.stderr)
