"""Rendered null studies: two names for one estimator must read "not settled", and a real
difference in the same study must still be found.

At 1 spp every sampler draws one uniformly random point per pixel in each dimension (the
stratified sampler's one stratum is the whole pixel; Owen scrambling makes the first Sobol
point uniform in every dimension, each scrambled with its own seed), so independent,
stratified and Owen-scrambled Sobol samples at 1 spp are one estimator with different random
numbers. NEE against plain path tracing at 16 spp is a real difference (a third of the error
on the Cornell box, docs/studies.md)."""

import json

from conftest import tiny_study

ONE_SPP = {"spp": [1]}


def test_rendered_nulls_are_not_settled_and_a_real_difference_is_found(mcrt):
    config = tiny_study(
        "nulls",
        axes={"spp": [1, 16], "sampler": [{"type": "independent"}, {"type": "stratified"},
                                          {"type": "sobol", "randomize": "owen"}],
              "integrator.nee": [True, False]},
        seeds=[0, 1, 2, 3, 4, 5, 6, 7],
        metric="rmse",
        expectations=[
            {"type": "compare", "algorithm": "sampler=stratified integrator.nee=true",
             "is": "lower", "than": "sampler=independent integrator.nee=true", "spp": [1]},
            {"type": "compare", "algorithm": "sampler=sobol integrator.nee=true",
             "is": "lower", "than": "sampler=independent integrator.nee=true", "spp": [1]},
            {"type": "compare", "algorithm": "sampler=sobol integrator.nee=false",
             "is": "higher", "than": "sampler=stratified integrator.nee=false", "spp": [1]},
            {"type": "compare", "algorithm": "sampler=independent integrator.nee=true",
             "is": "lower", "than": "sampler=independent integrator.nee=false", "spp": [16]}])
    mcrt.run("run", mcrt.write_config(config), "--jobs", "2", "--quiet", "--no-plots",
             "--no-html")
    report = json.loads(mcrt.run("report", "nulls", "--format", "json").stdout)
    grades = [e["grade"] for e in report["expectations"]]
    assert grades == ["not settled"] * 3 + ["holds"], report["expectations"]
    for expectation in report["expectations"][:3]:
        [interval] = expectation["intervals"]
        assert interval["low"] < 1 < interval["high"] and interval["seeds"] == 8, interval
