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
        # The leg of each geom (-1: not a foot), for looking contacts up in bulk.
        self._leg_of_geom = np.full(self.model.ngeom, -1)
        self._leg_of_geom[self._feet] = np.arange(4)
        self._elliptic = self.model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
        self._f6 = np.zeros(6)
        qpos, qvel = to_mujoco(q0, v0)
        self.data.qpos[:] = qpos
        self.data.qvel[:] = qvel
        mujoco.mj_forward(self.model, self.data)
        self._q = np.array(q0, dtype=float)
        self._v = np.array(v0, dtype=float)
        self._contact = self._feet_in_contact()
        # Per foot on the ground: its slide since touch-down (2,), None off the ground.
        self._touchdown = [np.zeros(2) if c else None for c in self._contact]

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
        lifted = [False] * 4
        force = np.asarray(push.force, dtype=float)
        point = np.asarray(push.point, dtype=float)
        t0 = self.data.time
        # The push is on over the whole step, off over it, or switches inside it (a window not
        # aligned with the ticks): MuJoCo's substeps run in one call unless it switches.
        on = [self._push_on(push, t0 + k * h) for k in range(n)]
        runs = [(on[0], n)] if all(o == on[0] for o in on) else [(o, 1) for o in on]
        for push_on, steps in runs:
            if push_on:
                r = self.data.xmat[self._body].reshape(3, 3)
                arm = self.data.xpos[self._body] + r @ point - self.data.xipos[self._body]
                self.data.xfrc_applied[self._body, 0:3] = force
                self.data.xfrc_applied[self._body, 3:6] = np.cross(arm, force)
            else:
                self.data.xfrc_applied[self._body, :] = 0.0
            mujoco.mj_step(self.model, self.data, nstep=steps)
        # The forces and contacts at the end of the step (MuJoCo's last substep), where the
        # compliant plant reports the mean over its substeps; at 2 substeps per tick the two
        # differ by the change of one substep.
        forces, contact = self._contacts()
        impulse += forces * n
        for i in range(4):
            if contact[i] and not self._contact[i]:
                self._touchdown[i] = np.zeros(2)
            elif not contact[i]:
                self._touchdown[i] = None
                lifted[i] |= start_contact[i]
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
        mean = impulse / n
        for i in range(4):
            c = self._contact[i]
            slip = 0.0
            slipping = False
            anchor = None
            if c:
                # How far the foot's material point at the contact has slid since touch-down:
                # its tangential velocity integrated over the steps. Not the sphere centre's
                # displacement, which a rolling foot moves without any slip.
                vt = self._contact_point_velocity(i)
                self._touchdown[i] = self._touchdown[i] + vt * dt
                slip = float(np.hypot(*self._touchdown[i]))
                slipping = bool(np.hypot(*vt) > SLIP_SPEED)
                xy = self._site_xy(i)
                anchor = [*(xy - self._touchdown[i]), self.ground_height + self.radii[i]]
            feet.append({
                "contact": bool(c),
                "force": mean[i].tolist(),
                "slipping": slipping,
                "lift_off": bool(lifted[i] and not c),
                "slip": slip,
                "anchor": anchor,
            })
        return {"q": q, "v": v, "time": float(self.data.time), "substeps": n, "feet": feet}

    @staticmethod
    def _push_on(push, t: float) -> bool:
        # A window aligned with the ticks starts and ends on substep boundaries; the tolerance
        # keeps round-off in the accumulated time from moving it by a substep.
        return push.duration > 0 and push.start - 1e-9 <= t < push.end - 1e-9

    # -- MuJoCo's contacts ----------------------------------------------------------------

    def _feet_in_contact(self) -> list[bool]:
        return self._contacts()[1]

    def _contacts(self) -> tuple[np.ndarray, list[bool]]:
        """World-frame force of the ground on each foot (4, 3) and which feet touch it, at the
        current substep (vectorised over MuJoCo's contacts: this runs every substep)."""
        out = np.zeros((4, 3))
        ncon = self.data.ncon
        if ncon == 0:
            return out, [False] * 4
        con = self.data.contact
        g1, g2 = con.geom1[:ncon], con.geom2[:ncon]
        f1, f2 = self._leg_of_geom[g1], self._leg_of_geom[g2]
        touching = con.dist[:ncon] <= 0.0
        # The foot is geom2 (the force on it is the contact's) or geom1 (its opposite).
        on2 = (g1 == self._ground) & (f2 >= 0) & touching
        on1 = (g2 == self._ground) & (f1 >= 0) & touching
        sel = on1 | on2
        if not sel.any():
            return out, [False] * 4
        leg = np.where(on2, f2, f1)[sel]
        sign = np.where(on2, 1.0, -1.0)[sel]
        # The force in the contact frame (rows of `frame`: the normal from geom1 to geom2,
        # then the tangents), on geom2. An elliptic cone's constraint rows are those
        # components; a pyramid's need MuJoCo's conversion.
        if self._elliptic:
            adr = con.efc_address[:ncon][sel]
            f = self.data.efc_force[adr[:, None] + np.arange(3)]
        else:
            f = np.empty((len(leg), 3))
            for row, k in enumerate(np.flatnonzero(sel)):
                mujoco.mj_contactForce(self.model, self.data, int(k), self._f6)
                f[row] = self._f6[:3]
        frames = con.frame[:ncon][sel].reshape(-1, 3, 3)
        world = np.einsum("kji,kj->ki", frames, f) * sign[:, None]
        np.add.at(out, leg, world)
        down = [False] * 4
        for i in leg:
            down[int(i)] = True
        return out, down

    def _site_xy(self, i: int) -> np.ndarray:
        return np.array(self.data.site_xpos[self._sites[i], 0:2])

    def _contact_point_velocity(self, i: int) -> np.ndarray:
        """Horizontal velocity (2,) of the foot sphere's material point touching the ground:
        the centre's velocity plus omega x (-r z)."""
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_SITE, self._sites[i], vel, 0)
        w, vc = vel[0:3], vel[3:6]
        r = self.radii[i]
        # omega x (0, 0, -r) = (-r w_y, r w_x, 0)
        return np.array([vc[0] - r * w[1], vc[1] + r * w[0]])
