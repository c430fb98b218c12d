//! Every failure case: non-finite state or reference (an error, no torques), a singular stance
//! leg (a hold with finite torques and a status, or with `strict` an error naming the leg), an infeasible QP (the relaxed fallback: finite torques and a
//! status saying what was relaxed and by how much), the iteration limit, invalid settings.

use crate::support::*;
use quadbal::controller::{
    BalanceController, ControlError, FallbackReason, FootTarget, PseudoInverseController,
    QpController, QpSolvers, Reference, Settings, State, TickStatus,
};
use quadbal::dynamics::{Dynamics, VectorQ};
use quadbal::{Leg, NumericDynamics};

fn rest() -> State {
    State {
        q: nominal(),
        v: VectorQ::zeros(),
    }
}

fn controllers() -> (
    QpController<NumericDynamics>,
    PseudoInverseController<NumericDynamics>,
) {
    (
        QpController::new(dynamics(), settings()).unwrap(),
        PseudoInverseController::new(dynamics(), settings()).unwrap(),
    )
}

fn both(
    state: &State,
    reference: &Reference,
) -> [Result<quadbal::controller::Command, ControlError>; 2] {
    let (mut a, mut b) = controllers();
    [
        a.step(state, reference, four_feet()),
        b.step(state, reference, four_feet()),
    ]
}

#[test]
fn non_finite_state_is_an_error() {
    let mut s = rest();
    s.q[7] = f64::NAN;
    for r in both(&s, &at_rest()) {
        assert!(
            matches!(
                r,
                Err(ControlError::NonFiniteState {
                    which: "q",
                    index: 7,
                    ..
                })
            ),
            "{r:?}"
        );
    }
    let mut s = rest();
    s.v[2] = f64::INFINITY;
    for r in both(&s, &at_rest()) {
        assert!(
            matches!(
                r,
                Err(ControlError::NonFiniteState {
                    which: "v",
                    index: 2,
                    ..
                })
            ),
            "{r:?}"
        );
    }
}

#[test]
fn non_finite_reference_is_an_error() {
    let mut r = at_rest();
    r.q[4] = f64::NAN;
    for res in both(&rest(), &r) {
        assert!(
            matches!(
                res,
                Err(ControlError::NonFiniteReference {
                    which: "q",
                    index: 4,
                    ..
                })
            ),
            "{res:?}"
        );
    }
    let mut r = at_rest();
    r.feedforward[0] = f64::NEG_INFINITY;
    for res in both(&rest(), &r) {
        assert!(
            matches!(
                res,
                Err(ControlError::NonFiniteReference {
                    which: "feedforward",
                    ..
                })
            ),
            "{res:?}"
        );
    }
    let mut r = at_rest();
    r.swing_feet[0] = Some(FootTarget {
        position: nalgebra::Vector3::new(0.0, f64::NAN, 0.0),
        ..FootTarget::default()
    });
    for res in both(&rest(), &r) {
        assert!(
            matches!(
                res,
                Err(ControlError::NonFiniteReference {
                    which: "swing_feet.position",
                    index: 1,
                    ..
                })
            ),
            "{res:?}"
        );
    }
}

fn strict() -> Settings {
    Settings {
        strict: true,
        ..settings()
    }
}

#[test]
fn singular_stance_leg_is_an_error_naming_the_leg_when_strict() {
    // RF's knee straight: J_L of RF is singular.
    let mut s = rest();
    s.q[Leg::RF.first_coordinate() + 2] = 0.0;
    let mut qp = QpController::new(dynamics(), strict()).unwrap();
    let mut pinv = PseudoInverseController::new(dynamics(), strict()).unwrap();
    for r in [
        qp.step(&s, &at_rest(), four_feet()),
        pinv.step(&s, &at_rest(), four_feet()),
    ] {
        match r {
            Err(ControlError::SingularLeg { leg, det, ratio }) => {
                assert_eq!(leg, Leg::RF);
                assert!(ratio < 0.05 && det.abs() < 1e-6, "{det} {ratio}");
            }
            other => panic!("expected SingularLeg(RF), got {other:?}"),
        }
    }
    // A straight knee on the swing leg is no error.
    let mut s = rest();
    s.q[Leg::LF.first_coordinate() + 2] = 0.0;
    let a = qp.step(&s, &at_rest(), three_feet()).unwrap();
    let b = pinv.step(&s, &at_rest(), three_feet()).unwrap();
    assert!(a.tau.iter().chain(b.tau.iter()).all(|t| t.is_finite()));
    // Nearly straight: below the ratio is an error, above it is not.
    let mut s = rest();
    s.q[Leg::RF.first_coordinate() + 2] = -0.02;
    assert!(matches!(
        qp.step(&s, &at_rest(), four_feet()),
        Err(ControlError::SingularLeg { leg: Leg::RF, .. })
    ));
    s.q[Leg::RF.first_coordinate() + 2] = -0.3;
    assert!(qp.step(&s, &at_rest(), four_feet()).is_ok());
}

/// The hold's torques are inverse dynamics at zero acceleration under its forces, on the
/// numeric dynamics: (h - J^T F)_a.
fn assert_hold_torques(state: &State, cmd: &quadbal::controller::Command) {
    let d = dynamics();
    let mut h = VectorQ::zeros();
    d.nonlinear_effects(&state.q, &state.v, &mut h);
    let mut jac = quadbal::dynamics::FootJacobians::zeros();
    d.foot_jacobians(&state.q, &mut jac);
    let f = nalgebra::SVector::<f64, 12>::from_column_slice(cmd.forces.as_slice());
    let gen = h - jac.transpose() * f;
    for j in 0..12 {
        let want = gen[6 + j];
        assert!(
            (cmd.tau[j] - want).abs() <= 1e-9 * (1.0 + want.abs()),
            "tau[{j}] = {} against {want}",
            cmd.tau[j]
        );
    }
    assert!(cmd.qdd.iter().all(|a| *a == 0.0));
}

#[test]
fn singular_stance_leg_holds_with_finite_torques_and_a_status() {
    let mut singular = rest();
    singular.q[Leg::RF.first_coordinate() + 2] = 0.0;
    let weight = model().total_mass() * model().gravity;
    let (mut qp, mut pinv) = controllers();
    for (name, ctrl) in [
        ("qp", &mut qp as &mut dyn BalanceController),
        ("pseudo-inverse", &mut pinv),
    ] {
        // No previous tick: the least-norm forces that carry the body at rest.
        let cmd = ctrl.step(&singular, &at_rest(), four_feet()).unwrap();
        let TickStatus::SingularLegHold(hold) = cmd.status else {
            panic!("{name}: expected a hold, got {:?}", cmd.status);
        };
        assert_eq!(hold.leg, Leg::RF, "{name}");
        assert!(hold.ratio < 0.05, "{name}: {}", hold.ratio);
        assert!(cmd.tau.iter().all(|t| t.is_finite()), "{name}");
        let fz: f64 = (0..4).map(|j| cmd.forces[(2, j)]).sum();
        assert!(
            (fz - weight).abs() < 1e-6 * weight,
            "{name}: {fz} against {weight}"
        );
        for j in 0..4 {
            let f = cmd.forces.column(j);
            let bound = settings().friction_bound() * f[2];
            assert!(f[0].abs().max(f[1].abs()) <= bound + 1e-12, "{name}: {f}");
        }
        assert_hold_torques(&singular, &cmd);

        // After a computed tick on the same feet, the hold keeps that tick's forces, on the
        // friction pyramid of mu / sqrt(2) (the baseline's may be outside it).
        let pushed = State {
            q: nominal(),
            v: VectorQ::from_fn(|i, _| if i == 0 { 0.3 } else { 0.0 }),
        };
        let before = ctrl.step(&pushed, &at_rest(), four_feet()).unwrap();
        assert!(!matches!(before.status, TickStatus::SingularLegHold(_)));
        let cmd = ctrl.step(&singular, &at_rest(), four_feet()).unwrap();
        assert!(
            matches!(cmd.status, TickStatus::SingularLegHold(_)),
            "{name}"
        );
        let mut kept = before.forces;
        for j in 0..4 {
            let bound = settings().friction_bound() * kept[(2, j)];
            kept[(0, j)] = kept[(0, j)].clamp(-bound, bound);
            kept[(1, j)] = kept[(1, j)].clamp(-bound, bound);
        }
        assert_eq!(cmd.forces, kept, "{name}");
        assert_hold_torques(&singular, &cmd);
        // A hold does not replace the remembered forces, and a regular state computes again.
        let again = ctrl.step(&singular, &at_rest(), four_feet()).unwrap();
        assert_eq!(again.forces, kept, "{name}");
        let back = ctrl.step(&rest(), &at_rest(), four_feet()).unwrap();
        assert!(
            !matches!(back.status, TickStatus::SingularLegHold(_)),
            "{name}"
        );
    }
}

#[test]
fn infeasible_qp_falls_back_to_relaxed_cop_rows() {
    // A margin larger than the polygon (no COP can satisfy it) with a minimum normal force:
    // no force satisfies both. The minimum normal force is relaxed first, then the COP rows;
    // friction is kept.
    let mut s = settings();
    s.margin_four_feet = 0.3;
    s.min_normal_force = 20.0;
    let mut qp = QpController::new(dynamics(), s.clone()).unwrap();
    let cmd = qp.step(&rest(), &at_rest(), four_feet()).unwrap();
    let TickStatus::SolvedRelaxed(r) = cmd.status else {
        panic!("expected a relaxed solve, got {:?}", cmd.status);
    };
    eprintln!("relaxed: {r:?}");
    // The cheapest group, the minimum normal force, is relaxed (all of it: F = 0 satisfies
    // the COP rows), the COP rows and friction are kept.
    assert!((r.normal_force - 20.0).abs() < 1e-6, "{r:?}");
    assert!(r.cop <= 1e-6, "{r:?}");
    assert!(r.friction <= 1e-6, "friction should not be relaxed: {r:?}");
    assert!(cmd.tau.iter().all(|t| t.is_finite()));
    assert!(cmd.forces.iter().all(|f| f.is_finite()));
    // With the COP rows' slack cheaper than the normal force's, the COP rows are relaxed.
    let mut s2 = s.clone();
    s2.slack_weights.normal_force = 1e4;
    let mut qp = QpController::new(dynamics(), s2).unwrap();
    let cmd = qp.step(&rest(), &at_rest(), four_feet()).unwrap();
    let TickStatus::SolvedRelaxed(r) = cmd.status else {
        panic!("expected a relaxed solve, got {:?}", cmd.status);
    };
    eprintln!("relaxed: {r:?}");
    assert!(
        r.cop > 0.01 && r.normal_force < 1e-6 && r.friction < 1e-6,
        "{r:?}"
    );
    assert!(cmd.tau.iter().all(|t| t.is_finite()));
    // A margin alone, with f_min = 0, is always feasible (F = 0, free fall): status Solved.
    let mut s = settings();
    s.margin_four_feet = 0.3;
    let mut qp = QpController::new(dynamics(), s).unwrap();
    let cmd = qp.step(&rest(), &at_rest(), four_feet()).unwrap();
    assert_eq!(cmd.status, TickStatus::Solved);
    assert!(
        cmd.forces.iter().all(|f| f.abs() < 1e-3),
        "{:?}",
        cmd.forces
    );
}

#[test]
fn infeasible_torque_limits_relax_before_friction() {
    // Torque limits and a minimum normal force that together exceed the joints: 2000 N per
    // foot needs about 230 N m at the knees (0.116 m lever) if vertical, still over 100 N m
    // when tilted to the friction bound, against their 60 N m limit.
    let mut s = settings();
    s.torque_limits = true;
    s.min_normal_force = 2000.0;
    s.slack_weights.normal_force = 1e6; // keep the normal-force rows: relax the torques
    let mut qp = QpController::new(dynamics(), s).unwrap();
    let cmd = qp.step(&rest(), &at_rest(), four_feet()).unwrap();
    let TickStatus::SolvedRelaxed(r) = cmd.status else {
        panic!("expected a relaxed solve, got {:?}", cmd.status);
    };
    eprintln!("relaxed: {r:?}, tau {:?}", cmd.tau.as_slice());
    assert!(
        r.torque > 1.0 && r.normal_force < 1e-6 && r.friction < 1e-6,
        "{r:?}"
    );
    assert!(cmd.tau.iter().all(|t| t.is_finite()));
}

#[test]
fn iteration_limit_gives_a_status_and_finite_polished_forces() {
    // Clarabel's limit, on Clarabel's path.
    let mut s = settings();
    s.solver.max_iter = 2;
    s.solver.warm_start = false;
    s.solver.active_set = false;
    let mut qp = QpController::new(dynamics(), s.clone()).unwrap();
    let mut v = VectorQ::zeros();
    v[1] = -0.5;
    let state = State { q: nominal(), v };
    let cmd = qp.step(&state, &at_rest(), four_feet()).unwrap();
    assert_eq!(cmd.status, TickStatus::MaxIterations);
    assert_eq!(cmd.iterations, 2);
    assert!(cmd.tau.iter().all(|t| t.is_finite()));
    let fric = friction_violation(&cmd, s.friction_coefficient, s.friction_model);
    assert!(fric <= 1e-9, "the polish keeps friction: {fric:e}");
}

#[test]
fn active_set_iteration_limit_falls_back_to_clarabel_and_says_so() {
    // A push the friction rows bind on: more than one iteration from cold.
    let mut s = settings();
    s.solver.active_set_max_iter = 1;
    s.solver.warm_start = false;
    let mut qp = QpController::new(dynamics(), s.clone()).unwrap();
    let mut v = VectorQ::zeros();
    v[1] = -0.5;
    let state = State { q: nominal(), v };
    let cmd = qp.step(&state, &at_rest(), four_feet()).unwrap();
    let TickStatus::Fallback(f) = cmd.status else {
        panic!("expected a fallback, got {:?}", cmd.status);
    };
    assert_eq!(f.reason, FallbackReason::MaxIterations, "{f:?}");
    assert_eq!(f.clarabel, "Solved", "{f:?}");
    assert!(
        f.exact && cmd.polished,
        "Clarabel's polish is exact here: {f:?}"
    );
    assert!(f.active_set_kkt > 1e-9, "{f:?}");
    assert_eq!(cmd.solvers, QpSolvers::ActiveSetThenClarabel);
    assert_eq!(cmd.active_set_iterations, 1);
    assert!(cmd.iterations > 0);
    // The same answer as the active-set solver without the limit.
    let mut full = QpController::new(dynamics(), settings()).unwrap();
    let exact = full.step(&state, &at_rest(), four_feet()).unwrap();
    assert_eq!(exact.status, TickStatus::Solved);
    assert_eq!(exact.solvers, QpSolvers::ActiveSet);
    let diff = (exact.forces - cmd.forces).abs().max();
    assert!(diff <= 1e-6, "forces differ by {diff:e} N");
    let fric = friction_violation(&cmd, s.friction_coefficient, s.friction_model);
    assert!(fric <= 1e-9, "{fric:e}");
}

#[test]
fn invalid_settings_name_the_field() {
    type Case = (fn(&mut Settings), &'static str);
    let cases: Vec<Case> = vec![
        (|s| s.kp_body[2] = -1.0, "kp_body[2]"),
        (|s| s.kv_body[5] = f64::NAN, "kv_body[5]"),
        (|s| s.weight_body[0] = 0.0, "weight_body[0]"),
        (
            |s| s.friction_coefficient = f64::NAN,
            "friction_coefficient",
        ),
        (|s| s.force_regularization = 0.0, "force_regularization"),
        (|s| s.margin_three_feet = -0.01, "margin_three_feet"),
        (|s| s.min_normal_force = f64::INFINITY, "min_normal_force"),
        (|s| s.singular_leg_ratio = 1.5, "singular_leg_ratio"),
        (|s| s.slack_weights.cop = 0.0, "slack_weights.cop"),
        (|s| s.solver.max_iter = 0, "solver.max_iter"),
        (
            |s| s.solver.active_set_max_iter = 0,
            "solver.active_set_max_iter",
        ),
        (|s| s.solver.tol_feas = 1.0, "solver.tol_feas"),
    ];
    for (mutate, name) in cases {
        let mut s = settings();
        mutate(&mut s);
        match s.validate() {
            Err(ControlError::InvalidSettings { field, .. }) => assert_eq!(field, name),
            other => panic!("{name}: expected InvalidSettings, got {other:?}"),
        }
        assert!(matches!(
            QpController::new(dynamics(), s.clone()),
            Err(ControlError::InvalidSettings { .. })
        ));
        assert!(matches!(
            PseudoInverseController::new(dynamics(), s),
            Err(ControlError::InvalidSettings { .. })
        ));
    }
    assert!(settings().validate().is_ok());
    assert_eq!(
        settings().friction_coefficient,
        model().friction_coefficient
    );
}

#[test]
fn a_hold_on_dynamics_that_overflow_is_an_error_not_nan_torques() {
    // RF's knee straight (a hold) at a velocity whose h overflows (v^2 ~ 1e400): no torques to
    // hold with, so the tick is the error, for both controllers.
    let mut s = rest();
    s.q[Leg::RF.first_coordinate() + 2] = 0.0;
    s.v.fill(1e200);
    for r in both(&s, &at_rest()) {
        assert!(
            matches!(r, Err(ControlError::NonFiniteDynamics("torques"))),
            "{r:?}"
        );
    }
}
