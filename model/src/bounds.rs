//! The physical bounds on a model file's values, decided once: the validator checks them and
//! names the field and the bound. Within them M(q), h(q, v), the foot Jacobians and chi stay
//! finite at every q the joints can reach (angles within [`MAX_JOINT_ANGLE`]) and every v within
//! the runtime's state bounds (`quadbal::bounds`): every length is at most [`MAX_LENGTH`] and
//! every mass and inertia at most [`MAX_MASS`] and [`MAX_INERTIA`], so each term is a sum of a
//! few hundred products of numbers below 1e6 or so, far from the float range (1e308).
//! `docs/input-bounds.md` tabulates them.

/// Largest length (m): every component of the body size, the joint origins, the foot point,
/// the centres of mass, and the nominal base height. Ten metres: no legged robot is longer.
pub const MAX_LENGTH: f64 = 10.0;
/// Smallest body size (m) along each axis: a centimetre.
pub const MIN_BODY_SIZE: f64 = 0.01;
/// Longest leg offset (joint origin, foot point or link centre of mass), in body diagonals
/// (|offset| <= this * |body.size|): the legs are bounded relative to the body they carry.
pub const MAX_OFFSET_BODY_DIAGONALS: f64 = 4.0;
/// Mass range of the body (kg): 100 g to 10 t.
pub const BODY_MASS: (f64, f64) = (0.1, 1e4);
/// Largest mass of a leg link (kg); a link may be massless (0).
pub const MAX_MASS: f64 = 1e4;
/// Largest principal moment of inertia of any link (kg m^2): a 10 t body 10 m long has about
/// 1e5.
pub const MAX_INERTIA: f64 = 1e5;
/// Range of gravity (m/s^2): from the Moon's 1.6 to ten times the Earth's, within (0, 100].
pub const MAX_GRAVITY: f64 = 100.0;
/// Largest friction coefficient (rubber on concrete is about 1).
pub const MAX_FRICTION_COEFFICIENT: f64 = 10.0;
/// Largest joint position limit in magnitude (rad): one turn each way.
pub const MAX_JOINT_ANGLE: f64 = std::f64::consts::TAU;
/// Largest joint torque limit (N m).
pub const MAX_TORQUE: f64 = 1e5;
/// Largest joint velocity limit (rad/s): about 1,000 rpm, beyond any leg joint's output.
pub const MAX_JOINT_VELOCITY: f64 = 100.0;
