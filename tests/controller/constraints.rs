//! On 200 seeded random states near the nominal stance, with four and with three feet: every
//! force inside its friction pyramid (or cone) with F_z >= 0 to 1e-7, the COP inside every
//! margin row, the dynamics equality (35) to 1e-8, and the torques consistent with the plant.

use crate::support::*;
use quadbal::controller::{BalanceController, FrictionModel, QpController, Settings, TickStatus};
use quadbal::{ContactSet, Dynamics, GeneratedDynamics};

/// With and without the warm start, and with the pyramid on the active-set solver and on
/// Clarabel alone (so that the active-set solver cold and warm, the warm-started active set of
/// Clarabel's path and Clarabel with its polish are all checked).
fn check(contacts: ContactSet, friction: FrictionModel, seed: u64) {
    for active_set in [true, false] {
        for warm in [true, false] {
            let mut s = settings();
            s.friction_model = friction;
            s.solver.warm_start = warm;
            s.solver.active_set = active_set;
            let ctrl = QpController::new(dynamics(), s.clone()).unwrap();
            run(ctrl, &s, contacts, friction, seed);
        }
    }
}

/// The controller on any dynamics; every check against the numeric dynamics.
fn run<D: Dynamics>(
    mut ctrl: QpController<D>,
    settings: &Settings,
    contacts: ContactSet,
    friction: FrictionModel,
    seed: u64,
) {
    let margin = settings.margin(contacts.n_stance());
    let mu = settings.friction_coefficient;
    let d = dynamics();
    let reference = at_rest();
    let mut rng = rng(seed);
    let mut iters = Vec::new();
    let mut warm = 0;
    let mut interior_ticks = 0;
    for n in 0..200 {
        let state = random_state(&mut rng);
        let cmd = ctrl.step(&state, &reference, contacts).unwrap();
        // The active-set solver solves the pyramid's QP exactly. On Clarabel's path a tick
        // whose cone is active, or whose polish fails, is Clarabel's interior point, and says
        // so.
        let exact = matches!(cmd.status, TickStatus::Solved);
        let clarabel_path = friction == FrictionModel::Cone || !settings.solver.active_set;
        let interior = clarabel_path && cmd.status == TickStatus::InteriorPoint;
        assert!(exact || interior, "case {n}: status {:?}", cmd.status);
        assert_eq!(cmd.polished, exact, "case {n}");
        interior_ticks += usize::from(interior);
        iters.push(cmd.iterations + cmd.active_set_iterations);
        warm += cmd.warm_started as usize;
        let e = eval(&d, contacts, &state);
        let fric = friction_violation(&cmd, mu, friction);
        assert!(fric <= 1e-7, "case {n}: friction violated by {fric:e} N");
        let cop = cop_violation(&e, contacts, &cmd, margin);
        assert!(
            cop <= 1e-7,
            "case {n}: COP outside a margin row by {cop:e} m"
        );
        let dynres = dynamics_residual(&e, contacts, &cmd);
        assert!(
            dynres <= 1e-8,
            "case {n}: dynamics rows residual {dynres:e}"
        );
        let qdd = plant_acceleration(&e, &cmd);
        let err = (qdd - cmd.qdd).norm() / cmd.qdd.norm().max(1.0);
        assert!(
            err <= 1e-8,
            "case {n}: plant acceleration differs by {err:e}"
        );
        let expected = e.chi * cmd.qdd_ind + e.c;
        assert!((expected - cmd.qdd).norm() <= 1e-9 * expected.norm().max(1.0));
        assert!(cmd.tau.iter().all(|t| t.is_finite()));
    }
    iters.sort_unstable();
    eprintln!(
        "{contacts} {friction:?} active set {} warm start {}: iterations median {} max {}, {} of 200 warm, {} interior points",
        settings.solver.active_set,
        settings.solver.warm_start,
        iters[iters.len() / 2],
        iters[iters.len() - 1],
        warm,
        interior_ticks
    );
}

#[test]
fn four_feet_pyramid() {
    check(four_feet(), FrictionModel::Pyramid, 1);
}

#[test]
fn three_feet_pyramid() {
    check(three_feet(), FrictionModel::Pyramid, 2);
}

#[test]
fn four_feet_cone() {
    check(four_feet(), FrictionModel::Cone, 3);
}

#[test]
fn three_feet_cone() {
    check(three_feet(), FrictionModel::Cone, 4);
}

#[test]
fn generated_dynamics_against_the_numeric_plant() {
    // The controller on the generated code; the plant check uses the numeric M and h.
    for (set, seed) in [(four_feet(), 5), (three_feet(), 6)] {
        let s = settings();
        let ctrl = QpController::new(GeneratedDynamics::new(model()).unwrap(), s.clone()).unwrap();
        run(ctrl, &s, set, FrictionModel::Pyramid, seed);
    }
}
