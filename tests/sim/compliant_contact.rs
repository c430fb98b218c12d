//! The compliant ground makes and breaks contact: a robot dropped from a few centimetres lands
//! and comes to rest about a millimetre deep; an upward pull larger than its weight lifts the
//! feet off, and the plant says so. Bad inputs are refused without changing the state.

use crate::support::*;
use nalgebra::Vector3;
use quadbal::dynamics::{FootPositions, VectorQ};
use quadbal::sim::{CompliantPlant, GroundParams, Plant, Push, SimError};
use quadbal::{ContactSet, Dynamics};

const DT: f64 = 1e-3;

fn plant(drop: f64) -> CompliantPlant<Dyn> {
    let d = dynamics();
    let ground = GroundParams::for_model(d.model());
    let mut q = nominal();
    q[2] += drop;
    CompliantPlant::new(d, q, VectorQ::zeros(), ground).unwrap()
}

#[test]
fn a_dropped_robot_lands_and_comes_to_rest() {
    let mut plant = plant(0.02);
    // A joint PD: it damps the body's sway only lightly (period 0.4 s), so the robot rocks
    // gently for a while after landing.
    let pd = JointPd::standing(plant.dynamics(), 400.0, 4.0);
    let weight = plant.dynamics().model().total_mass() * plant.dynamics().model().gravity;
    assert_eq!(plant.contacts(), ContactSet::NONE);
    let mut landed = None;
    let mut impulse = 0.0;
    for k in 0..2000 {
        let tau = pd.torque(plant.q(), plant.v());
        let r = plant.step(&tau, &Push::NONE, DT).unwrap();
        if landed.is_none() && r.contacts() == ContactSet::ALL {
            landed = Some(r.time);
        }
        if k >= 1600 {
            assert_eq!(r.contacts(), ContactSet::ALL);
            impulse += r.feet.iter().map(|f| f.force.z).sum::<f64>() * DT;
        }
    }
    // Free fall of 2 cm takes sqrt(2 * 0.02 / 9.81) = 64 ms; the stance torques, with nothing
    // to push against, stretch the legs towards the ground meanwhile.
    let t = landed.expect("never landed");
    assert!((0.02..0.07).contains(&t), "landed at {t}");
    let mut p = FootPositions::zeros();
    plant.dynamics().foot_positions(plant.q(), &mut p);
    let mean = impulse / 0.4;
    eprintln!(
        "landed at {t:.3} s; after 2 s: feet {:.2?} mm deep, |v| {:.1e}, mean normal force over \
         the last 0.4 s {mean:.2} N (weight {weight:.2} N)",
        (0..4).map(|j| -1e3 * p[(2, j)]).collect::<Vec<_>>(),
        plant.v().norm()
    );
    assert!((mean - weight).abs() < 1e-2 * weight);
    assert!(
        plant.v().fixed_rows::<3>(0).norm() < 0.05,
        "body still moving"
    );
    for j in 0..4 {
        assert!((0.5e-3..2e-3).contains(&-p[(2, j)]));
    }
}

#[test]
fn a_strong_upward_pull_lifts_the_feet_off() {
    let mut plant = plant(-1e-3);
    let pd = JointPd::standing(plant.dynamics(), 100.0, 2.0);
    let pull = Push::at_centre(Vector3::new(0.0, 0.0, 1000.0), 0.1, 0.1);
    let mut lift_off = None;
    for _ in 0..200 {
        let tau = pd.torque(plant.q(), plant.v());
        let r = plant.step(&tau, &pull, DT).unwrap();
        if r.time <= 0.1 {
            assert!(!r.any_lift_off() && r.contacts() == ContactSet::ALL);
        }
        if r.any_lift_off() && lift_off.is_none() {
            lift_off = Some(r.time);
            assert!(r.feet.iter().all(|f| f.force.z >= 0.0), "the ground pulled");
        }
    }
    let t = lift_off.expect("no lift-off");
    eprintln!(
        "lift-off at {t:.3} s, body {:.3} m up",
        plant.q()[2] - nominal()[2]
    );
    assert!((0.1..0.2).contains(&t), "lift-off at {t}");
    assert_eq!(plant.contacts(), ContactSet::NONE);
}

#[test]
fn bad_inputs_are_refused_and_leave_the_state_alone() {
    let mut plant = plant(-1e-3);
    let before = (*plant.q(), *plant.v(), plant.time());
    let tau = JointPd::standing(plant.dynamics(), 0.0, 0.0).tau0;
    let mut nan = tau;
    nan[4] = f64::NAN;
    assert!(matches!(
        plant.step(&nan, &Push::NONE, DT),
        Err(SimError::NonFiniteTorque { .. })
    ));
    assert!(matches!(
        plant.step(&tau, &Push::NONE, 0.0),
        Err(SimError::InvalidStep { .. })
    ));
    let bad_push = Push::at_centre(Vector3::new(f64::INFINITY, 0.0, 0.0), 0.0, 1.0);
    assert!(matches!(
        plant.step(&tau, &bad_push, DT),
        Err(SimError::NonFinitePush { .. })
    ));
    assert_eq!(before, (*plant.q(), *plant.v(), plant.time()));
    let mut ground = GroundParams::for_model(plant.dynamics().model());
    ground.normal_stiffness = -1.0;
    let err = CompliantPlant::new(dynamics(), nominal(), VectorQ::zeros(), ground).unwrap_err();
    assert!(err.to_string().contains("normal_stiffness"), "{err}");
}
