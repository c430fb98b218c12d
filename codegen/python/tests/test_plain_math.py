"""The importer's own arithmetic (``urdf/vec3.py``, ``urdf/trig.py``): what makes an import the
same on any CPU must also be accurate."""

import math

import numpy as np
import pytest

from quadbal_codegen.urdf import trig
from quadbal_codegen.urdf.vec3 import symmetric_eigenvalues, total


def test_sin_cos_are_correctly_rounded(monkeypatch):
    """Equal to the same series at 100 digits (so correctly rounded), within an ulp of libm's,
    on random angles and the ones URDFs write (0, -0, pi/2 rounded, 1.5708...)."""
    rng = np.random.default_rng(11)
    angles = [0.0, -0.0, math.pi / 2, -math.pi / 2, math.pi, 1.57079632679, 1.5708, 3.14159,
              1e-300, 7.0] + list(rng.uniform(-7.0, 7.0, 1500))
    ours = [trig.sin_cos(float(x)) for x in angles]
    monkeypatch.setattr(trig, "_DIGITS", 100)
    assert ours == [trig.sin_cos(float(x)) for x in angles]
    for x, (s, c) in zip(angles, ours):
        assert abs(s - math.sin(x)) <= math.ulp(math.sin(x)) and abs(c - math.cos(x)) <= math.ulp(c)
    assert trig.sin_cos(0.0) == (0.0, 1.0) and math.copysign(1.0, trig.sin(-0.0)) == -1.0
    with pytest.raises(ValueError):
        trig.sin_cos(math.inf)


def test_eigenvalues_match_lapack():
    rng = np.random.default_rng(5)
    cases = [np.diag((0.1, 0.2, 0.3 + 1e-12)), np.diag((1e-6, 1e-6, 2e-6))]  # a thin disc: c = a + b
    for _ in range(3000):
        a = rng.normal(size=(3, 3))
        r, _ = np.linalg.qr(a)
        cases.append(r @ np.diag(rng.uniform(1e-7, 1.0, 3)) @ r.T)
        cases.append(a + a.T)
    for m in cases:
        ours = symmetric_eigenvalues(tuple(tuple(float(x) for x in row) for row in m))
        assert np.allclose(ours, np.linalg.eigvalsh(m), rtol=0, atol=1e-14 * np.abs(m).max())


def test_total_adds_left_to_right():
    """Not compensated, unlike sum() from Python 3.12: the same result on every Python."""
    assert total([1e16, 1.0, -1e16]) == 0.0
    assert total([0.1] * 10) == 0.9999999999999999
