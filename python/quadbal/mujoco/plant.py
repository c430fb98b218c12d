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

#: MuJoCo's warnings after which it has reset the state to the model's reference pose
#: (`mj_checkPos`, `mj_checkVel`, `mj_checkAcc`: a NaN, infinite or huge qpos, qvel or qacc).
#: Stepping on from there would simulate a robot put back where the model file starts it, so a
#: step that meets one fails instead.
RESET_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
)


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
        self._foot_bodies = [int(self.model.geom_bodyid[g]) for g in self._feet]
        qpos, qvel = to_mujoco(q0, v0)
        self.data.qpos[:] = qpos
        self.data.qvel[:] = qvel
        mujoco.mj_forward(self.model, self.data)
        self._q = np.array(q0, dtype=float)
        self._v = np.array(v0, dtype=float)
        self._contact = self._feet_in_contact()
        # Per foot on the ground: its slide (x, y) since touch-down, None off the ground.
        self._slide = [(0.0, 0.0) if c else None for c in self._contact]
        self._velocity = np.zeros(6)

    # -- the quadbal.Plant protocol -------------------------------------------------------

    def state(self):
        """(q, v, t) in the project's coordinates."""
        return self._q.copy(), self._v.copy(), float(self.data.time)

    def set_stance(self, legs):
        """The ground decides which feet are down (as on the compliant plant): nothing to do."""

    def step(self, tau, push, dt: float) -> dict:
        """Advances one control period `dt` under the joint torques `tau` (12,) held constant
        and `push` (a `quadbal.Push`).

        If MuJoCo finds its state unstable during the step (a NaN, infinite or huge position,
        velocity or acceleration: `RESET_WARNINGS`), it resets the state to the model's
        reference pose; the step then puts the state back as it was before the step and
        returns `{"error": ...}` with MuJoCo's warning, which ends the run as the plant's
        failure."""
        h = self.model.opt.timestep
        n = int(round(dt / h))
        if n < 1 or abs(n * h - dt) > 1e-9 * dt:
            raise ValueError(f"the control period {dt} s is not a whole number of MuJoCo steps of {h} s")
        d = self.data
        d.ctrl[:] = tau
        t0 = d.time
        before = (d.qpos.copy(), d.qvel.copy(), d.act.copy(), [d.warning[w].number for w in RESET_WARNINGS])
        # The push is on over the whole step, off over it, or switches inside it (a window not
        # aligned with the ticks): MuJoCo's substeps run in one call unless it switches.
        on = [self._push_on(push, t0 + k * h) for k in range(n)]
        runs = [(on[0], n)] if all(o == on[0] for o in on) else [(o, 1) for o in on]
        for push_on, steps in runs:
            if push_on:
                force = np.asarray(push.force, dtype=float)
                r = d.xmat[self._body].reshape(3, 3)
                arm = d.xpos[self._body] + r @ np.asarray(push.point, dtype=float) - d.xipos[self._body]
                d.xfrc_applied[self._body, 0:3] = force
                d.xfrc_applied[self._body, 3:6] = np.cross(arm, force)
            else:
                d.xfrc_applied[self._body, :] = 0.0
            mujoco.mj_step(self.model, d, nstep=steps)
            unstable = self._reset_warning(before[3], t0)
            if unstable is not None:
                d.xfrc_applied[self._body, :] = 0.0
                d.qpos[:], d.qvel[:], d.act[:] = before[0], before[1], before[2]
                d.time = t0
                mujoco.mj_forward(self.model, d)
                return {"error": unstable}
        d.xfrc_applied[self._body, :] = 0.0
        # The forces and contacts at the end of the step (MuJoCo's last substep), where the
        # compliant plant reports the mean over its substeps; at 2 substeps per tick the two
        # differ by the change of one substep.
        forces, contact = self._contacts()
        if not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()):
            # Returned as is: the simulation names the first non-finite coordinate.
            q = np.full(18, math.nan)
            v = np.full(18, math.nan)
        else:
            q, v = from_mujoco(d.qpos, d.qvel, yaw_near=self._q[3])
        self._q, self._v = q, v
        feet = []
        vel = self._velocity
        for i in range(4):
            was, c = self._contact[i], contact[i]
            slip, slipping, anchor = 0.0, False, None
            if c:
                # How far the foot's material point at the contact has slid since touch-down:
                # its tangential velocity, the sphere centre's plus omega x (-r z), integrated
                # over the steps. Not the centre's displacement, which a rolling foot moves
                # without any slip.
                mujoco.mj_objectVelocity(self.model, d, mujoco.mjtObj.mjOBJ_SITE, self._sites[i], vel, 0)
                r = self.radii[i]
                vx, vy = vel[3] - r * vel[1], vel[4] + r * vel[0]
                sx, sy = self._slide[i] if was else (0.0, 0.0)
                sx, sy = sx + vx * dt, sy + vy * dt
                self._slide[i] = (sx, sy)
                slip = math.hypot(sx, sy)
                slipping = math.hypot(vx, vy) > SLIP_SPEED
                x, y = d.site_xpos[self._sites[i], 0:2]
                anchor = [x - sx, y - sy, self.ground_height + r]
            else:
                self._slide[i] = None
            feet.append({
                "contact": c,
                "force": forces[i].tolist(),
                "slipping": slipping,
                "lift_off": was and not c,
                "slip": slip,
                "anchor": anchor,
            })
        self._contact = contact
        return {"q": q, "v": v, "time": float(d.time), "substeps": n, "feet": feet}

    def _reset_warning(self, counts, t0: float) -> str | None:
        """MuJoCo's text for a reset warning raised since `counts` were read (or since the
        step from `t0` began: a reset also sets the time back to 0), else None."""
        d = self.data
        for w, count in zip(RESET_WARNINGS, counts):
            stat = d.warning[w]
            if stat.number != count or (stat.number > 0 and d.time < t0):
                text = mujoco.mju_warningText(w, stat.lastinfo)
                return f"MuJoCo reset its state in the step from t = {t0:.4f} s: {text}"
        return None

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
        current substep.

        The force is MuJoCo's external force on the foot's body (`cfrc_ext` after
        `mj_rnePostConstraint`): only the foot sphere of that body collides, and only with the
        ground, and no applied force acts on it (the push is on the trunk), so it is exactly
        the sum of the foot's contact forces (the same, to the last bit, as summing
        `mj_contactForce` over its contacts in the world frame; checked when this was
        written), at one call instead of a loop over contacts. A foot touches the ground when
        a contact names its geom (with the default zero margin MuJoCo makes none at a
        distance)."""
        mujoco.mj_rnePostConstraint(self.model, self.data)
        out = self.data.cfrc_ext[self._foot_bodies, 3:6].copy()
        ncon = self.data.ncon
        if ncon == 0:
            return out, [False] * 4
        con = self.data.contact
        touching = set(con.geom1[:ncon].tolist()) | set(con.geom2[:ncon].tolist())
        return out, [g in touching for g in self._feet]
