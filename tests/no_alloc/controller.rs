//! `step` performs no heap allocation after construction and one warm-up tick: a counting
//! global allocator over many ticks, for both controllers, four and three feet, pyramid and
//! cone, with and without the warm start, with the active-set solver and with Clarabel alone,
//! the optional rows and the relaxed fallback, counted separately for ticks by the solvers that
//! ran (the active-set solver, Clarabel, both, none).
//!
//! Clarabel 0.11.1 as published allocates once per solve in its timers; the vendored copy
//! (vendor/clarabel/PATCH.md) resets them in place, and this test is what holds it to that.

use crate::controller_support::*;
use crate::counting_alloc::allocations;
use quadbal::controller::{
    BalanceController, FrictionModel, PseudoInverseController, QpController, QpSolvers, State,
    TickStatus,
};
use quadbal::ContactSet;

/// Over the steps on `states` and `sets` after one warm-up step per contact set: the
/// allocations and ticks by the solvers that ran.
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
            counts.allocations += n;
            counts.bytes += allocated.bytes;
            match &cmd {
                Ok(c) => {
                    match c.solvers {
                        QpSolvers::None => counts.no_solver += 1,
                        QpSolvers::ActiveSet => counts.active_set += 1,
                        QpSolvers::Clarabel | QpSolvers::LastActiveSet => counts.clarabel += 1,
                        QpSolvers::ActiveSetThenClarabel => counts.both += 1,
                    }
                    counts.relaxed += usize::from(matches!(c.status, TickStatus::SolvedRelaxed(_)));
                    counts.warm += usize::from(c.warm_started);
                    if n > 0 {
                        eprintln!("{n} allocations in a tick by {:?}", c.solvers);
                    }
                }
                Err(e) => panic!("tick failed: {e}"),
            }
            std::hint::black_box(&cmd);
        }
    }
    counts
}

#[derive(Debug, Default)]
struct Counts {
    allocations: usize,
    bytes: usize,
    no_solver: usize,
    active_set: usize,
    clarabel: usize,
    both: usize,
    relaxed: usize,
    warm: usize,
}

/// A path a configuration must take at least once: its name and its count.
type Path = (&'static str, fn(&Counts) -> usize);

/// No allocation, and the paths `expect` names each ran at least once.
fn check(name: &str, c: &Counts, expect: &[Path]) {
    eprintln!("{name}: {c:?}");
    for (what, n) in expect {
        assert!(n(c) > 0, "{name}: {what} never ran: {c:?}");
    }
    assert_eq!(c.allocations, 0, "{name}: {c:?}");
}

const ACTIVE_SET: Path = ("the active-set solver", |c| c.active_set);
const CLARABEL: Path = ("Clarabel", |c| c.clarabel);
const RELAXED: Path = ("the relaxed QP", |c| c.relaxed);
const WARM: Path = ("a warm start", |c| c.warm);

// One test function: the counter is global and the test harness runs tests in threads.
#[test]
fn step_does_not_allocate() {
    let mut rng = rng(7);
    let states: Vec<State> = (0..200).map(|_| random_state(&mut rng)).collect();
    let sets = [four_feet(), three_feet()];
    for friction in [FrictionModel::Pyramid, FrictionModel::Cone] {
        for active_set in [true, false] {
            for warm in [true, false] {
                let mut s = settings();
                s.friction_model = friction;
                s.solver.warm_start = warm;
                s.solver.active_set = active_set;
                let mut qp = QpController::new(dynamics(), s).unwrap();
                let mut expect = vec![if friction == FrictionModel::Pyramid && active_set {
                    ACTIVE_SET
                } else {
                    CLARABEL
                }];
                if warm {
                    expect.push(WARM);
                }
                check(
                    &format!(
                        "QpController ({friction:?}, active set {active_set}, warm start {warm})"
                    ),
                    &count(&mut qp, &sets, &states),
                    &expect,
                );
            }
        }
    }
    let mut s = settings();
    s.torque_limits = true;
    s.min_normal_force = 5.0;
    let mut qp = QpController::new(dynamics(), s).unwrap();
    check(
        "QpController (torque limits, f_min)",
        &count(&mut qp, &sets, &states),
        &[ACTIVE_SET, WARM],
    );
    // The active-set solver stopped after one iteration: every tick that needs more falls back
    // to Clarabel.
    let mut s = settings();
    s.torque_limits = true;
    s.solver.active_set_max_iter = 1;
    s.solver.warm_start = false;
    let mut qp = QpController::new(dynamics(), s).unwrap();
    check(
        "QpController (active-set iteration limit: the fallback)",
        &count(&mut qp, &sets, &states),
        &[("the fallback", |c| c.both)],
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
        &[ACTIVE_SET],
    );
    // The relaxed fallback every tick: the active-set solver proves the QP infeasible, then
    // Clarabel solves the relaxed QP; and with Clarabel alone.
    for active_set in [true, false] {
        let mut s = settings();
        s.margin_four_feet = 0.3;
        s.margin_three_feet = 0.3;
        s.min_normal_force = 20.0;
        s.solver.active_set = active_set;
        let mut qp = QpController::new(dynamics(), s).unwrap();
        check(
            &format!("QpController (relaxed, active set {active_set})"),
            &count(&mut qp, &sets, &states),
            &[RELAXED],
        );
    }

    let mut pinv = PseudoInverseController::new(dynamics(), settings()).unwrap();
    let c = count(&mut pinv, &sets, &states);
    assert_eq!(c.allocations, 0, "PseudoInverseController: {c:?}");
}
