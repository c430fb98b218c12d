"""No input crashes the interpreter: seeded random garbage into every entry point of the
bindings (shapes, dtypes, NaN, infinities, magnitudes up to 1e300, wrong types) either raises a
ValueError / TypeError / QuadbalError, or returns float64 arrays, and a controller tick that
returns has finite torques (a dynamics call on a huge but finite state may give infinities:
that is arithmetic, not a crash)."""

from __future__ import annotations

import numpy as np
import pytest

import quadbal

MODEL = quadbal.Model.builtin("starleth")
ALLOWED = (ValueError, TypeError, quadbal.QuadbalError)


def garbage(rng):
    kind = rng.integers(0, 9)
    n = int(rng.choice([0, 1, 17, 18, 19, 36]))
    if kind == 0:
        return rng.normal(size=n)
    if kind == 1:
        a = MODEL.nominal_q + rng.normal(scale=10.0 ** rng.integers(-3, 301), size=18)
        return a
    if kind == 2:
        a = MODEL.nominal_q.copy()
        a[rng.integers(0, 18)] = rng.choice([np.nan, np.inf, -np.inf])
        return a
    if kind == 3:
        return rng.integers(-5, 5, size=18)  # ints: converted
    if kind == 4:
        return rng.normal(size=(18, 1))
    if kind == 5:
        return None
    if kind == 6:
        return "q"
    if kind == 7:
        return [1.0] * n
    return MODEL.nominal_q + rng.normal(scale=0.1, size=18)


STANCES = ["LF,RF,LH,RH", "RF,LH,RH", "LF", "", "XX", "LF,LF", None, 3, ["RF", "LH"]]


def stance(rng):
    return STANCES[rng.integers(0, len(STANCES))]


def check(call):
    try:
        out = call()
    except ALLOWED:
        return
    if isinstance(out, quadbal.Tick):
        # A tick that returns has torques to send: finite, always.
        assert np.all(np.isfinite(out.tau)) and np.all(np.isfinite(out.forces))
    elif isinstance(out, np.ndarray):
        assert out.dtype == np.float64


@pytest.mark.parametrize("seed", range(4))
def test_dynamics_and_controller_survive_garbage(seed):
    rng = np.random.default_rng(seed)
    d = quadbal.Dynamics(MODEL)
    c = quadbal.Controller(MODEL)
    for _ in range(300):
        q, v = garbage(rng), garbage(rng)
        s = stance(rng)
        check(lambda: d.mass_matrix(q))
        check(lambda: d.nonlinear_effects(q, v))
        check(lambda: d.foot_jacobians(q))
        check(lambda: d.chi(s, q))
        check(lambda: d.chidot_v(s, q, v))
        check(lambda: c.step(q, v, s))
        check(lambda: quadbal.Reference(q, v))


def test_a_controller_stays_usable_after_bad_ticks():
    c = quadbal.Controller(MODEL)
    q, v = MODEL.nominal_q, np.zeros(18)
    good = c.step(q, v).tau
    for bad in [np.full(18, np.nan), np.full(18, 1e300), np.zeros(18)]:
        try:
            tick = c.step(bad, v)
            assert np.all(np.isfinite(tick.tau))
        except ALLOWED:
            pass
    np.testing.assert_allclose(c.step(q, v).tau, good, rtol=0, atol=1e-6)
