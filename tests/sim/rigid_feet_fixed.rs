//! The rigid plant holds its stance feet exactly on their anchors (to 1e-9 m, with zero
//! velocity) through a swing, a push and a touch-down, and its reconstructed contact forces
//! satisfy the full equations of motion (4).

use crate::support::*;
use nalgebra::Vector3;
use quadbal::dynamics::{FootJacobians, FootPositions, MatrixV, VectorQ};
use quadbal::sim::{JointTorques, Plant, Push, RigidPlant};
use quadbal::{ContactSet, Dynamics, Leg, N_BASE};

const DT: f64 = 1e-3;

#[test]
fn stance_feet_stay_on_their_anchors() {
    let d = dynamics();
    let pd = JointPd::standing(&d, 150.0, 3.0);
    let q0 = nominal();
    let mut plant = RigidPlant::new(d.clone(), q0, VectorQ::zeros(), ContactSet::ALL).unwrap();
    let push = Push {
        force: Vector3::new(40.0, -80.0, 10.0),
        point: Vector3::new(0.1, 0.05, 0.05),
        start: 0.15,
        duration: 0.1,
    };
    let swing = ContactSet::ALL.without(Leg::LF);
    let (mut worst_p, mut worst_v, mut worst_eq) = (0.0f64, 0.0f64, 0.0f64);
    let (mut p, mut jac, mut m) = (
        FootPositions::zeros(),
        FootJacobians::zeros(),
        MatrixV::zeros(),
    );
    let mut lifted = 0.0f64;
    for k in 0..500 {
        let t = k as f64 * DT;
        if k == 100 {
            plant.set_stance(swing).unwrap();
        }
        if k == 350 {
            plant.set_stance(ContactSet::ALL).unwrap();
        }
        let mut tau = pd.torque(plant.q(), plant.v());
        if plant.stance() == swing {
            // Raise LF: bend its knee further (knees bend negative) while it swings.
            let bend = 0.3 * (std::f64::consts::PI * (t - 0.1) / 0.25).sin();
            tau[1] += 150.0 * bend;
            tau[2] -= 150.0 * 2.0 * bend;
        }
        tau += JointTorques::from_fn(|i, _| 2.0 * (0.37 * i as f64 + 31.0 * t).sin());

        // Forces of this step, checked against the unactuated rows of (4) at the start state.
        let (q, v) = (*plant.q(), *plant.v());
        let anchors = plant.anchors();
        let r = plant.step(&tau, &push, DT).unwrap();
        let (qn, vn) = (*plant.q(), *plant.v());
        d.foot_positions(&qn, &mut p);
        d.foot_jacobians(&qn, &mut jac);
        let foot_v = jac * vn;
        for leg in plant.stance().stance_legs() {
            let j = leg.index();
            if let Some(a) = anchors[j] {
                worst_p = worst_p.max((p.column(j) - a).norm());
            }
            worst_v = worst_v.max(foot_v.fixed_rows::<3>(3 * j).norm());
        }
        if plant.stance() == swing {
            lifted = lifted.max(p[(2, 0)]);
        }
        // Unactuated rows: M_1 qdd + h_ua = J_ua^T F + (J_push^T F_push)_ua, with qdd the
        // velocity change over the step.
        let mut h = VectorQ::zeros();
        d.mass_matrix(&q, &mut m);
        d.nonlinear_effects(&q, &v, &mut h);
        d.foot_jacobians(&q, &mut jac);
        let qdd = (vn - v) / DT;
        let mut jt_f = push.generalized_force(&q, &push.mean_force(t, t + DT));
        for leg in Leg::ALL {
            jt_f += jac.fixed_rows::<3>(3 * leg.index()).transpose() * r.foot(leg).force;
        }
        let ua = (m * qdd + h - jt_f).fixed_rows::<N_BASE>(0).norm();
        worst_eq = worst_eq.max(ua / (d.model().total_mass() * d.model().gravity));
    }
    eprintln!(
        "stance feet: worst position error {worst_p:.2e} m, worst velocity {worst_v:.2e} m/s, \
         LF lifted {lifted:.3} m, unactuated-row residual {worst_eq:.2e} of the weight"
    );
    assert!(worst_p < 1e-9, "foot moved {worst_p} m");
    assert!(worst_v < 1e-9, "foot velocity {worst_v} m/s");
    assert!(lifted > 0.01, "LF did not swing: {lifted}");
    // qdd from the velocity change differs from the step's acceleration by the change of chi
    // over the step (first order in the step).
    assert!(
        worst_eq < 0.05,
        "unactuated rows off by {worst_eq} of the weight"
    );
}

/// On a plant with a ground, a foot put down is projected onto it exactly (its leg's joints
/// moved, the body and the other feet untouched) and stays there; without one it is pinned
/// where it is. A ground that is not a number is refused.
#[test]
fn a_touchdown_is_projected_onto_the_ground() {
    let d = dynamics();
    let q0 = nominal();
    let three = ContactSet::ALL.without(Leg::LF);
    let mut p0 = FootPositions::zeros();
    d.foot_positions(&q0, &mut p0);
    // The ground 0.5 mm above LF (the foot short of it) and 0.3 mm below it (the foot in it).
    for offset in [5e-4, -3e-4] {
        let ground = p0[(2, Leg::LF.index())] + offset;
        let mut plant = RigidPlant::new(d.clone(), q0, VectorQ::zeros(), three)
            .unwrap()
            .with_ground(ground)
            .unwrap();
        assert_eq!(plant.ground(), Some(ground));
        plant.set_stance(ContactSet::ALL).unwrap();
        let mut p = FootPositions::zeros();
        d.foot_positions(plant.q(), &mut p);
        let lf = Leg::LF.index();
        assert!(
            (p[(2, lf)] - ground).abs() <= 1e-12,
            "{offset}: {}",
            p[(2, lf)]
        );
        assert!(
            (p.column(lf).xy() - p0.column(lf).xy()).norm() <= 1e-12,
            "{offset}"
        );
        for leg in three.stance_legs() {
            let j = leg.index();
            assert!((p.column(j) - p0.column(j)).norm() <= 1e-12, "{leg}");
        }
        assert_eq!(
            plant.q().fixed_rows::<N_BASE>(0),
            q0.fixed_rows::<N_BASE>(0)
        );
        assert_eq!(
            plant.anchors()[lf].unwrap(),
            Vector3::new(p0[(0, lf)], p0[(1, lf)], ground)
        );
        let pd = JointPd::standing(&d, 150.0, 3.0);
        for _ in 0..50 {
            let tau: JointTorques = pd.torque(plant.q(), plant.v());
            plant.step(&tau, &Push::NONE, DT).unwrap();
        }
        d.foot_positions(plant.q(), &mut p);
        assert!(
            (p[(2, lf)] - ground).abs() <= 1e-9,
            "{offset}: {}",
            p[(2, lf)]
        );
    }
    // Without a ground the foot stays where it is.
    let mut plant = RigidPlant::new(d.clone(), q0, VectorQ::zeros(), three).unwrap();
    assert_eq!(plant.ground(), None);
    plant.set_stance(ContactSet::ALL).unwrap();
    assert_eq!(plant.q(), &q0);
    assert!(RigidPlant::new(d.clone(), q0, VectorQ::zeros(), three)
        .unwrap()
        .with_ground(f64::NAN)
        .is_err());
}
