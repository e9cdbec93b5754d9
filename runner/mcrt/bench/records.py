"""Benchmark records: one JSON object per line in results/bench/records.jsonl, appended by every
benchmark run (scripts/bench_*.py) and read by tables.py. Standard library only: the scripts that
drive Mitsuba run in Mitsuba's own venv and import this with runner/ on sys.path.

A record (docs/performance.md, "The records"):

    {"record": 1, "kind": "paths_per_second", "date": "2026-12-22T00:04Z",
     "machine": {"cpu": "AMD EPYC", "vcpus": 2, "isa": "AVX2"},
     "versions": {"mcrt-render": "0.4.0", "build": "profile-guided", "mitsuba": "3.9.1"},
     "command": "python scripts/bench_mitsuba.py --only speed", "source": "measured",
     "loaded": false, "settings": {...}, "rows": [{...}, ...]}

`kind` says what the rows hold (KINDS); `isa` is the widest vector extension the CPU has, the
width Embree and Mitsuba's llvm variant run at (AVX-512: 16 lanes, AVX2: 8); `source` is
"measured" for a record a script wrote, else where a converted past measurement is documented;
`loaded` marks a run on a machine busy with other work, which the current tables pass over while
an unloaded record of the same kind and machine exists."""

import datetime
import json
import os
import platform
import re
import shlex
import subprocess
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ..paths import renderer_version

FORMAT = 1
DEFAULT_PATH = Path("results/bench/records.jsonl")

# kind -> the keys every row of it has (further keys are allowed).
KINDS = {
    # mcrt-render over Mitsuba 3 llvm in paths/s, medians of alternating renders.
    "paths_per_second": ("scene", "threads", "ratio"),
    # 1/(MSE x s) of mcrt's best sampler over Mitsuba's best, per scene, spp and thread count.
    "error_per_second": ("scene", "spp", "threads", "metric", "ratio"),
    # CPU microseconds per path in Embree and in each renderer's own code (perf).
    "time_split": ("scene", "threads", "renderer", "embree_us_per_path", "own_us_per_path"),
    # Each renderer's gain from 1 to 2 threads, pair by pair.
    "scaling": ("scene", "renderer", "gain"),
}

Record = dict[str, Any]


def isa_of(flags: Iterable[str]) -> str:
    """The widest x86 vector extension among /proc/cpuinfo's flags: what Embree and Mitsuba's
    llvm variant dispatch to (avx512f is AVX-512 Foundation, which every AVX-512 CPU has)."""
    present = set(flags)
    for flag, name in (("avx512f", "AVX-512"), ("avx2", "AVX2"), ("avx", "AVX"),
                       ("sse4_2", "SSE4.2")):
        if flag in present:
            return name
    return "unknown"


def machine(cpuinfo: Path = Path("/proc/cpuinfo")) -> dict[str, Any]:
    """This machine: CPU model, the CPUs this process may use, vector ISA."""
    model, flags = platform.processor() or "unknown CPU", list[str]()
    try:
        for line in cpuinfo.read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name":
                model = value.strip()
            elif key.strip() == "flags" and not flags:
                flags = value.split()
    except OSError:
        pass
    return {"cpu": model, "vcpus": len(os.sched_getaffinity(0)), "isa": isa_of(flags)}


def embree_version() -> str | None:
    """The system's Embree 3, which mcrt-render links (Debian's package), or None."""
    try:
        completed = subprocess.run(["dpkg-query", "-W", "-f", "${Version}", "libembree3-3"],
                                   capture_output=True, text=True, timeout=30, check=False)
    except OSError:
        return None
    return completed.stdout.strip() or None


def build_kind(renderer: str | os.PathLike[str]) -> str | None:
    """How the renderer was built, from the CMakeCache.txt of its build folder (BUILD/bin/
    mcrt-render): "profile-guided" when scripts/build.sh gave it a profile, else the CMake build
    type; None when there is no cache."""
    try:
        cache = (Path(renderer).resolve().parents[1] / "CMakeCache.txt").read_text()
    except (OSError, IndexError):
        return None
    values = dict(re.findall(r"^(\w+):\w+=(.*)$", cache, flags=re.M))
    if values.get("MCRT_PROFILE_USE"):
        return "profile-guided"
    return values.get("CMAKE_BUILD_TYPE") or None


def versions(renderer: str | os.PathLike[str], **others: Any) -> dict[str, Any]:
    """The versions a record names: mcrt-render's (`--version`) and its build, the system's
    Embree, and the caller's others (Mitsuba, Dr.Jit)."""
    try:
        mcrt_render = renderer_version(Path(renderer))
    except (OSError, RuntimeError):
        mcrt_render = "unknown"
    return {"mcrt-render": mcrt_render, "build": build_kind(renderer),
            "embree": embree_version(), **others}


def utc_now() -> str:
    return datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%MZ")


def this_command() -> str:
    return shlex.join([Path(sys.executable).name, *sys.argv])


def make_record(kind: str, rows: list[dict[str, Any]], *, versions: dict[str, Any],
                settings: dict[str, Any] | None = None, command: str | None = None,
                loaded: bool = False) -> Record:
    """A measured record of this machine, now, for the running command."""
    record: Record = {"record": FORMAT, "kind": kind, "date": utc_now(), "machine": machine(),
                      "versions": versions, "command": command or this_command(),
                      "source": "measured", "loaded": loaded, "settings": settings or {},
                      "rows": rows}
    check(record)
    return record


def check(record: Record) -> None:
    """Raises ValueError naming what a record lacks."""
    for key in ("kind", "date", "machine", "versions", "command", "source", "rows"):
        if key not in record:
            raise ValueError(f"bench record: no '{key}'")
    if record["kind"] not in KINDS:
        raise ValueError(f"bench record: unknown kind {record['kind']!r} "
                         f"(one of {', '.join(KINDS)})")
    for key in ("cpu", "vcpus", "isa"):
        if key not in record["machine"]:
            raise ValueError(f"bench record: machine has no '{key}'")
    if not re.fullmatch(r"\d{4}-\d\d-\d\d(T\d\d:\d\dZ)?", record["date"]):
        raise ValueError(f"bench record: date {record['date']!r} is not YYYY-MM-DD[THH:MMZ]")
    for index, row in enumerate(record["rows"]):
        missing = [key for key in KINDS[record["kind"]] if key not in row]
        if missing:
            raise ValueError(f"bench record: rows[{index}] has no {', '.join(missing)}")


def append(record: Record, path: Path = DEFAULT_PATH) -> Path:
    """Appends one record as one line (one write of a whole line, so concurrent appends do not
    interleave within a record); returns the file."""
    check(record)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("a", encoding="utf-8") as file:
        file.write(json.dumps(record, ensure_ascii=False, separators=(", ", ": ")) + "\n")
    return path


def read(path: Path = DEFAULT_PATH) -> list[Record]:
    """Every record of the file, in file order; a line that is not a valid record is an error
    naming its line number."""
    records = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
            check(record)
        except ValueError as error:
            raise ValueError(f"{path}:{number}: {error}") from None
        records.append(record)
    return records
