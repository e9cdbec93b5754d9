"""Parts of the study page: the image encoding (html_report.encode_half_rgb), decoded here
independently of the page's JS (tests/test_html_report.py checks the JS side against EXRs in a
browser), the escaping of embedded data, and the verdict section."""

import base64
import json
import zlib

import numpy as np
from mcrt.html_report import HALF_MAX, _script_json, _verdict, encode_half_rgb
from mcrt.measurements import aggregate
from mcrt.report import Report
from mcrt.verdict import Outcome


def _decode(text: str, shape) -> np.ndarray:
    planes = np.frombuffer(zlib.decompress(base64.b64decode(text)), dtype=np.uint8)
    low, high = planes.reshape(2, -1)
    return (low.astype(np.uint16) | (high.astype(np.uint16) << 8)).view("<f2").reshape(shape)


def test_halves_round_trip_in_row_major_order_with_low_bytes_first():
    rgb = np.random.default_rng(7).exponential(0.3, size=(5, 7, 3)).astype(np.float32)
    decoded = _decode(encode_half_rgb(rgb), rgb.shape)
    assert np.array_equal(decoded, rgb.astype(np.float16))
    # Half precision: 11 significant bits, so within 2^-11 relative of the float32 value.
    assert np.all(np.abs(decoded - rgb) <= 2.0 ** -11 * rgb + 2.0 ** -24)


def test_values_a_half_cannot_hold_are_clamped_not_made_infinite():
    rgb = np.array([[[1e6, -1e6, np.nan]]], dtype=np.float32)
    assert _decode(encode_half_rgb(rgb), rgb.shape).tolist() == [[[HALF_MAX, -HALF_MAX, 0.0]]]


def test_noisy_renders_compress_below_raw_halves():
    # A 1-spp-like image: mostly black with sparse bright pixels, as the chapter's Fig. 15.3.
    generator = np.random.default_rng(3)
    rgb = (generator.random((64, 64, 3)) < 0.2) * generator.exponential(1.0, (64, 64, 3))
    assert len(encode_half_rgb(rgb)) < 0.6 * rgb.size * 2


def test_script_json_cannot_close_its_script_element():
    value = {"label": "</script><script>alert(1)</script>"}
    text = _script_json(value)
    assert "</" not in text and json.loads(text) == value


def test_verdict_shows_every_expectation_or_says_there_is_none():
    measurements = aggregate("t", "", [])
    assert "no verdict: the config has no expectations" in _verdict(Report(measurements))
    outcome = Outcome(0, "slope", "holds", "slope <b>-0.5</b>", "-0.5", "MC rate",
                      "the slope's interval inside [-0.55, -0.45]")
    shown = _verdict(Report(measurements, [{"type": "slope"}], [outcome], "holds"))
    assert "Verdict: <strong>holds</strong>" in shown
    assert ("<td>MC rate</td><td>the slope&#x27;s interval inside [-0.55, -0.45]</td>"
            "<td>holds</td><td>slope &lt;b&gt;-0.5&lt;/b&gt;</td>") in shown
