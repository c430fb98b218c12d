//! Every failure case: non-finite state or reference (an error, no torques), a singular stance
//! leg (an error naming the leg), an infeasible QP (the relaxed fallback: finite torques and a
//! status saying what was relaxed and by how much), the iteration limit, invalid settings.

use crate::support::*;
use quadbal::controller::{
    BalanceController, ControlError, FootTarget, PseudoInverseController, QpController, QpStatus,
    Reference, Settings, State,
};
use quadbal::dynamics::VectorQ;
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

#[test]
fn singular_stance_leg_is_an_error_naming_the_leg() {
    // RF's knee straight: J_L of RF is singular.
    let mut s = rest();
    s.q[Leg::RF.first_coordinate() + 2] = 0.0;
    for r in both(&s, &at_rest()) {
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
    let (mut qp, mut pinv) = controllers();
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
    let QpStatus::SolvedRelaxed(r) = cmd.status else {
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
    let QpStatus::SolvedRelaxed(r) = cmd.status else {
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
    assert_eq!(cmd.status, QpStatus::Solved);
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
    let QpStatus::SolvedRelaxed(r) = cmd.status else {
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
    let mut s = settings();
    s.solver.max_iter = 2;
    s.solver.warm_start = false;
    let mut qp = QpController::new(dynamics(), s.clone()).unwrap();
    let mut v = VectorQ::zeros();
    v[1] = -0.5;
    let state = State { q: nominal(), v };
    let cmd = qp.step(&state, &at_rest(), four_feet()).unwrap();
    assert_eq!(cmd.status, QpStatus::MaxIterations);
    assert_eq!(cmd.iterations, 2);
    assert!(cmd.tau.iter().all(|t| t.is_finite()));
    let fric = friction_violation(&cmd, s.friction_coefficient, s.friction_model);
    assert!(fric <= 1e-9, "the polish keeps friction: {fric:e}");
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
