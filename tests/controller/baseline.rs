//! The pseudo-inverse baseline (eq. 20-21) applies the desired accelerations and so violates the
//! friction pyramid after a sideways push, where the QP keeps every force inside it; both satisfy
//! the dynamics rows and give plant-consistent torques.

use crate::support::*;
use quadbal::controller::{
    BalanceController, FrictionModel, PseudoInverseController, QpController, State, TickStatus,
};
use quadbal::dynamics::VectorQ;

#[test]
fn pseudo_inverse_slips_where_the_qp_does_not() {
    let s = settings();
    let mu = s.friction_coefficient;
    let mut qp = QpController::new(dynamics(), s.clone()).unwrap();
    let mut pinv = PseudoInverseController::new(dynamics(), s).unwrap();
    let d = dynamics();
    let reference = at_rest();
    for set in [four_feet(), three_feet()] {
        // A sideways push: 0.5 m/s along -y, so the PD law asks for 5 m/s^2 along +y, about
        // 0.5 g of lateral force against mu_A = 0.18.
        let mut v = VectorQ::zeros();
        v[1] = -0.5;
        let state = State { q: nominal(), v };
        let a = pinv.step(&state, &reference, set).unwrap();
        let b = qp.step(&state, &reference, set).unwrap();
        assert_eq!(a.status, TickStatus::Unconstrained);
        assert_eq!(
            a.qdd_ind, a.qdd_ind_desired,
            "the baseline applies the PD law as is"
        );
        let pinv_violation = friction_violation(&a, mu, FrictionModel::Pyramid);
        let qp_violation = friction_violation(&b, mu, FrictionModel::Pyramid);
        assert!(
            pinv_violation > 10.0,
            "{set}: the baseline should violate the pyramid (by {pinv_violation} N)"
        );
        assert!(
            qp_violation <= 1e-7,
            "{set}: the QP violates by {qp_violation:e} N"
        );
        let e = eval(&d, set, &state);
        for cmd in [&a, &b] {
            assert!(dynamics_residual(&e, set, cmd) <= 1e-8);
            let qdd = plant_acceleration(&e, cmd);
            assert!((qdd - cmd.qdd).norm() <= 1e-8 * cmd.qdd.norm().max(1.0));
        }
        eprintln!(
            "{set}: pyramid violated by {pinv_violation:.1} N (baseline), {qp_violation:e} N (QP)"
        );
    }
}

#[test]
fn baseline_equals_qp_when_nothing_binds() {
    // At rest in the nominal stance the desired accelerations are zero and admissible: both
    // controllers give the same accelerations. The forces agree up to their internal part,
    // which only the tiny force regularisation fixes in the QP (to its solver tolerance).
    let s = settings();
    let mut qp = QpController::new(dynamics(), s.clone()).unwrap();
    let mut pinv = PseudoInverseController::new(dynamics(), s).unwrap();
    let state = State {
        q: nominal(),
        v: VectorQ::zeros(),
    };
    let a = pinv.step(&state, &at_rest(), four_feet()).unwrap();
    let b = qp.step(&state, &at_rest(), four_feet()).unwrap();
    assert!((a.qdd_ind - b.qdd_ind).amax() <= 1e-6);
    let df = (a.forces - b.forces).amax();
    assert!(
        df <= 0.1,
        "forces differ by {df} N (of about 120 N per foot)"
    );
}
