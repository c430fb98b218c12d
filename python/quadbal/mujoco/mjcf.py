"""An MJCF model written from a quadbal model file, for MuJoCo as an independent plant.

The MJCF holds exactly the project's rigid-body model, so that MuJoCo's mass matrix and bias
forces equal the generated dynamics' (tests/test_mujoco_model.py checks this to 1e-9):

- the body is a free joint at the body frame's origin, with the model's body inertial (mass,
  COM, full inertia tensor about the COM in the body frame);
- each leg is three nested bodies (hip, thigh, shank) at the model's joint origins, frames
  aligned with their parent's at q = 0 (the model file has no joint rotations: the importer
  folds them into the link frames), a hinge about the model's axis, and the link's inertial;
- a link of zero mass (the paper's robot has a massless hip) has no body of its own, since
  MuJoCo refuses a moving body without mass ("mass and inertia of moving bodies must be larger
  than mjMINVAL"): its joint moves into the next link's body, anchored where it is (a body may
  have several joints, applied in order, each about its axis through its own anchor), which
  gives the same kinematic chain and, the link having no mass, the same dynamics;
- no armature, joint damping, friction loss or joint limits: the project's dynamics have
  none (limits are the controller's business, checked on the commanded torques);
- torques enter through one motor per joint (gear 1, no control range: a torque beyond the
  model's limit is the controller's fault and must show, not be clipped);
- geometry does not count for mass (`inertiafromgeom="false"`); only the foot spheres collide,
  with the ground plane.

Contact (the part that differs from the project's plants, by design):

- the foot is a sphere of the model's `foot_radius` centred at the model's foot point. A point
  foot (radius 0, the paper's robot) gets a sphere of `point_foot_radius` (1 cm) and the ground
  plane is lowered by that radius, so that the foot point rests where the project's plants put
  it;
- Coulomb friction with MuJoCo's elliptic cone (condim 3: no torsional or rolling friction),
  mu from the scenario's ground, and `noslip_iterations` so that a foot inside the cone does
  not creep (MuJoCo's soft contacts otherwise let stance feet drift by millimetres, which the
  recovery criteria's 1 mm of slip (docs/method.md, section 6) would count);
- `solref` (time constant 5 ms, critically damped) and the default `solimp`: a stiff ground
  that still needs only the 0.5 ms step;
- the integrator is `implicitfast` with a 0.5 ms timestep (the compliant plant's substep).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import numpy as np

LEGS = ("LF", "RF", "LH", "RH")
JOINTS = ("HAA", "HFE", "KFE")
LINKS = ("hip", "thigh", "shank")

#: The sphere given to a point foot (m).
POINT_FOOT_RADIUS = 0.01


@dataclass(frozen=True)
class ContactOptions:
    """How MuJoCo's contacts are set up (the defaults are the ones documented above)."""

    #: Coulomb friction coefficient of the feet on the ground.
    friction: float
    #: Integration step (s).
    timestep: float = 0.0005
    #: MuJoCo's contact `solref`: time constant (s) and damping ratio.
    solref: tuple[float, float] = (0.005, 1.0)
    #: MuJoCo's contact `solimp`.
    solimp: tuple[float, float, float, float, float] = (0.9, 0.95, 0.001, 0.5, 2.0)
    #: `pyramidal` or `elliptic`.
    cone: str = "elliptic"
    #: Iterations of MuJoCo's no-slip post-solve (0: off).
    noslip_iterations: int = 20
    #: The sphere of a point foot (m).
    point_foot_radius: float = POINT_FOOT_RADIUS


def _v(x) -> str:
    return " ".join(repr(float(a)) for a in x)


def _inertial(link: dict) -> str:
    m = float(link["mass"])
    if m == 0.0:
        return ""
    i = np.asarray(link["inertia"], dtype=float)
    full = (i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])
    return f'<inertial pos="{_v(link["com"])}" mass="{m!r}" fullinertia="{_v(full)}"/>'


def foot_radii(model_json: dict, options: ContactOptions) -> list[float]:
    """The sphere radius MuJoCo gives each foot: the model's, or the point-foot radius."""
    return [
        float(leg["foot_radius"]) if float(leg["foot_radius"]) > 0 else options.point_foot_radius
        for leg in model_json["legs"]
    ]


def ground_offset(model_json: dict, options: ContactOptions) -> float:
    """How far the ground plane is lowered (m): the point-foot radius if the feet are points.

    The model's feet are all points or all spheres (one offset for the one ground plane).
    """
    point = [float(leg["foot_radius"]) == 0.0 for leg in model_json["legs"]]
    if any(point) and not all(point):
        raise ValueError("a model whose feet are partly points and partly spheres has no one ground plane")
    return options.point_foot_radius if all(point) else 0.0


def write_mjcf(model, options: ContactOptions, ground_height: float = 0.0) -> str:
    """The MJCF text of `model` (a `quadbal.Model`), its ground at `ground_height` (m).

    Bodies are named `body`, `<leg>_<link>` (a massless link has none); joints `root`, `<leg>_<joint>`; the foot sites and
    geoms `<leg>_foot`; motors `<leg>_<joint>`. The order of MuJoCo's qpos / qvel after the
    free joint is the project's q_L order (LF, RF, LH, RH; HAA, HFE, KFE).
    """
    d = json.loads(model.to_json())
    if [leg["name"] for leg in d["legs"]] != list(LEGS):
        raise ValueError(f"legs {[leg['name'] for leg in d['legs']]} are not in the order {LEGS}")
    radii = foot_radii(d, options)
    plane_z = ground_height - ground_offset(d, options)
    mu = options.friction
    lines = [
        f"<mujoco model={quoteattr(d['name'])}>",
        "  <!-- Written by quadbal.mujoco.mjcf from the model file "
        f"{d['source']['path'] if isinstance(d.get('source'), dict) and 'path' in d['source'] else ''}"
        f" (sha256 {model.sha256}); see the module's docstring for the choices. -->",
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>',
        f'  <option timestep="{options.timestep!r}" gravity="0 0 {-float(d["gravity"])!r}" '
        f'integrator="implicitfast" cone="{options.cone}" noslip_iterations="{options.noslip_iterations}"/>',
        "  <default>",
        '    <joint type="hinge" limited="false" damping="0" armature="0" frictionloss="0"/>',
        '    <geom contype="0" conaffinity="0" condim="3"/>',
        '    <motor ctrllimited="false" gear="1"/>',
        "  </default>",
        "  <worldbody>",
        f'    <geom name="ground" type="plane" size="0 0 1" pos="0 0 {plane_z!r}" '
        f'contype="1" conaffinity="1" friction="{mu!r} 0 0" '
        f'solref="{_v(options.solref)}" solimp="{_v(options.solimp)}"/>',
        '    <body name="body" pos="0 0 0">',
        '      <freejoint name="root"/>',
        "      " + _inertial(d["body"]),
        f'      <geom name="body" type="box" size="{_v(np.asarray(d["body"]["size"]) / 2)}" mass="0"/>',
    ]
    for leg, r in zip(d["legs"], radii):
        indent = "      "
        opened = 0
        # Joints of massless links waiting for the next body: (name, axis, position relative to
        # the last body written).
        pending: list[tuple[str, list[float], np.ndarray]] = []
        offset = np.zeros(3)
        for k in range(3):
            offset = offset + np.asarray(leg["origins"][k], dtype=float)
            joint = f"{leg['name']}_{JOINTS[k]}"
            link = leg["links"][k]
            if float(link["mass"]) == 0.0 and k < 2:
                pending.append((joint, leg["axes"][k], offset.copy()))
                continue
            lines.append(f'{indent}<body name="{leg["name"]}_{LINKS[k]}" pos="{_v(offset)}">')
            indent += "  "
            opened += 1
            for name, axis, at in pending:
                lines.append(f'{indent}<joint name="{name}" axis="{_v(axis)}" pos="{_v(at - offset)}"/>')
            lines.append(f'{indent}<joint name="{joint}" axis="{_v(leg["axes"][k])}"/>')
            inertial = _inertial(link)
            if inertial:
                lines.append(indent + inertial)
            pending = []
            offset = np.zeros(3)
        foot = _v(leg["foot"])
        lines.append(
            f'{indent}<geom name="{leg["name"]}_foot" type="sphere" size="{r!r}" pos="{foot}" '
            f'contype="1" conaffinity="1" friction="{mu!r} 0 0" mass="0" '
            f'solref="{_v(options.solref)}" solimp="{_v(options.solimp)}"/>'
        )
        lines.append(f'{indent}<site name="{leg["name"]}_foot" pos="{foot}"/>')
        for _ in range(opened):
            indent = indent[:-2]
            lines.append(f"{indent}</body>")
    lines += ["    </body>", "  </worldbody>", "  <actuator>"]
    for leg in LEGS:
        for j in JOINTS:
            lines.append(f'    <motor name="{leg}_{j}" joint="{leg}_{j}"/>')
    lines += ["  </actuator>", "</mujoco>", ""]
    return "\n".join(lines)
