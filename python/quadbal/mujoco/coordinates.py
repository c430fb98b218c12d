"""The state conversion between MuJoCo's free joint and the project's coordinates, explicit.

The project: q = [x, y, z, yaw, pitch, roll, q_L], the body frame's origin in the world and its
Z-Y-X Euler angles (R = Rz(yaw) Ry(pitch) Rx(roll)), and v = dq/dt (Euler-angle rates, not an
angular velocity).

MuJoCo's free joint: qpos = [x, y, z, qw, qx, qy, qz] (the same origin, the orientation as a
unit quaternion), qvel = [world-frame linear velocity of that origin, body-frame angular
velocity]. The joints after it are the same in both.

So qvel = T(q) v with T = diag(I3, E(pitch, roll), I12), E mapping Euler rates to the body's
angular velocity, and the dynamics map as M_q = T^T M_mj T and h_q = T^T (h_mj + M_mj dT/dt v)
(the same kinetic energy, the same virtual work).
"""

from __future__ import annotations

import math

import numpy as np

NQ = 18


def quaternion_from_euler(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """[w, x, y, z] of Rz(yaw) Ry(pitch) Rx(roll)."""
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    return np.array(
        [
            cy * cp * cr + sy * sp * sr,
            cy * cp * sr - sy * sp * cr,
            cy * sp * cr + sy * cp * sr,
            sy * cp * cr - cy * sp * sr,
        ]
    )


def rotation_from_quaternion(w: float, x: float, y: float, z: float) -> np.ndarray:
    """The rotation matrix of a unit quaternion [w, x, y, z] (normalised first)."""
    n = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def euler_from_rotation(r: np.ndarray) -> tuple[float, float, float]:
    """(yaw, pitch, roll) of R = Rz(yaw) Ry(pitch) Rx(roll), pitch in [-pi/2, pi/2]."""
    pitch = float(np.arcsin(np.clip(-r[2, 0], -1.0, 1.0)))
    yaw = float(np.arctan2(r[1, 0], r[0, 0]))
    roll = float(np.arctan2(r[2, 1], r[2, 2]))
    return yaw, pitch, roll


def euler_rate_map(pitch: float, roll: float) -> np.ndarray:
    """E with omega_body = E [yaw_rate, pitch_rate, roll_rate] for Z-Y-X Euler angles."""
    sp, cp = np.sin(pitch), np.cos(pitch)
    sr, cr = np.sin(roll), np.cos(roll)
    return np.array([[-sp, 0.0, 1.0], [sr * cp, cr, 0.0], [cr * cp, -sr, 0.0]])


def euler_rate_map_dot(pitch: float, roll: float, pitch_rate: float, roll_rate: float) -> np.ndarray:
    """dE/dt."""
    sp, cp = np.sin(pitch), np.cos(pitch)
    sr, cr = np.sin(roll), np.cos(roll)
    return np.array(
        [
            [-cp * pitch_rate, 0.0, 0.0],
            [cr * cp * roll_rate - sr * sp * pitch_rate, -sr * roll_rate, 0.0],
            [-sr * cp * roll_rate - cr * sp * pitch_rate, -cr * roll_rate, 0.0],
        ]
    )


def velocity_map(q: np.ndarray) -> np.ndarray:
    """T(q), (18, 18): MuJoCo's qvel = T v."""
    t = np.eye(NQ)
    t[3:6, 3:6] = euler_rate_map(q[4], q[5])
    return t


def velocity_map_dot(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """dT/dt at (q, v)."""
    td = np.zeros((NQ, NQ))
    td[3:6, 3:6] = euler_rate_map_dot(q[4], q[5], v[4], v[5])
    return td


def to_mujoco(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(qpos (19,), qvel (18,)) of the project's (q, v)."""
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    qpos = np.concatenate([q[0:3], quaternion_from_euler(q[3], q[4], q[5]), q[6:]])
    qvel = velocity_map(q) @ v
    return qpos, qvel


def from_mujoco(qpos: np.ndarray, qvel: np.ndarray, yaw_near: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The project's (q, v) of MuJoCo's (qpos, qvel). The yaw is taken within pi of
    `yaw_near` (the previous step's), so that it stays continuous across +-pi.

    Runs once per control tick: scalar arithmetic (the entries of R that the angles need,
    E^-1 in closed form) rather than small numpy arrays, which cost more to make than to use.
    """
    w, x, y, z = (float(a) for a in qpos[3:7])
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    r00 = 1 - 2 * (y * y + z * z)
    r10 = 2 * (x * y + w * z)
    r20 = 2 * (x * z - w * y)
    r21 = 2 * (y * z + w * x)
    r22 = 1 - 2 * (x * x + y * y)
    pitch = math.asin(min(1.0, max(-1.0, -r20)))
    yaw = math.atan2(r10, r00)
    roll = math.atan2(r21, r22)
    yaw += 2 * math.pi * round((yaw_near - yaw) / (2 * math.pi))
    q = np.empty(NQ)
    q[0:3] = qpos[0:3]
    q[3], q[4], q[5] = yaw, pitch, roll
    q[6:] = qpos[7:]
    v = np.empty(NQ)
    v[0:3] = qvel[0:3]
    # E^-1 omega in closed form (E is singular only at pitch = +-pi/2).
    wx, wy, wz = float(qvel[3]), float(qvel[4]), float(qvel[5])
    sr, cr = math.sin(roll), math.cos(roll)
    yaw_rate = (sr * wy + cr * wz) / math.cos(pitch)
    v[3] = yaw_rate
    v[4] = cr * wy - sr * wz
    v[5] = wx + math.sin(pitch) * yaw_rate
    v[6:] = qvel[6:]
    return q, v
