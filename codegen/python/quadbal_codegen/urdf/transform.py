"""Rigid transforms as URDF writes them: ``<origin xyz rpy>`` is the pose of a child frame in
its parent, ``x_parent = translation + rotation @ x_child``. Plain floats in a fixed order of
operations (:mod:`.vec3`, :mod:`.trig`), so that the importer's output is the same on any CPU."""

from __future__ import annotations

from dataclasses import dataclass

from . import trig
from . import vec3 as v3
from .vec3 import Mat3, Vec3


def rpy_matrix(roll: float, pitch: float, yaw: float) -> Mat3:
    """URDF's fixed-axis roll, pitch, yaw: Rz(yaw) Ry(pitch) Rx(roll)."""
    sr, cr = trig.sin_cos(roll)
    sp, cp = trig.sin_cos(pitch)
    sy, cy = trig.sin_cos(yaw)
    rx = ((1.0, 0.0, 0.0), (0.0, cr, -sr), (0.0, sr, cr))
    ry = ((cp, 0.0, sp), (0.0, 1.0, 0.0), (-sp, 0.0, cp))
    rz = ((cy, -sy, 0.0), (sy, cy, 0.0), (0.0, 0.0, 1.0))
    return v3.matmul(v3.matmul(rz, ry), rx)


def axis_angle_matrix(axis: Vec3, angle: float) -> Mat3:
    """Rotation by ``angle`` about the unit vector ``axis`` (Rodrigues)."""
    k = v3.skew(v3.vec(axis))
    s, c = trig.sin_cos(angle)
    return v3.madd(v3.madd(v3.IDENTITY, v3.mscale(s, k)), v3.mscale(1.0 - c, v3.matmul(k, k)))


@dataclass(frozen=True)
class Transform:
    """The pose of a frame in another: ``x_outer = translation + rotation @ x_inner``."""

    rotation: Mat3
    translation: Vec3

    @staticmethod
    def identity() -> "Transform":
        return Transform(v3.IDENTITY, v3.ZERO)

    @staticmethod
    def from_xyz_rpy(xyz, rpy) -> "Transform":
        return Transform(rpy_matrix(*rpy), v3.vec(xyz))

    def __matmul__(self, inner: "Transform") -> "Transform":
        """``self @ inner``: the pose of ``inner``'s frame in ``self``'s outer frame."""
        return Transform(v3.matmul(self.rotation, inner.rotation),
                         v3.add(self.translation, v3.matvec(self.rotation, inner.translation)))

    def apply(self, point) -> Vec3:
        return v3.add(self.translation, v3.matvec(self.rotation, v3.vec(point)))

    def inverse(self) -> "Transform":
        rt = v3.transpose(self.rotation)
        return Transform(rt, v3.neg(v3.matvec(rt, self.translation)))

    def is_identity(self) -> bool:
        return self.rotation == v3.IDENTITY and all(x == 0.0 for x in self.translation)
