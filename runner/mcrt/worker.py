"""What one worker does with one job, the same on a local thread and on a Dask worker: unpack
the scene (and reference) bytes into a temporary folder, run one single-threaded mcrt-render,
and hand back its result line, exit code, stderr and the EXR bytes. No shared file system."""

import contextlib
import ctypes
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import psutil

from .canonical import JsonObject
from .quoting import short
from .scene_bundle import SceneBundle

STDERR_LIMIT = 16384   # bytes of stderr kept per job: the end, where the error is
MESSAGE_LIMIT = 400    # characters of a renderer's message quoted in the runner's own lines
# Job folders are named after the process that owns them, so that the next run can tell a
# folder left by a SIGKILLed runner (or Dask worker) from one in use.
JOB_FOLDER_PREFIX = "mcrt-job-"
_JOB_FOLDER = re.compile(rf"^{JOB_FOLDER_PREFIX}(\d+)-")
PR_SET_DEATHSIG = 1    # linux/prctl.h
_LIBC = ctypes.CDLL(None, use_errno=True) if sys.platform.startswith("linux") else None


def version_mismatch_message(found: str | None, planned: str) -> str:
    """Why a result from another mcrt-render build is not filed (render and integrate alike)."""
    return (f"the worker's mcrt-render is version {found}, the plan is for {planned}: install "
            f"the same build on every worker")


@dataclass
class RenderTask:
    job_id: int
    job: JsonObject               # without scene path, output, threads, reference
    scene: SceneBundle
    reference_exr: bytes | None
    renderer: str
    timeout_s: float | None
    # The version the job's identity was planned with (None: not checked). A Dask worker runs
    # its own mcrt-render; one of another version would file its image under an identity that
    # promises this version's.
    renderer_version: str | None = None


@dataclass
class RenderOutcome:
    job_id: int
    exit_code: int | None         # None: killed at the timeout
    result: JsonObject | None     # the parsed result line, if the renderer printed one
    stderr: str
    exr: bytes | None
    wall_s: float
    expected_version: str | None = None
    timeout_s: float | None = None   # the limit it was killed at: wall_s overruns it under load
    needs_image: bool = True      # False for an integration job: its result line is all

    @property
    def version_mismatch(self) -> bool:
        result = self.result or {}
        return self.expected_version is not None and bool(result) and \
            result.get("renderer_version") != self.expected_version

    @property
    def succeeded(self) -> bool:
        # `integrate` prints its numbers without a status; every failure line has one.
        result = self.result or {}
        return self.exit_code == 0 and bool(result) and \
            result.get("status", "ok") == "ok" and \
            (self.exr is not None or not self.needs_image) and not self.version_mismatch

    def failure_message(self) -> str:
        if self.exit_code is None:
            return f"timed out after {self.timeout_s:.1f} s"
        if self.version_mismatch and self.expected_version is not None:
            return (version_mismatch_message((self.result or {}).get("renderer_version"),
                                             self.expected_version)
                    + ("; the image was not kept" if self.needs_image else "; nothing was kept"))
        if self.result and self.result.get("message"):
            where, message = self.result.get("where"), short(str(self.result["message"]),
                                                             MESSAGE_LIMIT)
            return f"{short(str(where), MESSAGE_LIMIT)}: {message}" if where else message
        if self.exit_code < 0:
            return f"killed by signal {-self.exit_code}"
        if self.exit_code == 0:
            return "exit 0 but no ok result line" + (" and image" if self.needs_image else "")
        return f"exit code {self.exit_code}"


def last_json_line(stdout: str) -> JsonObject | None:
    """docs/job.md: the result line is the last line of stdout."""
    for line in reversed(stdout.strip().splitlines()):
        try:
            parsed = json.loads(line)
        except json.JSONDecodeError:
            return None
        return parsed if isinstance(parsed, dict) else None
    return None


def _child_setup(parent_pid: int, signal_mask: Iterable[int]) -> Callable[[], None]:
    """preexec_fn: the kernel SIGKILLs the renderer when the thread that started it ends, so a
    SIGKILLed runner leaves no renderer burning a core (Linux; elsewhere not arranged). Last,
    the signal mask of the runner's thread comes back: the fork was made with SIGINT blocked
    (_RunningRenders.start), and a SIGINT pending since is delivered here, before the exec."""
    libc = _LIBC

    def arrange() -> None:
        if libc is not None:
            libc.prctl(PR_SET_DEATHSIG, signal.SIGKILL, 0, 0, 0)
            if os.getppid() != parent_pid:   # the runner died before prctl took effect
                os._exit(1)
        signal.pthread_sigmask(signal.SIG_SETMASK, signal_mask)
    return arrange


def _owner_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale_job_folders() -> None:
    """Removes the job folders whose owning process is gone (a SIGKILLed runner's)."""
    root = Path(tempfile.gettempdir())
    for folder in root.glob(f"{JOB_FOLDER_PREFIX}*"):
        owner = _JOB_FOLDER.match(folder.name)
        if owner and not _owner_alive(int(owner.group(1))):
            shutil.rmtree(folder, ignore_errors=True)


def run_render_task(task: RenderTask) -> RenderOutcome:
    remove_stale_job_folders()
    with tempfile.TemporaryDirectory(prefix=f"{JOB_FOLDER_PREFIX}{os.getpid()}-") as name:
        folder = Path(name)
        scene_path = task.scene.write_into(folder / "scene")
        job = dict(task.job, scene=str(scene_path), threads=1, output={"exr": "out.exr"})
        if task.reference_exr is not None:
            (folder / "reference.exr").write_bytes(task.reference_exr)
            job["reference"] = "reference.exr"
        (folder / "job.json").write_text(json.dumps(job))
        exit_code, stdout, stderr, wall_s = run_command([task.renderer, "render", "job.json"],
                                                        folder, task.timeout_s)
        output = folder / "out.exr"
        exr = output.read_bytes() if exit_code == 0 and output.is_file() else None
        return RenderOutcome(task.job_id, exit_code, last_json_line(stdout),
                             stderr[-STDERR_LIMIT:], exr, wall_s, task.renderer_version,
                             task.timeout_s)


class RendersStopped(Exception):
    """A renderer was not started: the run was interrupted (stop_running_renders)."""


class _RunningRenders:
    """The renderer processes this process has in flight. A Ctrl-C reaches the renderers
    through the process group, but not one started just after it (its thread was between
    picking the job and the fork), nor one that outlives SIGINT; the pool's threads are joined
    at exit, so either would keep an interrupted run waiting until that render ends."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._processes: set[subprocess.Popen[str]] = set()
        self._stopped = False

    def start(self, command: list[str], cwd: str | os.PathLike[str] | None
              ) -> subprocess.Popen[str]:
        with self._lock:   # so that no start slips between stop()'s flag and its kills
            if self._stopped:
                raise RendersStopped(f"{command[0]} not started: the run was interrupted")
            # The child runs Python between fork and exec (the at-fork hooks, preexec_fn). A
            # Ctrl-C landing there printed a KeyboardInterrupt traceback from the child, and
            # its renderer then missed the Ctrl-C. Blocked, the SIGINT waits for the end of
            # _child_setup, where it ends the child quietly (Popen then raises SubprocessError).
            mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
            try:
                process = subprocess.Popen(command, cwd=cwd, stdout=subprocess.PIPE,
                                           stderr=subprocess.PIPE, text=True, errors="replace",
                                           preexec_fn=_child_setup(os.getpid(), mask))
            finally:
                signal.pthread_sigmask(signal.SIG_SETMASK, mask)
            self._processes.add(process)
            return process

    def finished(self, process: subprocess.Popen[str]) -> None:
        with self._lock:
            self._processes.discard(process)

    def stop(self) -> None:
        with self._lock:
            self._stopped = True
            for process in self._processes:
                _kill_tree(process)


_RUNNING = _RunningRenders()


def stop_running_renders() -> None:
    """Kills this process's renderers in flight and refuses to start more (an interrupted
    run); their jobs stay claimed by a process that is about to be gone, so a rerun takes
    them at once."""
    _RUNNING.stop()


def run_command(command: list[str], cwd: str | os.PathLike[str] | None, timeout_s: float | None
                ) -> tuple[int | None, str, str, float]:
    """(exit code, stdout, stderr, wall seconds) of one renderer run; exit code None when it
    was killed at the timeout."""
    process = _RUNNING.start(command, cwd)
    started = time.monotonic()   # the fork is not the job's: its cost varies with load
    try:
        stdout, stderr = process.communicate(timeout=timeout_s)
        exit_code = process.returncode
    except subprocess.TimeoutExpired:
        _kill_tree(process)
        stdout, stderr = process.communicate()
        exit_code = None
        stderr += f"\nmcrt: killed after the {timeout_s} s timeout"
    finally:
        _RUNNING.finished(process)
    return exit_code, stdout, stderr, time.monotonic() - started


def _kill_tree(process: subprocess.Popen[str]) -> None:
    """SIGKILL the renderer and everything it started. A wrapper script's children (or a
    renderer that forks) would otherwise outlive the timeout, keep burning a core and hold the
    output pipes open. The tree is listed before the kill, while the children still have
    their parent; the renderer keeps the runner's process group so Ctrl-C still reaches it."""
    try:
        victims = [*psutil.Process(process.pid).children(recursive=True)]
    except psutil.NoSuchProcess:
        victims = []
    process.kill()
    for victim in victims:
        with contextlib.suppress(psutil.NoSuchProcess):
            victim.kill()
