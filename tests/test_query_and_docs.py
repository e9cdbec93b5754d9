"""Results easy to get out: every `mcrt query` example of README.md and docs/*.md runs against a
real study's database through the `study_results` view; --format csv|json; `| head` ends
without a traceback."""

import csv
import io
import json
import re
import shlex
import subprocess

from conftest import REPO_ROOT, tiny_study

DOCS = [REPO_ROOT / "README.md", *sorted((REPO_ROOT / "docs").glob("*.md"))]


def _query_examples() -> list[tuple[str, list[str]]]:
    """(file, argv after `mcrt`) of each `mcrt query` line in a fenced block; a command's
    quoted SQL may run over several lines."""
    examples = []
    for path in DOCS:
        for block in re.findall(r"```[a-z]*\n(.*?)```", path.read_text(), re.DOTALL):
            for command in re.split(r"\n(?=(?:\.venv/bin/)?mcrt )", block):
                command = command.split("  #")[0].strip()
                if re.match(r"(\.venv/bin/)?mcrt query ", command):
                    examples.append((path.name, shlex.split(command)[1:]))
    return examples


def test_every_documented_query_runs_against_the_view(mcrt):
    mcrt.run("run", mcrt.write_config(tiny_study(name="default")), "--no-plots", "--no-html")
    examples = _query_examples()
    assert {"README.md", "schema.md", "config.md"} <= {name for name, _ in examples}
    for name, argv in examples:
        completed = mcrt.run(*argv, check=False)
        assert completed.returncode == 0, (name, argv, completed.stderr)
        assert not completed.stderr, (name, argv, completed.stderr)


def test_query_formats_and_the_view_columns(mcrt):
    mcrt.run("run", mcrt.write_config(tiny_study()), "--no-plots", "--no-html")
    sql = "SELECT study, sampler, sampler_randomize, nee, spp, seed, rmse, reference " \
          "FROM study_results ORDER BY sampler, spp, seed"
    rows = list(csv.DictReader(io.StringIO(mcrt.run("query", sql, "--format", "csv").stdout)))
    assert len(rows) == 12   # 3 spp x 2 samplers x 2 seeds
    assert {(row["sampler"], row["sampler_randomize"]) for row in rows} == {
        ("independent", ""), ("sobol", "owen")}
    assert all(row["study"] == "tiny" and row["nee"] == "1" and float(row["rmse"]) > 0
               and row["reference"].endswith(".exr") for row in rows)
    lines = mcrt.run("query", sql, "--format", "json").stdout.splitlines()
    assert [json.loads(line)["spp"] for line in lines] == [int(row["spp"]) for row in rows]
    table = mcrt.run("query", sql).stdout.splitlines()
    assert table[0].split() == ["study", "sampler", "sampler_randomize", "nee", "spp", "seed",
                                "rmse", "reference"] and len(table) == 13


def test_a_closed_pipe_ends_quietly(mcrt):
    mcrt.run("run", mcrt.write_config(tiny_study(axes={"spp": [1]}, seeds=[0])), "--no-plots",
             "--no-html")
    many = "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 200000) " \
           "SELECT i FROM n"
    for fmt in ("table", "csv", "json"):
        command = f"{shlex.join(mcrt.command('query', many, '--format', fmt))} | head -n 2"
        completed = subprocess.run(["bash", "-c", command], capture_output=True, text=True,
                                   env=mcrt.environment(), timeout=60, check=False)
        assert len(completed.stdout.splitlines()) == 2, fmt
        assert "Traceback" not in completed.stderr and "BrokenPipe" not in completed.stderr, \
            completed.stderr
