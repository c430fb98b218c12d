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

from . import vec3 as v3
from .mapping import KINDS, LEGS, QUADRANT_DOCS, QUADRANTS, Legs, map_joints
from .options import Options, leg_key
from .parse import Joint, Problems, Urdf, UrdfError
from .srdf import group_state
from .transform import Transform, axis_angle_matrix
from .tree import MassProps, RigidBody, merged_mass, rigid_body
from .vec3 import Mat3, Vec3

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
    local: Vec3
    radius: float
    centre: Vec3
    how: str


@dataclass(frozen=True)
class Leg:
    name: str
    joints: tuple[Joint, Joint, Joint]
    bodies: tuple[RigidBody, RigidBody, RigidBody]
    #: orientation of each moved link relative to the body frame at zero angles
    rotations: tuple[Mat3, Mat3, Mat3]
    origins: tuple[Vec3, Vec3, Vec3]
    axes: tuple[Vec3, Vec3, Vec3]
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


def snap_vector(v) -> Vec3:
    x, y, z = v
    return (snap_length(x), snap_length(y), snap_length(z))


def snap_axis(urdf: Urdf, joint: Joint, axis: Vec3) -> Vec3:
    """``axis`` as exactly +-x or +-y; anything else is not a quadbal leg joint."""
    big = [i for i, c in enumerate(axis) if abs(c) >= AXIS_SNAP]
    if len(big) != 1 or big[0] == 2 or abs(abs(axis[big[0]]) - 1.0) >= AXIS_SNAP:
        raise UrdfError(urdf.path, f'joint "{joint.name}"',
                        f"axis {[float(c) for c in axis]} in the body frame (the fixed rotations "
                        "folded in) is not along x or y")
    snapped = [0.0, 0.0, 0.0]
    snapped[big[0]] = math.copysign(1.0, axis[big[0]])
    return v3.vec(snapped)


def build(urdf: Urdf, options: Options) -> Model:
    legs = map_joints(urdf, options.joints)
    body = rigid_body(urdf, legs.base)
    # What a user gives with options (limits, standing angles, feet) is checked for every joint
    # and leg before anything fails, so that one run lists all that is missing.
    problems = Problems(urdf.path)
    _check_joint_name_keys(urdf, options, legs, problems)
    standing, nominal_how = _standing(urdf, options, legs, problems)
    built = {leg: _leg(urdf, options, legs, body, leg, standing.get(leg), problems)
             for leg in LEGS}
    problems.check()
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


def _leg(urdf: Urdf, options: Options, legs: Legs, body: RigidBody, name: str, nominal,
         problems: Problems) -> Leg | None:
    """One leg, folded; None (with its problems recorded) if an option it needs is missing."""
    joints = legs.joints[name]
    parent, parent_rotation = body, v3.IDENTITY
    origins, axes, rotations, bodies, links = [], [], [], [], []
    for joint in joints:
        at = parent.placements[joint.parent] @ joint.origin
        rotation = v3.matmul(parent_rotation, at.rotation)
        origins.append(snap_vector(v3.matvec(parent_rotation, at.translation)))
        axes.append(snap_axis(urdf, joint, v3.matvec(rotation, joint.axis)))
        child = rigid_body(urdf, joint.child)
        links.append(_snapped(merged_mass(urdf, child).rotated(rotation)))
        rotations.append(rotation)
        bodies.append(child)
        parent, parent_rotation = child, rotation
    _check_quadrant(urdf, name, joints[0], origins[0])
    limits, overrides = _limits(options, name, joints, problems)
    if nominal is not None:
        for joint, angle, lohi in zip(joints, nominal, limits[0]):
            if lohi is not None and not lohi[0] <= angle <= lohi[1]:
                problems.add(f'joint "{joint.name}"',
                             f"standing angle {angle!r} is outside its position limits "
                             f"[{lohi[0]!r}, {lohi[1]!r}]")
    foot = _foot(urdf, options, name, joints[2], bodies[2], rotations[2], problems)
    if nominal is None or foot is None or None in limits[0] + limits[1] + limits[2]:
        return None
    return Leg(name, joints, tuple(bodies), tuple(rotations), tuple(origins), tuple(axes),
               tuple(links), foot, *limits, tuple(nominal), tuple(overrides))


def _check_joint_name_keys(urdf: Urdf, options: Options, legs: Legs, problems: Problems) -> None:
    """An override keyed by a URDF joint name must name one of the 12 leg joints."""
    names = {j.name for chain in legs.joints.values() for j in chain}
    for key in sorted(options.joint_name_keys() - names):
        problems.add(f'option key "{key}"',
                     "is not a kind (HAA, HFE, KFE, or hip, thigh, calf), LEG.KIND (e.g. LF.KFE, "
                     "FL.calf) or the name of a leg joint of this URDF ("
                     + ", ".join(sorted(names)) + ")")


def _check_quadrant(urdf: Urdf, leg: str, haa: Joint, origin: Vec3) -> None:
    """A mapping that swaps legs is a mistake: each hip must be where its name says."""
    sx, sy = QUADRANTS[leg]
    if not (sx * origin[0] > 0.0 and sy * origin[1] > 0.0):
        raise UrdfError(urdf.path, f'joint "{haa.name}"',
                        f"mapped to leg {leg}, but its origin {[float(x) for x in origin]} in "
                        f"the body frame is not {QUADRANT_DOCS[leg]}: check the joint mapping")


def _limits(options: Options, leg: str, joints, problems: Problems):
    """Position, velocity and torque limits: the URDF's, unless an option overrides them; a
    missing or placeholder one is a problem, and None in its place."""
    position, velocity, torque, overrides = [], [], [], []
    for kind, joint in zip(KINDS, joints):
        where = f'joint "{joint.name}" ({leg} {kind})'
        def how(flag: str, value: str) -> str:
            return (f"{flag} {kind}={value} (every {kind}), or {leg}.{kind}=... or "
                    f"{joint.name}=... (this joint)")

        limit = joint.limit
        lohi = options.override(options.position_limits, leg, kind, joint.name)
        if lohi is not None:
            overrides.append(f"position {kind}")
        elif limit is None or limit.lower is None or limit.upper is None:
            problems.add(where, "has no position limits; give them with "
                                + how("--position-limit", "LOWER:UPPER"))
        else:
            lohi = (limit.lower, limit.upper)
        if lohi is not None:
            lo, hi = lohi
            if max(abs(lo), abs(hi)) > MAX_ANGLE:
                problems.add(where, f"position limits [{lo!r}, {hi!r}] rad go beyond one turn (a "
                                    "placeholder?); give real ones with "
                                    + how("--position-limit", "LOWER:UPPER"))
                lohi = None
            elif not lo < hi:
                problems.add(where, f"lower position limit {lo!r} is not below the upper {hi!r}")
                lohi = None
        position.append(None if lohi is None else (float(lohi[0]), float(lohi[1])))
        for table, attr, flag, label, out in (
            (options.velocity_limits, "velocity", "--velocity-limit", "velocity", velocity),
            (options.torque_limits, "effort", "--torque-limit", "torque", torque),
        ):
            value = options.override(table, leg, kind, joint.name)
            if value is not None:
                overrides.append(f"{label} {kind}")
            else:
                value = getattr(limit, attr) if limit is not None else None
                if value is None or value <= 0.0:
                    problems.add(where, f"has no positive {attr} limit; give one with "
                                        + how(flag, "VALUE"))
                    out.append(None)
                    continue
            if value <= 0.0 or (label == "torque" and value > MAX_TORQUE):
                problems.add(where, f"{label} limit {value!r} is not in (0, {MAX_TORQUE:g}]; use "
                                    + how(flag, "VALUE"))
                out.append(None)
                continue
            out.append(float(value))
    grouped = [f"{label} ({', '.join(k for k in KINDS if f'{label} {k}' in overrides)})"
               for label in ("position", "velocity", "torque")
               if any(o.startswith(label) for o in overrides)]
    return (tuple(position), tuple(velocity), tuple(torque)), grouped


def _foot(urdf: Urdf, options: Options, leg: str, kfe: Joint, shank: RigidBody,
          rotation: Mat3, problems: Problems) -> Foot | None:
    """The foot: the ``--foot-frame`` link's origin (radius 0) if given, else the collision
    sphere of the shank farthest from the knee, else the origin of a fixed link named *foot*.
    ``--foot-radius`` replaces the radius (a point foot's origin becomes the sphere's centre)."""
    radius_option = options.foot_radii.get(leg)

    def foot(link: str, local, radius: float, how: str) -> Foot:
        centre = shank.placements[link].apply(local)
        if radius_option is not None:
            how += f"; radius {radius_option!r} (--foot-radius, instead of {radius!r})"
            radius = radius_option
        return Foot(link, v3.vec(local), radius, snap_vector(v3.matvec(rotation, centre)), how)

    if leg in options.foot_frames:
        link = options.foot_frames[leg]
        if link not in shank.placements:
            problems.add(f'link "{link}"', f"named by --foot-frame {leg}, but it is not fixed to "
                                           f'the shank "{shank.frame}"')
            return None
        return foot(link, v3.ZERO, 0.0, f'point foot at the origin of link "{link}" '
                                         "(--foot-frame)")
    best = None
    for link, placement in shank.placements.items():
        for g in urdf.links[link].collisions:
            if g.shape == "sphere":
                distance = v3.norm(placement.apply(g.origin.translation))
                if best is None or distance > best[0]:
                    best = (distance, link, g)
    if best is not None:
        _, link, g = best
        return foot(link, g.origin.translation, g.radius,
                    f'collision sphere of link "{link}", radius {g.radius!r}')
    named = [link for link in shank.placements if "foot" in link.lower()]
    if named:
        return foot(named[0], v3.ZERO, 0.0, f'point foot at the origin of link "{named[0]}" '
                                             "(no collision sphere on the shank)")
    problems.add(f'joint "{kfe.name}"',
                 f'no foot: the shank "{shank.frame}" has no collision sphere and no fixed link '
                 f"named *foot*; name one with --foot-frame {leg}=LINK")
    return None


def _standing(urdf: Urdf, options: Options, legs: Legs, problems: Problems):
    """The standing pose per leg: ``--nominal`` where given, else the SRDF group state; the
    legs without one are problems (and left out)."""
    values = group_state(options.srdf.path, options.pose) if options.srdf else {}
    pose = {}
    for leg in LEGS:
        if leg in options.nominal:
            pose[leg] = options.nominal[leg]
            continue
        missing = [j.name for j in legs.joints[leg] if j.name not in values]
        if missing:
            where = (f'SRDF {options.srdf.label} group_state "{options.pose}" has no '
                     + ", ".join(missing) if options.srdf else "no SRDF")
            names = ",".join(j.name for j in legs.joints[leg])
            token = legs.joints[leg][0].name.split("_")[0]
            alias = f" or {token}=..." if token != leg and leg_key(token) == leg else ""
            problems.add(f"leg {leg} ({names})",
                         f"no standing angles ({where}); give the pose with --srdf/--pose or "
                         f"--nominal {leg}=HAA,HFE,KFE{alias} (radians, in the order {names})")
            continue
        pose[leg] = tuple(values[j.name] for j in legs.joints[leg])
    sources = []
    if any(leg not in options.nominal for leg in LEGS):
        sources.append(f'SRDF group state "{options.pose}"')
    if options.nominal:
        sources.append("--nominal for " + ", ".join(l for l in LEGS if l in options.nominal))
    return pose, " and ".join(sources)


def foot_in_body(leg: Leg, angles) -> Vec3:
    """The foot sphere's centre in the body frame at joint ``angles``."""
    point = leg.foot.centre
    for origin, axis, q in reversed(list(zip(leg.origins, leg.axes, angles))):
        point = v3.add(origin, v3.matvec(axis_angle_matrix(axis, q), point))
    return point


def _base_height(urdf: Urdf, legs: dict[str, Leg]) -> float:
    """Height of the body frame origin when standing level on the four feet: the mean over the
    legs of the contact point's depth (sphere centre minus radius) below it."""
    depths = [-(foot_in_body(leg, leg.nominal)[2] - leg.foot.radius) for leg in legs.values()]
    height = v3.total(depths) / len(depths)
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
            extent = tuple(tuple(abs(x) for x in row) for row in box.origin.rotation)
            return _clamped(v3.matvec(extent, box.size)), f'the {kind} box of link "{body.frame}"'
    hips = [leg.origins[0] for leg in legs.values()]
    length = max(h[0] for h in hips) - min(h[0] for h in hips)
    width = max(h[1] for h in hips) - min(h[1] for h in hips)
    return (_clamped([length, width, width / 2.0]),
            f'link "{body.frame}" has no box: the hips\' footprint, half as high as wide')


def _clamped(size) -> tuple[float, float, float]:
    lo, hi = BODY_SIZE
    return tuple(float(min(max(s, lo), hi)) for s in size)
