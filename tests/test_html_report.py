"""The study page in a real browser: a tiny study rendered by the real worker, its page written
by `mcrt report --html`, opened from disk in Debian's headless Chromium driven by Playwright.
Screenshots go to test-artifacts/html-report/. Every test fails on a console error or on any
request that is not to the page itself (the page must work offline)."""

import base64
import os
import re
import tempfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import REPO_ROOT, Mcrt, tiny_study
from mcrt import exr
from playwright.sync_api import sync_playwright

CHROMIUM = "/usr/bin/chromium"   # Debian's package (scripts/setup.sh); never a downloaded build
# No first-run, sync, update or background connections: the machine may have no network.
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]
ARTIFACTS = REPO_ROOT / "test-artifacts" / "html-report"
# The page stores halves: 11 significant bits, so a value is within 2^-11 of it relative, and
# the readout prints 5 significant digits (5e-5 relative); the absolute term covers subnormals.
HALF_RELATIVE = 2.0 ** -11
PRINT_RELATIVE = 5e-5
HALF_SUBNORMAL = 2.0 ** -24
RENDERS = 3 * 2 * 2   # spp x sampler x seeds of tiny_study


@pytest.fixture(scope="module")
def study(tmp_path_factory, renderer):
    mcrt = Mcrt(tmp_path_factory.mktemp("html"), renderer)
    run = mcrt.run("run", mcrt.write_config(tiny_study()), "--jobs", "2", "--no-plots")
    [default_page] = re.findall(r"^page: (.+)$", run.stdout, re.MULTILINE)
    printed = mcrt.run("report", "tiny", "--html", "--all-seeds", "-o",
                       mcrt.folder / "page").stdout.strip()
    return SimpleNamespace(mcrt=mcrt, default_page=default_page, page=printed)


@pytest.fixture(scope="module")
def browser():
    assert os.access(CHROMIUM, os.X_OK), \
        f"{CHROMIUM} missing: scripts/setup.sh installs Debian's chromium"
    with sync_playwright() as playwright, tempfile.TemporaryDirectory() as profile:
        context = playwright.chromium.launch_persistent_context(
            profile, executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True,
            viewport={"width": 1280, "height": 900})
        yield context
        context.close()


@pytest.fixture
def page(browser, study):
    page = browser.new_page()
    errors, requests = [], []
    page.on("console", lambda message: message.type == "error" and errors.append(message.text))
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.on("request", lambda request: requests.append(request.url))
    page.goto(f"file://{study.page}")
    page.wait_for_selector("#view[data-shown]")
    page.locator("#view").scroll_into_view_if_needed()
    yield page
    page.close()
    assert errors == [], errors
    assert [url for url in requests if not url.startswith(("file:", "data:"))] == []


def _render_path(study, algorithm_part: str, spp: int, seed: int) -> tuple[str, str, str]:
    """(label, render EXR, reference EXR) of one stored render."""
    [(algorithm, image, reference)] = study.mcrt.rows(
        "SELECT s.algorithm, r.image_path, f.path FROM study_jobs s JOIN results r USING (job_id)"
        " JOIN reference_images f ON f.id = s.reference_id "
        "WHERE s.algorithm LIKE ? AND s.spp = ? AND s.seed = ?", (f"%{algorithm_part}%", spp, seed))
    return (f"{algorithm} · {spp} spp · seed {seed}", study.mcrt.file(image),
            study.mcrt.file(reference))


def _pick(page, side: str, label: str) -> None:
    page.select_option(f"#image-{side}", label=label)
    _wait_drawn(page)


def _wait_drawn(page) -> None:
    """Until the canvas shows the current picks, view and exposure (set after each repaint)."""
    page.wait_for_function(
        "() => document.querySelector('#view').dataset.shown === [document.querySelector("
        "'#image-a').value, document.querySelector('#image-b').value, document.querySelector("
        "'#view-kind').value, document.querySelector('#exposure').value].join(' ')")


def _canvas(page) -> np.ndarray:
    """The viewer's canvas as (height, width, 4) bytes, read back from the page."""
    # Base64 of the raw bytes: a million-element JSON array would take seconds to pass over.
    data = page.evaluate("""() => {
      const canvas = document.querySelector('#view');
      const bytes = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      let text = '';
      for (let i = 0; i < bytes.length; i += 32768) {
        text += String.fromCharCode.apply(null, bytes.subarray(i, i + 32768));
      }
      return btoa(text);
    }""")
    return np.frombuffer(base64.b64decode(data), dtype=np.uint8).reshape(512, 512, 4)


def _hover_pixel(page, x: int, y: int, pixels: int = 16) -> None:
    """Moves the mouse to the centre of image pixel (x, y) of a fitted square image."""
    box = page.locator("#view").bounding_box()
    page.mouse.move(box["x"] + (x + 0.5) * box["width"] / pixels,
                    box["y"] + (y + 0.5) * box["height"] / pixels)


def _shot(page, name: str) -> None:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=ARTIFACTS / f"{name}.png", full_page=name == "page")


def test_run_and_report_write_a_self_contained_page(study):
    assert study.default_page.endswith("/results/html/tiny/index.html")
    text = Path(study.page).read_text(encoding="utf-8")
    assert text.count('src="data:image/png;base64,') == 3             # the three plots
    assert not re.search(r'(src|href)="(?!data:)', text)                # nothing to fetch
    assert "no verdict: the config has no expectations" in text


def test_default_page_shows_only_the_lowest_seed(study):
    # Seeds differ only by noise; the default page keeps one per (algorithm, spp) to stay small.
    default = Path(study.default_page).read_text(encoding="utf-8")
    full = Path(study.page).read_text(encoding="utf-8")
    assert default.count('"seed":0') == RENDERS // 2 and '"seed":1' not in default
    assert full.count('"seed":1') == RENDERS // 2
    assert len(default) < 0.75 * len(full)


def test_tables_render_every_row_and_sort_by_any_column(page, study):
    report_rows = study.mcrt.rows("SELECT COUNT(DISTINCT algorithm || ' ' || spp) FROM study_jobs")
    assert page.locator("#comparison tbody tr").count() == report_rows[0][0] == 6
    assert page.locator("#slopes tbody tr").count() == 2
    column = page.locator("#comparison th").all_text_contents().index("rmse")
    heading = page.locator("#comparison th").nth(column)
    cells = page.locator(f"#comparison tbody td:nth-child({column + 1})")
    heading.click()
    ascending = [float(value) for value in cells.evaluate_all("c => c.map(x => x.dataset.value)")]
    assert ascending == sorted(ascending) and len(set(ascending)) == 6
    heading.click()
    descending = [float(value) for value in cells.evaluate_all("c => c.map(x => x.dataset.value)")]
    assert descending == sorted(ascending, reverse=True)
    _shot(page, "page")


def test_switching_images_flipping_and_the_split_slider(page, study):
    assert page.locator("#image-a option").count() == 1 + RENDERS
    low, _, _ = _render_path(study, "independent", 1, 0)
    high, _, _ = _render_path(study, "independent", 16, 1)
    _pick(page, "a", low)
    _pick(page, "b", high)
    page.check('input[name="mode"][value="a"]')
    only_a = _canvas(page)
    page.keyboard.press("f")                                          # flip to B
    assert page.is_checked('input[name="mode"][value="b"]')
    only_b = _canvas(page)
    assert not np.array_equal(only_a, only_b)
    _pick(page, "a", high)
    assert np.array_equal(_canvas(page)[:, :, :3], only_b[:, :, :3])  # B's image is now A
    _pick(page, "a", low)

    page.keyboard.press("s")
    slider = page.locator("#split").bounding_box()
    middle_y = slider["y"] + slider["height"] / 2
    page.mouse.move(slider["x"] + slider["width"] / 2, middle_y)
    page.mouse.down()
    page.mouse.move(slider["x"] + 0.9 * slider["width"], middle_y, steps=5)
    page.mouse.up()
    split = float(page.input_value("#split"))
    assert split > 0.8
    shown = _canvas(page)
    left, right = int(0.5 * split * 512), int((1 + split) / 2 * 512)
    assert np.array_equal(shown[:, left, :3], only_a[:, left, :3])    # A left of the split
    assert np.array_equal(shown[:, right, :3], only_b[:, right, :3])  # B right of it
    _shot(page, "split")


def test_readout_and_error_view_match_the_exr(page, study):
    label, render_path, reference_path = _render_path(study, "sobol", 4, 0)
    render, reference = exr.read_rgb(render_path), exr.read_rgb(reference_path)
    y, x = np.unravel_index(np.argmax(render.sum(axis=-1) * (reference.sum(axis=-1) < 10)),
                            render.shape[:2])
    _pick(page, "a", label)
    _hover_pixel(page, x, y)
    assert page.text_content("#readout-pixel") == f"pixel ({x}, {y})"
    shown = [float(value) for value in page.text_content("#readout-a .rgb").split()]
    expected = render[y, x]
    assert np.all(np.abs(shown - expected) <= (HALF_RELATIVE + PRINT_RELATIVE) * np.abs(expected)
                  + HALF_SUBNORMAL), (shown, expected)
    assert page.text_content("#readout-b .label") == "reference"

    image_view = _canvas(page)
    page.select_option("#view-kind", "absolute")
    _wait_drawn(page)
    assert page.is_visible("#legend") and "absolute error" in page.text_content("#legend-title")
    assert not np.array_equal(_canvas(page), image_view)
    _hover_pixel(page, x, y)
    shown_error = float(page.text_content("#readout-a .error"))
    expected_error = np.abs(render[y, x] - reference[y, x]).mean()
    rounding = HALF_RELATIVE * (np.abs(render[y, x]) + np.abs(reference[y, x])).mean()
    assert abs(shown_error - expected_error) <= rounding + PRINT_RELATIVE * expected_error
    assert float(page.text_content("#readout-b .error")) == 0.0     # the reference itself
    page.select_option("#view-kind", "relative")
    _wait_drawn(page)
    _hover_pixel(page, x, y)
    scale = np.sqrt(reference[y, x] ** 2 + 0.01)
    relative = np.abs(render[y, x] - reference[y, x]) / scale
    # The page reads half floats: each value is off by up to HALF_RELATIVE of itself, so the
    # difference by that much of the two magnitudes (not of the difference), and the scale by
    # that much of itself.
    rounding = (HALF_RELATIVE * ((np.abs(render[y, x]) + np.abs(reference[y, x])) / scale
                                 + relative)).mean()
    shown_relative = float(page.text_content("#readout-a .error"))
    assert abs(shown_relative - relative.mean()) <= rounding + PRINT_RELATIVE * relative.mean()
    _shot(page, "relative-error")


def test_zoom_keeps_the_cursor_pixel_and_shows_whole_pixels(page, study):
    label, _, _ = _render_path(study, "independent", 4, 1)
    _pick(page, "a", label)
    _hover_pixel(page, 5, 7)
    page.mouse.wheel(0, -600)                                         # zoom in 4x about (5, 7)
    page.wait_for_timeout(50)
    assert page.text_content("#readout-pixel") == "pixel (5, 7)"
    cursor_x, cursor_y = int(5.5 * 512 / 16), int(7.5 * 512 / 16)   # the fitted zoom was 32
    block = _canvas(page)[cursor_y - 20:cursor_y + 20, cursor_x - 20:cursor_x + 20, :3]
    assert (block == block[20, 20]).all()    # 128 screen pixels per image pixel, no smoothing
    before = page.text_content("#readout-a .rgb")
    page.locator("#exposure").fill("2")
    _wait_drawn(page)
    assert page.text_content("#exposure-value") == "EV 2.0"
    _hover_pixel(page, 5, 7)
    assert page.text_content("#readout-a .rgb") == before            # readout stays linear
    _shot(page, "zoomed-exposed")
