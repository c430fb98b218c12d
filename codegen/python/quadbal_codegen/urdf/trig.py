"""Sine and cosine rounded correctly, computed in decimal arithmetic: the same bits on any CPU.

The C library's ``sin``/``cos`` (what ``math`` and numpy call, or numpy's own SIMD loops) are
accurate to within an ulp but not correctly rounded, and glibc picks an FMA or a non-FMA build of
them by CPU: a result can differ in its last bit from one machine to another, and with it every
inertia and height the importer writes. Here the value is computed with 60 significant digits
(Taylor series after reducing the angle by a 110-digit pi) and then rounded once to the nearest
double, so it is the correctly rounded result unless the exact value lies within about 1e-55
(relative) of a midpoint between two doubles. The importer calls this a few hundred times per
robot; speed does not matter.
"""

from __future__ import annotations

import math
from decimal import Decimal, localcontext

_PI = Decimal("3.14159265358979323846264338327950288419716939937510582097494459230781640628620"
              "899862803482534211706798214808651")
_DIGITS = 60


def sin_cos(x: float) -> tuple[float, float]:
    """``(sin x, cos x)``, each correctly rounded to a double."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"sin_cos of a non-finite angle {x!r}")
    if x == 0.0:
        return (x, 1.0)  # keeps the sign of -0.0, as the C library does
    with localcontext() as ctx:
        ctx.prec = _DIGITS + 10
        two_pi = 2 * _PI
        d = Decimal(x)  # exact: every double is a finite decimal
        r = d - two_pi * (d / two_pi).to_integral_value()
        r2 = r * r
        eps = Decimal(10) ** -(_DIGITS + 5)
        s, c = Decimal(0), Decimal(0)
        term_s, term_c, n = r, Decimal(1), 0
        while abs(term_s) > eps or abs(term_c) > eps:
            s += term_s
            c += term_c
            term_s = -term_s * r2 / ((2 * n + 2) * (2 * n + 3))
            term_c = -term_c * r2 / ((2 * n + 1) * (2 * n + 2))
            n += 1
        # float(Decimal) goes through the decimal string: one correct rounding
        return (float(s), float(c))


def sin(x: float) -> float:
    return sin_cos(x)[0]


def cos(x: float) -> float:
    return sin_cos(x)[1]
