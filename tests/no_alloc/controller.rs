//! `step` performs no heap allocation after construction and one warm-up tick: a counting
//! global allocator over many ticks, for both controllers, four and three feet, pyramid and
//! cone, with and without the warm start, the optional rows and the relaxed fallback, counted
//! separately for ticks in which Clarabel solves and those it does not.
//!
//! Clarabel 0.11.1 as published allocates once per solve in its timers; the vendored copy
//! (vendor/clarabel/PATCH.md) resets them in place, and this test is what holds it to that.

use crate::controller_support::*;
use crate::counting_alloc::allocations;
use quadbal::controller::{
    BalanceController, FrictionModel, PseudoInverseController, QpController, QpStatus, State,
};
use quadbal::ContactSet;

/// Over the steps on `states` and `sets` after one warm-up step per contact set: the
/// allocations in ticks where Clarabel did not run (warm-started, or the pseudo-inverse), and
/// in ticks where it did, with the number of its solves.
fn count<C: BalanceController>(ctrl: &mut C, sets: &[ContactSet], states: &[State]) -> Counts {
    let reference = at_rest();
    for &set in sets {
        ctrl.step(&states[0], &reference, set).unwrap();
    }
    let mut counts = Counts::default();
    for state in states {
        for &set in sets {
            let (allocated, cmd) = allocations(|| ctrl.step(state, &reference, set));
            let n = allocated.count;
            let solves = match &cmd {
                Ok(c) if c.status == QpStatus::Unconstrained || c.warm_started => 0,
                Ok(c) if matches!(c.status, QpStatus::SolvedRelaxed(_)) => 2,
                _ => 1,
            };
            if solves == 0 {
                counts.without_clarabel += n;
            } else {
                counts.with_clarabel += n;
                counts.bytes += allocated.bytes;
                counts.solves += solves;
            }
            std::hint::black_box(&cmd);
        }
    }
    counts
}

#[derive(Debug, Default)]
struct Counts {
    without_clarabel: usize,
    with_clarabel: usize,
    bytes: usize,
    solves: usize,
}

fn check(name: &str, c: &Counts) {
    eprintln!("{name}: {c:?}");
    assert!(c.solves > 0, "{name}: Clarabel never ran: {c:?}");
    assert_eq!(c.without_clarabel, 0, "{name}: {c:?}");
    assert_eq!(
        c.with_clarabel, 0,
        "{name}: allocations inside Clarabel's solve: {c:?}"
    );
}

// One test function: the counter is global and the test harness runs tests in threads.
#[test]
fn step_does_not_allocate() {
    let mut rng = rng(7);
    let states: Vec<State> = (0..200).map(|_| random_state(&mut rng)).collect();
    let sets = [four_feet(), three_feet()];
    for friction in [FrictionModel::Pyramid, FrictionModel::Cone] {
        for warm in [true, false] {
            let mut s = settings();
            s.friction_model = friction;
            s.solver.warm_start = warm;
            let mut qp = QpController::new(dynamics(), s).unwrap();
            check(
                &format!("QpController ({friction:?}, warm start {warm})"),
                &count(&mut qp, &sets, &states),
            );
        }
    }
    let mut s = settings();
    s.torque_limits = true;
    s.min_normal_force = 5.0;
    let mut qp = QpController::new(dynamics(), s).unwrap();
    check(
        "QpController (torque limits, f_min)",
        &count(&mut qp, &sets, &states),
    );
    // The real-robot defaults: the integral and the velocity filter (the Robust wrapper) and
    // the slip reaction (random states move the feet, so some ticks have slipping feet).
    let mut s = quadbal::controller::Settings::for_model(&model());
    s.velocity_filter = 20.0;
    s.slip.speed = 0.5;
    let qp = QpController::new(dynamics(), s.clone()).unwrap();
    let mut robust = quadbal::controller::Robust::new(qp, &s, 1e-3);
    check(
        "Robust<QpController> (integral, filter, slip reaction)",
        &count(&mut robust, &sets, &states),
    );
    // The relaxed fallback every tick.
    let mut s = settings();
    s.margin_four_feet = 0.3;
    s.margin_three_feet = 0.3;
    s.min_normal_force = 20.0;
    let mut qp = QpController::new(dynamics(), s).unwrap();
    check("QpController (relaxed)", &count(&mut qp, &sets, &states));

    let mut pinv = PseudoInverseController::new(dynamics(), settings()).unwrap();
    let c = count(&mut pinv, &sets, &states);
    assert_eq!(
        c.without_clarabel + c.with_clarabel,
        0,
        "PseudoInverseController: {c:?}"
    );
}
