"""Merging reference chunks by sample count and estimating the merged image's own variance."""

import math

import numpy as np
from mcrt.references import merge_chunks, merge_emitter_fractions, merge_reference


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
    noise = merge_chunks(chunks, counts)[1].mean()
    truth = sigma2 / sum(counts)
    pixels = math.prod(shape)
    standard_error = truth * math.sqrt(2 / ((len(counts) - 1) * pixels))
    assert abs(noise - truth) < 4 * standard_error, (noise, truth, standard_error)


def test_identical_chunks_have_no_noise():
    chunk = np.full((2, 2, 3), 0.25)
    assert (merge_chunks([chunk, chunk], [4, 4])[1] == 0.0).all()


def test_emitter_fractions_merge_by_sample_count():
    # A pixel that saw the light in 1 of 4 samples of one chunk and 0 of 12 of the other saw
    # it in 1 of 16 merged: (4 * 0.25 + 12 * 0) / 16.
    first = np.array([[0.25, 1.0]], dtype=np.float32)
    second = np.array([[0.0, 1.0]], dtype=np.float32)
    merged = merge_emitter_fractions([first, second], [4, 12])
    np.testing.assert_array_equal(merged, [[1 / 16, 1.0]])


def test_no_emitter_mask_when_a_chunk_has_none():
    assert merge_emitter_fractions([np.zeros((1, 1)), None], [1, 1]) is None


def test_masked_noise_is_the_reference_variance_over_the_unmarked_pixels():
    # 1x4 image, pixel 0 saw an emitter: pixels 0 and 1 are marked. Two chunks of 1 sample each
    # differ by 2 at pixel 0 (the noisy light edge) and by 0.2 at pixel 3: per-pixel
    # Var x = (x_1 - x_2)^2 / 4 (s^2 = d^2 / 2 over K - 1 = 1, over N = 2 samples).
    first = np.zeros((1, 4, 3))
    second = np.zeros((1, 4, 3))
    second[0, 0], second[0, 3] = 2.0, 0.2
    fraction = np.array([[0.5, 0.0, 0.0, 0.0]])
    merged = merge_reference([first, second], [fraction, fraction], [1, 1])
    np.testing.assert_allclose(merged.noise_variance, (1.0 + 0.01) / 4)
    np.testing.assert_allclose(merged.noise_variance_masked, 0.01 / 2)
    np.testing.assert_array_equal(merged.emitter_fraction, fraction)
    assert merge_reference([first, second], [fraction, None], [1, 1]).noise_variance_masked is None
