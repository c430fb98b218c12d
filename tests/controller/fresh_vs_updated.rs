//! A freshly built solver and one whose data were updated in place over many earlier ticks
//! (other states, other contact sets) give the same solution.

use crate::support::*;
use quadbal::controller::{BalanceController, Command, FrictionModel, QpController};

fn assert_same(a: &Command, b: &Command, what: &str) {
    let dt = (a.tau - b.tau).amax();
    let df = (a.forces - b.forces).amax();
    let da = (a.qdd_ind - b.qdd_ind).amax();
    assert!(
        dt <= 1e-9 && df <= 1e-9 && da <= 1e-9,
        "{what}: fresh and updated differ: tau {dt:e}, forces {df:e}, qdd_ind {da:e}"
    );
    assert_eq!(a.status, b.status, "{what}");
}

#[test]
fn fresh_and_updated_solvers_agree() {
    for friction in [FrictionModel::Pyramid, FrictionModel::Cone] {
        let mut s = settings();
        s.friction_model = friction;
        let reference = at_rest();
        let mut rng = rng(31);
        let mut updated = QpController::new(dynamics(), s.clone()).unwrap();
        for _ in 0..50 {
            let state = random_state(&mut rng);
            updated.step(&state, &reference, four_feet()).unwrap();
            updated.step(&state, &reference, three_feet()).unwrap();
        }
        for n in 0..10 {
            let state = random_state(&mut rng);
            for set in [four_feet(), three_feet()] {
                let mut fresh = QpController::new(dynamics(), s.clone()).unwrap();
                let a = fresh.step(&state, &reference, set).unwrap();
                let b = updated.step(&state, &reference, set).unwrap();
                assert_same(&a, &b, &format!("{friction:?} {set} case {n}"));
            }
        }
    }
}
