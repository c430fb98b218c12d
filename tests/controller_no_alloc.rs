//! `step` performs no heap allocation after construction and one warm-up tick, except one
//! inside Clarabel's `solve`: a counting global allocator over many ticks, for both
//! controllers, four and three feet, pyramid and cone, with and without the optional rows.
//!
//! The one allocation per QP solve is Clarabel 0.11.1's internal timers (no setting disables
//! them): `Info::reset` calls `Timers::reset_timer("solve")`, which clears the "solve" timer's
//! map of sub-timers and so drops the nested `InnerTimer`s with their own `HashMap`s; the next
//! `timeit!` inside the iteration loop (`SubTimersMap::start_subtimer`, timers.rs:82) then
//! allocates a fresh table for the nested map. The controller's own code allocates nothing,
//! which the pseudo-inverse controller (same terms, PD law and torques, no QP) shows with a
//! count of zero.

mod controller_support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use controller_support::*;
use quadbal::controller::{
    BalanceController, FrictionModel, PseudoInverseController, QpController, QpStatus, State,
};
use quadbal::ContactSet;

struct Counting;

static COUNTING: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static BYTES: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
            BYTES.fetch_add(layout.size(), Ordering::Relaxed);
        }
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations, bytes and QP solves during the steps over `states` and `sets`, after one
/// warm-up step per contact set.
fn count<C: BalanceController>(
    ctrl: &mut C,
    sets: &[ContactSet],
    states: &[State],
) -> (usize, usize, usize) {
    let reference = at_rest();
    for &set in sets {
        ctrl.step(&states[0], &reference, set).unwrap();
    }
    let mut solves = 0;
    ALLOCATIONS.store(0, Ordering::SeqCst);
    BYTES.store(0, Ordering::SeqCst);
    COUNTING.store(true, Ordering::SeqCst);
    for state in states {
        for &set in sets {
            let cmd = ctrl.step(state, &reference, set);
            solves += match &cmd {
                Ok(c) if c.status == QpStatus::Unconstrained => 0,
                Ok(c) if matches!(c.status, QpStatus::SolvedRelaxed(_)) => 2,
                _ => 1,
            };
            std::hint::black_box(&cmd);
        }
    }
    COUNTING.store(false, Ordering::SeqCst);
    (
        ALLOCATIONS.load(Ordering::SeqCst),
        BYTES.load(Ordering::SeqCst),
        solves,
    )
}

// One test function: the counter is global and the test harness runs tests in threads.
#[test]
fn step_does_not_allocate() {
    let mut rng = rng(7);
    let states: Vec<State> = (0..200).map(|_| random_state(&mut rng)).collect();
    let sets = [four_feet(), three_feet()];
    for friction in [FrictionModel::Pyramid, FrictionModel::Cone] {
        let mut s = settings();
        s.friction_model = friction;
        let mut qp = QpController::new(dynamics(), s).unwrap();
        let (n, bytes, solves) = count(&mut qp, &sets, &states);
        eprintln!("QpController ({friction:?}): {n} allocations, {bytes} bytes, {solves} solves");
        assert_eq!(
            n, solves,
            "QpController ({friction:?}): {n} allocations, {solves} solves"
        );
    }
    let mut s = settings();
    s.torque_limits = true;
    s.min_normal_force = 5.0;
    let mut qp = QpController::new(dynamics(), s).unwrap();
    let (n, bytes, solves) = count(&mut qp, &sets, &states);
    eprintln!(
        "QpController (torque limits, f_min): {n} allocations, {bytes} bytes, {solves} solves"
    );
    assert_eq!(
        n, solves,
        "QpController (torque limits, f_min): {n} allocations, {solves} solves"
    );

    let mut pinv = PseudoInverseController::new(dynamics(), settings()).unwrap();
    let (n, _, _) = count(&mut pinv, &sets, &states);
    assert_eq!(
        n, 0,
        "PseudoInverseController allocated {n} times in 400 ticks"
    );
}
