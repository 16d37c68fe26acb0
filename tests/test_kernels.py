"""The compiled penetration kernel (``runtime.planner.kernels``, the ``fast`` extra) gives exactly the
numpy kernel's values (``pruning._deepest``), so numba changes no choice of the planner."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from runtime.planner import constants as K
from runtime.planner import kernels, pruning

pytest.importorskip("numba")


def _view(rng: np.random.Generator, A: int = 6, F: int = 30, P: int = 7) -> SimpleNamespace:
    """A library view's solid tables: random capsules round a root near the origin, some of them points."""
    root = np.zeros((A, F, 3))
    root[..., :2] = rng.normal(scale=0.1, size=(A, F, 2))
    caps = rng.normal(scale=0.25, size=(A, F, P, 2, 3)) + np.array([0.0, 0.0, 1.0])
    caps[..., :2] += root[:, :, None, None, :2]
    caps[:, :, 0, 1] = caps[:, :, 0, 0]  # a head: a sphere
    caps[:, ::3, 1, 1, :2] = caps[:, ::3, 1, 0, :2]  # an upright part on some frames
    radii = rng.uniform(0.03, 0.12, P)
    bx = caps[..., :2] - root[:, :, None, None, :2]
    body_extent = (np.sqrt((bx ** 2).sum(-1)) + radii[None, None, :, None]).max(axis=(2, 3))
    return SimpleNamespace(root=root, caps=caps, radii=radii, body_extent=body_extent,
                           cap_mid=0.5 * (caps[:, :, :, 0] + caps[:, :, :, 1]),
                           cap_half=0.5 * np.linalg.norm(caps[:, :, :, 1] - caps[:, :, :, 0], axis=-1))


def _body(rng: np.random.Generator, view: SimpleNamespace, m: int, spread: float, exempt: bool) -> pruning.Body:
    A, F, P = view.caps.shape[:3]
    th = rng.uniform(-np.pi, np.pi, m)
    ex = rng.random((m, P)) < 0.2 if exempt else None
    return pruning.Body(view, rng.integers(0, A, m), rng.integers(0, F, m), np.cos(th), np.sin(th),  # type: ignore[arg-type]
                        rng.normal(scale=spread, size=m), rng.normal(scale=spread, size=m), ex)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_compiled_kernel_equals_numpy(seed: int, monkeypatch: pytest.MonkeyPatch) -> None:
    if not kernels.available():
        pytest.skip("the compiled kernel is switched off (STAGEFIGHT_NO_NUMBA)")
    rng = np.random.default_rng(seed)
    va, vo = _view(rng), _view(rng, P=5)
    m = 4000
    a = _body(rng, va, m, 0.4, exempt=seed % 2 == 0)
    o = _body(rng, vo, m, 0.4, exempt=seed % 2 == 1)
    compiled = kernels.deepest(a, o, K.TOUCH_DEPTH)
    monkeypatch.setattr(kernels, "available", lambda: False)
    plain = pruning._deepest(a, o)
    assert (plain > 0).sum() > m // 10  # the bodies do pass into each other on many rows
    assert (plain == 0).sum() > m // 10
    np.testing.assert_array_equal(compiled, plain)
