"""The write-up of one study into results/<study>/: report.md (claim, verdict with the numbers it
rests on, and report.py's tables: comparison, slopes, equal time, bias; plots, the config,
provenance and the command that reproduces it), its PNG plots, and summary.json, from which
`write_index` builds results/README.md. Everything is read from the store; nothing is computed
that the store's rows do not hold."""

import json
import os
import platform
import subprocess
from pathlib import Path

from . import integrate_study, plot
from .canonical import JsonObject, file_checksum
from .config import INTEGRATE_KIND
from .output_escaping import markdown_cell, markdown_text
from .report import (
    Report,
    build_report,
    expectation_table,
    job_notes,
    judged,
    markdown_section,
    measured_tables,
)
from .store import Store
from .studies import integration_study, measurements_of
from .study_design import study_design
from .verdict import HOLDS, NOT, NOT_SETTLED, PART, Outcome, family_alpha

MARKS = {HOLDS: "✓", PART: "~", NOT: "✗", NOT_SETTLED: "?"}   # per expectation in the index


def _git_commit(outputs: Path) -> str:
    """The checkout's commit, flagged when anything but the `outputs` folder (the results the
    write-ups go to, which writing up study after study changes) differs from it."""
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], capture_output=True, text=True,
                              check=False).stdout.strip()

    commit = git("rev-parse", "--short=12", "HEAD") or "unknown"
    top, outputs = git("rev-parse", "--show-toplevel"), outputs.resolve()
    inside = bool(top) and outputs.is_relative_to(Path(top).resolve())
    changed = git("status", "--porcelain", "--untracked-files=no", "--", ".",
                  *([f":(exclude){outputs}"] if inside else []))
    return commit + (" (with uncommitted changes)" if changed else "")


def _machine() -> str:
    model = "unknown CPU"
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        for line in cpuinfo.read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return f"{os.cpu_count()} cores ({model}), {platform.system()} {platform.machine()}"


def _cell(text: str) -> str:
    """Text for a Markdown table cell: a bare | would end the cell, a newline the row."""
    return markdown_cell(text)


def _verdict_section(report: Report, reading: str) -> list[str]:
    lines = markdown_section(expectation_table(report))
    return lines + ([f"Reading: {markdown_text(reading)}", ""] if reading else [])


def _measured(store: Store, study_name: str, config: JsonObject,
              folder: Path) -> tuple[Report, list[Path]]:
    """The study's report and its plots (one convergence plot per integrand for integrals)."""
    if config.get("kind") != INTEGRATE_KIND:
        report = build_report(store, study_name)
        return report, plot.plot_study(store, report.measurements, folder)
    study = integration_study(study_name, config)
    measurements = measurements_of(store, study_name, config)
    plots = [plot.plot_convergence(integrate_study.for_integrand(measurements, study, name),
                                   folder / f"{study_name}-{name}-rmse-vs-n.png", "N points")
             for name in dict.fromkeys(config["integrands"])]
    report = judged(measurements, config["expectations"], family_alpha(config))
    report.design = study_design(store, study_name, config, family_alpha(config))
    return report, plots


def write_study_report(store: Store, study_name: str, folder: Path, renderer_version: str,
                       command: str, renderer: Path | None = None) -> Path:
    """Writes folder/report.md, its plots and summary.json; returns the report's path."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    config = store.study_config(study_name)
    if not config.get("expectations"):
        raise ValueError(f"study {study_name!r} has no expectations: a verdict needs at least one")
    report, plots = _measured(store, study_name, config, folder)
    m = report.measurements
    # Times of single integrations are mostly process start-up: no equal-time table for them.
    tables = measured_tables(report, config.get("kind") != INTEGRATE_KIND)
    notes = job_notes(m)
    lines = [f"# Study `{study_name}`", "", f"**Claim.** {markdown_text(config['claim'])}", "",
             f"**Verdict: {report.verdict}.**", "",
             *([*report.design.lines(), ""] if report.design else []),
             *_verdict_section(report, config.get("reading", "")),
             *[line for table in tables for line in markdown_section(table)],
             markdown_text(notes[0]), *[f"- {markdown_text(note)}" for note in notes[1:]], "",
             "## Plots", "", *[f"![{path.stem}]({path.name})" for path in plots], "",
             "## Reproduce", "", "```", command, "```", "",
             f"Renderer `mcrt-render --version` {renderer_version}"
             + (f" (binary SHA-256 {file_checksum(renderer)[:16]})" if renderer else "")
             + f", checkout at git commit {_git_commit(folder.parent)}, "
             f"machine: {_machine()}.", "",
             "## Config", "", "```json", json.dumps(config, indent=2), "```", ""]
    path = folder / "report.md"
    path.write_text("\n".join(lines))
    summary = {"study": study_name, "claim": config["claim"], "verdict": report.verdict,
               "key_numbers": _key_numbers(report.outcomes),
               "plot": plots[0].name if plots else None,
               "outcomes": [{"grade": o.grade, "detail": o.detail, "short": o.short,
                             "why": o.why}
                            for o in report.outcomes]}
    (folder / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return path


def _key_numbers(outcomes: list[Outcome]) -> str:
    holding = sum(outcome.grade == HOLDS for outcome in outcomes)
    return f"{holding}/{len(outcomes)} hold: " + " · ".join(
        f"{MARKS[outcome.grade]} {outcome.short}" for outcome in outcomes)


def write_index(results: Path) -> Path:
    """results/README.md: one line per written-up study (verdict, key numbers, links), then the
    sections written by hand below the table (from its first `## ` heading on), kept as they are."""
    results = Path(results)
    path = results / "README.md"
    lines = ["# Results", "", "One line per study (`scripts/run-studies.sh` writes them; "
             "docs/studies.md says how they are run and judged; the sections below the table "
             "are written by hand and kept).", "",
             "| study | verdict | key numbers | report | figure |",
             "| --- | --- | --- | --- | --- |"]
    for summary_path in sorted(results.glob("*/summary.json")):
        summary = json.loads(summary_path.read_text())
        folder = summary_path.parent.name
        figure = f"[plot]({folder}/{summary['plot']})" if summary["plot"] else ""
        lines.append(f"| {summary['study']} | {summary['verdict']} | "
                     f"{_cell(summary['key_numbers'])} | "
                     f"[report]({folder}/report.md) | {figure} |")
    path.write_text("\n".join(lines + _hand_written_sections(path)) + "\n")
    return path


def _hand_written_sections(index: Path) -> list[str]:
    """What follows the table in an existing index: its lines from the first `## ` heading on."""
    if not index.is_file():
        return []
    lines = index.read_text().splitlines()
    start = next((i for i, line in enumerate(lines) if line.startswith("## ")), len(lines))
    return ["", *lines[start:]] if start < len(lines) else []
