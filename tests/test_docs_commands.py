"""Every `mcrt` and `mcrt-render` command that README.md and docs/*.md show is run by this test,
as written, against a tiny study: an example that does not work fails here, not for a reader.

Which lines: in every fenced block of README.md and docs/*.md whose language is none, `sh`,
`bash`, `shell` or `console`, each line that starts (after an optional `$ `) with `mcrt `,
`mcrt-render `, `.venv/bin/mcrt ` or `build/bin/mcrt-render `. A line ending in a backslash, or
one whose quotes are still open, continues on the next line.

Where: through `bash -o pipefail`, one line at a time in document order, in a sandbox laid out
like the repository root after `bash scripts/run-default-study.sh`, scaled down. One fresh copy
of the sandbox per document:
- `mcrt` and `mcrt-render` are on PATH, and also at .venv/bin/mcrt and build/bin/mcrt-render:
  the runner under test and the real renderer. runner/ holds a copy of the runner under test,
  so that its defaults (results/mcrt.sqlite, build/bin/mcrt-render) are the sandbox's, never
  the repository's, whether the runner takes them from its package's location or from the
  working folder.
- configs/ holds the repository's study configs, each shrunk to a tiny study (`shrink_study`:
  16x16 pixels, its first three spp values, its first two seeds, a 64-spp reference in 2 chunks;
  integration studies their first three counts, 2 trials, 2 seeds). configs/scenes/ holds the
  scenes except heavy-1m.glb, so `mcrt-render bench` times the Cornell box alone.
- results/mcrt.sqlite already holds the tiny `default` study, as after
  `mcrt run configs/default.json` (its plots and page are not drawn, to save time).
- job.json is the README's job example (its first json block) at 16x16 pixels;
  reference.exr is the same job at 256 spp.

Placeholders: these upper-case words in a command stand for what the sandbox has (see
PLACEHOLDERS): JOB.json -> job.json, CONFIG -> configs/default.json, STUDY -> default,
DIR -> out, A.exr -> cornell.exr, REF.exr -> reference.exr; and any `--scheduler ADDRESS`
becomes a Dask LocalCluster that this test starts on 127.0.0.1.

What passes: exit code 0, something on stdout, no Python traceback on stderr. A deliberately
failing example carries a trailing comment `# fails: ...`: it passes when it exits non-zero
(exactly N with `# fails: exit N ...`) and says why on stderr (containing the text in double
quotes, if the comment quotes one), again without a traceback.
"""

import json
import os
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
DOCS = [REPO_ROOT / "README.md", *sorted((REPO_ROOT / "docs").glob("*.md"))]
SHELL_FENCES = {"", "sh", "bash", "shell", "console"}
COMMAND = re.compile(r"^(?:\$ )?((?:\.venv/bin/|build/bin/)?mcrt(?:-render)? .*)$")
FENCE = re.compile(r"^\s*```\s*([\w-]*)")
FAILS = re.compile(r"#\s*fails:(?P<why>.*)$")
FAIL_CODE = re.compile(r"\bexit (\d+)")
FAIL_MESSAGE = re.compile(r'"([^"]+)"')
PLACEHOLDERS = {"JOB.json": "job.json", "CONFIG": "configs/default.json", "STUDY": "default",
                "DIR": "out", "A.exr": "cornell.exr", "REF.exr": "reference.exr"}
SCHEDULER = re.compile(r"--scheduler\s+\S+")
TINY = {"resolution": [16, 16], "spp_values": 3, "seeds": 2, "reference_spp": 64}


@dataclass(frozen=True)
class DocCommand:
    doc: str       # path relative to the repository
    line: int      # 1-based line of the command's first line
    text: str      # the command as bash gets it, continuation lines joined
    fails: bool    # a deliberately failing example (`# fails: ...`)
    exit_code: int | None  # with `# fails: exit N`, the code it must exit with
    message: str | None    # with `# fails: ... "TEXT"`, what stderr must contain

    def __str__(self):
        return f"{self.doc}:{self.line}: {self.text}"


def _is_complete(text: str) -> bool:
    if text.endswith("\\"):
        return False
    try:
        shlex.split(text, comments=True)
    except ValueError:  # a quotation still open: the command goes on in the next line
        return False
    return True


def extract_commands(markdown: str, doc: str) -> list[DocCommand]:
    """The command lines of `markdown`'s shell blocks (see the module docstring)."""
    commands, fence, pending, start = [], None, None, 0
    for number, line in enumerate(markdown.splitlines(), start=1):
        opening = FENCE.match(line)
        if opening:
            fence = opening.group(1) if fence is None else None
            pending = None
            continue
        if fence not in SHELL_FENCES:
            continue
        if pending is None:
            match = COMMAND.match(line.strip())
            if not match:
                continue
            pending, start = match.group(1), number
        else:
            pending = pending[:-1] + line if pending.endswith("\\") else pending + "\n" + line
        if _is_complete(pending):
            why = FAILS.search(pending)
            code = FAIL_CODE.search(why.group("why")) if why else None
            message = FAIL_MESSAGE.search(why.group("why")) if why else None
            commands.append(DocCommand(doc, start, pending, why is not None,
                                       int(code.group(1)) if code else None,
                                       message.group(1) if message else None))
            pending = None
    return commands


def substitute_placeholders(command: str, scheduler: str | None) -> str:
    for word, value in PLACEHOLDERS.items():
        command = re.sub(rf"(?<![\w.-]){re.escape(word)}(?![\w-])", value, command)
    if scheduler:
        command = SCHEDULER.sub(f"--scheduler {scheduler}", command)
    return command


def shrink_study(config: dict) -> dict:
    """A shipped config cut to a study that runs in seconds, keeping its axes and names."""
    config = json.loads(json.dumps(config))
    # A range of seeds shrinks to its first look's, as a list.
    seeds = config["seeds"]
    config["seeds"] = (list(range(seeds["min"])) if isinstance(seeds, dict) else seeds)[
        :TINY["seeds"]]
    if config.get("kind") == "integrate":
        config["counts"] = config["counts"][:TINY["spp_values"]]
        config["trials"] = 2
        config.pop("slope_range", None)
        return config
    config["base_job"]["resolution"] = TINY["resolution"]
    if "spp" in config.get("axes", {}):
        config["axes"]["spp"] = config["axes"]["spp"][:TINY["spp_values"]]
    config["reference"].update(spp=TINY["reference_spp"], chunks=2)
    return config


# --- the extractor itself, on made-up documents ---------------------------------------------

def test_extractor_reads_shell_blocks_only_and_joins_continued_lines():
    markdown = "\n".join([
        "mcrt plan outside.json",
        "```sh",
        "$ mcrt plan a.json   # a comment",
        "bash scripts/test.sh",
        ".venv/bin/mcrt query \"SELECT 1",
        "  AS one\"",
        "build/bin/mcrt-render samples \\",
        "  --count 4",
        "mcrt-render bad.json   # fails: exit 2, \"spp: expected\"",
        "```",
        "```json",
        "mcrt run not-a-command.json",
        "```",
        "```",
        "mcrt-render --version   # fails: no",
        "```"])
    commands = extract_commands(markdown, "doc.md")
    assert [(c.line, c.text, c.fails, c.exit_code, c.message) for c in commands] == [
        (3, "mcrt plan a.json   # a comment", False, None, None),
        (5, '.venv/bin/mcrt query "SELECT 1\n  AS one"', False, None, None),
        (7, "build/bin/mcrt-render samples   --count 4", False, None, None),
        (9, 'mcrt-render bad.json   # fails: exit 2, "spp: expected"', True, 2, "spp: expected"),
        (15, "mcrt-render --version   # fails: no", True, None, None)]


def test_placeholders_are_whole_words_and_scheduler_addresses_are_replaced():
    assert (substitute_placeholders("mcrt report STUDY --html -o DIR # see DIR/index.html", None)
            == "mcrt report default --html -o out # see out/index.html")
    assert substitute_placeholders("mcrt-render compare A.exr REF.exr", None) == (
        "mcrt-render compare cornell.exr reference.exr")
    assert substitute_placeholders("mcrt run MYCONFIG.json STUDYX", None) == (
        "mcrt run MYCONFIG.json STUDYX")
    assert substitute_placeholders("mcrt run CONFIG --scheduler tcp://10.0.0.5:8786 --jobs 2",
                                   "tcp://127.0.0.1:4242") == (
        "mcrt run configs/default.json --scheduler tcp://127.0.0.1:4242 --jobs 2")


def test_the_docs_show_commands_at_all():
    # Guards the test below against passing on nothing: a changed extractor or a README whose
    # commands lost their prefix would otherwise leave it with no lines to run.
    found = {doc.name: extract_commands(doc.read_text(), doc.name) for doc in DOCS}
    assert len(found["README.md"]) >= 5
    assert sum(map(len, found.values())) >= 20


# --- the sandbox ------------------------------------------------------------------------------

def _run(command: list[str], cwd: Path, env: dict, timeout=240) -> subprocess.CompletedProcess:
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout, check=False)


def _environment(root: Path) -> dict:
    env = {key: value for key, value in os.environ.items() if key != "MCRT_RENDER"}
    env["PYTHONPATH"] = str(root / "runner")
    env["PATH"] = os.pathsep.join([str(root / ".venv" / "bin"), str(root / "build" / "bin"),
                                   env.get("PATH", "")])
    return env


def _readme_job() -> dict:
    readme = (REPO_ROOT / "README.md").read_text()
    for block in re.findall(r"```json\n(.*?)```", readme, flags=re.S):
        job = json.loads(block)
        if isinstance(job, dict) and "scene" in job:
            return job
    raise AssertionError("README.md has no json block with a job (a \"scene\" key)")


def _lay_out_sandbox(root: Path, renderer: Path) -> None:
    shutil.copytree(REPO_ROOT / "runner" / "mcrt", root / "runner" / "mcrt",
                    ignore=shutil.ignore_patterns("__pycache__"))
    (root / "build" / "bin").mkdir(parents=True)
    (root / "build" / "bin" / "mcrt-render").symlink_to(renderer.resolve())
    (root / ".venv" / "bin").mkdir(parents=True)
    launcher = root / ".venv" / "bin" / "mcrt"
    launcher.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m mcrt.cli "$@"\n')
    launcher.chmod(0o755)
    (root / "configs" / "scenes").mkdir(parents=True)
    for scene in (REPO_ROOT / "configs" / "scenes").iterdir():
        if scene.name != "heavy-1m.glb":
            (root / "configs" / "scenes" / scene.name).symlink_to(scene)
    for config in (REPO_ROOT / "configs").rglob("*.json"):
        target = root / config.relative_to(REPO_ROOT)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(json.dumps(shrink_study(json.loads(config.read_text())), indent=1))
    job = _readme_job()
    job["resolution"] = TINY["resolution"]
    (root / "job.json").write_text(json.dumps(job))
    reference = dict(job, spp=256, output={"exr": "reference.exr"})
    (root / "reference-job.json").write_text(json.dumps(reference))


@pytest.fixture(scope="session")
def sandbox_template(tmp_path_factory, renderer) -> Path:
    root = tmp_path_factory.mktemp("docs-sandbox") / "repo"
    _lay_out_sandbox(root, renderer)
    env = _environment(root)
    for setup in (["mcrt-render", "reference-job.json"],
                  ["mcrt", "run", "configs/default.json", "--no-plots", "--no-html"]):
        done = _run(setup, root, env)
        assert done.returncode == 0, f"sandbox set-up {setup} failed:\n{done.stderr}"
    return root


@pytest.fixture
def cluster_address():
    """A Dask scheduler on 127.0.0.1 with one in-process worker, started on first use."""
    started = []

    def address() -> str:
        if not started:
            distributed = pytest.importorskip("distributed")
            started.append(distributed.LocalCluster(
                n_workers=1, threads_per_worker=2, processes=False, protocol="tcp",
                host="127.0.0.1", dashboard_address=None))
        return started[0].scheduler_address

    yield address
    for cluster in started:
        cluster.close()


def _problem(command: DocCommand, done: subprocess.CompletedProcess) -> str | None:
    """Why `done` is not what `command` promises, or None."""
    if "Traceback (most recent call last)" in done.stderr:
        return "printed a Python traceback"
    if command.fails:
        if done.returncode == 0:
            return "exit 0, but the doc marks it as failing"
        if command.exit_code is not None and done.returncode != command.exit_code:
            return f"exit {done.returncode}, the doc says exit {command.exit_code}"
        if command.message is not None and command.message not in done.stderr:
            return f"stderr lacks the doc's message {command.message!r}"
        return None if done.stderr.strip() else "failed without a word on stderr"
    if done.returncode != 0:
        return f"exit {done.returncode}"
    return None if done.stdout.strip() else "printed nothing"


DOCS_WITH_COMMANDS = [doc for doc in DOCS if extract_commands(doc.read_text(), doc.name)]


@pytest.mark.renderer
@pytest.mark.parametrize("doc", DOCS_WITH_COMMANDS, ids=lambda doc: doc.name)
def test_every_command_of_the_doc_runs_as_written(doc, sandbox_template, tmp_path,
                                                  cluster_address):
    root = tmp_path / "repo"
    shutil.copytree(sandbox_template, root, symlinks=True)
    env = _environment(root)
    relative = str(doc.relative_to(REPO_ROOT))
    problems = []
    for command in extract_commands(doc.read_text(), relative):
        scheduler = cluster_address() if SCHEDULER.search(command.text) else None
        text = substitute_placeholders(command.text, scheduler)
        done = _run(["bash", "-o", "pipefail", "-c", text], root, env)
        problem = _problem(command, done)
        if problem:
            problems.append(f"{command}\n    {problem}; stderr: {done.stderr.strip()[-400:]}")
    assert not problems, f"{len(problems)} command(s) of {relative} do not work:\n" + "\n".join(
        problems)


def test_the_architecture_docs_name_every_module_and_folder():
    runner_doc = (REPO_ROOT / "docs" / "architecture-runner.md").read_text()
    modules = sorted(path.name for path in (REPO_ROOT / "runner" / "mcrt").glob("*.py")
                     if path.name != "__init__.py")
    assert [name for name in modules if f"`{name}`" not in runner_doc] == []
    named = set(re.findall(r"^\| `(\w+\.py)` \|", runner_doc, flags=re.M))
    assert sorted(named - set(modules)) == [], "the table names modules that are gone"
    renderer_doc = (REPO_ROOT / "docs" / "architecture.md").read_text()
    folders = sorted(path.name for path in (REPO_ROOT / "renderer").iterdir() if path.is_dir())
    assert [name for name in folders if f"`{name}/`" not in renderer_doc] == []


def test_every_relative_link_of_the_docs_points_to_a_file():
    missing = []
    for doc in [*DOCS, REPO_ROOT / "results" / "README.md"]:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", doc.read_text()):
            if not re.match(r"\w+:", target) and not (doc.parent / target).exists():
                missing.append(f"{doc.relative_to(REPO_ROOT)}: {target}")
    assert missing == []


def _named_paths(token: str) -> list[str]:
    """`a/b.h/.cpp` names a/b.h and a/b.cpp; anything else names itself."""
    if "/." not in token:
        return [token]
    first, _, extension = token.rpartition("/.")
    return [first, f"{first.rsplit('.', 1)[0]}.{extension}"]


def test_every_source_path_the_docs_name_exists():
    # Files are renamed and removed while the docs stand still; concepts.md is mostly paths.
    source = r"`((?:renderer|runner|configs|scripts|tests|docs)/[\w./-]+)`"
    missing = [f"{doc.name}: {path}" for doc in DOCS
               for token in re.findall(source, doc.read_text())
               for path in _named_paths(token) if not (REPO_ROOT / path).exists()]
    assert missing == []
