"""MuJoCo as a plant of a quadbal simulation: `MujocoPlant` answers the `quadbal.Plant`
protocol (`state()`, `set_stance(legs)`, `step(tau, push, dt)`), so that
`quadbal.Simulation(scenario).run(plant=...)` runs the scenario with the Rust controller in
the loop of MuJoCo's physics, and writes the same records as `quadbal simulate`.

One `step` is one control period: the torques are held (zero-order hold) over the MuJoCo
substeps it takes, the push acts on the substeps that start inside its window (a world-frame
force at its point of the body, applied as a force and moment about the body's COM through
`xfrc_applied`), and the ground decides which feet are down.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from .coordinates import from_mujoco, to_mujoco
from .mjcf import LEGS, ContactOptions, foot_radii, write_mjcf

#: A foot counts as slipping on a substep where the tangential speed of its sphere's centre
#: exceeds this (m/s): 1 mm/s, far above what MuJoCo's no-slip solve leaves on a sticking foot
#: (about 1e-6 m/s) and far below a foot that slides.
SLIP_SPEED = 1e-3


class MujocoPlant:
    """The robot of `model` (a `quadbal.Model`) in MuJoCo, starting at (q0, v0).

    `friction` is the ground's Coulomb mu; `ground_height` the height of the plane the foot
    spheres stand on (m); `options` the remaining contact and solver choices (`ContactOptions`).
    """

    name = "mujoco"

    def __init__(self, model, q0, v0, *, friction: float, ground_height: float = 0.0,
                 options: ContactOptions | None = None):
        import json

        self.options = options or ContactOptions(friction=friction)
        if self.options.friction != friction:
            raise ValueError(f"friction {friction} differs from options.friction {self.options.friction}")
        self.friction_coefficient = float(friction)
        self.xml = write_mjcf(model, self.options, ground_height)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        self.radii = foot_radii(json.loads(model.to_json()), self.options)
        self.ground_height = float(ground_height)
        self._body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "body")
        self._ground = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, "ground")
        self._feet = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, f"{leg}_foot") for leg in LEGS]
        self._sites = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, f"{leg}_foot") for leg in LEGS]
        self._foot_of_geom = {g: i for i, g in enumerate(self._feet)}
        qpos, qvel = to_mujoco(q0, v0)
        self.data.qpos[:] = qpos
        self.data.qvel[:] = qvel
        mujoco.mj_forward(self.model, self.data)
        self._q = np.array(q0, dtype=float)
        self._v = np.array(v0, dtype=float)
        self._contact = self._feet_in_contact()
        self._touchdown = [self._site_xy(i) if c else None for i, c in enumerate(self._contact)]
        self._force = np.zeros(6)

    # -- the quadbal.Plant protocol -------------------------------------------------------

    def state(self):
        """(q, v, t) in the project's coordinates."""
        return self._q.copy(), self._v.copy(), float(self.data.time)

    def set_stance(self, legs):
        """The ground decides which feet are down (as on the compliant plant): nothing to do."""

    def step(self, tau, push, dt: float) -> dict:
        """Advances one control period `dt` under the joint torques `tau` (12,) held constant
        and `push` (a `quadbal.Push`)."""
        h = self.model.opt.timestep
        n = int(round(dt / h))
        if n < 1 or abs(n * h - dt) > 1e-9 * dt:
            raise ValueError(f"the control period {dt} s is not a whole number of MuJoCo steps of {h} s")
        self.data.ctrl[:] = tau
        start_contact = list(self._contact)
        impulse = np.zeros((4, 3))
        slipping = [False] * 4
        lifted = [False] * 4
        force = np.asarray(push.force, dtype=float)
        point = np.asarray(push.point, dtype=float)
        for _ in range(n):
            t = self.data.time
            # A window aligned with the ticks starts and ends on substep boundaries; the
            # tolerance keeps round-off in the accumulated time from moving it by a substep.
            on = push.start - 1e-9 <= t < push.end - 1e-9 and push.duration > 0
            if on:
                r = self.data.xmat[self._body].reshape(3, 3)
                p = self.data.xpos[self._body] + r @ point
                arm = p - self.data.xipos[self._body]
                self.data.xfrc_applied[self._body, 0:3] = force
                self.data.xfrc_applied[self._body, 3:6] = np.cross(arm, force)
            else:
                self.data.xfrc_applied[self._body, :] = 0.0
            mujoco.mj_step(self.model, self.data)
            forces = self._contact_forces()
            impulse += forces * h
            contact = self._feet_in_contact()
            for i in range(4):
                if contact[i] and not self._contact[i]:
                    self._touchdown[i] = self._site_xy(i)
                if not contact[i]:
                    self._touchdown[i] = None
                    if start_contact[i]:
                        lifted[i] = True
                elif self._tangential_speed(i) > SLIP_SPEED:
                    slipping[i] = True
            self._contact = contact
        self.data.xfrc_applied[self._body, :] = 0.0
        if not (np.all(np.isfinite(self.data.qpos)) and np.all(np.isfinite(self.data.qvel))):
            # Returned as is: the simulation names the first non-finite coordinate.
            q = np.full(18, math.nan)
            v = np.full(18, math.nan)
        else:
            q, v = from_mujoco(self.data.qpos, self.data.qvel, yaw_near=self._q[3])
        self._q, self._v = q, v
        feet = []
        anchors = []
        mean = impulse / (n * h)
        for i in range(4):
            c = self._contact[i]
            slip = 0.0
            anchor = None
            if c and self._touchdown[i] is not None:
                xy = self._site_xy(i)
                slip = float(np.hypot(*(xy - self._touchdown[i])))
                anchor = [*self._touchdown[i], self.ground_height + self.radii[i]]
            feet.append({
                "contact": bool(c),
                "force": mean[i].tolist(),
                "slipping": bool(slipping[i]),
                "lift_off": bool(lifted[i] and not c),
                "slip": slip,
                "anchor": anchor,
            })
        return {"q": q, "v": v, "time": float(self.data.time), "substeps": n, "feet": feet}

    # -- MuJoCo's contacts ----------------------------------------------------------------

    def _feet_in_contact(self) -> list[bool]:
        down = [False] * 4
        for k in range(self.data.ncon):
            c = self.data.contact[k]
            for g, other in ((c.geom1, c.geom2), (c.geom2, c.geom1)):
                if other == self._ground and g in self._foot_of_geom and c.dist <= 0.0:
                    down[self._foot_of_geom[g]] = True
        return down

    def _contact_forces(self) -> np.ndarray:
        """World-frame force of the ground on each foot (4, 3) at the current substep."""
        out = np.zeros((4, 3))
        f6 = np.zeros(6)
        for k in range(self.data.ncon):
            c = self.data.contact[k]
            if c.geom1 == self._ground and c.geom2 in self._foot_of_geom:
                i, sign = self._foot_of_geom[c.geom2], 1.0
            elif c.geom2 == self._ground and c.geom1 in self._foot_of_geom:
                i, sign = self._foot_of_geom[c.geom1], -1.0
            else:
                continue
            mujoco.mj_contactForce(self.model, self.data, k, f6)
            # f6[:3] is in the contact frame (rows of `frame`: normal from geom1 to geom2, then
            # the tangents): the force on geom2.
            frame = np.asarray(c.frame).reshape(3, 3)
            out[i] += sign * (frame.T @ f6[:3])
        return out

    def _site_xy(self, i: int) -> np.ndarray:
        return np.array(self.data.site_xpos[self._sites[i], 0:2])

    def _tangential_speed(self, i: int) -> float:
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_SITE, self._sites[i], vel, 0)
        return float(np.hypot(vel[3], vel[4]))
