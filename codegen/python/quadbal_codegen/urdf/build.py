"""A parsed URDF -> the quadbal model: rigid bodies merged, joint rotations folded, foot,
limits, standing pose and base height.

Folding: quadbal's joint frames are pure translations of their parent's at zero angles, while a
URDF joint carries a fixed rotation. With ``R_k`` the orientation of leg link k relative to the
base link at zero angles (the product of every origin rotation on the way, fixed joints
included), the link is described in the frame ``F_k`` = link frame rotated by ``R_k^T``, which
is parallel to the body frame at zero angles: the origin of joint k becomes ``R_{k-1} p``, its
axis ``R_k a``, the link's centre of mass ``R_k c`` and inertia ``R_k I R_k^T``. This is exact:
``orient(F_k) = orient(F_{k-1}) Rot(R_k a, q)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .mapping import KINDS, LEGS, QUADRANT_DOCS, QUADRANTS, Legs, map_joints
from .options import Options
from .parse import Joint, Urdf, UrdfError
from .srdf import group_state
from .transform import Transform, axis_angle_matrix
from .tree import MassProps, RigidBody, merged_mass, rigid_body

#: An axis component this close to 0 after folding is round-off of the fixed rotations
#: (HyQ's pi/2 written as 1.57079632679 leaves about 5e-12).
AXIS_SNAP = 1e-9
#: Origins and centres of mass this close to 0 are round-off of the folding.
LENGTH_SNAP = 1e-12
MAX_ANGLE = 2.0 * math.pi
MAX_TORQUE = 1e5
BODY_SIZE = (0.01, 10.0)


@dataclass(frozen=True)
class Foot:
    """The contact sphere: ``centre`` in the folded shank frame, and where it came from."""

    link: str
    #: the centre in ``link``'s own URDF frame
    local: np.ndarray
    radius: float
    centre: np.ndarray
    how: str


@dataclass(frozen=True)
class Leg:
    name: str
    joints: tuple[Joint, Joint, Joint]
    bodies: tuple[RigidBody, RigidBody, RigidBody]
    #: orientation of each moved link relative to the body frame at zero angles
    rotations: tuple[np.ndarray, np.ndarray, np.ndarray]
    origins: np.ndarray
    axes: np.ndarray
    links: tuple[MassProps, MassProps, MassProps]
    foot: Foot
    position_limits: tuple[tuple[float, float], ...]
    velocity_limits: tuple[float, float, float]
    torque_limits: tuple[float, float, float]
    nominal: tuple[float, float, float]
    #: the limits an option replaced, e.g. ``"torque (HAA, KFE)"``, for the file's comments
    overrides: tuple[str, ...]


@dataclass(frozen=True)
class Model:
    """The imported model, every vector and inertia in quadbal's (folded) frames."""

    name: str
    options: Options
    urdf: Urdf
    body: RigidBody
    body_mass: MassProps
    size: tuple[float, float, float]
    size_how: str
    #: the pose of the URDF root link's frame in the body frame
    root_in_body: Transform
    legs: dict[str, Leg]
    base_height: float
    nominal_how: str


def snap_length(x: float) -> float:
    return 0.0 if abs(x) < LENGTH_SNAP else float(x)


def snap_vector(v) -> np.ndarray:
    return np.array([snap_length(x) for x in v])


def snap_axis(urdf: Urdf, joint: Joint, axis: np.ndarray) -> np.ndarray:
    """``axis`` as exactly +-x or +-y; anything else is not a quadbal leg joint."""
    big = [i for i, c in enumerate(axis) if abs(c) >= AXIS_SNAP]
    if len(big) != 1 or big[0] == 2 or abs(abs(axis[big[0]]) - 1.0) >= AXIS_SNAP:
        raise UrdfError(urdf.path, f'joint "{joint.name}"',
                        f"axis {[float(c) for c in axis]} in the body frame (the fixed rotations "
                        "folded in) is not along x or y")
    snapped = np.zeros(3)
    snapped[big[0]] = math.copysign(1.0, axis[big[0]])
    return snapped


def build(urdf: Urdf, options: Options) -> Model:
    legs = map_joints(urdf, options.joints)
    body = rigid_body(urdf, legs.base)
    standing, nominal_how = _standing(urdf, options, legs)
    built = {leg: _leg(urdf, options, legs, body, leg, standing[leg]) for leg in LEGS}
    size, size_how = _size(urdf, body, built)
    return Model(
        name=options.name,
        options=options,
        urdf=urdf,
        body=body,
        body_mass=_snapped(merged_mass(urdf, body)),
        size=size,
        size_how=size_how,
        root_in_body=body.placements[urdf.root],
        legs=built,
        base_height=_base_height(urdf, built),
        nominal_how=nominal_how,
    )


def _snapped(props: MassProps) -> MassProps:
    return MassProps(props.mass, snap_vector(props.com), props.inertia)


def _leg(urdf: Urdf, options: Options, legs: Legs, body: RigidBody, name: str,
         nominal) -> Leg:
    joints = legs.joints[name]
    parent, parent_rotation = body, np.eye(3)
    origins, axes, rotations, bodies, links = [], [], [], [], []
    for joint in joints:
        at = parent.placements[joint.parent] @ joint.origin
        rotation = parent_rotation @ at.rotation
        origins.append(snap_vector(parent_rotation @ at.translation))
        axes.append(snap_axis(urdf, joint, rotation @ joint.axis))
        child = rigid_body(urdf, joint.child)
        links.append(_snapped(merged_mass(urdf, child).rotated(rotation)))
        rotations.append(rotation)
        bodies.append(child)
        parent, parent_rotation = child, rotation
    _check_quadrant(urdf, name, joints[0], origins[0])
    limits, overrides = _limits(urdf, options, name, joints)
    for joint, angle, (lo, hi) in zip(joints, nominal, limits[0]):
        if not lo <= angle <= hi:
            raise UrdfError(urdf.path, f'joint "{joint.name}"',
                            f"standing angle {angle!r} is outside its position limits "
                            f"[{lo!r}, {hi!r}]")
    return Leg(name, joints, tuple(bodies), tuple(rotations), np.array(origins), np.array(axes),
               tuple(links), _foot(urdf, options, name, joints[2], bodies[2], rotations[2]),
               *limits, tuple(nominal), tuple(overrides))


def _check_quadrant(urdf: Urdf, leg: str, haa: Joint, origin: np.ndarray) -> None:
    """A mapping that swaps legs is a mistake: each hip must be where its name says."""
    sx, sy = QUADRANTS[leg]
    if not (sx * origin[0] > 0.0 and sy * origin[1] > 0.0):
        raise UrdfError(urdf.path, f'joint "{haa.name}"',
                        f"mapped to leg {leg}, but its origin {[float(x) for x in origin]} in "
                        f"the body frame is not {QUADRANT_DOCS[leg]}: check the joint mapping")


def _limits(urdf: Urdf, options: Options, leg: str, joints):
    """Position, velocity and torque limits: the URDF's, unless an option overrides them."""
    position, velocity, torque, overrides = [], [], [], []
    for kind, joint in zip(KINDS, joints):
        where = f'joint "{joint.name}"'
        limit = joint.limit
        key = f"{leg}.{kind}"
        lohi = options.override(options.position_limits, leg, kind)
        if lohi is not None:
            overrides.append(f"position {kind}")
        elif limit is None or limit.lower is None or limit.upper is None:
            raise UrdfError(urdf.path, where, f"has no position limits; give them with "
                                              f"--position-limit {kind}=LOWER:UPPER")
        else:
            lohi = (limit.lower, limit.upper)
        lo, hi = lohi
        if max(abs(lo), abs(hi)) > MAX_ANGLE:
            raise UrdfError(urdf.path, where,
                            f"position limits [{lo!r}, {hi!r}] rad go beyond one turn (a "
                            "placeholder?); give real ones with "
                            f"--position-limit {kind}=LOWER:UPPER (or {key}=...)")
        if not lo < hi:
            raise UrdfError(urdf.path, where, f"lower position limit {lo!r} is not below the "
                                              f"upper {hi!r}")
        position.append((float(lo), float(hi)))
        for table, attr, flag, label, out in (
            (options.velocity_limits, "velocity", "--velocity-limit", "velocity", velocity),
            (options.torque_limits, "effort", "--torque-limit", "torque", torque),
        ):
            value = options.override(table, leg, kind)
            if value is not None:
                overrides.append(f"{label} {kind}")
            else:
                value = getattr(limit, attr) if limit is not None else None
                if value is None or value <= 0.0:
                    raise UrdfError(urdf.path, where, f"has no positive {attr} limit; give "
                                                      f"one with {flag} {kind}=VALUE")
            if value <= 0.0 or (label == "torque" and value > MAX_TORQUE):
                raise UrdfError(urdf.path, where, f"{label} limit {value!r} is not in "
                                                  f"(0, {MAX_TORQUE:g}]; use {flag} {kind}=VALUE")
            out.append(float(value))
    grouped = [f"{label} ({', '.join(k for k in KINDS if f'{label} {k}' in overrides)})"
               for label in ("position", "velocity", "torque")
               if any(o.startswith(label) for o in overrides)]
    return (tuple(position), tuple(velocity), tuple(torque)), grouped


def _foot(urdf: Urdf, options: Options, leg: str, kfe: Joint, shank: RigidBody,
          rotation: np.ndarray) -> Foot:
    """The foot: the ``--foot-frame`` link's origin (radius 0) if given, else the collision
    sphere of the shank farthest from the knee, else the origin of a fixed link named *foot*."""
    def foot(link: str, local, radius: float, how: str) -> Foot:
        centre = shank.placements[link].apply(local)
        return Foot(link, np.asarray(local, dtype=float), radius,
                    snap_vector(rotation @ centre), how)

    if leg in options.foot_frames:
        link = options.foot_frames[leg]
        if link not in shank.placements:
            raise UrdfError(urdf.path, f'link "{link}"', f"named by --foot-frame {leg}, but it "
                            f'is not fixed to the shank "{shank.frame}"')
        return foot(link, np.zeros(3), 0.0, f'point foot at the origin of link "{link}" '
                                            "(--foot-frame)")
    best = None
    for link, placement in shank.placements.items():
        for g in urdf.links[link].collisions:
            if g.shape == "sphere":
                distance = np.linalg.norm(placement.apply(g.origin.translation))
                if best is None or distance > best[0]:
                    best = (distance, link, g)
    if best is not None:
        _, link, g = best
        return foot(link, g.origin.translation, g.radius,
                    f'collision sphere of link "{link}", radius {g.radius!r}')
    named = [link for link in shank.placements if "foot" in link.lower()]
    if named:
        return foot(named[0], np.zeros(3), 0.0, f'point foot at the origin of link "{named[0]}" '
                                                "(no collision sphere on the shank)")
    raise UrdfError(urdf.path, f'joint "{kfe.name}"',
                    f'no foot: the shank "{shank.frame}" has no collision sphere and no fixed '
                    f"link named *foot*; name one with --foot-frame {leg}=LINK")


def _standing(urdf: Urdf, options: Options, legs: Legs):
    """The standing pose per leg: ``--nominal`` where given, else the SRDF group state."""
    values = group_state(options.srdf.path, options.pose) if options.srdf else {}
    pose = {}
    for leg in LEGS:
        if leg in options.nominal:
            pose[leg] = options.nominal[leg]
            continue
        missing = [j.name for j in legs.joints[leg] if j.name not in values]
        if missing:
            where = (f'SRDF {options.srdf.label} group_state "{options.pose}"' if options.srdf
                     else "no SRDF")
            raise UrdfError(urdf.path, f'joint "{missing[0]}"',
                            f"no standing angle ({where}); give the pose with --srdf/--pose or "
                            f"--nominal {leg}=HAA,HFE,KFE")
        pose[leg] = tuple(values[j.name] for j in legs.joints[leg])
    sources = []
    if any(leg not in options.nominal for leg in LEGS):
        sources.append(f'SRDF group state "{options.pose}"')
    if options.nominal:
        sources.append("--nominal for " + ", ".join(l for l in LEGS if l in options.nominal))
    return pose, " and ".join(sources)


def foot_in_body(leg: Leg, angles) -> np.ndarray:
    """The foot sphere's centre in the body frame at joint ``angles``."""
    point = leg.foot.centre
    for origin, axis, q in reversed(list(zip(leg.origins, leg.axes, angles))):
        point = origin + axis_angle_matrix(axis, q) @ point
    return point


def _base_height(urdf: Urdf, legs: dict[str, Leg]) -> float:
    """Height of the body frame origin when standing level on the four feet: the mean over the
    legs of the contact point's depth (sphere centre minus radius) below it."""
    depths = [-(foot_in_body(leg, leg.nominal)[2] - leg.foot.radius) for leg in legs.values()]
    height = sum(depths) / len(depths)
    if not height > 0.0:
        raise UrdfError(urdf.path, "", f"the feet in the standing pose are not below the body "
                                       f"(base height {height!r} m)")
    return height


def _size(urdf: Urdf, body: RigidBody, legs: dict[str, Leg]):
    """The box drawn for the body: the base link's own box, or the hips' footprint."""
    link = urdf.links[body.frame]
    for kind, shapes in (("collision", link.collisions), ("visual", link.visuals)):
        box = next((g for g in shapes if g.shape == "box"), None)
        if box is not None:
            size = np.abs(box.origin.rotation) @ box.size
            return _clamped(size), f'the {kind} box of link "{body.frame}"'
    hips = np.array([leg.origins[0] for leg in legs.values()])
    length, width = np.ptp(hips[:, 0]), np.ptp(hips[:, 1])
    return (_clamped([length, width, width / 2.0]),
            f'link "{body.frame}" has no box: the hips\' footprint, half as high as wide')


def _clamped(size) -> tuple[float, float, float]:
    lo, hi = BODY_SIZE
    return tuple(float(min(max(s, lo), hi)) for s in size)
