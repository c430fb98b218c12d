"""Spatial (6D) algebra on scalars that are either Python floats or CasADi SX scalars.

Everything here works element by element on tuples, so that model constants stay Python floats
and fold away (``0.0 * x`` is never built, ``1.0 * x`` is ``x``), and CasADi's own on-the-fly
simplification removes the rest (``x * 0``, ``x + (-y) -> x - y``, ...).

Conventions (Featherstone's, in coordinates):

* a ``Vec3`` is a tuple of 3 scalars, a ``Mat3`` a tuple of 3 rows;
* a motion vector is ``(w, v)``: angular velocity and the linear velocity of the point at the
  frame origin; a force vector is ``(n, f)``: moment about the frame origin and force;
* a spatial inertia is ``(m, h, I)`` with ``h = m c`` (first moment) and ``I`` the rotational
  inertia about the frame origin (symmetric, stored as a full ``Mat3``);
* a ``Transform`` ``(R, p)`` is the pose of a child frame in its parent:
  ``x_parent = p + R x_child``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

import casadi as ca

Scalar = Union[float, ca.SX]
Vec3 = tuple
Mat3 = tuple

ZERO3: Vec3 = (0.0, 0.0, 0.0)
IDENTITY3: Mat3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def is_zero(x: Scalar) -> bool:
    """Whether ``x`` is a constant zero (a float 0 or an SX constant 0)."""
    if isinstance(x, ca.SX):
        return x.is_zero()
    return x == 0.0


def scale(k: float, x: Scalar) -> Scalar:
    """``k * x`` for a float ``k``, without building trivial products."""
    if k == 0.0 or is_zero(x):
        return 0.0
    if k == 1.0:
        return x
    if k == -1.0:
        return -x
    return k * x


def add(*xs: Scalar) -> Scalar:
    """Sum, skipping constant zeros."""
    acc: Scalar = 0.0
    for x in xs:
        if is_zero(x):
            continue
        acc = x if is_zero(acc) else acc + x
    return acc


def mul(a: Scalar, b: Scalar) -> Scalar:
    if is_zero(a) or is_zero(b):
        return 0.0
    return a * b


# ------------------------------------------------------------------------------------ 3-vectors


def vadd(a: Vec3, b: Vec3) -> Vec3:
    return tuple(add(x, y) for x, y in zip(a, b))


def vsub(a: Vec3, b: Vec3) -> Vec3:
    return tuple(add(x, -y) if not is_zero(y) else x for x, y in zip(a, b))


def vscale(k: Scalar, a: Vec3) -> Vec3:
    if isinstance(k, float):
        return tuple(scale(k, x) for x in a)
    return tuple(mul(k, x) for x in a)


def dot(a: Vec3, b: Vec3) -> Scalar:
    return add(*(mul(x, y) for x, y in zip(a, b)))


def sub(x: Scalar, y: Scalar) -> Scalar:
    """x - y, without building trivial differences."""
    if is_zero(y):
        return x
    if is_zero(x):
        return -y
    return x - y


def cross(a: Vec3, b: Vec3) -> Vec3:
    return (
        sub(mul(a[1], b[2]), mul(a[2], b[1])),
        sub(mul(a[2], b[0]), mul(a[0], b[2])),
        sub(mul(a[0], b[1]), mul(a[1], b[0])),
    )


def matvec(m: Mat3, v: Vec3) -> Vec3:
    return tuple(dot(row, v) for row in m)


def matTvec(m: Mat3, v: Vec3) -> Vec3:
    """``m^T v``."""
    return tuple(add(*(mul(m[i][j], v[i]) for i in range(3))) for j in range(3))


def matmul(a: Mat3, b: Mat3) -> Mat3:
    return tuple(tuple(add(*(mul(a[i][k], b[k][j]) for k in range(3))) for j in range(3)) for i in range(3))


def transpose(m: Mat3) -> Mat3:
    return tuple(tuple(m[j][i] for j in range(3)) for i in range(3))


def column(m: Mat3, j: int) -> Vec3:
    return (m[0][j], m[1][j], m[2][j])


def rotation(axis: Vec3, c: Scalar, s: Scalar) -> Mat3:
    """Rotation by the angle with cosine ``c`` and sine ``s`` about the constant unit ``axis``.

    Rodrigues' formula written as ``a a^T + c (1 - a a^T) + s [a]x``, entry by entry with float
    coefficients, so that an axis-aligned axis gives exactly the plain rotation (entries 0, 1,
    ``c``, ``s``, ``-s``) and a general axis costs two products and two sums per entry.
    """
    a = [float(x) for x in axis]
    skew = ((0.0, -a[2], a[1]), (a[2], 0.0, -a[0]), (-a[1], a[0], 0.0))
    rows = []
    for i in range(3):
        row = []
        for j in range(3):
            aa = a[i] * a[j]
            const = aa
            kc = (1.0 if i == j else 0.0) - aa
            ks = skew[i][j]
            row.append(add(const, scale(kc, c), scale(ks, s)))
        rows.append(tuple(row))
    return tuple(rows)


def sym_from_upper(u: dict) -> Mat3:
    return tuple(tuple(u[(min(i, j), max(i, j))] for j in range(3)) for i in range(3))


def rotate_sym(r: Mat3, m: Mat3) -> Mat3:
    """``R M R^T`` for a symmetric ``M``, computing the upper triangle only."""
    rm = matmul(r, m)
    upper = {}
    for i in range(3):
        for j in range(i, 3):
            upper[(i, j)] = add(*(mul(rm[i][k], r[j][k]) for k in range(3)))
    return sym_from_upper(upper)


def rotate_sym_axis(k: int, cs: tuple, m: Mat3, c2s2: tuple) -> Mat3:
    """``R M R^T`` for a symmetric ``M`` and a rotation about coordinate axis ``k``.

    With (i, j) the other two axes in cyclic order, the (i, j) block turns by twice the angle
    (``c2s2`` = cos 2t, sin 2t) and its trace is invariant; the off-block entries turn once.
    """
    c, s = cs
    c2, s2 = c2s2
    i, j = (k + 1) % 3, (k + 2) % 3
    mii, mjj, mij = m[i][i], m[j][j], m[i][j]
    trace = add(mii, mjj)
    half_diff = scale(0.5, sub(mii, mjj))
    half_sum = scale(0.5, trace)
    nii = sub(add(half_sum, mul(half_diff, c2)), mul(mij, s2))
    njj = sub(trace, nii)
    nij = add(mul(half_diff, s2), mul(mij, c2))
    # the axis row: (R M R^T)_{k i} = c m_ki - s m_kj, (R M R^T)_{k j} = s m_ki + c m_kj
    nki = sub(mul(c, m[k][i]), mul(s, m[k][j]))
    nkj = add(mul(s, m[k][i]), mul(c, m[k][j]))
    out = {(k, k): m[k][k], (i, i): nii, (j, j): njj}
    out[(min(i, j), max(i, j))] = nij
    out[(min(k, i), max(k, i))] = nki
    out[(min(k, j), max(k, j))] = nkj
    return sym_from_upper(out)


# ------------------------------------------------------------------------------ spatial vectors


@dataclass(frozen=True)
class Motion:
    w: Vec3
    v: Vec3

    def __add__(self, o: "Motion") -> "Motion":
        return Motion(vadd(self.w, o.w), vadd(self.v, o.v))

    def cross_motion(self, o: "Motion") -> "Motion":
        """``self x o`` (spatial cross product on motions)."""
        return Motion(cross(self.w, o.w), vadd(cross(self.w, o.v), cross(self.v, o.w)))

    def cross_force(self, f: "Force") -> "Force":
        """``self x* f`` (spatial cross product on forces)."""
        return Force(vadd(cross(self.w, f.n), cross(self.v, f.f)), cross(self.w, f.f))


@dataclass(frozen=True)
class Force:
    n: Vec3
    f: Vec3

    def __add__(self, o: "Force") -> "Force":
        return Force(vadd(self.n, o.n), vadd(self.f, o.f))


ZERO_MOTION = Motion(ZERO3, ZERO3)
ZERO_FORCE = Force(ZERO3, ZERO3)


@dataclass(frozen=True)
class Inertia:
    """Spatial inertia about a frame origin: mass, first moment ``h = m c``, rotational inertia."""

    m: Scalar
    h: Vec3
    I: Mat3

    @staticmethod
    def from_com(mass: float, com: Vec3, inertia_com: Mat3) -> "Inertia":
        """From mass, centre of mass and rotational inertia about the centre of mass (floats)."""
        c = [float(x) for x in com]
        # written out, not sum(): Python 3.12 adds floats with compensation, 3.11 does not
        cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2]
        inertia = tuple(
            tuple(
                float(inertia_com[i][j]) + mass * ((cc if i == j else 0.0) - c[i] * c[j])
                for j in range(3)
            )
            for i in range(3)
        )
        return Inertia(float(mass), tuple(mass * x for x in c), inertia)

    def __add__(self, o: "Inertia") -> "Inertia":
        return Inertia(
            add(self.m, o.m),
            vadd(self.h, o.h),
            tuple(tuple(add(self.I[i][j], o.I[i][j]) for j in range(3)) for i in range(3)),
        )

    def is_zero(self) -> bool:
        return is_zero(self.m) and all(is_zero(x) for x in self.h) and all(
            is_zero(x) for row in self.I for x in row
        )

    def apply(self, m: Motion) -> Force:
        """``I m``: ``n = I w + h x v``, ``f = m v - h x w``."""
        n = vadd(matvec(self.I, m.w), cross(self.h, m.v))
        f = vsub(vscale(self.m, m.v), cross(self.h, m.w))
        return Force(n, f)


ZERO_INERTIA = Inertia(0.0, ZERO3, ((0.0,) * 3,) * 3)


@dataclass(frozen=True)
class Transform:
    """Pose ``(R, p)`` of a child frame in its parent frame: ``x_parent = p + R x_child``.

    For a rotation about a coordinate axis, ``axis`` is its index and ``cs`` the cosine and sine
    of the angle; inertias are then rotated with the cheaper double-angle formula.
    """

    R: Mat3
    p: Vec3
    axis: int | None = None
    cs: tuple | None = None

    def motion_to_child(self, m: Motion) -> Motion:
        """A motion in parent coordinates, expressed in child coordinates."""
        w = matTvec(self.R, m.w)
        v = matTvec(self.R, vsub(m.v, cross(self.p, m.w)))
        return Motion(w, v)

    def force_to_parent(self, f: Force) -> Force:
        """A force in child coordinates, expressed in parent coordinates."""
        ff = matvec(self.R, f.f)
        n = vadd(matvec(self.R, f.n), cross(self.p, ff))
        return Force(n, ff)

    def inertia_to_parent(self, i: Inertia) -> Inertia:
        """A spatial inertia in child coordinates, expressed in parent coordinates.

        With g = R h: h_p = g + m p and
        I_p = R I R^T - [p]x [g]x - [g + m p]x [p]x
            = R I R^T + 2 (p.g) 1 - (g p^T + p g^T) + m (|p|^2 1 - p p^T),
        whose last term is a constant when m and p are; upper triangle only.
        """
        g = matvec(self.R, i.h)
        h = vadd(g, vscale(i.m, self.p))
        if self.axis is not None:
            rot = rotate_sym_axis(self.axis, self.cs, i.I, self._double_angle())
        else:
            rot = rotate_sym(self.R, i.I)
        p = self.p
        pp = dot(p, p)
        upper = {}
        for r in range(3):
            for c in range(r, 3):
                if r == c:
                    # 2 (p.g) - 2 p_r g_r = sum over k != r of (2 p_k) g_k
                    cross_terms = add(*(mul(scale(2.0, p[k]), g[k]) for k in range(3) if k != r))
                    const = mul(i.m, sub(pp, mul(p[r], p[r])))
                    upper[(r, c)] = add(rot[r][c], cross_terms, const)
                else:
                    sym = add(mul(g[r], p[c]), mul(p[r], g[c]))
                    const = mul(i.m, mul(p[r], p[c]))
                    upper[(r, c)] = sub(rot[r][c], add(sym, const))
        return Inertia(i.m, h, sym_from_upper(upper))

    def _double_angle(self):
        """cos 2t and sin 2t of this rotation (built once per transform)."""
        cached = getattr(self, "_c2s2", None)
        if cached is None:
            c, s = self.cs
            cached = (sub(mul(c, c), mul(s, s)), 2.0 * mul(c, s))
            object.__setattr__(self, "_c2s2", cached)
        return cached

    def point_to_parent(self, x: Vec3) -> Vec3:
        return vadd(self.p, matvec(self.R, x))
