//! A minimum normal force: every stance foot keeps at least f_min, the other rows still hold.

use crate::support::*;
use quadbal::controller::{BalanceController, QpController, TickStatus};

#[test]
fn every_stance_foot_keeps_the_minimum_normal_force() {
    let mut s = settings();
    s.min_normal_force = 40.0;
    let mut ctrl = QpController::new(dynamics(), s.clone()).unwrap();
    let d = dynamics();
    let mut rng = rng(61);
    for n in 0..100 {
        let mut state = random_state(&mut rng);
        state.v *= 3.0;
        for set in [four_feet(), three_feet()] {
            let cmd = ctrl.step(&state, &at_rest(), set).unwrap();
            assert_eq!(cmd.status, TickStatus::Solved, "case {n} {set}");
            for (leg, f) in cmd.stance_forces() {
                assert!(f.z >= 40.0 - 1e-7, "case {n} {set} {leg}: F_z = {}", f.z);
            }
            let e = eval(&d, set, &state);
            assert!(dynamics_residual(&e, set, &cmd) <= 1e-8);
            assert!(friction_violation(&cmd, s.friction_coefficient, s.friction_model) <= 1e-7);
            let cop = cop_violation(&e, set, &cmd, s.margin(set.n_stance()));
            assert!(cop <= 1e-7, "case {n} {set}: COP {cop:e}");
        }
    }
}
