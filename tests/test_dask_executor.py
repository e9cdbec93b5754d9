"""The Dask executor against a real scheduler and two worker processes on 127.0.0.1: the same
code path as the local pool, with job, scene and reference shipped as bytes."""

import json

import pytest
from conftest import tiny_study


@pytest.fixture
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as local:
        yield local


def test_dask_run_matches_the_local_run(mcrt, cluster, tmp_path):
    config = tiny_study(name="furnace-dask", scene="furnace.gltf")
    config["base_job"]["background"] = [1, 1, 1]   # the furnace's light: it has no emitter
    path = mcrt.write_config(config)
    mcrt.run("run", path, "--executor", "dask", "--scheduler", cluster.scheduler_address,
             "--no-plots")
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status = 'done'") == 12 + 2
    dask_rows = mcrt.rows("SELECT j.identity, r.rmse FROM jobs j JOIN results r "
                          "ON r.job_id = j.id ORDER BY j.identity")
    # The same study through the local pool gives the same identities and the same numbers:
    # the renderer is deterministic and both executors run the same worker function.
    from conftest import Mcrt

    local = Mcrt(tmp_path / "local", mcrt.renderer)
    local.folder.mkdir()
    local.run("run", local.write_config(config), "--no-plots")
    assert local.rows("SELECT j.identity, r.rmse FROM jobs j JOIN results r ON r.job_id = j.id "
                      "ORDER BY j.identity") == dask_rows
    report = json.loads(mcrt.run("report", "furnace-dask", "--format", "json").stdout)
    assert len(report["rows"]) == 6
