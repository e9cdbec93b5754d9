"""Ctrl-C ends `mcrt run` with one line and exit 130, and the rerun resumes; a failed reference
chunk is named with its reason and the --retry hint at the end of the output."""

import os
import re
import signal
import sqlite3
import stat
import subprocess
import time
from pathlib import Path

import pytest
from conftest import tiny_study


def _done(mcrt) -> int:
    try:
        return mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE kind = 'study' AND status = 'done'")
    except sqlite3.OperationalError:   # no database or schema yet
        return 0


def _wrapper(tmp_path: Path, renderer: Path, name: str, before_render: str) -> Path:
    """A renderer that runs the shell lines `before_render` in the job's folder first."""
    wrapper = tmp_path / name
    wrapper.write_text(f"#!/bin/sh\n{before_render}\nexec {renderer} \"$@\"\n")
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    return wrapper


def _sigint_as_at_a_terminal() -> None:
    """preexec_fn: SIGINT back to its default. A shell without job control starts a command
    run with `&` with SIGINT ignored, and an ignored signal stays ignored in every process
    below it (Python then installs no KeyboardInterrupt), so a test suite started that way,
    `bash scripts/test.sh &` in a script, ran this test against a runner deaf to its SIGINT:
    the cause of its failures in fresh clones (2026-12-22; reproduced under `trap '' INT`)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_ends_with_one_line_and_the_rerun_resumes(mcrt, renderer, tmp_path):
    # The first two study renders run; every later one hangs, deaf to SIGINT, as a renderer
    # started just after the Ctrl-C would be: the runner must kill those itself. And the run
    # is interrupted with exactly 2 of 6 done however fast the machine is.
    slots = tmp_path / "slots"
    slots.mkdir()
    wrapper = _wrapper(tmp_path, renderer, "two-then-hang", f"""
if [ -f job.json ] && grep -q '"seed": [0-2][,}}]' job.json \\
   && grep -q '"resolution": \\[16, 16\\]' job.json; then
  mkdir {slots}/1 2>/dev/null || mkdir {slots}/2 2>/dev/null || {{ trap '' INT; exec sleep 600; }}
fi""")
    config = mcrt.write_config(tiny_study(axes={"spp": [4, 16]}, seeds=[0, 1, 2]))
    # Its own session, so the SIGINT reaches the renderers too, as a terminal's Ctrl-C does.
    # PYTHONFAULTHANDLER: should it hang, SIGABRT prints every thread's stack.
    process = subprocess.Popen(mcrt.command("run", config, "--jobs", "2", "--no-plots",
                                            "--no-html"), stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True,
                               env=dict(mcrt.environment(wrapper), PYTHONFAULTHANDLER="1"),
                               start_new_session=True, preexec_fn=_sigint_as_at_a_terminal)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None and _done(mcrt) < 2:
        time.sleep(0.05)
    assert process.poll() is None, process.communicate()
    os.killpg(process.pid, signal.SIGINT)
    try:
        _, stderr = process.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        os.kill(process.pid, signal.SIGABRT)
        pytest.fail(f"mcrt run still running 60 s after the SIGINT:\n{process.communicate()[1]}")
    assert process.returncode == 130, stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    assert stderr.strip().splitlines()[-1] == "interrupted: 2 of 6 done; rerun to resume", stderr
    finished = mcrt.rows("SELECT id, updated_at FROM jobs WHERE kind = 'study' "
                         "AND status = 'done'")
    mcrt.run("run", config, "--no-plots", "--no-html")
    assert _done(mcrt) == 6
    placeholders = ", ".join("?" * len(finished))
    assert mcrt.rows(f"SELECT id, updated_at FROM jobs WHERE id IN ({placeholders})",
                     [job_id for job_id, _ in finished]) == finished   # not rendered again


def test_a_failed_reference_chunk_is_named_with_its_reason_and_the_retry_hint(mcrt, renderer,
                                                                             tmp_path):
    # The first reference chunk (seed 1000000) fails, but not its 1x1 check render.
    wrapper = _wrapper(tmp_path, renderer, "chunk-fails", """
if [ -f job.json ] && grep -q '"seed": 1000000[,}]' job.json \\
   && grep -q '"resolution": \\[16, 16\\]' job.json; then
  echo "simulated disk error" >&2
  exit 3
fi""")
    config = mcrt.write_config(tiny_study(axes={"spp": [1]}, seeds=[0]))
    failed = mcrt.run("run", config, "--no-plots", "--no-html", renderer=wrapper, check=False)
    assert failed.returncode == 1
    *_, chunk_line, hint = failed.stderr.strip().splitlines()
    assert re.fullmatch(r"failed: reference [0-9a-f]{32} chunk 0: exit code 3 \(its 1 jobs wait "
                        r"for it\)", chunk_line), failed.stderr
    assert hint.startswith("mcrt: 1 failed; fix the cause, then `mcrt run CONFIG --retry`")
    mcrt.run("run", config, "--no-plots", "--no-html", "--retry")
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status != 'done'") == 0
