//! Every one of the 16 contact sets (flight to full stance) gives a finite, plant-consistent
//! command, and a swing foot with a Cartesian target gets the joint accelerations of its PD law.

use crate::support::*;
use nalgebra::Vector3;
use quadbal::controller::{
    BalanceController, FootTarget, PseudoInverseController, QpController, Reference, TickStatus,
};
use quadbal::dynamics::{Dynamics, FootVector};
use quadbal::{ContactSet, Leg};

#[test]
fn every_contact_set_gives_a_consistent_command() {
    let d = dynamics();
    let mut qp = QpController::new(dynamics(), settings()).unwrap();
    let mut pinv = PseudoInverseController::new(dynamics(), settings()).unwrap();
    let mut rng = rng(41);
    for set in ContactSet::all() {
        for _ in 0..5 {
            let state = random_state(&mut rng);
            let e = eval(&d, set, &state);
            for cmd in [
                qp.step(&state, &at_rest(), set).unwrap(),
                pinv.step(&state, &at_rest(), set).unwrap(),
            ] {
                assert!(cmd.tau.iter().all(|t| t.is_finite()), "{set}");
                assert_eq!(cmd.n_ind, set.n_ind());
                assert_eq!(cmd.stance_forces().count(), set.n_stance());
                for leg in set.swing_legs() {
                    assert!(cmd.force(leg).is_none());
                    assert_eq!(cmd.forces.column(leg.index()).norm(), 0.0);
                }
                if cmd.status != TickStatus::Unconstrained {
                    assert_eq!(cmd.status, TickStatus::Solved, "{set}");
                    assert!(dynamics_residual(&e, set, &cmd) <= 1e-8, "{set}");
                    let fric = friction_violation(&cmd, 0.25, settings().friction_model);
                    assert!(set.n_stance() == 0 || fric <= 1e-7, "{set}: {fric}");
                }
                // The baseline applies the desired accelerations whatever the forces can do: with
                // fewer than three feet (two point feet exert no moment about the line through
                // them) its least-squares forces cannot realise them.
                if cmd.status == TickStatus::Unconstrained && set.n_stance() < 3 {
                    continue;
                }
                let qdd = plant_acceleration(&e, &cmd);
                assert!(
                    (qdd - cmd.qdd).norm() <= 1e-8 * cmd.qdd.norm().max(1.0),
                    "{set}: plant, {:?}",
                    cmd.status
                );
            }
        }
    }
}

#[test]
fn swing_foot_target_maps_through_the_leg_jacobian() {
    let d = dynamics();
    let set = three_feet();
    let mut rng = rng(42);
    let state = random_state(&mut rng);
    let mut reference = Reference::at_rest(nominal());
    let e = eval(&d, set, &state);
    let p = e.feet.column(Leg::LF.index()).into_owned();
    let target = FootTarget {
        position: p + Vector3::new(0.02, 0.0, 0.05),
        velocity: Vector3::new(0.1, 0.0, 0.2),
        acceleration: Vector3::new(0.0, 0.0, 1.0),
    };
    reference.swing_feet[Leg::LF.index()] = Some(target);
    let s = settings();
    let mut qp = QpController::new(dynamics(), s.clone()).unwrap();
    let cmd = qp.step(&state, &reference, set).unwrap();
    // The desired foot acceleration from the desired body and leg accelerations.
    let des = cmd.qdd_ind_desired;
    let mut jdv = FootVector::zeros();
    d.foot_jdot_v(&state.q, &state.v, &mut jdv);
    let rows = e.jac.fixed_view::<3, 18>(0, 0);
    let v_foot = rows * state.v;
    let col = set.independent_index(Leg::LF).unwrap();
    let mut qdd = state.v * 0.0;
    for i in 0..6 {
        qdd[i] = des[i];
    }
    for k in 0..3 {
        qdd[Leg::LF.first_coordinate() + k] = des[col + k];
    }
    let a_foot = rows * qdd + jdv.fixed_rows::<3>(0);
    let a_star = target.acceleration
        + (target.velocity - v_foot) * s.kv_foot
        + (target.position - p) * s.kp_foot;
    assert!(
        (a_foot - a_star).norm() <= 1e-6 * a_star.norm(),
        "{a_foot} vs {a_star}"
    );
}
