//! The same run twice gives bit-identical states and reports, on both plants.

use crate::support::*;
use nalgebra::Vector3;
use quadbal::dynamics::VectorQ;
use quadbal::sim::{CompliantPlant, GroundParams, Plant, Push, RigidPlant, StepReport};
use quadbal::{ContactSet, Dynamics};

fn run(plant: &mut impl Plant) -> (Vec<u64>, Vec<StepReport>) {
    let pd = JointPd::standing(&dynamics(), 100.0, 2.0);
    let push = Push {
        force: Vector3::new(150.0, 150.0, 0.0),
        point: Vector3::new(0.05, 0.0, 0.05),
        start: 0.1,
        duration: 0.1,
    };
    let mut bits = Vec::new();
    let mut reports = Vec::new();
    for _ in 0..300 {
        let tau = pd.torque(plant.q(), plant.v());
        reports.push(plant.step(&tau, &push, 1e-3).unwrap());
        bits.extend(
            plant
                .q()
                .iter()
                .chain(plant.v().iter())
                .map(|x| x.to_bits()),
        );
    }
    (bits, reports)
}

#[test]
fn rigid_runs_are_identical() {
    let make =
        || RigidPlant::new(dynamics(), nominal(), VectorQ::zeros(), ContactSet::ALL).unwrap();
    let (a, ra) = run(&mut make());
    let (b, rb) = run(&mut make());
    assert!(a == b, "states differ");
    assert!(ra == rb, "reports differ");
}

#[test]
fn compliant_runs_are_identical() {
    let make = || {
        let d = dynamics();
        let ground = GroundParams::for_model(d.model());
        let mut q = nominal();
        q[2] -= 1e-3;
        CompliantPlant::new(d, q, VectorQ::zeros(), ground).unwrap()
    };
    let (a, ra) = run(&mut make());
    let (b, rb) = run(&mut make());
    assert!(a == b, "states differ");
    assert!(ra == rb, "reports differ");
    assert!(
        ra.iter().any(|r| r.any_slip()),
        "the push should make the feet slide"
    );
}
