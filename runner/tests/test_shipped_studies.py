"""The shipped study configs are valid, their expectations name algorithms the studies have, and
every study has a reference of at least 4096 spp and at least 4 seeds per point (the issue's
rules). run-studies.sh refuses an unknown study by name."""

import subprocess

import pytest
from mcrt.canonical import renderer_canonicalizer
from mcrt.config import IntegrationStudy, expectation_errors, load_study
from mcrt.integrate_study import expand_points
from mcrt.jobs import expand_jobs
from mcrt.suites import expectation_labels
from study_configs import REPO_ROOT

CONFIGS = sorted((REPO_ROOT / "configs" / "studies").glob("*.json")) + [
    REPO_ROOT / "configs" / "default.json"]


@pytest.mark.parametrize("path", CONFIGS, ids=lambda path: path.stem)
def test_shipped_study_is_valid_and_judged(path, renderer):
    study = load_study(path)
    if isinstance(study, IntegrationStudy):
        labels = sorted({planned.algorithm for planned in expand_points(study)})
        assert expectation_errors(study.raw["expectations"], labels) == []
        assert len(study.seeds) >= 4 and study.trials >= 2
    else:
        canonicalize = renderer_canonicalizer(renderer)
        labels = expectation_labels(
            [(p.job, p.variant, p.algorithm) for p in expand_jobs(study, canonicalize)],
            "scene" in study.axes)
        assert expectation_errors(study.raw["expectations"], labels) == []
        assert study.reference.spp >= 4096
        assert len(study.seeds) >= 4
    assert study.raw["expectations"], "a study without expectations has no verdict"


def test_run_studies_refuses_an_unknown_study():
    result = subprocess.run(["bash", str(REPO_ROOT / "scripts" / "run-studies.sh"), "no-such"],
                            capture_output=True, text=True, timeout=30, check=False)
    assert result.returncode == 2
    assert "no config configs/studies/no-such.json for study 'no-such'" in result.stderr
