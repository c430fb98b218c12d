"""Symbolic derivation of the quadruped's dynamics, kinematics and contact maps (CasADi SX).

The robot is the kinematic tree of SPEC section 2: a root chain of six joints (prismatic x, y, z
along the world axes, then revolute z, y, x: yaw, pitch, roll, so R = Rz Ry Rx) with massless
links between them, the body on the last one (RX), and four 3-joint legs (LF, RF, LH, RH; HAA,
HFE, KFE). q = v-integrable coordinates of that tree, qd = dq/dt.

Everything is derived with recursive algorithms on spatial algebra (``spatial.py``), never by
differentiating a Lagrangian:

* ``M(q)``: composite rigid body algorithm (CRBA);
* ``h(q, v) = V + G``: recursive Newton-Euler (RNEA) with qdd = 0, gravity as a fictitious
  upward acceleration of the root; ``G(q)``: the same with v = 0;
* foot positions and world-frame foot Jacobians: forward kinematics;
* ``Jdot v``: a recursive velocity/acceleration pass (or forward AD, whichever is smaller);
* per contact set, ``chi``, ``chidot v_ind`` and ``chidot`` from SPEC section 3, with the leg
  Jacobian inverted through its adjugate and determinant.

Each joint's sine and cosine are computed once per function and reused; model parameters are
Python floats and fold into the expressions; structural zeros are left out of the outputs'
sparsity.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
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


def build_tree(model: Model) -> list[Joint]:
    """The 18 joints in coordinate order: PX PY PZ RZ RY RX, then per leg HAA HFE KFE."""
    tree = []
    for i, name in enumerate(BASE_NAMES):
        axis = E[i % 3] if i < 3 else E[2 - (i - 3)]
        inertia = sp.ZERO_INERTIA
        if name == "RX":
            b = model.body.inertial
            inertia = Inertia.from_com(b.mass, b.com, b.inertia)
        tree.append(Joint(name, i - 1, i >= 3, axis, sp.ZERO3, inertia))
    for l, leg in enumerate(model.legs):
        for j in range(JOINTS_PER_LEG):
            link = leg.links[j]
            parent = N_BASE - 1 if j == 0 else len(tree) - 1
            inertia = Inertia.from_com(link.mass, link.com, link.inertia)
            if link.mass == 0.0:
                inertia = sp.ZERO_INERTIA
            tree.append(
                Joint(
                    f"{leg.name}_{JOINT_NAMES[j]}",
                    parent,
                    True,
                    tuple(float(x) for x in leg.axes[j]),
                    tuple(float(x) for x in leg.origins[j]),
                    inertia,
                    l,
                )
            )
    return tree


def aligned_axis(axis) -> tuple:
    """(k, sign) if ``axis`` is +-e_k exactly, else (None, 0)."""
    for k in range(3):
        if all((axis[i] == 0.0) if i != k else abs(axis[i]) == 1.0 for i in range(3)):
            return k, (1.0 if axis[k] > 0 else -1.0)
    return None, 0.0


def leg_coordinates(leg: int) -> list[int]:
    return [N_BASE + JOINTS_PER_LEG * leg + j for j in range(JOINTS_PER_LEG)]


class Kinematics:
    """The q-dependent joint transforms of one function's expression graph (sin/cos once)."""

    def __init__(self, model: Model, tree: list[Joint], q: ca.SX):
        self.model = model
        self.tree = tree
        self.q = [q[i] for i in range(NQ)]
        self.X: list[Transform] = []
        self.cs: dict[int, tuple] = {}
        for i, jt in enumerate(tree):
            if jt.revolute:
                c, s = ca.cos(self.q[i]), ca.sin(self.q[i])
                self.cs[i] = (c, s)
                k, sign = aligned_axis(jt.axis)
                cs = None if k is None else (c, s if sign > 0 else -s)
                self.X.append(Transform(sp.rotation(jt.axis, c, s), jt.origin, k, cs))
            else:
                self.X.append(Transform(sp.IDENTITY3, sp.vadd(jt.origin, sp.vscale(self.q[i], jt.axis))))
        self._world = None

    # ---- subspaces
    def S(self, i: int, qd: sp.Scalar = 1.0) -> Motion:
        jt = self.tree[i]
        a = sp.vscale(qd, jt.axis) if not isinstance(qd, float) else sp.vscale(qd, jt.axis)
        return Motion(a, sp.ZERO3) if jt.revolute else Motion(sp.ZERO3, a)

    def S_dot_force(self, i: int, f: Force) -> sp.Scalar:
        jt = self.tree[i]
        return sp.dot(jt.axis, f.n if jt.revolute else f.f)

    def children(self, i: int) -> list[int]:
        return [k for k, jt in enumerate(self.tree) if jt.parent == i]

    # ---- world-frame kinematics, relative to the body origin
    def world(self):
        """World rotation of every joint frame and its origin relative to the body origin.

        Returns ``(Rw, d)``: ``Rw[i]`` the world orientation of frame i, ``d[i]`` the world-frame
        vector from the body origin (the point of the rotational root joints) to frame i's
        origin (zero for the root chain).
        """
        if self._world is None:
            Rw, d = [], []
            for i, jt in enumerate(self.tree):
                if jt.parent < 0:
                    Rp, dp = sp.IDENTITY3, sp.ZERO3
                else:
                    Rp, dp = Rw[jt.parent], d[jt.parent]
                X = self.X[i]
                Rw.append(sp.matmul(Rp, X.R) if jt.revolute else Rp)
                d.append(sp.vadd(dp, sp.matvec(Rp, jt.origin)) if jt.leg is not None else sp.ZERO3)
            self._world = (Rw, d)
        return self._world

    def world_axis(self, i: int) -> sp.Vec3:
        """The world direction of joint i's axis (computed with the parent's rotation)."""
        Rw, _ = self.world()
        jt = self.tree[i]
        Rp = sp.IDENTITY3 if jt.parent < 0 else Rw[jt.parent]
        return sp.matvec(Rp, jt.axis)

    def chain(self, i: int) -> list[int]:
        out = []
        while i >= 0:
            out.append(i)
            i = self.tree[i].parent
        return out[::-1]

    def foot_offset(self, leg: int) -> sp.Vec3:
        """World vector from the body origin to the foot of ``leg``."""
        Rw, d = self.world()
        k = leg_coordinates(leg)[-1]
        return sp.vadd(d[k], sp.matvec(Rw[k], self.model.legs[leg].foot))

    def foot_position(self, leg: int) -> sp.Vec3:
        return sp.vadd(self.q[0:3], self.foot_offset(leg))

    def foot_jacobian(self, leg: int) -> dict[int, sp.Vec3]:
        """Columns (coordinate -> world 3-vector) of the foot-tip velocity Jacobian."""
        _, d = self.world()
        df = self.foot_offset(leg)
        cols = {}
        for i in self.chain(leg_coordinates(leg)[-1]):
            jt = self.tree[i]
            a = self.world_axis(i)
            cols[i] = sp.cross(a, sp.vsub(df, d[i])) if jt.revolute else a
        return cols


# ------------------------------------------------------------------------------- the algorithms


def rnea(kin: Kinematics, v: list | None, gravity: float) -> list:
    """Inverse dynamics with qdd = 0: tau = V(q, v) + G(q) (v=None: G only)."""
    tree = kin.tree
    n = len(tree)
    vel: list[Motion] = [None] * n
    acc: list[Motion] = [None] * n
    f: list[Force] = [None] * n
    a0 = Motion(sp.ZERO3, (0.0, 0.0, gravity))
    for i, jt in enumerate(tree):
        X = kin.X[i]
        if jt.parent < 0:
            vp, ap = sp.ZERO_MOTION, a0
        else:
            vp, ap = vel[jt.parent], acc[jt.parent]
        if v is None:
            vel[i] = sp.ZERO_MOTION
            acc[i] = X.motion_to_child(ap)
        else:
            Sq = kin.S(i, v[i])
            vel[i] = X.motion_to_child(vp) + Sq
            acc[i] = X.motion_to_child(ap) + vel[i].cross_motion(Sq)
        I = jt.inertia
        if I.is_zero():
            f[i] = sp.ZERO_FORCE
        else:
            f[i] = I.apply(acc[i])
            if v is not None:
                f[i] = f[i] + vel[i].cross_force(I.apply(vel[i]))
    tau = [None] * n
    for i in reversed(range(n)):
        jt = tree[i]
        tau[i] = kin.S_dot_force(i, f[i])
        if jt.parent >= 0:
            f[jt.parent] = f[jt.parent] + kin.X[i].force_to_parent(f[i])
    return tau


def crba(kin: Kinematics) -> dict:
    """Joint-space inertia matrix, as {(row, col): entry} for row <= col... and mirrored."""
    tree = kin.tree
    n = len(tree)
    Ic = [jt.inertia for jt in tree]
    for i in reversed(range(n)):
        p = tree[i].parent
        if p >= 0 and not Ic[i].is_zero():
            Ic[p] = Ic[p] + kin.X[i].inertia_to_parent(Ic[i])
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


def foot_jdot_v_recursive(kin: Kinematics, leg: int, v: list) -> sp.Vec3:
    """Classical foot acceleration at qdd = 0 (world frame), by a recursive pass.

    Angular velocity and acceleration of each link, and the acceleration of each frame origin,
    propagated from the root in world coordinates (no point velocities are needed).
    """
    Rw, d = kin.world()
    w = sp.ZERO3
    wd = sp.ZERO3
    acc = sp.ZERO3  # acceleration of the current frame origin (the root chain: qdd = 0)
    prev = None
    chain = kin.chain(leg_coordinates(leg)[-1])
    for i in chain:
        jt = kin.tree[i]
        if jt.leg is not None:
            Rp = Rw[jt.parent]
            r = sp.matvec(Rp, jt.origin)
            acc = _point_acc(acc, w, wd, r)
        if jt.revolute:
            a = sp.vscale(v[i], kin.world_axis(i))
            wd = sp.vadd(wd, sp.cross(w, a))
            w = sp.vadd(w, a)
    k = chain[-1]
    r = sp.matvec(Rw[k], kin.model.legs[leg].foot)
    return _point_acc(acc, w, wd, r)


def _point_acc(acc, w, wd, r):
    return sp.vadd(acc, sp.vadd(sp.cross(wd, r), sp.cross(w, sp.cross(w, r))))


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
        return sp._sub(sp.mul(m[r[0]][c[0]], m[r[1]][c[1]]), sp.mul(m[r[0]][c[1]], m[r[1]][c[0]]))

    C = [[cof(i, j) if (i + j) % 2 == 0 else None for j in range(3)] for i in range(3)]
    for i in range(3):
        for j in range(3):
            if C[i][j] is None:
                r = [k for k in range(3) if k != i]
                c = [k for k in range(3) if k != j]
                # (-1)^(i+j) minor, written as a difference in the other order (no negation)
                C[i][j] = sp._sub(sp.mul(m[r[0]][c[1]], m[r[1]][c[0]]), sp.mul(m[r[0]][c[0]], m[r[1]][c[1]]))
    return tuple(tuple(C[j][i] for j in range(3)) for i in range(3))


def det_from_adjugate(m, adj) -> sp.Scalar:
    """det m = sum_k m[0][k] adj[k][0]."""
    return sp.add(*(sp.mul(m[0][k], adj[k][0]) for k in range(3)))


class Derivation:
    """Builds all functions of the IR for one model."""

    def __init__(self, model: Model, use_cse: bool = True):
        self.model = model
        self.tree = build_tree(model)
        self.use_cse = use_cse
        self.specs: list[FunctionSpec] = []
        self.timings: dict[str, float] = {}

    # ---- helpers
    def _fn(self, name, module, doc, kind, inputs, outputs, contact_set=None):
        in_names = [n for n, _ in inputs]
        out_names = [n for n, _ in outputs]
        outs = [x for _, x in outputs]
        if self.use_cse:
            outs = ca.cse(outs)
        f = ca.Function(name, [x for _, x in inputs], outs, in_names, out_names)
        self.specs.append(FunctionSpec(name, module, doc, kind, contact_set, f, in_names, out_names))
        return f

    def _q(self):
        q = ca.SX.sym("q", NQ)
        return q, Kinematics(self.model, self.tree, q)

    # ---- dynamics
    def mass_matrix(self):
        q, kin = self._q()
        M = crba(kin)
        return self._fn(
            "mass_matrix",
            "dynamics",
            "Joint-space inertia matrix M(q) (18 x 18, symmetric).",
            "mass_matrix",
            [("q", q)],
            [("m", sparse(M, NV, NV))],
        )

    def nonlinear_effects(self):
        q, kin = self._q()
        v = ca.SX.sym("v", NV)
        tau = rnea(kin, [v[i] for i in range(NV)], self.model.gravity)
        return self._fn(
            "nonlinear_effects",
            "dynamics",
            "Nonlinear effects h(q, v) = V(q, v) + G(q): Coriolis, centrifugal and gravity "
            "generalized forces (18), i.e. the inverse dynamics at zero acceleration.",
            "nonlinear_effects",
            [("q", q), ("v", v)],
            [("h", vector(tau))],
        )

    def gravity(self):
        q, kin = self._q()
        tau = rnea(kin, None, self.model.gravity)
        return self._fn(
            "gravity",
            "dynamics",
            "Generalized gravity forces G(q) (18).",
            "gravity",
            [("q", q)],
            [("g", vector(tau))],
        )

    # ---- kinematics
    def foot_positions(self):
        q, kin = self._q()
        P = {}
        for l in range(N_LEGS):
            for r, x in enumerate(kin.foot_position(l)):
                P[(r, l)] = x
        return self._fn(
            "foot_positions",
            "kinematics",
            "World positions of the feet (3 x 4, column j = leg j in the order LF, RF, LH, RH).",
            "foot_positions",
            [("q", q)],
            [("p", sparse(P, 3, N_LEGS))],
        )

    def foot_jacobians(self):
        q, kin = self._q()
        J = {}
        for l in range(N_LEGS):
            for c, col in kin.foot_jacobian(l).items():
                for r in range(3):
                    J[(3 * l + r, c)] = col[r]
        return self._fn(
            "foot_jacobians",
            "kinematics",
            "World-frame foot-tip velocity Jacobians (12 x 18; rows 3j..3j+3 = leg j).",
            "foot_jacobians",
            [("q", q)],
            [("j", sparse(J, 3 * N_LEGS, NV))],
        )

    def foot_jdot_v(self):
        q, kin = self._q()
        v = ca.SX.sym("v", NV)
        vl = [v[i] for i in range(NV)]
        out = []
        for l in range(N_LEGS):
            out.extend(foot_jdot_v_recursive(kin, l, vl))
        return self._fn(
            "foot_jdot_v",
            "kinematics",
            "Jdot(q, v) v (12): the world-frame classical acceleration of each foot tip at zero "
            "joint acceleration (rows 3j..3j+3 = leg j).",
            "foot_jdot_v",
            [("q", q), ("v", v)],
            [("jdot_v", vector(out))],
        )

    def leg_jacobian_determinants(self):
        q, kin = self._q()
        dets = []
        for l in range(N_LEGS):
            JL = self._leg_block(kin, l)
            dets.append(det_from_adjugate(JL, adjugate(JL)))
        return self._fn(
            "leg_jacobian_determinants",
            "kinematics",
            "det J_L,j (4): the determinant of each leg's 3 x 3 foot Jacobian with respect to its "
            "own joints; zero with the knee straight (the leg is then singular).",
            "leg_jacobian_determinants",
            [("q", q)],
            [("det", vector(dets))],
        )

    def _leg_block(self, kin, l):
        cols = kin.foot_jacobian(l)
        idx = leg_coordinates(l)
        return tuple(tuple(cols[idx[c]][r] for c in range(3)) for r in range(3))

    # ---- contact
    def _chi_blocks(self, kin, bits):
        """Per stance leg: (adj J_L, det J_L, F = -J_L^-1 J_b as 3 x 6 rows)."""
        out = {}
        for l in range(N_LEGS):
            if not bits >> l & 1:
                continue
            cols = kin.foot_jacobian(l)
            idx = leg_coordinates(l)
            JL = tuple(tuple(cols[idx[c]][r] for c in range(3)) for r in range(3))
            adj = adjugate(JL)
            det = det_from_adjugate(JL, adj)
            k = -1.0 / det
            F = []
            for r in range(3):
                row = []
                for c in range(N_BASE):
                    row.append(sp.mul(k, sp.add(*(sp.mul(adj[r][m], cols[c][m]) for m in range(3)))))
                F.append(row)
            out[l] = (adj, det, k, F)
        return out

    @staticmethod
    def independent(bits):
        """Column of each independent coordinate: body 0..5 then the swing legs' joints."""
        cols = list(range(N_BASE))
        for l in range(N_LEGS):
            if not bits >> l & 1:
                cols.extend(leg_coordinates(l))
        return cols

    def chi(self, bits):
        q, kin = self._q()
        ind = self.independent(bits)
        blocks = self._chi_blocks(kin, bits)
        C = self._chi_entries(bits, blocks)
        return self._fn(
            f"chi_{contact_set_name(bits)}",
            "contact",
            f"chi(q) for {contact_set_label(bits)}: qd = chi qd_ind (18 x {len(ind)}).",
            "chi",
            [("q", q)],
            [("chi", sparse(C, NV, len(ind)))],
            contact_set=bits,
        )

    def _chi_entries(self, bits, blocks):
        ind = self.independent(bits)
        C = {}
        for c in range(N_BASE):
            C[(c, c)] = 1.0
        for col, i in enumerate(ind):
            if i >= N_BASE:
                C[(i, col)] = 1.0
        for l, (_, _, _, F) in blocks.items():
            for r, i in enumerate(leg_coordinates(l)):
                for c in range(N_BASE):
                    C[(i, c)] = F[r][c]
        return C

    def _qd(self, bits, blocks, v_ind):
        """qd = chi v_ind, as a list of 18 scalars."""
        ind = self.independent(bits)
        qd = [0.0] * NV
        for col, i in enumerate(ind):
            qd[i] = v_ind[col]
        for l, (_, _, _, F) in blocks.items():
            for r, i in enumerate(leg_coordinates(l)):
                qd[i] = sp.add(*(sp.mul(F[r][c], v_ind[c]) for c in range(N_BASE)))
        return qd

    def chidot_v(self, bits):
        q, kin = self._q()
        ind = self.independent(bits)
        v = ca.SX.sym("v_ind", len(ind))
        vl = [v[i] for i in range(len(ind))]
        blocks = self._chi_blocks(kin, bits)
        qd = self._qd(bits, blocks, vl)
        out = [0.0] * NV
        for l, (adj, det, k, F) in blocks.items():
            a = foot_jdot_v_recursive(kin, l, qd)
            for r, i in enumerate(leg_coordinates(l)):
                out[i] = sp.mul(k, sp.dot(adj[r], a))
        return self._fn(
            f"chidot_v_{contact_set_name(bits)}",
            "contact",
            f"chidot(q, chi v_ind) v_ind for {contact_set_label(bits)} (18): the velocity-product "
            "term of qdd = chi qdd_ind + chidot qd_ind.",
            "chidot_v",
            [("q", q), ("v_ind", v)],
            [("chidot_v", vector(out, NV))],
            contact_set=bits,
        )

    def chidot(self, bits):
        q, kin = self._q()
        ind = self.independent(bits)
        v = ca.SX.sym("v_ind", len(ind))
        vl = [v[i] for i in range(len(ind))]
        blocks = self._chi_blocks(kin, bits)
        qd = self._qd(bits, blocks, vl)
        C = {}
        qd_sx = ca.vertcat(*[x if isinstance(x, ca.SX) else ca.SX(x) for x in qd])
        for l, (_, _, _, F) in blocks.items():
            Fm = ca.vertcat(*[ca.horzcat(*[x if isinstance(x, ca.SX) else ca.SX(x) for x in row]) for row in F])
            Fd = ca.jtimes(Fm, q, qd_sx)
            for r, i in enumerate(leg_coordinates(l)):
                for c in range(N_BASE):
                    C[(i, c)] = Fd[r, c]
        return self._fn(
            f"chidot_{contact_set_name(bits)}",
            "contact",
            f"chidot(q, chi v_ind) for {contact_set_label(bits)} (18 x {len(ind)}): the time "
            "derivative of chi along qd = chi v_ind.",
            "chidot",
            [("q", q), ("v_ind", v)],
            [("chidot", sparse(C, NV, len(ind)))],
            contact_set=bits,
        )

    # ---- all
    def build(self) -> list[FunctionSpec]:
        steps: list[tuple[str, Callable]] = [
            ("mass_matrix", self.mass_matrix),
            ("nonlinear_effects", self.nonlinear_effects),
            ("gravity", self.gravity),
            ("foot_positions", self.foot_positions),
            ("foot_jacobians", self.foot_jacobians),
            ("foot_jdot_v", self.foot_jdot_v),
            ("leg_jacobian_determinants", self.leg_jacobian_determinants),
        ]
        for bits in range(1 << N_LEGS):
            steps.append((f"chi_{bits}", lambda b=bits: self.chi(b)))
        for bits in range(1 << N_LEGS):
            steps.append((f"chidot_v_{bits}", lambda b=bits: self.chidot_v(b)))
        for bits in range(1 << N_LEGS):
            steps.append((f"chidot_{bits}", lambda b=bits: self.chidot(b)))
        for label, step in steps:
            t0 = time.perf_counter()
            step()
            self.timings[label] = time.perf_counter() - t0
        order = {k: i for i, k in enumerate(
            ["mass_matrix", "nonlinear_effects", "gravity", "foot_positions", "foot_jacobians",
             "foot_jdot_v", "leg_jacobian_determinants"])}
        # IR order: dynamics and kinematics first, then per contact set chi, chidot_v, chidot.
        fixed = [s for s in self.specs if s.contact_set is None]
        per_set = sorted((s for s in self.specs if s.contact_set is not None),
                         key=lambda s: (s.contact_set, ["chi", "chidot_v", "chidot"].index(s.kind)))
        fixed.sort(key=lambda s: order[s.name])
        self.specs = fixed + per_set
        return self.specs


def derive(model: Model, use_cse: bool = True) -> list[FunctionSpec]:
    return Derivation(model, use_cse=use_cse).build()
