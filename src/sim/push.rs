//! An external push on the main body: a constant world-frame force applied at a point fixed in
//! the body, over a time window.

use nalgebra::{Matrix3, Vector3};

use crate::dynamics::VectorQ;

/// A force `force` (N, world frame) acting at `point` (m, body frame, from the body frame's
/// origin at the body centre of mass) from `start` for `duration` seconds.
///
/// The window is half-open, `[start, start + duration)`. A step that covers only part of the
/// window feels the force scaled by the covered fraction, so the impulse `force * duration` is
/// delivered exactly whatever the step size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// World-frame force on the robot (N).
    pub force: Vector3<f64>,
    /// Application point in the body frame (m).
    pub point: Vector3<f64>,
    /// Start time (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
}

impl Push {
    /// No push at all.
    pub const NONE: Push = Push {
        force: Vector3::new(0.0, 0.0, 0.0),
        point: Vector3::new(0.0, 0.0, 0.0),
        start: 0.0,
        duration: 0.0,
    };

    /// A push at the body centre.
    pub fn at_centre(force: Vector3<f64>, start: f64, duration: f64) -> Self {
        Push {
            force,
            point: Vector3::zeros(),
            start,
            duration,
        }
    }

    /// The end of the window (s).
    pub fn end(&self) -> f64 {
        self.start + self.duration
    }

    /// Whether every field is finite and the duration is not negative.
    pub fn is_valid(&self) -> bool {
        self.force
            .iter()
            .chain(self.point.iter())
            .all(|x| x.is_finite())
            && self.start.is_finite()
            && self.duration.is_finite()
            && self.duration >= 0.0
    }

    /// The first invalid part of the push, if any: `force` or `point` (not finite), `window`
    /// (start or duration not finite, or a negative duration).
    pub fn invalid_field(&self) -> Option<&'static str> {
        if !self.force.iter().all(|x| x.is_finite()) {
            Some("force")
        } else if !self.point.iter().all(|x| x.is_finite()) {
            Some("point")
        } else if !(self.start.is_finite() && self.duration.is_finite() && self.duration >= 0.0) {
            Some("window")
        } else {
            None
        }
    }

    /// The force at time `t` (zero outside the window).
    pub fn force_at(&self, t: f64) -> Vector3<f64> {
        if t >= self.start && t < self.end() {
            self.force
        } else {
            Vector3::zeros()
        }
    }

    /// The mean force over `[t0, t1]`: the force times the fraction of the interval inside the
    /// window.
    pub fn mean_force(&self, t0: f64, t1: f64) -> Vector3<f64> {
        let overlap = (t1.min(self.end()) - t0.max(self.start)).max(0.0);
        if overlap > 0.0 && t1 > t0 {
            self.force * (overlap / (t1 - t0))
        } else {
            Vector3::zeros()
        }
    }

    /// The world position of the application point at `q`.
    pub fn application_point(&self, q: &VectorQ) -> Vector3<f64> {
        Vector3::new(q[0], q[1], q[2]) + body_rotation(q) * self.point
    }

    /// The generalized force J_push^T f of a world force `f` at the application point, with
    /// J_push = d(point)/dq: `f` on the body position rows, E^T (R r x f) on the yaw, pitch,
    /// roll rows (E the map from Euler-angle rates to the world angular velocity), zero on the
    /// joints.
    pub fn generalized_force(&self, q: &VectorQ, f: &Vector3<f64>) -> VectorQ {
        let mut out = VectorQ::zeros();
        if *f == Vector3::zeros() {
            return out;
        }
        let moment = (body_rotation(q) * self.point).cross(f);
        let e = euler_rate_map(q);
        out.fixed_rows_mut::<3>(0).copy_from(f);
        out.fixed_rows_mut::<3>(3)
            .copy_from(&(e.transpose() * moment));
        out
    }
}

/// R = Rz(yaw) Ry(pitch) Rx(roll) of the body, from q[3..6] = [yaw, pitch, roll].
pub fn body_rotation(q: &VectorQ) -> Matrix3<f64> {
    let (sy, cy) = q[3].sin_cos();
    let (sp, cp) = q[4].sin_cos();
    let (sr, cr) = q[5].sin_cos();
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    rz * ry * rx
}

/// E with omega_world = E [yaw_dot, pitch_dot, roll_dot]: columns z, Rz(yaw) y, Rz(yaw) Ry(pitch) x.
pub fn euler_rate_map(q: &VectorQ) -> Matrix3<f64> {
    let (sy, cy) = q[3].sin_cos();
    let (sp, cp) = q[4].sin_cos();
    Matrix3::new(0.0, -sy, cy * cp, 0.0, cy, sy * cp, 1.0, 0.0, -sp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generalized_force_is_the_transpose_of_the_point_jacobian() {
        let push = Push {
            force: Vector3::new(30.0, -20.0, 10.0),
            point: Vector3::new(0.1, -0.05, 0.04),
            start: 0.0,
            duration: 1.0,
        };
        let mut q = VectorQ::zeros();
        for (i, x) in [0.1, -0.2, 0.3, 0.4, -0.3, 0.2].iter().enumerate() {
            q[i] = *x;
        }
        let g = push.generalized_force(&q, &push.force);
        for i in 0..6 {
            let step = 1e-6;
            let (mut qp, mut qm) = (q, q);
            qp[i] += step;
            qm[i] -= step;
            let d = (push.application_point(&qp) - push.application_point(&qm)) / (2.0 * step);
            assert!((d.dot(&push.force) - g[i]).abs() < 1e-7, "row {i}");
        }
        assert!(g.rows(6, 12).iter().all(|&x| x == 0.0));
    }

    #[test]
    fn mean_force_delivers_the_impulse_on_any_grid() {
        let push = Push::at_centre(Vector3::new(200.0, 0.0, 0.0), 0.5, 0.1);
        let dt = 0.7e-3;
        let mut impulse = 0.0;
        let mut t = 0.0;
        while t < 1.0 {
            impulse += push.mean_force(t, t + dt).x * dt;
            t += dt;
        }
        assert!((impulse - 20.0).abs() < 1e-9, "{impulse}");
    }
}
