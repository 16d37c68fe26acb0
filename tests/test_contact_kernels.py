"""The planner's batched geometry kernels give the same bits as the plain numpy they replace
(issue 14 item 2: cheaper without changing a choice)."""

from __future__ import annotations

import numpy as np

from runtime.planner.geometry import candidate_pairs, segment_distance


def test_candidate_pairs_equal_nonzero_of_the_outer_and() -> None:
    rng = np.random.default_rng(14)
    for _ in range(300):
        m, p, q = (int(x) for x in rng.integers(0, 24, size=3))
        ua = rng.random((m, p)) < rng.random()
        uo = rng.random((m, q)) < rng.random()
        i, a, o = np.nonzero(ua[:, :, None] & uo[:, None, :])
        got = candidate_pairs(ua, uo)
        for w, g in zip((i * p + a, i * q + o), got):
            assert np.array_equal(w, g)
            assert np.issubdtype(g.dtype, np.integer)


def test_candidate_pairs_of_empty_masks() -> None:
    for shape in ((0, 15), (7, 15)):
        for ua, uo in ((np.zeros(shape, bool), np.ones(shape, bool)), (np.ones(shape, bool), np.zeros(shape, bool))):
            a, o = candidate_pairs(ua, uo)
            assert a.size == o.size == 0


def test_segment_distance_against_a_dense_search() -> None:
    rng = np.random.default_rng(3)
    p1, q1, p2, q2 = rng.normal(size=(4, 200, 3))
    q1[:20] = p1[:20]        # a point against a segment
    q2[20:40] = p2[20:40]    # a segment against a point
    q2[40:60] = p2[40:60] + (q1 - p1)[40:60]  # parallel segments
    d = segment_distance(p1, q1, p2, q2)
    s = np.linspace(0.0, 1.0, 201)
    a = p1[:, None] + (q1 - p1)[:, None] * s[None, :, None]
    b = p2[:, None] + (q2 - p2)[:, None] * s[None, :, None]
    brute = np.linalg.norm(a[:, :, None] - b[:, None, :], axis=-1).min(axis=(1, 2))
    assert np.all(d <= brute + 1e-9)
    assert np.all(d >= brute - 0.02)
