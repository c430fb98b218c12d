//! Spatial (6D) vector algebra after Featherstone, "Rigid Body Dynamics Algorithms" (2008), ch. 2,
//! on nalgebra 3-vectors: motion vectors [angular; linear], force vectors [moment; force],
//! Plücker transforms and spatial inertias. Everything is `Copy` and lives on the stack.

use core::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// A spatial motion vector (velocity, acceleration, joint axis): angular part, then the linear
/// velocity of the body-fixed point at the frame origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Angular part ω, in the frame's coordinates (rad/s for a velocity, rad/s² for an
    /// acceleration; a unit axis for a revolute joint's subspace).
    pub angular: Vector3<f64>,
    /// Linear part: the velocity of the body-fixed point at the frame origin (m/s). For an
    /// acceleration (m/s²) this is the spatial one, not that point's classical acceleration.
    pub linear: Vector3<f64>,
}

/// A spatial force vector: moment about the frame origin, then the force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Force {
    /// Moment about the frame origin (N m), in the frame's coordinates.
    pub angular: Vector3<f64>,
    /// Force (N), in the frame's coordinates.
    pub linear: Vector3<f64>,
}

impl Motion {
    /// The motion [angular; linear].
    pub const fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Motion { angular, linear }
    }

    /// No motion.
    pub fn zero() -> Self {
        Motion::new(Vector3::zeros(), Vector3::zeros())
    }

    /// The 6-vector [angular; linear].
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.angular.x,
            self.angular.y,
            self.angular.z,
            self.linear.x,
            self.linear.y,
            self.linear.z,
        )
    }

    /// `self ×m m`: the motion cross product (derivative of `m` moving with velocity `self`).
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion::new(
            self.angular.cross(&m.angular),
            self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        )
    }

    /// `self ×* f`: the force cross product.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(
            self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            self.angular.cross(&f.linear),
        )
    }

    /// The scalar product with a force (power).
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }

    /// Linear velocity (or spatial linear acceleration) of the body-fixed point at `r`.
    pub fn linear_at(&self, r: &Vector3<f64>) -> Vector3<f64> {
        self.linear + self.angular.cross(r)
    }
}

impl Force {
    /// The force [moment; force].
    pub const fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Force { angular, linear }
    }

    /// No force.
    pub fn zero() -> Self {
        Force::new(Vector3::zeros(), Vector3::zeros())
    }

    /// The 6-vector [moment; force].
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.angular.x,
            self.angular.y,
            self.angular.z,
            self.linear.x,
            self.linear.y,
            self.linear.z,
        )
    }
}

macro_rules! vector_ops {
    ($t:ident) => {
        impl Add for $t {
            type Output = $t;
            fn add(self, o: $t) -> $t {
                $t::new(self.angular + o.angular, self.linear + o.linear)
            }
        }
        impl Sub for $t {
            type Output = $t;
            fn sub(self, o: $t) -> $t {
                $t::new(self.angular - o.angular, self.linear - o.linear)
            }
        }
        impl AddAssign for $t {
            fn add_assign(&mut self, o: $t) {
                self.angular += o.angular;
                self.linear += o.linear;
            }
        }
        impl Neg for $t {
            type Output = $t;
            fn neg(self) -> $t {
                $t::new(-self.angular, -self.linear)
            }
        }
        impl Mul<f64> for $t {
            type Output = $t;
            fn mul(self, s: f64) -> $t {
                $t::new(self.angular * s, self.linear * s)
            }
        }
    };
}
vector_ops!(Motion);
vector_ops!(Force);

/// A Plücker coordinate transform `B X A` from frame A (parent) to frame B (child):
/// `rotation` E takes A coordinates to B coordinates, `translation` r is the origin of B in A
/// coordinates. As a 6x6 motion matrix it is [E 0; -E r× E].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// E: takes A coordinates to B coordinates (the transpose of B's orientation in A).
    pub rotation: Matrix3<f64>,
    /// r: the origin of B relative to the origin of A, in A coordinates (m).
    pub translation: Vector3<f64>,
}

impl Transform {
    /// B coincides with A.
    pub fn identity() -> Self {
        Transform {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// Frame B is frame A shifted by `r` (A coordinates), not rotated.
    pub fn translation(r: Vector3<f64>) -> Self {
        Transform {
            rotation: Matrix3::identity(),
            translation: r,
        }
    }

    /// Frame B is frame A rotated by `r_ab` (the orientation of B in A, i.e. B coordinates to A
    /// coordinates), same origin.
    pub fn rotation(r_ab: Matrix3<f64>) -> Self {
        Transform {
            rotation: r_ab.transpose(),
            translation: Vector3::zeros(),
        }
    }

    /// `X m`: a motion vector in A coordinates expressed in B coordinates.
    pub fn apply_motion(&self, m: &Motion) -> Motion {
        Motion::new(
            self.rotation * m.angular,
            self.rotation * (m.linear - self.translation.cross(&m.angular)),
        )
    }

    /// `X^-1 m`: a motion vector in B coordinates expressed in A coordinates.
    pub fn inverse_apply_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation.transpose() * m.angular;
        Motion::new(
            w,
            self.rotation.transpose() * m.linear + self.translation.cross(&w),
        )
    }

    /// `X* f`: a force vector in A coordinates expressed in B coordinates.
    pub fn apply_force(&self, f: &Force) -> Force {
        Force::new(
            self.rotation * (f.angular - self.translation.cross(&f.linear)),
            self.rotation * f.linear,
        )
    }

    /// `X^T f`: a force vector in B coordinates expressed in A coordinates.
    pub fn transpose_apply_force(&self, f: &Force) -> Force {
        let force = self.rotation.transpose() * f.linear;
        Force::new(
            self.rotation.transpose() * f.angular + self.translation.cross(&force),
            force,
        )
    }

    /// `X^T I X`: an inertia in B coordinates expressed in A coordinates.
    pub fn transpose_apply_inertia(&self, inertia: &SpatialInertia) -> SpatialInertia {
        let et = self.rotation.transpose();
        let r = self.translation;
        let m = inertia.mass;
        let eh = et * inertia.first_moment;
        let rx = skew(&r);
        let rotational =
            et * inertia.rotational * self.rotation - rx * skew(&eh) - skew(&(eh + r * m)) * rx;
        SpatialInertia {
            mass: m,
            first_moment: eh + r * m,
            rotational,
        }
    }

    /// The composition `self * other`: first `other` (A to B), then `self` (B to C).
    pub fn compose(&self, other: &Transform) -> Transform {
        Transform {
            rotation: self.rotation * other.rotation,
            translation: other.translation + other.rotation.transpose() * self.translation,
        }
    }

    /// The 6x6 motion transform matrix [E 0; -E r× E].
    pub fn motion_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        let e = self.rotation;
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&e);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&e);
        x.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(-e * skew(&self.translation)));
        x
    }
}

/// The spatial inertia of a rigid body about a frame's origin, in that frame: mass m, first
/// moment h = m c (c the centre of mass) and the rotational inertia about the origin
/// Ī = I_c + m (|c|² 1 - c cᵀ). As a 6x6 matrix it is [Ī h×; h×ᵀ m 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialInertia {
    /// m (kg).
    pub mass: f64,
    /// h = m c, c the centre of mass in the frame's coordinates (kg m).
    pub first_moment: Vector3<f64>,
    /// Ī: rotational inertia about the frame origin, not the centre of mass (kg m²).
    pub rotational: Matrix3<f64>,
}

impl SpatialInertia {
    /// A massless body, such as the links between the root joints.
    pub fn zero() -> Self {
        SpatialInertia {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// From the mass, the centre of mass and the rotational inertia about the centre of mass.
    pub fn from_com(mass: f64, com: &Vector3<f64>, inertia_com: &Matrix3<f64>) -> Self {
        let cx = skew(com);
        SpatialInertia {
            mass,
            first_moment: com * mass,
            rotational: inertia_com - cx * cx * mass,
        }
    }

    /// The 6x6 matrix [Ī h×; h×ᵀ m 1].
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut i = Matrix6::zeros();
        let hx = skew(&self.first_moment);
        i.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotational);
        i.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        i.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        i.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.mass));
        i
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    fn add(self, o: SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            rotational: self.rotational + o.rotational,
        }
    }
}

impl AddAssign for SpatialInertia {
    fn add_assign(&mut self, o: SpatialInertia) {
        *self = *self + o;
    }
}

impl Mul<&Motion> for &SpatialInertia {
    type Output = Force;
    /// `I v` = [Ī ω + h × v; m v - h × ω].
    fn mul(self, v: &Motion) -> Force {
        Force::new(
            self.rotational * v.angular + self.first_moment.cross(&v.linear),
            v.linear * self.mass - self.first_moment.cross(&v.angular),
        )
    }
}

/// The cross-product matrix: `skew(a) b = a × b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Rotation matrix about the unit axis `axis` by `angle` (right-handed), by Rodrigues' formula
/// c 1 + s k× + (1 - c) k kᵀ, written out element by element.
pub fn axis_angle(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    Matrix3::new(
        c + t * x * x,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        c + t * y * y,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        c + t * z * z,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_transform() -> Transform {
        Transform {
            rotation: axis_angle(&Vector3::new(0.36, 0.48, 0.8), 0.7),
            translation: Vector3::new(0.3, -0.2, 0.5),
        }
    }

    fn sample_inertia() -> SpatialInertia {
        SpatialInertia::from_com(
            2.5,
            &Vector3::new(0.1, -0.05, 0.2),
            &Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.2, -0.03, 0.02, -0.03, 0.25),
        )
    }

    fn close(a: &Matrix6<f64>, b: &Matrix6<f64>) -> bool {
        (a - b).norm() <= 1e-13 * (1.0 + a.norm())
    }

    #[test]
    fn transforms_match_their_matrices() {
        let x = sample_transform();
        let xm = x.motion_matrix();
        let m = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(1.0, -2.0, 0.5));
        let f = Force::new(Vector3::new(-0.4, 0.7, 0.2), Vector3::new(0.3, 0.1, -1.1));
        let eps = 1e-14;
        assert!((x.apply_motion(&m).to_vector() - xm * m.to_vector()).norm() < eps);
        let xinv = xm.try_inverse().unwrap();
        assert!((x.inverse_apply_motion(&m).to_vector() - xinv * m.to_vector()).norm() < eps);
        // X* = X^-T
        assert!((x.apply_force(&f).to_vector() - xinv.transpose() * f.to_vector()).norm() < eps);
        assert!(
            (x.transpose_apply_force(&f).to_vector() - xm.transpose() * f.to_vector()).norm() < eps
        );
        let i = sample_inertia();
        assert!(close(
            &x.transpose_apply_inertia(&i).matrix(),
            &(xm.transpose() * i.matrix() * xm)
        ));
        let y = Transform {
            rotation: axis_angle(&Vector3::new(0.0, 0.6, 0.8), -1.2),
            translation: Vector3::new(-0.1, 0.4, 0.05),
        };
        assert!(close(
            &y.compose(&x).motion_matrix(),
            &(y.motion_matrix() * xm)
        ));
    }

    #[test]
    fn inertia_and_cross_products_match_their_matrices() {
        let i = sample_inertia();
        let v = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(1.0, -2.0, 0.5));
        let m = Motion::new(Vector3::new(-0.7, 0.2, 0.4), Vector3::new(0.2, 0.9, -0.6));
        assert!(((&i * &v).to_vector() - i.matrix() * v.to_vector()).norm() < 1e-14);
        // v×m as a matrix [w× 0; v× w×]; v×* = -(v×m)^T
        let mut crm = Matrix6::zeros();
        crm.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&skew(&v.angular));
        crm.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&skew(&v.angular));
        crm.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew(&v.linear));
        assert!((v.cross_motion(&m).to_vector() - crm * m.to_vector()).norm() < 1e-14);
        let f = &i * &m;
        assert!((v.cross_force(&f).to_vector() + crm.transpose() * f.to_vector()).norm() < 1e-14);
        // the inertia is symmetric positive definite
        assert!(i.matrix().cholesky().is_some());
        assert!((i.matrix() - i.matrix().transpose()).norm() == 0.0);
    }

    #[test]
    fn rodrigues_is_a_right_handed_rotation() {
        let r = axis_angle(&Vector3::z(), 0.5);
        let e = r * Vector3::x();
        assert!((e - Vector3::new(0.5f64.cos(), 0.5f64.sin(), 0.0)).norm() < 1e-15);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-15);
        let axis = Vector3::new(0.36, 0.48, 0.8);
        let k = skew(&axis);
        let series = Matrix3::identity() + k * 0.7f64.sin() + k * k * (1.0 - 0.7f64.cos());
        assert!((axis_angle(&axis, 0.7) - series).norm() < 1e-15);
        assert!((axis_angle(&axis, 0.7) * axis - axis).norm() < 1e-15);
    }
}
