//! The robot standing in the nominal stance under gravity-compensating torques (from the
//! least-norm static force distribution) stays put on both plants.
//!
//! Under these torques alone (no feedback) the stance is an equilibrium, but an unstable one:
//! with the joints torque-driven the stance is a mechanism whose pitch, roll and height modes
//! grow about tenfold every 0.2 s (rigid plant, from a 1e-6 rad/s perturbation). The rigid plant
//! starts exactly at the equilibrium and must hold it to round-off; the compliant plant, which
//! sinks into the ground first, adds a weak joint-space PD about the nominal joint angles, which
//! does no work at the equilibrium.

use std::time::Instant;

use crate::support::*;
use nalgebra::Vector3;
use quadbal::dynamics::VectorQ;
use quadbal::sim::{CompliantPlant, GroundParams, Plant, Push, RigidPlant};
use quadbal::{ContactSet, Dynamics, Leg};

const DT: f64 = 1e-3;
/// The compliant test's joint PD (N m/rad, N m s/rad).
const JOINT_STIFFNESS: f64 = 100.0;
const JOINT_DAMPING: f64 = 2.0;

fn body_position(q: &VectorQ) -> Vector3<f64> {
    Vector3::new(q[0], q[1], q[2])
}

fn body_angles(q: &VectorQ) -> Vector3<f64> {
    Vector3::new(q[3], q[4], q[5])
}

#[test]
fn rigid_standing_robot_stays_put() {
    let d = dynamics();
    let q0 = nominal();
    let (tau, f_static) = gravity_compensation(&d, &q0);
    let mut plant = RigidPlant::new(d, q0, VectorQ::zeros(), ContactSet::ALL).unwrap();
    for _ in 0..1000 {
        let r = plant.step(&tau, &Push::NONE, DT).unwrap();
        assert!(!r.any_slip() && !r.any_lift_off(), "{r:?}");
        for leg in Leg::ALL {
            let f = r.foot(leg).force;
            let expected = f_static.fixed_rows::<3>(3 * leg.index());
            assert!((f - expected).norm() < 1e-6, "{leg}: {f:?} vs {expected:?}");
        }
    }
    let q = plant.q();
    let dp = (body_position(q) - body_position(&q0)).norm();
    let da = (body_angles(q) - body_angles(&q0)).norm();
    eprintln!("rigid: body moved {dp:.2e} m, {da:.2e} rad in 1 s");
    assert!(dp < 1e-9 && da < 1e-9);
}

#[test]
fn compliant_standing_robot_settles_and_stays_put() {
    let d = dynamics();
    let q0 = nominal();
    let (tau, f_static) = gravity_compensation(&d, &q0);
    let ground = GroundParams::for_model(d.model());
    // Start with the feet already sunk by the mean static depth, so the ground carries the
    // robot from the first substep.
    let mean_fz = (0..4).map(|j| f_static[3 * j + 2]).sum::<f64>() / 4.0;
    let mut start = q0;
    start[2] -= ground.static_sink(mean_fz);
    let mut plant = CompliantPlant::new(d.clone(), start, VectorQ::zeros(), ground).unwrap();
    let joints = |q: &VectorQ| q.fixed_rows::<12>(6).into_owned();
    let torque = |q: &VectorQ, v: &VectorQ| {
        tau + (joints(&q0) - joints(q)) * JOINT_STIFFNESS - joints(v) * JOINT_DAMPING
    };
    // Settle.
    for _ in 0..500 {
        let tau = torque(plant.q(), plant.v());
        let r = plant.step(&tau, &Push::NONE, DT).unwrap();
        assert!(!r.any_slip() && !r.any_lift_off(), "{r:?}");
    }
    let settled = *plant.q();
    let started = Instant::now();
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    let mut last = None;
    for _ in 0..1000 {
        let tau = torque(plant.q(), plant.v());
        let r = plant.step(&tau, &Push::NONE, DT).unwrap();
        assert!(!r.any_slip() && !r.any_lift_off(), "{r:?}");
        assert_eq!(r.contacts(), ContactSet::ALL);
        let q = plant.q();
        worst.0 = worst
            .0
            .max((body_position(q) - body_position(&settled)).norm());
        worst.1 = worst.1.max((body_angles(q) - body_angles(&settled)).norm());
        worst.2 = worst
            .2
            .max(r.feet.iter().map(|f| f.slip).fold(0.0, f64::max));
        last = Some(r);
    }
    let wall = started.elapsed().as_secs_f64();
    let r = last.unwrap();
    let mut p = quadbal::dynamics::FootPositions::zeros();
    d.foot_positions(plant.q(), &mut p);
    let sink: Vec<f64> = Leg::ALL.iter().map(|l| -p[(2, l.index())]).collect();
    let forces: Vec<f64> = r.feet.iter().map(|f| f.force.z).collect();
    eprintln!(
        "compliant: sink {sink:.5?} m, normal forces {forces:.2?} N (static {:.2?}), body drift \
         {:.2e} m, {:.2e} rad over 1 s after settling, foot displacement {:.2e} m, body sank a further \
         {:.3e} m; 1 s simulated in {wall:.3} s wall (real-time factor {:.0})",
        (0..4).map(|j| f_static[3 * j + 2]).collect::<Vec<_>>(),
        worst.0,
        worst.1,
        worst.2,
        start[2] - plant.q()[2],
        1.0 / wall
    );
    for s in &sink {
        assert!((0.5e-3..2e-3).contains(s), "sink {s}");
    }
    assert!(worst.0 < 1e-3, "body drift {} m", worst.0);
    assert!(worst.1 < 1e-2, "body rotation {} rad", worst.1);
}
