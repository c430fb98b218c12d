"""3-vectors and 3x3 matrices as tuples of Python floats, each result from one fixed sequence of
IEEE-754 double operations.

Why not numpy: the importer's output is committed (``models/*.toml``) and re-derived in
``make import-check``, so it must come out bit for bit on any x86-64 CPU. numpy hands small
matrix products to OpenBLAS, which picks its kernels (and with them the order of the additions
and the use of FMA) by CPU, and its own SIMD loops for reductions and ``sin``/``cos`` are chosen
by CPU too. Here every sum is written out left to right, every product is a plain ``*``
(CPython never fuses a multiply and an add), so a result depends only on the inputs; ``sum()`` is
not used either, because Python 3.12 changed how it adds floats. The transcendental functions
come from :mod:`.trig` for the same reason.
"""

from __future__ import annotations

import math

Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]

ZERO: Vec3 = (0.0, 0.0, 0.0)
IDENTITY: Mat3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
ZERO3: Mat3 = (ZERO, ZERO, ZERO)


def vec(v) -> Vec3:
    """Any three numbers as a :data:`Vec3` of floats."""
    x, y, z = v
    return (float(x), float(y), float(z))


def mat(rows) -> Mat3:
    """Any 3x3 nested sequence as a :data:`Mat3` of floats."""
    a, b, c = rows
    return (vec(a), vec(b), vec(c))


def total(values) -> float:
    """The floats of ``values`` added left to right, starting from 0.0."""
    s = 0.0
    for x in values:
        s = s + x
    return s


def add(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def neg(a: Vec3) -> Vec3:
    return (-a[0], -a[1], -a[2])


def scale(k: float, a: Vec3) -> Vec3:
    return (k * a[0], k * a[1], k * a[2])


def dot(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a: Vec3) -> float:
    """Euclidean length; ``math.sqrt`` is correctly rounded (IEEE 754) on every CPU."""
    return math.sqrt(dot(a, a))


def matvec(m: Mat3, v: Vec3) -> Vec3:
    return (dot(m[0], v), dot(m[1], v), dot(m[2], v))


def transpose(m: Mat3) -> Mat3:
    return ((m[0][0], m[1][0], m[2][0]), (m[0][1], m[1][1], m[2][1]),
            (m[0][2], m[1][2], m[2][2]))


def matmul(a: Mat3, b: Mat3) -> Mat3:
    bt = transpose(b)
    return tuple(tuple(dot(row, col) for col in bt) for row in a)


def madd(a: Mat3, b: Mat3) -> Mat3:
    return (add(a[0], b[0]), add(a[1], b[1]), add(a[2], b[2]))


def mscale(k: float, m: Mat3) -> Mat3:
    return (scale(k, m[0]), scale(k, m[1]), scale(k, m[2]))


def outer(a: Vec3, b: Vec3) -> Mat3:
    return (scale(a[0], b), scale(a[1], b), scale(a[2], b))


def symmetrised(m: Mat3) -> Mat3:
    """``(m + m^T) / 2``: a sum of rotated inertias is symmetric up to round-off."""
    return mscale(0.5, madd(m, transpose(m)))


def congruence(r: Mat3, m: Mat3) -> Mat3:
    """``r m r^T``, the matrix ``m`` in a frame rotated by ``r``."""
    return matmul(matmul(r, m), transpose(r))


def skew(a: Vec3) -> Mat3:
    """``[a]x``, the matrix of ``x -> a x x``."""
    return ((0.0, -a[2], a[1]), (a[2], 0.0, -a[0]), (-a[1], a[0], 0.0))


def is_zero(m: Mat3) -> bool:
    return all(x == 0.0 for row in m for x in row)


def symmetric_eigenvalues(m: Mat3) -> Vec3:
    """The eigenvalues of the symmetric ``m``, ascending: cyclic Jacobi rotations (Golub and Van
    Loan, Matrix Computations, 8.5), accurate to round-off of the largest, with no function but
    ``sqrt``, so the same on any CPU. For the importer's physical-inertia check (positive
    definite, triangle inequality of the principal moments), which a thin disc meets with
    equality: a closed form through ``acos`` loses 1e-8 of the largest moment there."""
    a = [list(row) for row in m]
    for _ in range(50):
        off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2]
        if off == 0.0:
            break
        for p, q in ((0, 1), (0, 2), (1, 2)):
            if a[p][q] == 0.0:
                continue
            theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q])
            t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1.0))
            c = 1.0 / math.sqrt(t * t + 1.0)
            s = t * c
            for k in range(3):  # a <- a J (columns p, q)
                akp, akq = a[k][p], a[k][q]
                a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
            for k in range(3):  # a <- J^T a (rows p, q)
                apk, aqk = a[p][k], a[q][k]
                a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
            a[p][q] = a[q][p] = 0.0
    lo, mid, hi = sorted((a[0][0], a[1][1], a[2][2]))
    return (lo, mid, hi)
