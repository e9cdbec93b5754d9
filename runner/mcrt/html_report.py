"""The study page: one self-contained HTML file (docs/html-report.md) with the claim, config,
verdict, sortable comparison tables and plots, and an image viewer over the reference and every
stored render. Everything it shows comes from the store and the report built from it.

Images travel as linear RGB in IEEE half precision, byte planes split (all low bytes, then all
high bytes, so the slowly varying sign/exponent bytes sit together) and zlib-compressed, then
base64. The page inflates them with the browser's own DecompressionStream and draws them to a
canvas with exposure in JS: one copy of each image serves display, exposure, error views and
readout, where a PNG beside it would add bytes and still clip everything above exposure 0."""

import base64
import html
import json
import math
import re
import zlib
from pathlib import Path

import numpy as np

from . import exr
from .canonical import Json, JsonObject
from .paths import publish_bytes
from .report import (
    Report,
    Table,
    TableValue,
    bias_table,
    comparison_table,
    cost_table,
    equal_time_table,
    expectation_table,
    job_notes,
    shown,
    slope_table,
    suite_table,
)
from .store import Store

ASSETS = Path(__file__).with_name("html_assets")
SCRIPTS = ("sortable_table.js", "half_images.js", "image_viewer.js")   # in dependency order
HALF_MAX = 65504.0   # largest finite half: brighter values are clamped to it, not made infinite


def encode_half_rgb(rgb: np.ndarray) -> str:
    """(height, width, 3) linear RGB -> base64 of zlib(low bytes of every half, then high
    bytes), row-major from the top row, channels interleaved."""
    halves = np.clip(np.nan_to_num(rgb), -HALF_MAX, HALF_MAX).astype("<f2")
    planes = halves.reshape(-1).view(np.uint8).reshape(-1, 2).T
    return base64.b64encode(zlib.compress(planes.tobytes(), 9)).decode("ascii")


def _viewer_images(store: Store, study: str, all_seeds: bool
                   ) -> tuple[list[JsonObject], list[str]]:
    """The references first, then each stored render naming its reference by index; plus a
    note per image file that is gone (listed on the page, not fatal). Unless `all_seeds`, only
    the lowest seed of each (algorithm, spp): other seeds differ only by noise, and leaving them
    out keeps a 256x256 study page a quarter of the size."""
    rows = [dict(row) for row in store.study_result_rows(study)]
    if not all_seeds:
        lowest: dict[tuple[str, int], int] = {}   # (algorithm, spp) -> its lowest seed
        for row in rows:
            key = (row["algorithm"], row["spp"])
            lowest[key] = min(lowest.get(key, row["seed"]), row["seed"])
        rows = [row for row in rows if row["seed"] == lowest[(row["algorithm"], row["spp"])]]
    images: list[JsonObject] = []   # as the page's script reads them
    missing: list[str] = []
    reference_index: dict[str, int | None] = {}   # path -> index in images

    def add(label: str, path: str, **fields: Json) -> int | None:
        if not Path(path).is_file():
            missing.append(f"{label}: {path}")
            return None
        rgb = exr.read_rgb(path)
        images.append({"label": label, "height": rgb.shape[0], "width": rgb.shape[1],
                       "pixels": encode_half_rgb(rgb), **fields})
        return len(images) - 1

    references = sorted({row["reference_path"] for row in rows})
    for number, path in enumerate(references, start=1):
        label = "reference" if len(references) == 1 else f"reference {number}"
        reference_index[path] = add(label, path, kind="reference", reference=None)
    for row in rows:
        label = f"{row['algorithm']} · {row['spp']} spp · seed {row['seed']}"
        if reference_index[row["reference_path"]] is None:
            # Without its reference a render has no error view; leave it out and say so.
            missing.append(f"{label}: its reference is missing, so it is not in the viewer")
            continue
        add(label, row["image_path"], kind="render", algorithm=row["algorithm"],
            spp=row["spp"], seed=row["seed"], reference=reference_index[row["reference_path"]])
    return images, missing


def _cell(value: TableValue, digits: int | None) -> str:
    """A table cell; a number's data-value sorts numerically (blank for NaN, last in either
    order)."""
    if isinstance(value, str):
        return f"<td>{html.escape(value)}</td>"
    sortable: str | float
    if value is None or math.isnan(value):
        sortable = ""
    else:
        sortable = {math.inf: "Infinity", -math.inf: "-Infinity"}.get(value, value)
    return f'<td class="number" data-value="{sortable}">{html.escape(shown(value, digits))}</td>'


def _table(table: Table | None) -> str:
    """report.py's table as a sortable HTML table, its note above it."""
    if table is None:
        return ""
    head = "".join(f'<th scope="col" tabindex="0">{html.escape(c.heading)}</th>'
                   for c in table.columns)
    body = "\n".join("<tr>" + "".join(_cell(value, column.digits) for value, column in
                                       zip(row, table.columns, strict=True)) + "</tr>"
                     for row in table.rows)
    return (f'<p class="hint">{html.escape(table.note)}</p>'
            f'<table id="{table.id}" class="sortable"><thead><tr>{head}</tr></thead>'
            f"<tbody>\n{body}\n</tbody></table>")


def _section(table: Table | None) -> str:
    return f"<h3>{html.escape(table.title)}</h3>{_table(table)}" if table else ""


def _verdict(report: Report) -> str:
    """The verdict and every expectation's grade and numbers (runner/mcrt/verdict.py)."""
    if not report.verdict:
        return '<p class="verdict none">no verdict: the config has no expectations</p>'
    design = "".join(f'<p class="design">{html.escape(line)}</p>'
                     for line in (report.design.lines() if report.design else []))
    return (f'<p class="verdict">Verdict: <strong>{html.escape(report.verdict)}</strong></p>'
            + design + _table(expectation_table(report)))


def _plot_figures(plot_paths: list[Path]) -> str:
    figures = []
    for path in plot_paths:
        data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
        figures.append(f'<figure><img alt="{html.escape(Path(path).stem)}" '
                       f'src="data:image/png;base64,{data}"></figure>')
    return "\n".join(figures) or "<p>no plots</p>"


def _script_json(value: Json) -> str:
    """JSON safe inside <script>: no '</' can end the element early."""
    return json.dumps(value, separators=(",", ":")).replace("</", "<\\/")


def build_html_page(store: Store, report: Report, plot_paths: list[Path],
                    all_seeds: bool = False) -> str:
    m = report.measurements
    config = store.study_config(m.study)
    images, missing = _viewer_images(store, m.study, all_seeds)
    counts, *notes = job_notes(m)
    notes += [f"image missing: {entry}" for entry in missing]
    parts = {
        "title": html.escape(f"mcrt study {m.study}"),
        "study": html.escape(m.study),
        "claim": html.escape(m.claim),
        "verdict": _verdict(report),
        "config": html.escape(json.dumps(config, indent=2)),
        "comparison": _table(comparison_table(m)),
        "suite": _section(suite_table(report)),
        "slopes": _table(slope_table(m)),
        "cost": _section(cost_table(m)),
        "equal_time": _section(equal_time_table(m)),
        "bias": _section(bias_table(report)),
        "counts": html.escape(counts),
        "notes": "".join(f"<li>{html.escape(note)}</li>" for note in notes),
        "plots": _plot_figures(plot_paths),
        "style": (ASSETS / "page.css").read_text(),
        "images": _script_json(images),
        "script": "\n".join((ASSETS / name).read_text() for name in SCRIPTS),
    }
    # One pass, so text from the store that happens to contain "{{name}}" stays as it is.
    return re.sub(r"\{\{(\w+)\}\}", lambda match: parts[match[1]],
                  (ASSETS / "page.html").read_text())


def write_html_report(store: Store, report: Report, page_path: Path,
                      plot_paths: list[Path], all_seeds: bool = False) -> Path:
    """Writes the page (temp + rename, so a reader never sees half of it); returns its path."""
    page_path = Path(page_path)
    publish_bytes(build_html_page(store, report, plot_paths, all_seeds).encode("utf-8"), page_path)
    return page_path
