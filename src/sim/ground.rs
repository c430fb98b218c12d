//! The compliant ground: a spring-damper normal force that never pulls, and Coulomb friction
//! with stiction through a tangential spring anchored where the foot touched down, which slides
//! along with the foot whenever its force would leave the friction cone.
//!
//! Forces are evaluated at the *predicted* foot position p + h pdot of a substep of length h,
//! and reported with their sensitivity to the foot velocity (`gains`), so the plant can treat
//! the stiff springs and dampers implicitly (see [`CompliantPlant`](super::CompliantPlant)).
//! Whether a foot sticks or slides is decided on the force that acts at the end of the
//! implicit step, not on the prediction: a stiff spring's predicted force overshoots by far
//! more than the friction cone's width, and deciding on it makes feet slide that would stick.

use nalgebra::{Vector2, Vector3};

use super::SimError;
use crate::Model;

/// Ground parameters, per foot.
///
/// The defaults of [`GroundParams::for_model`]: the normal stiffness makes the standing robot
/// (its whole weight shared by four feet) sink [`STANDING_SINK`] = 1 mm; the normal damping gives
/// the body's vertical bounce on the four springs a damping ratio of [`DAMPING_RATIO`] = 0.8; the
/// tangential spring and damper are the same as the normal ones, so a foot at the edge of the
/// friction cone (|F_t| = mu F_z) is deflected elastically by only mu times the sink, 0.25 mm
/// with mu = 0.25, well below the 1 mm a foot may slip. For the 50 kg model: k = 1.226e5 N/m,
/// c = 1.98e3 N s/m, a bounce frequency of 15.8 Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundParams {
    /// Normal stiffness k_n (N/m): F_z = k_n depth - c_n zdot, clipped at zero (no pull).
    pub normal_stiffness: f64,
    /// Normal damping c_n (N s/m).
    pub normal_damping: f64,
    /// Stiffness k_t (N/m) of the stiction spring between the foot and its anchor.
    pub tangential_stiffness: f64,
    /// Damping c_t (N s/m) of the foot's tangential velocity while it sticks.
    pub tangential_damping: f64,
    /// Coulomb coefficient mu: the tangential force never exceeds mu F_z.
    pub friction_coefficient: f64,
    /// Height of the ground plane (m).
    pub height: f64,
}

/// How deep the standing robot sinks with [`GroundParams::for_model`] (m).
pub const STANDING_SINK: f64 = 1e-3;
/// Damping ratio of the body's vertical bounce with [`GroundParams::for_model`].
pub const DAMPING_RATIO: f64 = 0.8;

impl GroundParams {
    /// The documented defaults for `model`: see the type's documentation.
    pub fn for_model(model: &Model) -> Self {
        let weight = model.total_mass() * model.gravity;
        let k = weight / (4.0 * STANDING_SINK);
        // Vertical bounce: mass m on four springs k and dampers c: omega = sqrt(4 k / m),
        // zeta = 4 c / (2 m omega).
        let omega = (4.0 * k / model.total_mass()).sqrt();
        let c = DAMPING_RATIO * 2.0 * model.total_mass() * omega / 4.0;
        GroundParams {
            normal_stiffness: k,
            normal_damping: c,
            tangential_stiffness: k,
            tangential_damping: c,
            friction_coefficient: model.friction_coefficient,
            height: 0.0,
        }
    }

    /// The depth (m) at which a foot carries the normal force `normal` (N) at rest.
    pub fn static_sink(&self, normal: f64) -> f64 {
        normal / self.normal_stiffness
    }

    /// Every parameter finite, stiffnesses positive, dampings and mu not negative.
    pub fn validate(&self) -> Result<(), SimError> {
        let checks: [(&'static str, f64, bool, &'static str); 6] = [
            (
                "normal_stiffness",
                self.normal_stiffness,
                self.normal_stiffness > 0.0,
                "must be positive",
            ),
            (
                "normal_damping",
                self.normal_damping,
                self.normal_damping >= 0.0,
                "must not be negative",
            ),
            (
                "tangential_stiffness",
                self.tangential_stiffness,
                self.tangential_stiffness > 0.0,
                "must be positive",
            ),
            (
                "tangential_damping",
                self.tangential_damping,
                self.tangential_damping >= 0.0,
                "must not be negative",
            ),
            (
                "friction_coefficient",
                self.friction_coefficient,
                self.friction_coefficient >= 0.0,
                "must not be negative",
            ),
            ("height", self.height, true, "must be finite"),
        ];
        for (name, value, ok, reason) in checks {
            if !value.is_finite() {
                return Err(SimError::InvalidParameter {
                    name,
                    value,
                    reason: "must be finite",
                });
            }
            if !ok {
                return Err(SimError::InvalidParameter {
                    name,
                    value,
                    reason,
                });
            }
        }
        Ok(())
    }
}

/// The ground's state under one foot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootContact {
    /// The foot is below the ground plane.
    pub in_contact: bool,
    /// Where the foot touched down (world x, y); meaningful while `in_contact`.
    pub touchdown: Vector2<f64>,
    /// The stiction spring's anchor (world x, y): the touch-down point, moved along whenever
    /// the foot slides.
    pub anchor: Vector2<f64>,
}

/// The force of the ground on a foot for one substep if it sticks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForce {
    /// The force (world, ground on robot) at the predicted foot position p + h pdot, with the
    /// stiction spring holding the foot to its anchor.
    pub force: Vector3<f64>,
    /// Per world axis, -dF/d(pdot) of the implicit step (c + h k on each axis of an active
    /// spring-damper, 0 off the ground): F(pdot + dv) = force - gains .* dv.
    pub gains: Vector3<f64>,
    /// The foot is in contact but its predicted normal force vanished (it is being pulled
    /// off): no force.
    pub released: bool,
}

impl ContactForce {
    const NONE: ContactForce = ContactForce {
        force: Vector3::new(0.0, 0.0, 0.0),
        gains: Vector3::new(0.0, 0.0, 0.0),
        released: false,
    };
}

impl FootContact {
    /// The state of a foot at `p`: in contact, anchored where it stands, if below the ground
    /// (a foot exactly on the plane touches down when it first sinks).
    pub fn new(p: &Vector3<f64>, params: &GroundParams) -> Self {
        FootContact {
            in_contact: p.z < params.height,
            touchdown: p.xy(),
            anchor: p.xy(),
        }
    }

    /// Horizontal distance of the foot at `p` from its touch-down point; 0 off the ground.
    pub fn slip(&self, p: &Vector3<f64>) -> f64 {
        if self.in_contact {
            (p.xy() - self.touchdown).norm()
        } else {
            0.0
        }
    }

    /// The ground force on the foot at `p` moving at `pdot` over a substep of `h` seconds if
    /// it sticks, updating touch-down and lift-off. Whether it sticks is decided by the plant
    /// on the force that acts once the step is solved
    /// (see [`FootContact::slide_direction`]).
    pub fn stick(
        &mut self,
        params: &GroundParams,
        p: &Vector3<f64>,
        pdot: &Vector3<f64>,
        h: f64,
    ) -> ContactForce {
        let depth = params.height - p.z;
        if depth <= 0.0 {
            self.in_contact = false;
            return ContactForce::NONE;
        }
        if !self.in_contact {
            self.in_contact = true;
            self.touchdown = p.xy();
            self.anchor = p.xy();
        }
        let (kn, cn) = (params.normal_stiffness, params.normal_damping);
        let normal = kn * (depth - h * pdot.z) - cn * pdot.z;
        if normal <= 0.0 {
            return ContactForce {
                released: true,
                ..ContactForce::NONE
            };
        }
        let (kt, ct) = (params.tangential_stiffness, params.tangential_damping);
        let predicted = p.xy() + pdot.xy() * h;
        let tangential = -(predicted - self.anchor) * kt - pdot.xy() * ct;
        let (gn, gt) = (cn + h * kn, ct + h * kt);
        ContactForce {
            force: Vector3::new(tangential.x, tangential.y, normal),
            gains: Vector3::new(gt, gt, gn),
            released: false,
        }
    }

    /// Whether a foot that would need `force` to stick slides instead (Coulomb: the tangential
    /// force would leave the friction cone), and if so the unit direction of that tangential
    /// force, along which its friction then acts.
    pub fn slide_direction(params: &GroundParams, force: &Vector3<f64>) -> Option<Vector2<f64>> {
        let tangential = force.xy();
        let limit = params.friction_coefficient * force.z.max(0.0);
        let norm = tangential.norm();
        // norm > limit >= 0, so the direction exists.
        (norm > limit).then(|| tangential / norm)
    }

    /// After a substep in which the foot slid to `p` under the friction force `tangential`:
    /// the anchor follows, so that the spring alone carries that force there.
    pub fn slid_to(&mut self, params: &GroundParams, p: &Vector3<f64>, tangential: &Vector2<f64>) {
        self.anchor = p.xy() + tangential / params.tangential_stiffness;
    }
}
