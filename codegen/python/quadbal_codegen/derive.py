"""Symbolic derivation of the quadruped's dynamics, kinematics and contact maps (CasADi SX).

The robot is the kinematic tree of docs/method.md, section 2: a root chain of six joints (prismatic x, y, z
along the world axes, then revolute z, y, x: yaw, pitch, roll, so R = Rz Ry Rx) with massless
links between them, the body on the last one (RX), and four 3-joint legs (LF, RF, LH, RH; HAA,
HFE, KFE), each joint frame a translation ``origins[j]`` of its parent then a rotation about
``axes[j]``. Velocities are the plain time derivatives qd.

Everything is derived with recursive algorithms on spatial algebra (``spatial.py``), never by
differentiating a Lagrangian:

* ``M(q)``: the composite rigid body algorithm (CRBA) over the legs, with the root chain's rows
  in closed form from the body's composite inertia (or the plain CRBA over all 18 joints);
* ``h(q, v) = V + G``: the recursive Newton-Euler algorithm (RNEA) with qdd = 0, gravity as an
  upward acceleration of the root, each link's wrench in spatial form about its joint frame or
  by Newton and Euler about its centre of mass (the smaller);
* ``G(q)``: the RNEA with v = 0, whose backward pass then only accumulates subtree masses and
  first moments (``rnea_static``); x, y and yaw rows come out structurally zero;
* foot positions and world-frame foot Jacobians: forward kinematics of each leg relative to
  the body (levers from the tip inwards), rotated into the world once;
* ``Jdot v``: spatial velocity/acceleration recursion to the foot (forward AD of J v is the
  alternative; the smaller is kept);
* per contact set (docs/method.md, section 3), ``chi``, ``chidot v_ind`` and (``with_chidot``) ``chidot``.
  A stance leg's 3 x 3 Jacobian is inverted through its adjugate and determinant in one of the
  leg's own frames, where it is sparse (J_L,world = R_f J_f, so J_L,world^-1 = adj(J_f) R_f^T / det);
  ``chidot_v`` = -J_L^-1 Jdot qd uses the foot acceleration in that frame (the foot does not
  move, so the omega x v_foot term is zero and left out); ``chidot`` = -J_L^-1 (d/dt [G_f|J_f])
  [1; F] in that frame, or forward AD of chi, whichever is smaller;
* fused functions, several of the above on one expression graph (one CasADi Function with
  several outputs, ``casadi.cse`` over all of them) so that a caller pays for the shared work
  once: ``all_terms`` (M, h, foot positions, foot Jacobians, det J_L) and, per contact set,
  ``contact_terms`` (chi, chidot v_ind) and ``tick_terms`` (all of them from q and v, what a
  control tick needs). Each part keeps the formulation its own function chose (for this model
  also the smallest fused combination).

The joint frames are first slid along their axes so that no origin has a component along its
own joint's axis (``axial_origins``): the same robot, fewer non-zero constants.

Where formulations compete, ``Derivation`` builds each and keeps the one with the fewest
instructions (``choices``). Each joint's sine and cosine are computed once per function; model
parameters are Python floats that fold into the expressions (axis-aligned joints give plain
rotations); constant zeros are left out of the outputs' sparsity; ``casadi.cse`` merges
repeated subexpressions.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import casadi as ca

from . import spatial as sp
from .model import JOINT_NAMES, JOINTS_PER_LEG, LEG_NAMES, Model
from .spatial import Force, Inertia, Motion, Transform

N_BASE = 6
N_LEGS = len(LEG_NAMES)
NQ = N_BASE + N_LEGS * JOINTS_PER_LEG
NV = NQ
BASE_NAMES = ("PX", "PY", "PZ", "RZ", "RY", "RX")
E = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


# ------------------------------------------------------------------------------------ the tree


@dataclass(frozen=True)
class Joint:
    name: str
    parent: int  # -1: the world
    revolute: bool
    axis: tuple  # unit axis in the joint frame (= in the parent frame at q = 0)
    origin: tuple  # joint frame origin in the parent frame at q = 0
    inertia: Inertia  # spatial inertia of the link the joint moves, about the joint frame
    leg: int | None = None
    #: the same link's mass, centre of mass and rotational inertia about it (the model's
    #: numbers, for ``rnea``'s Newton-Euler form); None for a massless link
    com_inertial: tuple | None = None


def build_tree(model: Model) -> list[Joint]:
    """The 18 joints in coordinate order: PX PY PZ RZ RY RX, then per leg HAA HFE KFE."""
    tree = []
    for i, name in enumerate(BASE_NAMES):
        axis = E[i % 3] if i < 3 else E[2 - (i - 3)]
        inertia, com_inertial = sp.ZERO_INERTIA, None
        if name == "RX":
            b = model.body.inertial
            inertia = Inertia.from_com(b.mass, b.com, b.inertia)
            com_inertial = _com_inertial(b)
        tree.append(Joint(name, i - 1, i >= 3, axis, sp.ZERO3, inertia, None, com_inertial))
    for l, leg in enumerate(model.legs):
        for j in range(JOINTS_PER_LEG):
            link = leg.links[j]
            parent = N_BASE - 1 if j == 0 else len(tree) - 1
            inertia = Inertia.from_com(link.mass, link.com, link.inertia)
            com_inertial = _com_inertial(link)
            if link.mass == 0.0:
                inertia, com_inertial = sp.ZERO_INERTIA, None
            tree.append(
                Joint(
                    f"{leg.name}_{JOINT_NAMES[j]}",
                    parent,
                    True,
                    tuple(float(x) for x in leg.axes[j]),
                    tuple(float(x) for x in leg.origins[j]),
                    inertia,
                    l,
                    com_inertial,
                )
            )
    return tree


def _com_inertial(inertial) -> tuple:
    """(mass, centre of mass, rotational inertia about it) as floats."""
    return (float(inertial.mass), tuple(float(x) for x in inertial.com),
            tuple(tuple(float(x) for x in row) for row in inertial.inertia))


def axial_origins(model: Model) -> Model:
    """The same robot with each leg joint's frame slid along its (axis-aligned) axis so that its
    origin has no component along the axis, in the parent frame.

    A revolute joint's frame may sit anywhere on its axis: moving it by s along the axis a moves
    no point of the robot, only the joint frame's origin (by s a in the parent frame) and so the
    coordinates of what hangs from it (the link's centre of mass, the next joint's origin, the
    foot: by -s a, since the rotation about a leaves a unchanged). The joint angles, foot points,
    M, h and the Jacobians are the same functions of q and v. The imported robots' origins have
    no zeros (ANYmal's HFE sits 0.1 m along its own axis from the HAA frame), and every non-zero
    component of an origin costs products in each transform through that joint (v - p x w,
    n + p x f, the composite inertias); one zero per joint is free. Applied before anything is
    derived, so every function sees the same frames.
    """
    import dataclasses

    legs = []
    for leg in model.legs:
        origins = [list(o) for o in leg.origins]
        foot = list(leg.foot)
        links = list(leg.links)
        for j in range(JOINTS_PER_LEG):
            k, _ = aligned_axis(leg.axes[j])
            if k is None or origins[j][k] == 0.0:
                continue
            s = origins[j][k]
            origins[j][k] = 0.0
            child = origins[j + 1] if j + 1 < JOINTS_PER_LEG else foot
            child[k] = child[k] + s
            com = list(links[j].com)
            com[k] = com[k] + s
            links[j] = dataclasses.replace(links[j], com=tuple(com))
        legs.append(dataclasses.replace(
            leg, origins=tuple(tuple(o) for o in origins), foot=tuple(foot), links=tuple(links)))
    return dataclasses.replace(model, legs=tuple(legs))


def aligned_axis(axis) -> tuple:
    """(k, sign) if ``axis`` is +-e_k exactly, else (None, 0)."""
    for k in range(3):
        if all((axis[i] == 0.0) if i != k else abs(axis[i]) == 1.0 for i in range(3)):
            return k, (1.0 if axis[k] > 0 else -1.0)
    return None, 0.0


def leg_coordinates(leg: int) -> list[int]:
    return [N_BASE + JOINTS_PER_LEG * leg + j for j in range(JOINTS_PER_LEG)]


BODY = -1  # frame index of the body in LegKinematics.to_frame


class Kinematics:
    """The q-dependent joint transforms of one function's expression graph (sin/cos once)."""

    def __init__(self, model: Model, tree: list[Joint], q: ca.SX):
        self.model = model
        self.tree = tree
        self.q = [q[i] for i in range(NQ)]
        self.X: list[Transform] = []
        for i, jt in enumerate(tree):
            if jt.revolute:
                c, s = ca.cos(self.q[i]), ca.sin(self.q[i])
                k, sign = aligned_axis(jt.axis)
                cs = None if k is None else (c, s if sign > 0 else -s)
                self.X.append(Transform(sp.rotation(jt.axis, c, s), jt.origin, k, cs))
            else:
                self.X.append(Transform(sp.IDENTITY3, sp.vadd(jt.origin, sp.vscale(self.q[i], jt.axis))))
        self._cache: dict = {}

    def _cached(self, key, build):
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    # ---- subspaces
    def S(self, i: int, qd: sp.Scalar = 1.0) -> Motion:
        jt = self.tree[i]
        a = sp.vscale(qd, jt.axis)
        return Motion(a, sp.ZERO3) if jt.revolute else Motion(sp.ZERO3, a)

    def S_dot_force(self, i: int, f: Force) -> sp.Scalar:
        jt = self.tree[i]
        return sp.dot(jt.axis, f.n if jt.revolute else f.f)

    def chain(self, i: int) -> list[int]:
        """Joints from the root to joint i."""
        out = []
        while i >= 0:
            out.append(i)
            i = self.tree[i].parent
        return out[::-1]

    # ---- the body (the root chain's last frame; its origin is the rotation centre)
    def body_rotation(self) -> sp.Mat3:
        """R = Rz Ry Rx: body frame to world."""

        def build():
            R = sp.IDENTITY3
            for i in range(3, N_BASE):
                R = sp.matmul(R, self.X[i].R)
            return R

        return self._cached("R_b", build)

    def body_to_world(self, v: sp.Vec3) -> sp.Vec3:
        return sp.matvec(self.body_rotation(), v)

    def base_axes_world(self) -> dict:
        """World direction of each rotational root joint's axis (yaw: z, pitch: Rz y, roll: Rz Ry x)."""

        def build():
            out, R = {}, sp.IDENTITY3
            for i in range(3, N_BASE):
                out[i] = sp.matvec(R, self.tree[i].axis)
                R = sp.matmul(R, self.X[i].R)
            return out

        return self._cached("axes_w", build)

    def base_axes_body(self) -> dict:
        """Body-frame direction of each rotational root joint's axis (the columns of T, with
        omega_body = T d(yaw, pitch, roll)/dt)."""

        def build():
            out = {}
            for i in range(3, N_BASE):
                t = self.tree[i].axis
                for k in range(i + 1, N_BASE):
                    t = sp.matTvec(self.X[k].R, t)
                out[i] = t
            return out

        return self._cached("axes_b", build)

    def leg(self, l: int) -> "LegKinematics":
        return self._cached(("leg", l), lambda: LegKinematics(self, l))

    # ---- feet
    def foot_position(self, l: int) -> sp.Vec3:
        return sp.vadd(self.q[0:3], self.body_to_world(self.leg(l).p_body))

    def foot_jacobian(self, l: int) -> dict[int, sp.Vec3]:
        """Columns (coordinate -> world 3-vector) of the world-frame foot-tip velocity Jacobian."""
        leg = self.leg(l)
        d = self.body_to_world(leg.p_body)
        cols = {i: E[i] for i in range(3)}
        for i, a in self.base_axes_world().items():
            cols[i] = sp.cross(a, d)
        for j, i in enumerate(leg.idx):
            cols[i] = self.body_to_world(leg.column(j, BODY))
        return cols

    def foot_acceleration(self, l: int, qd: list, frame: int | None, contact: bool = False) -> sp.Vec3:
        """Classical acceleration of the foot at qdd = 0, i.e. Jdot(q, qd) qd.

        Spatial velocities and accelerations are propagated in the joints' own frames
        (v_i = X_i v_p + S_i qd_i, a_i = X_i a_p + v_i x S_i qd_i); at the foot point r the
        classical acceleration is a + alpha x r + omega x v_P. ``frame``: the leg frame to express
        it in (BODY or 0..2), None for the world. ``contact``: the foot is known not to move
        (qd = chi v_ind of a set with this foot in stance), so omega x v_P = 0 is left out.
        """
        vel, acc = sp.ZERO_MOTION, sp.ZERO_MOTION
        for i in self.chain(leg_coordinates(l)[-1]):
            X = self.X[i]
            Sq = self.S(i, qd[i])
            vel = X.motion_to_child(vel) + Sq
            acc = X.motion_to_child(acc) + vel.cross_motion(Sq)
        leg = self.leg(l)
        r = leg.foot
        a = sp.vadd(acc.v, sp.cross(acc.w, r))
        if not contact:
            v_p = sp.vadd(vel.v, sp.cross(vel.w, r))
            a = sp.vadd(a, sp.cross(vel.w, v_p))
        if frame is None:
            return self.body_to_world(leg.to_frame(a, 2, BODY))
        return leg.to_frame(a, 2, frame)


class LegKinematics:
    """One leg's kinematics, relative to the body. Frames: BODY (-1), then 0, 1, 2 = the frames of
    HAA, HFE, KFE (each after its joint's rotation); ``R[j]`` maps frame j to frame j-1."""

    def __init__(self, kin: Kinematics, l: int):
        self.kin = kin
        self.idx = leg_coordinates(l)
        lm = kin.model.legs[l]
        self.R = [kin.X[i].R for i in self.idx]
        self.o = [tuple(float(x) for x in o) for o in lm.origins]
        self.a = [tuple(float(x) for x in a) for a in lm.axes]
        self.foot = tuple(float(x) for x in lm.foot)
        # lever[j]: the foot relative to joint j's origin, in frame j (from the tip inwards)
        lever = [None, None, self.foot]
        for j in (1, 0):
            lever[j] = sp.vadd(self.o[j + 1], sp.matvec(self.R[j + 1], lever[j + 1]))
        self.lever = lever
        #: the foot in the body frame
        self.p_body = sp.vadd(self.o[0], sp.matvec(self.R[0], lever[0]))

    def to_frame(self, v: sp.Vec3, src: int, dst: int) -> sp.Vec3:
        """A free vector in frame ``src`` expressed in frame ``dst``."""
        if dst < src:
            for j in range(src, dst, -1):
                v = sp.matvec(self.R[j], v)
        else:
            for j in range(src + 1, dst + 1):
                v = sp.matTvec(self.R[j], v)
        return v

    def column(self, j: int, frame: int) -> sp.Vec3:
        """Column j of dP_foot/dq_L (axis_j x lever_j), expressed in ``frame``."""
        return self.to_frame(sp.cross(self.a[j], self.lever[j]), j, frame)

    def jacobian(self, frame: int) -> sp.Mat3:
        cols = [self.column(j, frame) for j in range(JOINTS_PER_LEG)]
        return tuple(tuple(cols[c][r] for c in range(3)) for r in range(3))

    def offset(self, frame: int) -> sp.Vec3:
        """The foot relative to the body origin, in ``frame``."""
        if frame == BODY:
            return self.p_body
        d = self.lever[frame]
        for j in range(frame + 1):
            d = sp.vadd(d, self.to_frame(self.o[j], j - 1, frame))
        return d

    def world_rotation(self, frame: int) -> sp.Mat3:
        """Orientation of ``frame`` in the world (dense)."""
        R = self.kin.body_rotation()
        for j in range(frame + 1):
            R = sp.matmul(R, self.R[j])
        return R


# ------------------------------------------------------------------------------- the algorithms


def rnea(kin: Kinematics, v: list, gravity: float, com_form: bool = False) -> list:
    """Inverse dynamics with qdd = 0: tau = V(q, v) + G(q).

    Gravity enters as an upward acceleration of the root. ``com_form``: each link's wrench by
    Newton and Euler about its centre of mass (``newton_euler_com``) instead of the spatial
    ``I a + v x* I v`` about the joint frame's origin; the same wrench, fewer operations when
    the centre of mass is off every axis.
    """
    tree = kin.tree
    n = len(tree)
    vel: list[Motion] = [None] * n
    acc: list[Motion] = [None] * n
    f: list[Force] = [None] * n
    a0 = Motion(sp.ZERO3, (0.0, 0.0, gravity))
    for i, jt in enumerate(tree):
        X = kin.X[i]
        vp, ap = (sp.ZERO_MOTION, a0) if jt.parent < 0 else (vel[jt.parent], acc[jt.parent])
        Sq = kin.S(i, v[i])
        vel[i] = X.motion_to_child(vp) + Sq
        acc[i] = X.motion_to_child(ap) + vel[i].cross_motion(Sq)
        I = jt.inertia
        if I.is_zero():
            f[i] = sp.ZERO_FORCE
        elif com_form:
            f[i] = newton_euler_com(jt.com_inertial, vel[i], acc[i])
        else:
            f[i] = I.apply(acc[i]) + vel[i].cross_force(I.apply(vel[i]))
    tau = [None] * n
    for i in reversed(range(n)):
        jt = tree[i]
        tau[i] = kin.S_dot_force(i, f[i])
        if jt.parent >= 0:
            f[jt.parent] = f[jt.parent] + kin.X[i].force_to_parent(f[i])
    return tau


def newton_euler_com(com_inertial: tuple, vel: Motion, acc: Motion) -> Force:
    """The wrench ``I a + v x* I v`` of a link with spatial velocity ``vel`` and acceleration
    ``acc`` (at the frame origin O), about O, from its mass m, centre of mass c and rotational
    inertia I_c about c: with cdot = v_O + w x c the velocity of the centre of mass, its
    classical acceleration is a_O + alpha x c + w x cdot, so F = m (a_O + alpha x c + w x cdot),
    N_c = I_c alpha + w x I_c w and n_O = N_c + c x F. About 20 operations fewer per link than
    the spatial form about O with a centre of mass off every axis (its I_O and h both dense).
    """
    m, c, Ic = com_inertial
    w, alpha = vel.w, acc.w
    cdot = sp.vadd(vel.v, sp.cross(w, c))
    F = sp.vscale(m, sp.vadd(sp.vadd(acc.v, sp.cross(alpha, c)), sp.cross(w, cdot)))
    N = sp.vadd(sp.matvec(Ic, alpha), sp.cross(w, sp.matvec(Ic, w)))
    return Force(sp.vadd(N, sp.cross(c, F)), F)


def rnea_static(kin: Kinematics, gravity: float) -> list:
    """G(q): the RNEA with v = 0 (and qdd = 0).

    With v = 0 every link's acceleration is the root's upward acceleration g_up (in its own
    frame), so the wrench a subtree transmits through joint i is [h_i x g_up; m_i g_up], with
    m_i and h_i the subtree's mass and first moment about joint i: the backward pass only has to
    accumulate h (h_parent += R h + m p) and the forward pass only to rotate g.
    """
    tree = kin.tree
    n = len(tree)
    g_up = [None] * n
    for i, jt in enumerate(tree):
        gp = (0.0, 0.0, gravity) if jt.parent < 0 else g_up[jt.parent]
        g_up[i] = sp.matTvec(kin.X[i].R, gp) if jt.revolute else gp
    m = [jt.inertia.m for jt in tree]
    h = [jt.inertia.h for jt in tree]
    for i in reversed(range(n)):
        p = tree[i].parent
        if p >= 0:
            X = kin.X[i]
            h[p] = sp.vadd(h[p], sp.vadd(sp.matvec(X.R, h[i]), sp.vscale(m[i], X.p)))
            m[p] = sp.add(m[p], m[i])
    tau = []
    for i, jt in enumerate(tree):
        if jt.revolute:
            tau.append(sp.dot(jt.axis, sp.cross(h[i], g_up[i])))
        else:
            tau.append(sp.dot(jt.axis, sp.vscale(m[i], g_up[i])))
    return tau


def crba(kin: Kinematics) -> dict:
    """Joint-space inertia matrix {(row, col): entry} (both triangles) by the CRBA."""
    tree = kin.tree
    n = len(tree)
    Ic = _composites(kin)
    M = {}
    for i in range(n):
        F = Ic[i].apply(kin.S(i))
        M[(i, i)] = kin.S_dot_force(i, F)
        j = i
        while tree[j].parent >= 0:
            F = kin.X[j].force_to_parent(F)
            j = tree[j].parent
            M[(j, i)] = kin.S_dot_force(j, F)
            M[(i, j)] = M[(j, i)]
    return M


def _composites(kin: Kinematics) -> list[Inertia]:
    tree = kin.tree
    Ic = [jt.inertia for jt in tree]
    for i in reversed(range(len(tree))):
        p = tree[i].parent
        if p >= 0 and not Ic[i].is_zero():
            Ic[p] = Ic[p] + kin.X[i].inertia_to_parent(Ic[i])
    return Ic


def crba_floating(kin: Kinematics) -> dict:
    """The CRBA with the root chain's rows done in closed form from the body's composite.

    The root chain's motion subspace in body coordinates is [[0, T], [R^T, 0]] (T: the body-frame
    axes of yaw, pitch, roll), so for a force F (body frame) produced by a leg joint the root
    rows are R F_lin (world) and T^T F_ang; the root block from the body-frame composite
    (m, h, I) is m 1 (translations), (a_j x R h)_i (translation i, rotation j, world axes a_j)
    and t_i . I t_j (rotations).
    """
    tree = kin.tree
    n = len(tree)
    Ic = _composites(kin)
    body = N_BASE - 1
    R = kin.body_rotation()
    t = kin.base_axes_body()
    a_w = kin.base_axes_world()
    M = {}

    def put(r, c, x):
        M[(r, c)] = x
        M[(c, r)] = x

    for i in range(N_BASE, n):
        F = Ic[i].apply(kin.S(i))
        put(i, i, kin.S_dot_force(i, F))
        j = i
        while j != body:
            F = kin.X[j].force_to_parent(F)
            j = tree[j].parent
            if j != body:
                put(j, i, kin.S_dot_force(j, F))
        f_w = sp.matvec(R, F.f)
        for r in range(3):
            put(r, i, sp.dot(tree[r].axis, f_w))
        for r in range(3, N_BASE):
            put(r, i, sp.dot(t[r], F.n))
    C = Ic[body]
    h_w = sp.matvec(R, C.h)
    for r in range(3):
        for c in range(r, 3):
            put(r, c, sp.mul(C.m, sp.dot(tree[r].axis, tree[c].axis)))
        for c in range(3, N_BASE):
            put(r, c, sp.dot(tree[r].axis, sp.cross(a_w[c], h_w)))
    It = {c: sp.matvec(C.I, t[c]) for c in range(3, N_BASE)}
    for r in range(3, N_BASE):
        for c in range(r, N_BASE):
            put(r, c, sp.dot(t[r], It[c]))
    return M


# --------------------------------------------------------------------------- output assembly


def sparse(entries: dict, nrow: int, ncol: int) -> ca.SX:
    """An SX matrix from {(row, col): scalar}, constant zeros left structurally zero."""
    trip = sorted(((c, r), x) for (r, c), x in entries.items() if not sp.is_zero(x))
    rows = [r for (c, r), _ in trip]
    cols = [c for (c, r), _ in trip]
    spy = ca.Sparsity.triplet(nrow, ncol, rows, cols)
    if not trip:
        return ca.SX(spy)
    nz = ca.vertcat(*[x if isinstance(x, ca.SX) else ca.SX(float(x)) for _, x in trip])
    return ca.SX(spy, nz)


def vector(values: list, n: int | None = None) -> ca.SX:
    n = len(values) if n is None else n
    return sparse({(i, 0): x for i, x in enumerate(values)}, n, 1)


@dataclass
class FunctionSpec:
    name: str
    module: str
    doc: str
    kind: str
    contact_set: int | None
    function: ca.Function
    input_names: list[str]
    output_names: list[str]


def contact_set_name(bits: int) -> str:
    legs = [LEG_NAMES[i].lower() for i in range(N_LEGS) if bits >> i & 1]
    return "stance_" + "_".join(legs) if legs else "flight"


def contact_set_label(bits: int) -> str:
    legs = [LEG_NAMES[i] for i in range(N_LEGS) if bits >> i & 1]
    return "stance " + ", ".join(legs) if legs else "flight (no foot on the ground)"


# ----------------------------------------------------------------------------- contact maps


def adjugate(m) -> tuple:
    """Adjugate (transposed cofactor matrix) of a 3x3 matrix of scalars."""

    def cof(i, j):
        r = [k for k in range(3) if k != i]
        c = [k for k in range(3) if k != j]
        return sp.sub(sp.mul(m[r[0]][c[0]], m[r[1]][c[1]]), sp.mul(m[r[0]][c[1]], m[r[1]][c[0]]))

    C = [[cof(i, j) if (i + j) % 2 == 0 else None for j in range(3)] for i in range(3)]
    for i in range(3):
        for j in range(3):
            if C[i][j] is None:
                r = [k for k in range(3) if k != i]
                c = [k for k in range(3) if k != j]
                # (-1)^(i+j) minor, written as a difference in the other order (no negation)
                C[i][j] = sp.sub(sp.mul(m[r[0]][c[1]], m[r[1]][c[0]]), sp.mul(m[r[0]][c[0]], m[r[1]][c[1]]))
    return tuple(tuple(C[j][i] for j in range(3)) for i in range(3))


def det_from_adjugate(m, adj) -> sp.Scalar:
    """det m = sum_k m[0][k] adj[k][0]."""
    return sp.add(*(sp.mul(m[0][k], adj[k][0]) for k in range(3)))


LEG_FRAMES = (BODY, 0, 1, 2)


def _sx(x) -> ca.SX:
    return x if isinstance(x, ca.SX) else ca.SX(float(x))


def _matrix(rows) -> ca.SX:
    return ca.vertcat(*[ca.horzcat(*[_sx(x) for x in row]) for row in rows])


@dataclass
class Choice:
    """Which of several equivalent formulations was kept for a function, and the counts."""

    kept: str
    counts: dict


@dataclass
class Args:
    """The symbolic inputs of one function and the kinematics built on them (each joint's sine
    and cosine once): what every term builder reads. ``v`` is v, or v_ind of a contact set."""

    q: ca.SX
    kin: Kinematics
    v: ca.SX | None = None
    v_name: str | None = None

    @property
    def vl(self) -> list:
        """The entries of ``v`` as scalars."""
        return [self.v[i] for i in range(self.v.numel())]

    @property
    def inputs(self) -> list[tuple[str, ca.SX]]:
        return [("q", self.q)] + ([] if self.v is None else [(self.v_name, self.v)])


#: A term builder: ``Args -> [(output name, SX)]``.
Term = Callable[[Args], list]


@dataclass
class Built:
    """How a function was built: its second input ((name, length), or None for q alone), its
    candidate term builders and the label of the one kept."""

    velocity: tuple | None
    candidates: dict[str, Term]
    kept: str


class Derivation:
    """Builds all functions of the IR for one model.

    Where several equivalent formulations exist (the frame a leg Jacobian is inverted in, AD
    versus a closed form, ...), each is built and the one with the fewest instructions kept;
    ``choices`` records them. Fused functions (``all_terms``, ``contact_terms_<set>``) reuse the
    kept formulation of each function they fuse (``fusions``: fused name -> parts).
    """

    def __init__(self, model: Model, use_cse: bool = True, with_chidot: bool = False):
        self.model = axial_origins(model)
        self.tree = build_tree(self.model)
        self.use_cse = use_cse
        self.with_chidot = with_chidot
        self.specs: list[FunctionSpec] = []
        self.choices: dict[str, Choice] = {}
        self.built: dict[str, Built] = {}
        self.fusions: dict[str, list[str]] = {}
        self.timings: dict[str, float] = {}

    # ---- helpers
    def _function(self, name, inputs, outputs) -> ca.Function:
        in_names = [n for n, _ in inputs]
        out_names = [n for n, _ in outputs]
        outs = [x for _, x in outputs]
        if self.use_cse:
            outs = ca.cse(outs)
        return ca.Function(name, [x for _, x in inputs], outs, in_names, out_names)

    def _args(self, velocity) -> Args:
        """Fresh inputs: q, and the second input ``velocity = (name, length)`` if given."""
        q = ca.SX.sym("q", NQ)
        kin = Kinematics(self.model, self.tree, q)
        if velocity is None:
            return Args(q, kin)
        name, n = velocity
        return Args(q, kin, ca.SX.sym(name, n), name)

    def _add(self, name, module, doc, kind, candidates, velocity=None,
             contact_set=None) -> ca.Function:
        """Build every candidate ``label -> Term`` on fresh inputs; keep the smallest."""
        built = {}
        for label, term in candidates.items():
            args = self._args(velocity)
            outputs = term(args)
            built[label] = (self._function(name, args.inputs, outputs), args.inputs, outputs)
        kept = min(built, key=lambda k: built[k][0].n_instructions())
        if len(built) > 1:
            self.choices[name] = Choice(kept, {k: b[0].n_instructions() for k, b in built.items()})
        self.built[name] = Built(velocity, candidates, kept)
        f, inputs, outputs = built[kept]
        self.specs.append(
            FunctionSpec(name, module, doc, kind, contact_set, f,
                         [n for n, _ in inputs], [n for n, _ in outputs])
        )
        return f

    def _fuse(self, name, module, doc, kind, parts, contact_set=None) -> ca.Function:
        """One function with the outputs of the already built functions ``parts``, in order,
        each by the formulation its own function kept, on one expression graph: the joints'
        sines and cosines, the rotations and whatever else the terms share (through the
        ``Kinematics`` caches, then ``ca.cse`` over all outputs) are computed once."""
        velocities = {self.built[p].velocity for p in parts} - {None}
        if len(velocities) > 1:
            raise ValueError(f"{name}: the fused functions disagree on their second input "
                             f"{sorted(velocities)}")
        terms = [self.built[p].candidates[self.built[p].kept] for p in parts]

        def fused(args):
            outputs = [out for term in terms for out in term(args)]
            names = [n for n, _ in outputs]
            if len(set(names)) != len(names):
                raise ValueError(f"{name}: fused outputs share a name: {names}")
            return outputs

        self.fusions[name] = list(parts)
        return self._add(name, module, doc, kind, {"fused": fused}, next(iter(velocities), None),
                         contact_set)

    # ---- dynamics
    def mass_matrix(self):
        def make(algorithm):
            return lambda a: [("m", sparse(algorithm(a.kin), NV, NV))]

        return self._add("mass_matrix", "dynamics",
                         "Joint-space inertia matrix M(q) (18 x 18, symmetric).",
                         "mass_matrix", {"crba": make(crba), "crba_floating": make(crba_floating)})

    def nonlinear_effects(self):
        def make(com_form):
            return lambda a: [("h", vector(rnea(a.kin, a.vl, self.model.gravity, com_form)))]

        return self._add(
            "nonlinear_effects", "dynamics",
            "Nonlinear effects h(q, v) = V(q, v) + G(q) (18): Coriolis, centrifugal and gravity "
            "generalized forces, the inverse dynamics at zero acceleration.",
            "nonlinear_effects",
            {"rnea": make(False), "rnea about the centres of mass": make(True)}, ("v", NV))

    def gravity(self):
        def static(a):
            return [("g", vector(rnea_static(a.kin, self.model.gravity)))]

        def full(a):
            return [("g", vector(rnea(a.kin, [0.0] * NV, self.model.gravity)))]

        return self._add("gravity", "dynamics", "Generalized gravity forces G(q) (18).",
                         "gravity", {"rnea_static": static, "rnea": full})

    def all_terms(self):
        parts = ["mass_matrix", "nonlinear_effects", "foot_positions", "foot_jacobians",
                 "leg_jacobian_determinants"]
        return self._fuse(
            "all_terms", "dynamics",
            "M(q) (18 x 18), h(q, v) (18), the world foot positions (3 x 4), the world-frame foot "
            "Jacobians (12 x 18) and det J_L,j (4) in one function, each joint's sine and cosine "
            "computed once for all of them: equal to `mass_matrix`, `nonlinear_effects`, "
            "`foot_positions`, `foot_jacobians` and `leg_jacobian_determinants`, whose "
            "formulations it reuses.",
            "all_terms", parts)

    # ---- kinematics
    def foot_positions(self):
        def make(a):
            P = {(r, l): x for l in range(N_LEGS) for r, x in enumerate(a.kin.foot_position(l))}
            return [("p", sparse(P, 3, N_LEGS))]

        return self._add(
            "foot_positions", "kinematics",
            "World positions of the feet (3 x 4, column j = leg j in the order LF, RF, LH, RH).",
            "foot_positions", {"fk": make})

    def _jacobian_entries(self, kin):
        J = {}
        for l in range(N_LEGS):
            for c, col in kin.foot_jacobian(l).items():
                for r in range(3):
                    J[(3 * l + r, c)] = col[r]
        return J

    def foot_jacobians(self):
        def make(a):
            return [("j", sparse(self._jacobian_entries(a.kin), 3 * N_LEGS, NV))]

        return self._add(
            "foot_jacobians", "kinematics",
            "World-frame foot-tip velocity Jacobians (12 x 18; rows 3j..3j+3 = leg j).",
            "foot_jacobians", {"fk": make})

    def foot_jdot_v(self):
        def recursive(a):
            vl = a.vl
            out = [x for l in range(N_LEGS) for x in a.kin.foot_acceleration(l, vl, None)]
            return [("jdot_v", vector(out))]

        def jtimes(a):
            J = sparse(self._jacobian_entries(a.kin), 3 * N_LEGS, NV)
            return [("jdot_v", ca.jtimes(ca.mtimes(J, a.v), a.q, a.v))]

        return self._add(
            "foot_jdot_v", "kinematics",
            "Jdot(q, v) v (12): the world-frame classical acceleration of each foot tip at zero "
            "joint acceleration (rows 3j..3j+3 = leg j).",
            "foot_jdot_v", {"recursive": recursive, "jtimes": jtimes}, ("v", NV))

    def leg_jacobian_determinants(self):
        def make(frame):
            def term(a):
                dets = []
                for l in range(N_LEGS):
                    JL = a.kin.leg(l).jacobian(frame)
                    dets.append(det_from_adjugate(JL, adjugate(JL)))
                return [("det", vector(dets))]

            return term

        return self._add(
            "leg_jacobian_determinants", "kinematics",
            "det J_L,j (4): the determinant of each leg's 3 x 3 foot Jacobian with respect to its "
            "own joints (frame invariant); zero with the knee straight, where chi does not exist.",
            "leg_jacobian_determinants", {f"frame {f}": make(f) for f in LEG_FRAMES})

    # ---- contact
    @staticmethod
    def independent(bits):
        """Coordinate of each independent coordinate: body 0..5 then the swing legs' joints."""
        cols = list(range(N_BASE))
        for l in range(N_LEGS):
            if not bits >> l & 1:
                cols.extend(leg_coordinates(l))
        return cols

    @staticmethod
    def _frame_jacobian(kin, l, frame):
        """(G_f, J_f) = R_f^T [J_b | J_L]: leg l's foot Jacobian in its frame f (3 x 6, 3 x 3).

        R_f^T J_b = [R_f^T | t_f x d_f]: t_f the root joints' axes and d_f the foot's offset
        from the body origin, both in frame f.
        """
        leg = kin.leg(l)
        Rt = sp.transpose(leg.world_rotation(frame))
        d = leg.offset(frame)
        cols = {c: sp.column(Rt, c) for c in range(3)}
        for i, t in kin.base_axes_body().items():
            cols[i] = sp.cross(leg.to_frame(t, BODY, frame), d)
        G = tuple(tuple(cols[c][r] for c in range(N_BASE)) for r in range(3))
        return G, leg.jacobian(frame)

    def _stance_blocks(self, kin, bits, layout):
        """Per stance leg: (adj, k, F) with k = -1/det J_f and F = -J_L^-1 J_b (3 x 6 rows).

        ``layout = (f, g)``: J_L,world = R_f J_f with J_f the leg Jacobian in leg frame f, so
        J_L,world^-1 = adj(J_f) R_f^T / det J_f and F = k adj(J_f) G_f with G_f = R_f^T J_b.
        The adjugate and determinant are taken in leg frame g >= f, where J is sparser:
        J_f = Q J_g with Q the rotation from g to f gives adj(J_f) = adj(J_g) Q^T. Each leg's
        block is built once per expression graph (cached on ``kin``), so the terms of a fused
        function share it.
        """
        f, g = layout

        def block(l):
            leg = kin.leg(l)
            G, _ = self._frame_jacobian(kin, l, f)
            Jg = leg.jacobian(g)
            adj_g = adjugate(Jg)
            k = -1.0 / det_from_adjugate(Jg, adj_g)
            adj = tuple(leg.to_frame(row, g, f) for row in adj_g)
            F = [[sp.mul(k, sp.add(*(sp.mul(adj[r][m], G[m][c]) for m in range(3))))
                  for c in range(N_BASE)] for r in range(3)]
            return adj, k, F

        return {l: kin._cached(("stance", l, layout), lambda: block(l))
                for l in range(N_LEGS) if bits >> l & 1}

    def _chi_entries(self, bits, blocks):
        ind = self.independent(bits)
        C = {}
        for col, i in enumerate(ind):
            C[(i, col)] = 1.0
        for l, (_, _, F) in blocks.items():
            for r, i in enumerate(leg_coordinates(l)):
                for c in range(N_BASE):
                    C[(i, c)] = F[r][c]
        return C

    def _qd(self, bits, blocks, v_ind):
        """qd = chi v_ind, as a list of 18 scalars."""
        qd = [0.0] * NV
        for col, i in enumerate(self.independent(bits)):
            qd[i] = v_ind[col]
        for l, (_, _, F) in blocks.items():
            for r, i in enumerate(leg_coordinates(l)):
                qd[i] = sp.add(*(sp.mul(F[r][c], v_ind[c]) for c in range(N_BASE)))
        return qd

    @staticmethod
    def _layout_label(layout):
        f, g = layout
        return f"frame {f}" if f == g else f"frame {f}, adj in {g}"

    def chi(self, bits, layouts):
        n_ind = len(self.independent(bits))

        def make(layout):
            def term(a):
                C = self._chi_entries(bits, self._stance_blocks(a.kin, bits, layout))
                return [("chi", sparse(C, NV, n_ind))]

            return term

        return self._add(
            f"chi_{contact_set_name(bits)}", "contact",
            f"chi(q) for {contact_set_label(bits)} (18 x {n_ind}): qd = chi qd_ind, with "
            "qd_ind = [body; swing legs' joints].",
            "chi", {self._layout_label(x): make(x) for x in layouts}, contact_set=bits)

    def chidot_v(self, bits, layouts):
        n_ind = len(self.independent(bits))

        def make(layout):
            def term(a):
                blocks = self._stance_blocks(a.kin, bits, layout)
                qd = self._qd(bits, blocks, a.vl)
                out = [0.0] * NV
                for l, (adj, k, _) in blocks.items():
                    # Jdot qd of a foot that does not move, in frame f; chidot_v = -J_L^-1 Jdot qd
                    acc = a.kin.foot_acceleration(l, qd, layout[0], contact=True)
                    for r, i in enumerate(leg_coordinates(l)):
                        out[i] = sp.mul(k, sp.dot(adj[r], acc))
                return [("chidot_v", vector(out, NV))]

            return term

        return self._add(
            f"chidot_v_{contact_set_name(bits)}", "contact",
            f"chidot(q, chi v_ind) v_ind for {contact_set_label(bits)} (18): the velocity term "
            "of qdd = chi qdd_ind + chidot qd_ind (non-zero on the stance legs' rows only).",
            "chidot_v", {self._layout_label(x): make(x) for x in layouts}, ("v_ind", n_ind),
            contact_set=bits)

    def chidot(self, bits, layouts, methods=("ad", "closed")):
        n_ind = len(self.independent(bits))

        def ad(layout):
            def term(a):
                blocks = self._stance_blocks(a.kin, bits, layout)
                qd = ca.vertcat(*[_sx(x) for x in self._qd(bits, blocks, a.vl)])
                C = {}
                for l, (_, _, F) in blocks.items():
                    Fd = ca.jtimes(_matrix(F), a.q, qd)
                    for r, i in enumerate(leg_coordinates(l)):
                        for c in range(N_BASE):
                            C[(i, c)] = Fd[r, c]
                return [("chidot", sparse(C, NV, n_ind))]

            return term

        def closed(layout):
            # In leg frame f: J_w = R_f [G_f | J_f] with G_f = R_f^T J_b, so
            # Jdot_w [1; F] = R_f (omega_f x (G_f + J_f F) + (d/dt [G_f | J_f]) [1; F]) and the
            # first term is zero (G_f + J_f F = 0): d/dt chi_j = k adj_f (Gdot_f + Jdot_f F).
            def term(a):
                blocks = self._stance_blocks(a.kin, bits, layout)
                qd = ca.vertcat(*[_sx(x) for x in self._qd(bits, blocks, a.vl)])
                C = {}
                for l, (adj, k, F) in blocks.items():
                    G, JL = self._frame_jacobian(a.kin, l, layout[0])
                    Jd = ca.jtimes(ca.horzcat(_matrix(G), _matrix(JL)), a.q, qd)
                    M = Jd[:, :N_BASE] + ca.mtimes(Jd[:, N_BASE:], _matrix(F))
                    Kd = ca.mtimes(_matrix(adj), M) * _sx(k)
                    for r, i in enumerate(leg_coordinates(l)):
                        for c in range(N_BASE):
                            C[(i, c)] = Kd[r, c]
                return [("chidot", sparse(C, NV, n_ind))]

            return term

        candidates = {}
        for method, make in (("ad", ad), ("closed", closed)):
            if method not in methods:
                continue
            for x in layouts:
                candidates[f"{method}, {self._layout_label(x)}"] = make(x)
        return self._add(
            f"chidot_{contact_set_name(bits)}", "contact",
            f"chidot(q, chi v_ind) for {contact_set_label(bits)} (18 x {n_ind}): the time "
            "derivative of chi along qd = chi v_ind (non-zero on the stance legs' rows, body "
            "columns).",
            "chidot", candidates, ("v_ind", n_ind), contact_set=bits)

    def contact_terms(self, bits):
        name = contact_set_name(bits)
        n_ind = len(self.independent(bits))
        return self._fuse(
            f"contact_terms_{name}", "contact",
            f"chi(q) (18 x {n_ind}) and chidot(q, chi v_ind) v_ind (18) for "
            f"{contact_set_label(bits)} in one function"
            + (", sharing the stance legs' Jacobian inverses and each joint's sine and cosine"
               if bits else "")
            + ": equal to `chi` and `chidot_v`, whose formulations (leg frames) it reuses.",
            "contact_terms", [f"chi_{name}", f"chidot_v_{name}"], contact_set=bits)

    def tick_terms(self, bits):
        """Everything one control tick asks of the dynamics for a contact set, from (q, v): the
        outputs of ``all_terms`` and of ``contact_terms_<set>`` on one expression graph, with
        v_ind taken from v (the body rates, then the swing legs' joint rates, as the controller
        takes it). What the two share (each joint's sine and cosine, the body rotation, the leg
        rotations and levers that both the world-frame foot Jacobians and the stance legs'
        Jacobian inverses are built from) is then computed once instead of once per call."""
        name = contact_set_name(bits)
        n_ind = len(self.independent(bits))
        ind = self.independent(bits)
        parts = ["all_terms", f"contact_terms_{name}"]
        whole = [self.built[p].candidates[self.built[p].kept] for p in self.fusions["all_terms"]]
        contact = [self.built[p].candidates[self.built[p].kept]
                   for p in self.fusions[f"contact_terms_{name}"]]

        def fused(a):
            outputs = [out for term in whole for out in term(a)]
            # The contact terms read v_ind: the same SX elements of v, so the graph is shared.
            sub = Args(a.q, a.kin, ca.vertcat(*[a.v[i] for i in ind]), "v_ind")
            outputs += [out for term in contact for out in term(sub)]
            return outputs

        self.fusions[f"tick_terms_{name}"] = parts
        return self._add(
            f"tick_terms_{name}", "contact",
            f"M(q), h(q, v), the world foot positions, the world-frame foot Jacobians, det J_L,j, "
            f"chi(q) (18 x {n_ind}) and chidot(q, chi v_ind) v_ind for {contact_set_label(bits)}, "
            "with v_ind = [v_body; the swing legs' joint rates] taken from v: everything a "
            "control tick needs, in one function that computes what they share once; equal to "
            f"`all_terms(q, v)` and `contact_terms(q, v_ind)`, whose formulations it reuses.",
            "tick_terms", {"fused": fused}, ("v", NV), contact_set=bits)

    # ---- all
    def build(self) -> list[FunctionSpec]:
        """Derive everything. The contact functions' layouts (frames) are chosen on the full
        stance set, whose cost is the sum of its legs', and reused for the other sets; the
        fused functions come last, from the formulations their parts kept."""
        steps: list[tuple[str, Callable]] = [
            ("mass_matrix", self.mass_matrix),
            ("nonlinear_effects", self.nonlinear_effects),
            ("gravity", self.gravity),
            ("foot_positions", self.foot_positions),
            ("foot_jacobians", self.foot_jacobians),
            ("foot_jdot_v", self.foot_jdot_v),
            ("leg_jacobian_determinants", self.leg_jacobian_determinants),
            ("all_terms", self.all_terms),
        ]
        for label, step in steps:
            t0 = time.perf_counter()
            step()
            self.timings[label] = time.perf_counter() - t0
        full = (1 << N_LEGS) - 1
        kinds = [("chi", self.chi), ("chidot_v", self.chidot_v)]
        if self.with_chidot:
            kinds.append(("chidot", self.chidot))
        for kind, make in kinds:
            t0 = time.perf_counter()
            make(full, LAYOUTS)
            kept = self.choices[f"{kind}_{contact_set_name(full)}"].kept
            layout = next(x for x in LAYOUTS if kept.endswith(self._layout_label(x)))
            method = kept.split(",")[0] if kind == "chidot" else None
            for bits in range(full):
                if kind == "chidot":
                    make(bits, [layout], (method,))
                else:
                    make(bits, [layout])
            self.timings[kind] = time.perf_counter() - t0
        t0 = time.perf_counter()
        for bits in range(full + 1):
            self.contact_terms(bits)
        self.timings["contact_terms"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        for bits in range(full + 1):
            self.tick_terms(bits)
        self.timings["tick_terms"] = time.perf_counter() - t0
        kind_order = {"chi": 0, "chidot_v": 1, "chidot": 2, "contact_terms": 3, "tick_terms": 4}
        self.specs.sort(key=lambda s: (s.contact_set is not None, s.contact_set or 0,
                                       kind_order.get(s.kind, 0)))
        return self.specs

#: (frame of J_b and of the result, frame of the adjugate) per leg. Taking the adjugate in an
#: outer frame (g > f) was tried too and never paid for the rotation back for this model.
LAYOUTS = tuple((f, f) for f in LEG_FRAMES)


def derive(model: Model, use_cse: bool = True, with_chidot: bool = False) -> Derivation:
    """Derive every function of the IR; returns the Derivation (``.specs``, ``.choices``).

    ``with_chidot``: also the ``chidot_<set>`` matrices. Nothing in quadbal calls them (the
    controller needs chidot v_ind only), and they were about 28 % of the generated lines, so the
    default build leaves them out (``derive --with-chidot`` puts them in)."""
    d = Derivation(model, use_cse=use_cse, with_chidot=with_chidot)
    d.build()
    return d
