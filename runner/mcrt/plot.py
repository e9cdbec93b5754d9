"""Figures of a study from the store: RMSE vs spp (log-log, one line per algorithm, error bars
of one standard error), RMSE vs render time, and an image strip of crops beside the reference
with error heat maps, in the manner of the chapter's Fig. 15.3/15.4."""

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from . import exr  # noqa: E402
from .measurements import Measurements  # noqa: E402
from .store import Store  # noqa: E402

STRIP_ALGORITHMS = 4    # rows of the image strip at most
STRIP_SPP_LEVELS = 4    # columns of renders at most


def _legend(m: Measurements, algorithm: str) -> str:
    """The label with the slope every output reports: per-seed fits, mean ± s.e. over seeds."""
    slope = m.slopes.get((algorithm, m.fit_metric))
    if slope is None:
        return algorithm
    error = "" if np.isnan(slope.standard_error) else f" ± {slope.standard_error:.2f}"
    return f"{algorithm} (slope {slope.slope:.2f}{error})"


def plot_convergence(m: Measurements, path: Path, x_label: str = "samples per pixel") -> Path:
    """The ranking metric's mean over seeds against N, one standard error as bars."""
    figure, axes = plt.subplots(figsize=(7, 5))
    for algorithm in m.algorithms:
        cells = [c for c in m.series(algorithm) if m.metric in c.metrics]
        errors = [c.metrics[m.metric].standard_error for c in cells]
        axes.errorbar([c.spp for c in cells], [c.metrics[m.metric].mean for c in cells],
                      yerr=[0 if np.isnan(e) else e for e in errors], marker="o", capsize=3,
                      label=_legend(m, algorithm))
    axes.set(xscale="log", yscale="log", xlabel=x_label, ylabel=m.metric,
             title=f"{m.study}: {m.metric} vs {x_label}")
    axes.legend(fontsize=7)
    axes.grid(True, which="both", alpha=0.3)
    return _save(figure, path)


def plot_rmse_vs_time(m: Measurements, path: Path) -> Path:
    figure, axes = plt.subplots(figsize=(7, 5))
    for algorithm in m.algorithms:
        cells = [c for c in m.series(algorithm) if m.metric in c.metrics]
        axes.plot([c.time_s for c in cells], [c.metrics[m.metric].mean for c in cells],
                  marker="o", label=algorithm)
    time = "cost (s, fastest of the interleaved, pinned timings)" if m.costs else \
        "render time (s, one thread)"
    axes.set(xscale="log", yscale="log", xlabel=time, ylabel=m.metric,
             title=f"{m.study}: {m.metric} vs render time")
    axes.legend(fontsize=7)
    axes.grid(True, which="both", alpha=0.3)
    return _save(figure, path)


def _display(rgb: np.ndarray) -> np.ndarray:
    """Linear radiance to sRGB-ish display values (gamma 2.2, clamped); NaN-free by clamping."""
    display: np.ndarray = np.clip(np.nan_to_num(rgb), 0.0, 1.0) ** (1 / 2.2)
    return display


def _center_crop(image: np.ndarray) -> np.ndarray:
    height, width = image.shape[:2]
    return image[height // 4: height - height // 4, width // 4: width - width // 4]


def plot_image_strip(store: Store, m: Measurements, path: Path) -> Path | None:
    """Seed-0-or-lowest renders at up to four spp levels per algorithm, each above its
    |render - reference| heat map, with the reference at the right."""
    rows = [dict(row) for row in store.study_result_rows(m.study)]
    rows = [row for row in rows if row["image_path"] and Path(row["image_path"]).is_file()]
    if not rows:
        return None
    algorithms = sorted({row["algorithm"] for row in rows})[:STRIP_ALGORITHMS]
    levels = sorted({row["spp"] for row in rows})
    if len(levels) > STRIP_SPP_LEVELS:
        picks = np.linspace(0, len(levels) - 1, STRIP_SPP_LEVELS).round().astype(int)
        levels = [levels[i] for i in picks]
    figure, grid = plt.subplots(2 * len(algorithms), len(levels) + 1, squeeze=False,
                                figsize=(2.2 * (len(levels) + 1), 2.2 * 2 * len(algorithms)))
    for axis in grid.flat:
        axis.set_axis_off()
    for a, algorithm in enumerate(algorithms):
        chosen: dict[int, dict[str, Any]] = {}   # spp -> its database row
        for row in rows:
            if row["algorithm"] == algorithm and row["spp"] in levels:
                best = chosen.get(row["spp"])
                if best is None or row["seed"] < best["seed"]:
                    chosen[row["spp"]] = row
        reference = None
        for column, spp in enumerate(levels):
            if spp not in chosen:
                continue
            row = chosen[spp]
            render = _center_crop(exr.read_rgb(row["image_path"]))
            reference = _center_crop(exr.read_rgb(row["reference_path"]))
            error = np.abs(render - reference).mean(axis=-1)
            grid[2 * a, column].imshow(_display(render))
            grid[2 * a, column].set_title(f"{spp} spp", fontsize=7)
            heat = grid[2 * a + 1, column].imshow(error, cmap="inferno",
                                                   vmin=0, vmax=max(float(error.max()), 1e-6))
            figure.colorbar(heat, ax=grid[2 * a + 1, column], fraction=0.046)
        grid[2 * a, 0].text(0, -0.25, algorithm, fontsize=7, transform=grid[2 * a, 0].transAxes)
        if reference is not None:
            grid[2 * a, -1].imshow(_display(reference))
            grid[2 * a, -1].set_title("reference", fontsize=7)
    figure.suptitle(f"{m.study}: crops, |error| below each")
    return _save(figure, path)


def _save(figure: Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def plot_study(store: Store, m: Measurements, folder: Path) -> list[Path]:
    folder = Path(folder)
    # A metric no result has (rmse_masked where every pixel sees an emitter) has no curve to
    # draw, and matplotlib refuses log axes without data.
    measured = any(m.metric in cell.metrics for cell in m.cells)
    paths = [plot_convergence(m, folder / f"{m.study}-rmse-vs-spp.png") if measured else None,
             plot_rmse_vs_time(m, folder / f"{m.study}-rmse-vs-time.png") if measured else None,
             plot_image_strip(store, m, folder / f"{m.study}-image-strip.png")]
    return [path for path in paths if path is not None]
