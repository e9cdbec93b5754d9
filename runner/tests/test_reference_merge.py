"""Merging reference chunks by sample count and estimating the merged image's own variance."""

import math

import numpy as np

from mcrt.references import merge_chunks, merge_emitter_fractions


def test_merge_is_the_sample_weighted_mean_in_double():
    rng = np.random.default_rng(1)
    chunks = [rng.random((3, 4, 3)).astype(np.float32) for _ in range(3)]
    counts = [5, 3, 2]
    merged, _ = merge_chunks(chunks, counts)
    expected = np.average(np.stack(chunks).astype(np.float64), axis=0, weights=counts)
    assert merged.dtype == np.float64
    np.testing.assert_allclose(merged, expected, rtol=1e-12)


def test_noise_estimate_is_unbiased_within_four_standard_errors():
    # Chunk means of n_i samples with per-sample variance sigma^2: Var(chunk) = sigma^2 / n_i,
    # Var(merged) = sigma^2 / N. The estimate averages P independent pixel-channel estimates,
    # each with variance 2 (sigma^2/N)^2 / (K - 1) (chi-square with K - 1 degrees of freedom).
    rng = np.random.default_rng(20240607)
    sigma2, counts, shape = 0.3, [40, 40, 30, 30, 20, 20, 10, 10], (64, 64, 3)
    chunks = [rng.normal(0.5, math.sqrt(sigma2 / n), shape) for n in counts]
    _, noise = merge_chunks(chunks, counts)
    truth = sigma2 / sum(counts)
    pixels = math.prod(shape)
    standard_error = truth * math.sqrt(2 / ((len(counts) - 1) * pixels))
    assert abs(noise - truth) < 4 * standard_error, (noise, truth, standard_error)


def test_identical_chunks_have_no_noise():
    chunk = np.full((2, 2, 3), 0.25)
    assert merge_chunks([chunk, chunk], [4, 4])[1] == 0.0


def test_emitter_fractions_merge_by_sample_count():
    # A pixel that saw the light in 1 of 4 samples of one chunk and 0 of 12 of the other saw
    # it in 1 of 16 merged: (4 * 0.25 + 12 * 0) / 16.
    first = np.array([[0.25, 1.0]], dtype=np.float32)
    second = np.array([[0.0, 1.0]], dtype=np.float32)
    merged = merge_emitter_fractions([first, second], [4, 12])
    np.testing.assert_array_equal(merged, [[1 / 16, 1.0]])


def test_no_emitter_mask_when_a_chunk_has_none():
    assert merge_emitter_fractions([np.zeros((1, 1)), None], [1, 1]) is None
