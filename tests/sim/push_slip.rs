//! A large tangential push on a robot that holds its posture (gravity compensation and a stiff
//! joint PD): the rigid plant reports that its pinned feet would slip, and on the compliant
//! plant they do slide.
//!
//! With gravity compensation alone (no feedback at all) a push does not load the feet: the
//! constant torques do not resist the body's motion, the body simply accelerates, and the light
//! legs pass on almost nothing but their static forces (friction ratio 0.02 under 200 N on the
//! rigid plant). The push reaches the ground only through a stiff leg.

use crate::support::*;
use nalgebra::Vector3;
use quadbal::dynamics::VectorQ;
use quadbal::sim::{CompliantPlant, GroundParams, Plant, Push, RigidPlant};
use quadbal::{ContactSet, Dynamics};

const DT: f64 = 1e-3;
/// The posture-holding joint PD (N m/rad, N m s/rad).
const STIFFNESS: f64 = 1500.0;
/// More joint damping destabilizes the 1 kHz sampled PD once a foot slides (the leg's joints
/// then see only the light leg links); at 5 kHz 20 N m s/rad is fine.
const DAMPING: f64 = 5.0;

/// 200 N along +x at the body centre from 0.1 s for 0.1 s: more than mu times the weight
/// (0.25 * 490 N), so no distribution of the contact forces can hold it without slipping.
fn push() -> Push {
    Push::at_centre(Vector3::new(200.0, 0.0, 0.0), 0.1, 0.1)
}

#[test]
fn rigid_plant_reports_a_would_be_slip() {
    let d = dynamics();
    let q0 = nominal();
    let pd = JointPd::standing(&d, STIFFNESS, DAMPING);
    let mut plant = RigidPlant::new(d, q0, VectorQ::zeros(), ContactSet::ALL).unwrap();
    let mut first_slip = None;
    let mut max_ratio = 0.0f64;
    for k in 0..150 {
        let tau = pd.torque(plant.q(), plant.v());
        let r = plant.step(&tau, &push(), DT).unwrap();
        if k < 100 {
            assert!(!r.any_slip(), "slip before the push at {}", r.time);
        } else {
            max_ratio = r
                .feet
                .iter()
                .map(|f| f.friction_ratio)
                .fold(max_ratio, f64::max);
        }
        if r.any_slip() && first_slip.is_none() {
            first_slip = Some(r.time);
        }
        // The pinned feet do not move whatever the forces.
        assert!(r.feet.iter().all(|f| f.contact && f.slip == 0.0));
    }
    eprintln!("rigid: first would-be slip at {first_slip:?} s, max friction ratio {max_ratio:.2}");
    let t = first_slip.expect("no slip reported");
    assert!((0.1..0.2).contains(&t), "slip reported at {t}");
    assert!(max_ratio > 0.25);
}

#[test]
fn compliant_feet_slide() {
    let d = dynamics();
    let q0 = nominal();
    let pd = JointPd::standing(&d, STIFFNESS, DAMPING);
    let (_, f) = gravity_compensation(&d, &q0);
    let ground = GroundParams::for_model(d.model());
    let mut start = q0;
    start[2] -= ground.static_sink(f[2]);
    let mut plant = CompliantPlant::new(d, start, VectorQ::zeros(), ground).unwrap();
    let mut first_slip = None;
    let mut max_slip = 0.0f64;
    for k in 0..200 {
        let tau = pd.torque(plant.q(), plant.v());
        let r = plant.step(&tau, &push(), DT).unwrap();
        if k < 100 {
            assert!(!r.any_slip(), "slip before the push at {}", r.time);
        }
        if r.any_slip() && first_slip.is_none() {
            first_slip = Some(r.time);
        }
        max_slip = r.feet.iter().map(|f| f.slip).fold(max_slip, f64::max);
    }
    eprintln!("compliant: first slip at {first_slip:?} s, feet slid up to {max_slip:.4} m");
    let t = first_slip.expect("no slip");
    assert!((0.1..0.2).contains(&t), "slip at {t}");
    assert!(max_slip > 1e-3, "feet slid only {max_slip} m");
}

/// On ice (mu = 0) every loaded foot slides from the first substep with no friction at all:
/// the plant stays finite, the ground's force on each foot is purely normal, and the push moves
/// the robot as a whole, so its horizontal momentum grows by the push's impulse (20 N s).
#[test]
fn frictionless_feet_slide_without_friction() {
    let d = dynamics();
    let q0 = nominal();
    let pd = JointPd::standing(&d, STIFFNESS, DAMPING);
    let (_, f) = gravity_compensation(&d, &q0);
    let ground = GroundParams {
        friction_coefficient: 0.0,
        ..GroundParams::for_model(d.model())
    };
    let mut start = q0;
    start[2] -= ground.static_sink(f[2]);
    let mut plant = CompliantPlant::new(d, start, VectorQ::zeros(), ground).unwrap();
    for _ in 0..300 {
        let tau = pd.torque(plant.q(), plant.v());
        let r = plant.step(&tau, &push(), DT).unwrap();
        assert!(plant
            .q()
            .iter()
            .chain(plant.v().iter())
            .all(|x| x.is_finite()));
        for foot in &r.feet {
            assert_eq!((foot.force.x, foot.force.y), (0.0, 0.0), "at {}", r.time);
        }
    }
    let [px, py] = horizontal_momentum(plant.dynamics(), plant.q(), plant.v());
    eprintln!("on ice: horizontal momentum after the push ({px:.3}, {py:.3}) N s");
    assert!((px - 20.0).abs() < 1e-6 * 20.0, "p_x = {px}");
    assert!(py.abs() < 1e-9, "p_y = {py}");
}
