//! Fault injection: each plant given a non-finite torque, a non-finite push, a push so large
//! that its generalized force overflows, and a state whose dynamics overflow refuses the step
//! with the error that names the cause (not a later, unrelated one), and keeps its state.

use crate::support::*;
use nalgebra::Vector3;
use quadbal::dynamics::VectorQ;
use quadbal::sim::{CompliantPlant, GroundParams, Plant, Push, RigidPlant, SimError};
use quadbal::{ContactSet, Joint, Leg};

const DT: f64 = 1e-3;

fn rigid(v: VectorQ) -> Box<dyn Plant> {
    Box::new(RigidPlant::new(dynamics(), nominal(), v, ContactSet::ALL).unwrap())
}

fn compliant(v: VectorQ) -> Box<dyn Plant> {
    let mut q = nominal();
    q[2] -= 1e-3;
    let ground = GroundParams::for_model(&model());
    Box::new(CompliantPlant::new(dynamics(), q, v, ground).unwrap())
}

type Make = fn(VectorQ) -> Box<dyn Plant>;
const PLANTS: [(&str, Make); 2] = [("rigid", rigid), ("compliant", compliant)];

fn tau0() -> quadbal::sim::JointTorques {
    JointPd::standing(&dynamics(), 0.0, 0.0).tau0
}

/// Steps `plant` and checks that it failed without touching its state.
fn fails(plant: &mut dyn Plant, tau: &quadbal::sim::JointTorques, push: &Push) -> SimError {
    let before = (*plant.q(), *plant.v(), plant.time(), plant.contacts());
    let err = plant.step(tau, push, DT).unwrap_err();
    assert_eq!(
        before,
        (*plant.q(), *plant.v(), plant.time(), plant.contacts())
    );
    err
}

#[test]
fn a_non_finite_torque_names_its_joint() {
    for (name, make) in PLANTS {
        let mut plant = make(VectorQ::zeros());
        plant.step(&tau0(), &Push::NONE, DT).unwrap();
        let mut tau = tau0();
        tau[7] = f64::NEG_INFINITY;
        let err = fails(&mut *plant, &tau, &Push::NONE);
        match err {
            SimError::NonFiniteTorque {
                leg,
                joint,
                value,
                time,
            } => {
                assert_eq!((leg, joint), (Leg::LH, Joint::HFE), "{name}");
                assert_eq!(value, f64::NEG_INFINITY, "{name}");
                assert_eq!(time, DT, "{name}");
            }
            e => panic!("{name}: {e}"),
        }
        assert!(err.to_string().contains("joint LH HFE"), "{name}: {err}");
        tau[7] = tau0()[7];
        tau[0] = f64::NAN;
        assert!(
            matches!(
                fails(&mut *plant, &tau, &Push::NONE),
                SimError::NonFiniteTorque {
                    leg: Leg::LF,
                    joint: Joint::HAA,
                    ..
                }
            ),
            "{name}"
        );
    }
}

#[test]
fn a_non_finite_push_is_named() {
    for (name, make) in PLANTS {
        let mut plant = make(VectorQ::zeros());
        let mut push = Push::at_centre(Vector3::new(0.0, f64::INFINITY, 0.0), 0.0, 1.0);
        let e = fails(&mut *plant, &tau0(), &push);
        assert!(
            matches!(e, SimError::NonFinitePush { what: "force", time } if time == 0.0),
            "{name}: {e}"
        );
        push.force.y = 10.0;
        push.point.x = f64::NAN;
        let e = fails(&mut *plant, &tau0(), &push);
        assert!(
            matches!(e, SimError::NonFinitePush { what: "point", .. }),
            "{name}: {e}"
        );
        push.point.x = 0.0;
        push.duration = f64::INFINITY;
        let e = fails(&mut *plant, &tau0(), &push);
        assert!(
            matches!(e, SimError::NonFinitePush { what: "window", .. }),
            "{name}: {e}"
        );
        // Finite, but its moment about the body overflows.
        let huge = Push {
            force: Vector3::new(1e308, -1e308, 0.0),
            point: Vector3::new(0.0, 0.0, 10.0),
            start: 0.0,
            duration: 1.0,
        };
        let e = fails(&mut *plant, &tau0(), &huge);
        assert!(
            matches!(
                e,
                SimError::NonFinitePush {
                    what: "generalized force",
                    ..
                }
            ),
            "{name}: {e}"
        );
    }
}

/// A finite but huge push at the body centre: its generalized force is finite, the state it
/// makes is not usable. The step that makes it fails, naming the state.
#[test]
fn a_huge_finite_push_overflows_the_state_at_that_step() {
    for (name, make) in PLANTS {
        let mut plant = make(VectorQ::zeros());
        let push = Push::at_centre(Vector3::new(1e308, 0.0, 0.0), 2.0 * DT, 1.0);
        plant.step(&tau0(), &push, DT).unwrap();
        plant.step(&tau0(), &push, DT).unwrap();
        let e = fails(&mut *plant, &tau0(), &push);
        match e {
            SimError::NonFiniteState { which, time, .. } => {
                assert!(which == "q" || which == "v", "{name}: {e}");
                assert!((2.0 * DT..3.0 * DT).contains(&time), "{name}: {e}");
            }
            e => panic!("{name}: {e}"),
        }
        assert!(e.to_string().contains("state became non-finite"), "{e}");
    }
}

/// A velocity whose Coriolis terms overflow (v^2 > f64::MAX): NaN in the first substep.
#[test]
fn an_overflowing_velocity_is_caught_in_the_first_substep() {
    for (name, make) in PLANTS {
        let mut v = VectorQ::zeros();
        v[3] = 1e160; // yaw rate
        let mut plant = make(v);
        let e = fails(&mut *plant, &tau0(), &Push::NONE);
        assert!(
            matches!(e, SimError::NonFiniteState { time, .. } if time == 0.0),
            "{name}: {e}"
        );
    }
}

#[test]
fn a_non_finite_initial_state_is_named() {
    let mut q = nominal();
    q[4] = f64::NAN;
    let e = RigidPlant::new(dynamics(), q, VectorQ::zeros(), ContactSet::ALL).unwrap_err();
    assert!(
        matches!(
            e,
            SimError::NonFiniteInitial {
                which: "q",
                coordinate: 4,
                ..
            }
        ),
        "{e}"
    );
    let mut v = VectorQ::zeros();
    v[9] = f64::INFINITY;
    let ground = GroundParams::for_model(&model());
    let e = CompliantPlant::new(dynamics(), nominal(), v, ground).unwrap_err();
    assert!(
        matches!(
            e,
            SimError::NonFiniteInitial {
                which: "v",
                coordinate: 9,
                ..
            }
        ),
        "{e}"
    );
}

/// Through the simulation: the standing push of 1e308 N (issue 12: it overflowed the compliant
/// plant's state and the stop was blamed on a singular leg) is refused before the run, also
/// when it was set in code after the file was read, naming the field and the bound. (An overflow
/// that gets past the bounds is caught by the plants themselves: the tests above.)
#[test]
fn the_simulation_refuses_an_overflowing_push_up_front() {
    use quadbal::scenario::{PlantKind, RunError, Scenario, ScenarioError, Simulation};
    for plant in [PlantKind::Compliant, PlantKind::Rigid] {
        let mut s = Scenario::resolve("standing-push").unwrap();
        s.plant = plant;
        s.push.as_mut().unwrap().force =
            quadbal::scenario::PushForce::Newtons(Vector3::new(1e308, 0.0, 0.0));
        match Simulation::new(&s) {
            Err(RunError::Scenario(ScenarioError::Invalid { field, message, .. })) => {
                assert_eq!(field, "push.force", "{plant:?}");
                assert!(message.contains("weights of the robot"), "{message}");
            }
            Err(e) => panic!("{plant:?}: {e}"),
            Ok(_) => panic!("{plant:?}: a push of 1e308 N was accepted"),
        }
    }
}
