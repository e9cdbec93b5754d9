"""Faults of the processes: the runner SIGKILLed again and again, a worker (mcrt-render)
SIGKILLed or SIGSTOPped while the runner goes on, a renderer that hangs with children of its
own. Each test shows what survives (every finished result, unchanged), what is reported, and
that a rerun repairs the rest. Real processes throughout: the real runner, the real renderer."""

import json
import os
import signal
import sqlite3
import stat
import time

import psutil
from conftest import tiny_study
from test_faults_storage import assert_results_kept, finished_results


def _study_results(mcrt) -> int:
    if not mcrt.db.exists():
        return 0
    try:
        return mcrt.scalar("SELECT COUNT(*) FROM results r JOIN jobs j ON j.id = r.job_id "
                           "WHERE j.kind = 'study'")
    except sqlite3.OperationalError:   # the schema may not be written yet
        return 0


def wait_until(condition, process, limit_s=60.0, what="condition"):
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        found = condition()
        if found:
            return found
        assert process.poll() is None, f"runner exited before {what}: {process.communicate()}"
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


def job_of(renderer: psutil.Process) -> dict:
    """The job a running mcrt-render was given: job.json in its working folder."""
    with open(os.path.join(renderer.cwd(), "job.json")) as stream:
        return json.load(stream)


def study_renderers(runner_pid: int) -> list[psutil.Process]:
    """The runner's mcrt-render children now rendering a study job (one with a reference, not
    a reference chunk or a 1x1 validation render)."""
    found = []
    for child in psutil.Process(runner_pid).children(recursive=True):
        try:
            if child.name() != "mcrt-render" or child.status() == psutil.STATUS_STOPPED:
                continue
            job = job_of(child)
        except (psutil.Error, OSError, ValueError):
            continue
        if "reference" in job and job.get("resolution") != [1, 1]:
            found.append(child)
    return found


def test_runner_sigkilled_three_times_loses_no_result(mcrt):
    config = tiny_study(axes={"spp": [64, 128]}, seeds=[0, 1, 2, 3, 4, 5])
    config["base_job"]["resolution"] = [48, 48]
    path = mcrt.write_config(config)
    total, kept, kills = 12, {}, 0
    for at_least in (2, 5, 8):
        runner = mcrt.start("run", path, "--jobs", "2", "--no-plots", "--quiet")
        wait_until(lambda at_least=at_least: _study_results(mcrt) >= at_least, runner,
                   what=f"{at_least} results")
        runner.send_signal(signal.SIGKILL)
        runner.wait()   # reaped: its pid is gone, so its claims are stale at once
        kills += 1
        assert_results_kept(mcrt, kept)   # nothing recorded before any kill changed or went
        kept = finished_results(mcrt)
        done = _study_results(mcrt)
        assert done < total, "the study finished before the kill; make it larger"
        # What is reported: plan counts exactly what survived.
        plan = mcrt.run("plan", path).stdout
        assert f"{total} jobs, {done} done, 0 failed, {total - done} to run" in plan, plan
    mcrt.run("run", path, "--jobs", "2", "--no-plots", "--quiet")
    assert_results_kept(mcrt, kept)
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status != 'done'") == 0
    assert mcrt.scalar("SELECT COUNT(*) FROM results") == total + 2   # one per job, + 2 chunks
    # A job is rendered again only when a kill caught it in flight: at most two per kill.
    assert mcrt.scalar("SELECT SUM(attempts) FROM jobs") <= total + 2 + 2 * kills


def test_killed_and_stopped_workers_cost_one_job_each(mcrt):
    config = tiny_study(axes={"spp": [64, 128]}, seeds=[0, 1, 2, 3])
    config["base_job"]["resolution"] = [48, 48]
    path = mcrt.write_config(config)
    runner = mcrt.start("run", path, "--jobs", "2", "--no-plots", "--quiet", "--timeout", "4")
    killed = wait_until(lambda: study_renderers(runner.pid), runner, what="a study render")[0]
    killed_job = job_of(killed)
    killed.send_signal(signal.SIGKILL)
    stopped = wait_until(lambda: [p for p in study_renderers(runner.pid) if p.pid != killed.pid],
                         runner, what="a second study render")[0]
    stopped_job = job_of(stopped)
    stopped.send_signal(signal.SIGSTOP)   # hangs forever unless the timeout kills it
    stdout, stderr = runner.communicate(timeout=120)
    assert runner.returncode == 1, stderr
    failures = {(spp, seed): (code, error) for spp, seed, code, error in mcrt.rows(
        "SELECT s.spp, s.seed, j.exit_code, j.error FROM study_jobs s JOIN jobs j "
        "ON j.id = s.job_id WHERE j.status = 'failed'")}
    assert failures == {(killed_job["spp"], killed_job["seed"]): (-9, "killed by signal 9"),
                        (stopped_job["spp"], stopped_job["seed"]): (None, "timed out after 4.0 s")}
    assert "killed by signal 9" in stdout and "timed out after 4.0 s" in stdout
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE kind = 'study' AND status = 'done'") == 6
    assert not psutil.pid_exists(stopped.pid) or stopped.status() == psutil.STATUS_ZOMBIE
    kept = finished_results(mcrt)
    mcrt.run("run", path, "--jobs", "2", "--no-plots", "--quiet", "--retry")
    assert_results_kept(mcrt, kept)
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status != 'done'") == 0


def test_hanging_renderer_is_killed_with_its_children_at_the_timeout(mcrt, renderer, tmp_path):
    # A wrapper that, on seed 1, starts a child that hangs and waits for it (not exec): killing
    # the wrapper alone would leave the child running. Its pid is written down to check.
    children = tmp_path / "hanging-children"
    wrapper = tmp_path / "hanging-render"
    wrapper.write_text(f"""#!/bin/sh
if [ -f job.json ] && grep -q '"seed": 1[,}}]' job.json; then
  sleep 300 &
  echo $! >> {children}
  wait
fi
exec {renderer} "$@"
""")
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    path = mcrt.write_config(tiny_study(axes={"spp": [1, 4]}))
    started = time.monotonic()
    hung = mcrt.run("run", path, "--jobs", "2", "--no-plots", "--timeout", "2", renderer=wrapper,
                    check=False)
    assert time.monotonic() - started < 60
    assert hung.returncode == 1
    assert mcrt.rows("SELECT s.seed, j.exit_code, j.error FROM study_jobs s JOIN jobs j "
                     "ON j.id = s.job_id WHERE j.status = 'failed' ORDER BY s.spp") \
        == [(1, None, "timed out after 2.0 s")] * 2
    assert "timed out after 2.0 s" in hung.stdout
    pids = [int(pid) for pid in children.read_text().split()]
    assert len(pids) == 2
    for pid in pids:   # gone, or a zombie waiting for a reaper that is not ours
        assert not psutil.pid_exists(pid) or psutil.Process(pid).status() == psutil.STATUS_ZOMBIE
    kept = finished_results(mcrt)
    mcrt.run("run", path, "--no-plots", "--quiet", "--retry")   # the real renderer
    assert_results_kept(mcrt, kept)
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status != 'done'") == 0



def _other_build(renderer, tmp_path):
    """A worker (on Dask: another machine) whose mcrt-render is another build: `--version` is
    asked of the runner's renderer, the results come back from the other one."""
    other = tmp_path / "other-build-render"
    other.write_text(f"""#!/bin/sh
if [ "$1" = "render" ] || [ "$1" = "integrate" ]; then
  {renderer} "$@" | sed 's/"renderer_version":"[^"]*"/"renderer_version":"0.0.1-other"/'
  exit 0
fi
exec {renderer} "$@"
""")
    other.chmod(other.stat().st_mode | stat.S_IEXEC)
    return other, os.popen(f"{renderer} --version").read().strip()


def test_a_worker_with_another_renderer_version_files_nothing(mcrt, renderer, tmp_path):
    other, version = _other_build(renderer, tmp_path)
    path = mcrt.write_config(tiny_study(axes={"spp": [1, 4]}, seeds=[0]))
    mismatched = mcrt.run("run", path, "--no-plots", "--no-html", "--quiet", renderer=other,
                          check=False)
    assert mismatched.returncode == 1
    errors = {error for (error,) in mcrt.rows("SELECT error FROM jobs WHERE status = 'failed'")}
    assert errors == {f"the worker's mcrt-render is version 0.0.1-other, the plan is for "
                      f"{version}: install the same build on every worker; the image was not kept"}
    assert mcrt.scalar("SELECT COUNT(*) FROM results") == 0
    mcrt.run("run", path, "--no-plots", "--no-html", "--quiet", "--retry")   # the real renderer
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status != 'done'") == 0


def test_an_integration_worker_with_another_renderer_version_files_nothing(mcrt, renderer,
                                                                          tmp_path):
    other, version = _other_build(renderer, tmp_path)
    path = mcrt.write_config({"kind": "integrate", "name": "integrals", "claim": "N^-1/2",
                              "integrands": ["disk"], "samplers": [{"type": "independent"}],
                              "counts": [16, 64], "seeds": [0], "trials": 2})
    mismatched = mcrt.run("run", path, renderer=other, check=False)
    assert mismatched.returncode == 1
    assert mismatched.stderr.count(f"the worker's mcrt-render is version 0.0.1-other, the plan "
                                   f"is for {version}") == 2, mismatched.stderr
    assert mcrt.scalar("SELECT COUNT(*) FROM integration_results") == 0
    mcrt.run("run", path, "--retry")   # the real renderer
    assert mcrt.scalar("SELECT COUNT(*) FROM integration_results") == 2
