//! When the PD law's accelerations are admissible (small errors, the body well inside its
//! support polygon), the QP returns them: admissible == desired, to the bias of the force
//! regularisation.

use crate::support::*;
use quadbal::controller::{BalanceController, QpController, Reference, State, TickStatus};
use quadbal::dynamics::VectorQ;
use quadbal::ContactSet;
use rand::Rng;

fn check(contacts: ContactSet, q_ref: VectorQ, seed: u64) {
    let mut ctrl = QpController::new(dynamics(), settings()).unwrap();
    let reference = Reference::at_rest(q_ref);
    let mut rng = rng(seed);
    let mut worst: f64 = 0.0;
    for n in 0..100 {
        // Small errors: the desired accelerations stay around 0.5 m/s^2.
        let mut q = q_ref;
        let mut v = VectorQ::zeros();
        for i in 0..6 {
            q[i] += rng.gen_range(-0.002..0.002);
            v[i] = rng.gen_range(-0.02..0.02);
        }
        let state = State { q, v };
        let cmd = ctrl.step(&state, &reference, contacts).unwrap();
        assert_eq!(cmd.status, TickStatus::Solved, "case {n}");
        let d = cmd.qdd_ind_desired;
        let err = (cmd.qdd_ind - d).amax();
        let scale = d.amax().max(1.0);
        worst = worst.max(err / scale);
        assert!(
            err <= 1e-6 * scale,
            "case {n}: admissible differs from desired by {err:e} (|desired| {scale})"
        );
    }
    eprintln!("{contacts}: worst relative |admissible - desired| = {worst:e}");
}

#[test]
fn four_feet_nominal() {
    check(four_feet(), nominal(), 11);
}

#[test]
fn three_feet_body_over_the_triangle() {
    // LF swings: move the body towards the centroid of RF, LH, RH (-0.083, -0.062) so that the
    // COM projection is inside the triangle shrunk by the 0.03 m margin.
    check(three_feet(), shifted_stance(-0.06, -0.045), 12);
}
