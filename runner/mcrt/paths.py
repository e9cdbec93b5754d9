"""Where things are: the renderer, the results folder and what may be written. Defaults come from
the working folder (a checkout, or any folder a user runs `mcrt` in) and flags, never from where
the package is installed."""

import contextlib
import os
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path

DEFAULT_DB = Path("results") / "mcrt.sqlite"
BUILT_RENDERER = Path("build") / "bin" / "mcrt-render"
RENDERER_HELP = (f"mcrt-render (default $MCRT_RENDER, then {BUILT_RENDERER} in the working folder, "
                 f"then mcrt-render on PATH)")


def find_renderer(explicit: str | None) -> Path:
    """--renderer PATH, else $MCRT_RENDER, else build/bin/mcrt-render in the working folder,
    else mcrt-render on PATH."""
    on_path = shutil.which("mcrt-render")
    candidate = explicit or os.environ.get("MCRT_RENDER") or (
        BUILT_RENDERER if BUILT_RENDERER.is_file() or not on_path else on_path)
    path = Path(candidate).resolve()
    if not (path.is_file() and os.access(path, os.X_OK)):
        source = "--renderer" if explicit else "MCRT_RENDER" if os.environ.get("MCRT_RENDER") else (
            "default location")
        raise FileNotFoundError(f"{source}: no executable mcrt-render at {path} ({RENDERER_HELP})")
    return path


def renderer_version(renderer: Path) -> str:
    """`mcrt-render --version`, part of every job's identity: a new renderer renders anew."""
    completed = subprocess.run([str(renderer), "--version"], capture_output=True, text=True,
                               timeout=30, check=False)
    if completed.returncode != 0 or not completed.stdout.strip():
        raise RuntimeError(f"{renderer} --version failed (exit {completed.returncode}): "
                           f"{completed.stderr.strip()}")
    return completed.stdout.strip()


class UnreadableImage(Exception):
    """An EXR in the results that cannot be decoded (truncated, overwritten, not an EXR)."""


class ResultsUnwritable(Exception):
    """A write below the results folder failed: a full disk, a read-only mount. The run stops at
    once, since every later write would fail alike; every result recorded stays, and the jobs in
    hand are claimed again by the next run, which sees this process gone."""


class OutsideResults(ResultsUnwritable, ValueError):
    """A path below the results folder that a symbolic link points outside it."""


@contextlib.contextmanager
def report_files_unwritable(db_path: Path, folder: Path) -> Iterator[None]:
    """Plots, study pages and write-ups are made from the database after every result is
    recorded, so a full or read-only folder there costs only those files: one line names the
    file and how to write them again, instead of a traceback."""
    try:
        yield
    except OSError as error:
        # matplotlib writes through an open file object, so its errors name no file.
        where = error.filename or f"into {folder}"
        raise ResultsUnwritable(
            f"cannot write {where}: {error.strerror or error}; every result is recorded in "
            f"{db_path}. Free space or make the folder writable, then `mcrt report STUDY --html` "
            f"or `mcrt plot STUDY -o DIR` writes the files again") from error


class ResultsFolder:
    """The one folder the runner writes into: the database's folder. Renders, references and
    temporary files live below it, and no path can be made to point outside it."""

    def __init__(self, db_path: Path):
        self.root = Path(db_path).resolve().parent

    def inside(self, *parts: str) -> Path:
        path = self.root.joinpath(*parts).resolve()
        if not path.is_relative_to(self.root):
            # A symbolic link among the results' subfolders: one line, as for any unwritable
            # folder (ResultsUnwritable), never a write through it.
            raise OutsideResults(
                f"{self.root.joinpath(*parts)} resolves to {path}, outside the results folder "
                f"{self.root} (through a symbolic link): the runner writes and reads only inside "
                f"it; replace the link with a folder, or use another --db")
        return path

    def render_path(self, identity: str) -> Path:
        return self.inside("renders", identity[:2], f"{identity}.exr")

    def reference_path(self, identity: str) -> Path:
        return self.inside("refs", f"{identity}.exr")

    def chunk_path(self, reference_identity: str, chunk_index: int) -> Path:
        return self.inside("refs", "chunks", reference_identity, f"{chunk_index}.exr")


def publish_bytes(data: bytes, final: Path) -> None:
    """Write to a temporary name beside `final`, fsync, then rename: a reader (or a rerun after
    SIGKILL) sees either no file or the whole file, never a torn one."""
    final.parent.mkdir(parents=True, exist_ok=True)
    temporary = final.with_name(f".{final.name}.{os.getpid()}.tmp")
    try:
        with open(temporary, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, final)
    except OSError as error:
        # A full disk: the torn temporary would only keep the space taken. write() and fsync()
        # errors name no file; the caller's message should.
        temporary.unlink(missing_ok=True)
        error.filename = error.filename or str(final)
        raise
