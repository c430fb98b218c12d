"""Rigid bodies of a URDF: every link fixed to another (through any chain of fixed joints) is
merged into it, mass properties by the parallel-axis theorem with the rotations of the fixed
joints, so that what is left is one rigid body per moving joint and one for the base."""

from __future__ import annotations

from dataclasses import dataclass

from . import vec3 as v3
from .parse import Urdf, UrdfError
from .transform import Transform
from .vec3 import Mat3, Vec3


@dataclass(frozen=True)
class MassProps:
    """Mass, centre of mass, and rotational inertia about the centre of mass, in one frame."""

    mass: float
    com: Vec3
    inertia: Mat3

    def rotated(self, rotation: Mat3) -> "MassProps":
        """The same body, in a frame rotated by ``rotation.T`` (coordinates ``rotation @ x``)."""
        return MassProps(self.mass, v3.matvec(rotation, self.com),
                         v3.symmetrised(v3.congruence(rotation, self.inertia)))


@dataclass(frozen=True)
class RigidBody:
    """A link and every link fixed to it, each member's frame placed in the ``frame`` link's."""

    frame: str
    #: member link -> its frame in ``frame``'s, ``frame`` first, then outwards
    placements: dict[str, Transform]

    def merged_names(self) -> list[str]:
        """The members other than ``frame`` itself."""
        return [name for name in self.placements if name != self.frame]


def fixed_top(urdf: Urdf, link: str) -> str:
    """The highest link reached from ``link`` by going up fixed joints only."""
    joint = urdf.parent_joint(link)
    while joint is not None and joint.type == "fixed":
        link = joint.parent
        joint = urdf.parent_joint(link)
    return link


def fixed_ancestors(urdf: Urdf, link: str) -> list[str]:
    """``link`` and the links above it through fixed joints, nearest first."""
    chain = [link]
    joint = urdf.parent_joint(link)
    while joint is not None and joint.type == "fixed":
        chain.append(joint.parent)
        joint = urdf.parent_joint(joint.parent)
    return chain


def rigid_body(urdf: Urdf, frame: str) -> RigidBody:
    """The rigid body that contains link ``frame``, in ``frame``'s coordinates. Walked outwards
    from ``frame`` (down fixed joints, and up them inverted), so that the links below it get
    their placements without the round-off of an inverse."""
    placements = {frame: Transform.identity()}
    todo = [frame]
    while todo:
        link = todo.pop(0)
        up = urdf.parent_joint(link)
        steps = [(j.child, placements[link] @ j.origin) for j in urdf.child_joints(link)
                 if j.type == "fixed"]
        if up is not None and up.type == "fixed":
            steps.append((up.parent, placements[link] @ up.origin.inverse()))
        for other, placement in steps:
            if other not in placements:
                placements[other] = placement
                todo.append(other)
    return RigidBody(frame, placements)


def merged_mass(urdf: Urdf, body: RigidBody) -> MassProps:
    """Total mass, mass-weighted centre of mass and inertia about it, of all members; links
    without ``<inertial>`` are massless. Checked to be a physical rigid body."""
    parts = []
    for name, placement in body.placements.items():
        inertial = urdf.links[name].inertial
        if inertial is None:
            continue
        local = placement @ inertial.origin
        parts.append((inertial.mass, local.translation,
                      v3.congruence(local.rotation, inertial.inertia)))
    mass = v3.total(m for m, _, _ in parts)
    com = v3.ZERO
    for m, c, _ in parts:
        com = v3.add(com, v3.scale(m, c))
    com = (com[0] / mass, com[1] / mass, com[2] / mass) if mass > 0.0 else v3.ZERO
    inertia = v3.ZERO3
    for m, c, i in parts:
        d = v3.sub(c, com)
        steiner = v3.madd(v3.mscale(v3.dot(d, d), v3.IDENTITY), v3.mscale(-1.0, v3.outer(d, d)))
        inertia = v3.madd(inertia, v3.madd(i, v3.mscale(m, steiner)))
    props = MassProps(mass, com, v3.symmetrised(inertia))
    _check_physical(urdf, body, props)
    return props


def _check_physical(urdf: Urdf, body: RigidBody, props: MassProps) -> None:
    """What the model validator demands of a link: zero inertia when massless, else positive
    definite with principal moments that satisfy the triangle inequality."""
    merged = body.merged_names()
    element = f'link "{body.frame}"' + (f" (merged with {', '.join(merged)})" if merged else "")
    if props.mass == 0.0:
        if not v3.is_zero(props.inertia):
            raise UrdfError(urdf.path, element, "massless but with a non-zero inertia")
        return
    a, b, c = v3.symmetric_eigenvalues(props.inertia)
    if a <= 0.0:
        raise UrdfError(urdf.path, element,
                        f"merged inertia is not positive definite (smallest eigenvalue {a:e})")
    if c > a + b + 1e-9 * (a + b + c):
        raise UrdfError(urdf.path, element, "merged inertia violates the triangle inequality "
                                            "of principal moments (no rigid body has it)")
