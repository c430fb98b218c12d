"""Rigid bodies of a URDF: every link fixed to another (through any chain of fixed joints) is
merged into it, mass properties by the parallel-axis theorem with the rotations of the fixed
joints, so that what is left is one rigid body per moving joint and one for the base."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parse import Urdf, UrdfError
from .transform import Transform


@dataclass(frozen=True)
class MassProps:
    """Mass, centre of mass, and rotational inertia about the centre of mass, in one frame."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray

    def rotated(self, rotation: np.ndarray) -> "MassProps":
        """The same body, in a frame rotated by ``rotation.T`` (coordinates ``rotation @ x``)."""
        inertia = rotation @ self.inertia @ rotation.T
        return MassProps(self.mass, rotation @ self.com, 0.5 * (inertia + inertia.T))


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
                      local.rotation @ inertial.inertia @ local.rotation.T))
    mass = sum(m for m, _, _ in parts)
    com = sum((m * c for m, c, _ in parts), np.zeros(3)) / mass if mass > 0.0 else np.zeros(3)
    inertia = np.zeros((3, 3))
    for m, c, i in parts:
        d = c - com
        inertia += i + m * (d @ d * np.eye(3) - np.outer(d, d))
    props = MassProps(mass, com, 0.5 * (inertia + inertia.T))
    _check_physical(urdf, body, props)
    return props


def _check_physical(urdf: Urdf, body: RigidBody, props: MassProps) -> None:
    """What the model validator demands of a link: zero inertia when massless, else positive
    definite with principal moments that satisfy the triangle inequality."""
    merged = body.merged_names()
    element = f'link "{body.frame}"' + (f" (merged with {', '.join(merged)})" if merged else "")
    if props.mass == 0.0:
        if props.inertia.any():
            raise UrdfError(urdf.path, element, "massless but with a non-zero inertia")
        return
    a, b, c = np.linalg.eigvalsh(props.inertia)
    if a <= 0.0:
        raise UrdfError(urdf.path, element,
                        f"merged inertia is not positive definite (smallest eigenvalue {a:e})")
    if c > a + b + 1e-9 * (a + b + c):
        raise UrdfError(urdf.path, element, "merged inertia violates the triangle inequality "
                                            "of principal moments (no rigid body has it)")
