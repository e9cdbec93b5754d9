"""Ctrl-C ends `mcrt run` with one line and exit 130, and the rerun resumes; a failed reference
chunk is named with its reason and the --retry hint at the end of the output."""

import os
import re
import signal
import sqlite3
import stat
import subprocess
import time

from conftest import tiny_study


def _done(mcrt) -> int:
    try:
        return mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE kind = 'study' AND status = 'done'")
    except sqlite3.OperationalError:   # no database or schema yet
        return 0


def test_ctrl_c_ends_with_one_line_and_the_rerun_resumes(mcrt):
    # 24 jobs: the run must outlast the poll below. With 12 it twice ended, all done, before
    # the poll saw 2 of them (first pytest runs of fresh clones, 2026-12-22; cause not found).
    config = mcrt.write_config(tiny_study(axes={"spp": [64, 128, 256, 512]}, seeds=list(range(6)),
                                          base_job=dict(tiny_study()["base_job"],
                                                        resolution=[48, 48])))
    # Its own session, so the SIGINT reaches the renderers too, as a terminal's Ctrl-C does.
    process = subprocess.Popen(mcrt.command("run", config, "--jobs", "2", "--no-plots",
                                            "--no-html"), stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, env=mcrt.environment(),
                               start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None and _done(mcrt) < 2:
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    last = stderr.strip().splitlines()[-1]
    match = re.fullmatch(r"interrupted: (\d+) of 24 done; rerun to resume", last)
    assert match, stderr
    done = int(match.group(1))
    assert 2 <= done < 24
    assert done == _done(mcrt)
    mcrt.run("run", config, "--no-plots", "--no-html")
    assert _done(mcrt) == 24


def test_a_failed_reference_chunk_is_named_with_its_reason_and_the_retry_hint(mcrt, renderer,
                                                                             tmp_path):
    # The first reference chunk (seed 1000000) fails, but not its 1x1 check render.
    wrapper = tmp_path / "chunk-fails"
    wrapper.write_text(f"""#!/bin/sh
if [ -f job.json ] && grep -q '"seed": 1000000[,}}]' job.json \\
   && grep -q '"resolution": \\[16, 16\\]' job.json; then
  echo "simulated disk error" >&2
  exit 3
fi
exec {renderer} "$@"
""")
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    config = mcrt.write_config(tiny_study(axes={"spp": [1]}, seeds=[0]))
    failed = mcrt.run("run", config, "--no-plots", "--no-html", renderer=wrapper, check=False)
    assert failed.returncode == 1
    *_, chunk_line, hint = failed.stderr.strip().splitlines()
    assert re.fullmatch(r"failed: reference [0-9a-f]{32} chunk 0: exit code 3 \(its 1 jobs wait "
                        r"for it\)", chunk_line), failed.stderr
    assert hint.startswith("mcrt: 1 failed; fix the cause, then `mcrt run CONFIG --retry`")
    mcrt.run("run", config, "--no-plots", "--no-html", "--retry")
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status != 'done'") == 0
