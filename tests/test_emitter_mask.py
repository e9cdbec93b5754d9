"""The emitter mask end to end on the Cornell box, whose camera sees the area light: the
reference's emitter_fraction channel, the masked RMSE that leaves out the light's outline, and
the runner merging the mask into a study's reference and recording the new errors."""

import json
import subprocess

import numpy as np
from conftest import SCENES, tiny_study
from mcrt import exr
from mcrt.measurements import study_measurements
from mcrt.store import Store
from scipy import ndimage


def render(renderer, folder, name, **job) -> dict:
    job = {"scene": str(SCENES / "cornell-box.gltf"), "resolution": [64, 64],
           "output": {"exr": str(folder / f"{name}.exr")}, **job}
    (folder / f"{name}.json").write_text(json.dumps(job))
    completed = subprocess.run([str(renderer), "render", str(folder / f"{name}.json")],
                               capture_output=True, text=True, timeout=120, check=True)
    return json.loads(completed.stdout.strip().splitlines()[-1])


def test_masked_rmse_leaves_out_the_lights_outline(renderer, tmp_path):
    render(renderer, tmp_path, "reference", spp=512,
           sampler={"type": "sobol", "randomize": "owen"}, seed=1000)
    result = render(renderer, tmp_path, "test", spp=16, seed=3,
                    reference=str(tmp_path / "reference.exr"))
    metrics = result["metrics"]
    fraction = exr.read_channel(tmp_path / "reference.exr", "emitter_fraction")
    outline = (fraction > 0) & (fraction < 1)
    assert outline.sum() > 20, "the camera sees the light's outline"
    # The rule of docs/job.md, written independently: the pixel or a neighbour saw an emitter.
    marked = ndimage.maximum_filter(fraction, size=3, mode="constant") > 0
    assert not (outline & ~marked).any()
    assert metrics["rmse_masked_pixels"] == int((~marked).sum())

    squared = ((exr.read_rgb(str(tmp_path / "test.exr")).astype(np.float64)
                - exr.read_rgb(str(tmp_path / "reference.exr"))) ** 2).sum(axis=-1)
    assert np.isclose(metrics["rmse"] ** 2, squared.sum() / (3 * squared.size), rtol=1e-6)
    assert np.isclose(metrics["rmse_masked"] ** 2, squared[~marked].sum() / (3 * (~marked).sum()),
                      rtol=1e-6)
    # The issue measured 91-99.8 % of the independent sampler's MSE on the outline; with this
    # fixed seed most of it is on the marked pixels, a few percent of the image.
    share = squared[marked].sum() / squared.sum()
    print(f"marked {marked.sum()} of {marked.size} pixels ({outline.sum()} on the outline) "
          f"carry {share:.1%} of the MSE; rmse {metrics['rmse']:.4f}, "
          f"rmse_masked {metrics['rmse_masked']:.4f}, rmse_display {metrics['rmse_display']:.4f}")
    assert marked.mean() < 0.1
    assert share > 0.5
    assert metrics["rmse_masked"] < 0.5 * metrics["rmse"]


def test_a_study_records_masked_and_display_errors_against_a_merged_mask(mcrt):
    config = mcrt.write_config(tiny_study(axes={"spp": [4]}, seeds=[0]))
    mcrt.run("run", config, "--jobs", "2")
    reference_path = mcrt.db.parent / mcrt.scalar("SELECT path FROM reference_images")
    fraction = exr.read_channel(reference_path, "emitter_fraction")
    assert fraction is not None and ((fraction > 0) & (fraction < 1)).any()
    rows = mcrt.rows("SELECT r.rmse, r.rmse_masked, r.rmse_masked_pixels, r.rmse_display "
                     "FROM results r JOIN study_jobs s USING (job_id)")
    marked = ndimage.maximum_filter(fraction, size=3, mode="constant") > 0
    for rmse, rmse_masked, pixels, rmse_display in rows:
        assert pixels == int((~marked).sum()) < 16 * 16
        assert 0 < rmse_masked < rmse and 0 < rmse_display
    # The light's outline is the reference's noisiest part too: its own variance over the
    # unmarked pixels, what rmse_masked's noise correction subtracts, is well below the whole's.
    noise, noise_masked = mcrt.rows("SELECT noise_variance, noise_variance_masked "
                                    "FROM reference_images")[0]
    assert 0 < noise_masked < 0.5 * noise
    # The measurement model ranks by rmse_masked (the default) and corrects it by that variance.
    measurements = study_measurements(Store(mcrt.db, read_only=True), "tiny")
    assert measurements.metric == "rmse_masked"
    assert measurements.fit_metric == "corrected_rmse_masked"
    for result in measurements.seed_results:
        assert np.isclose(result.metrics["corrected_rmse_masked"] ** 2,
                          result.metrics["rmse_masked"] ** 2 - noise_masked)
