//! No solve allocates: a counting global allocator (armed on this thread only, so tests in
//! parallel threads do not see each other) around cold solves, warm solves from the last set,
//! from a given set and from a rejected one, and failing solves (infeasible, iteration limit,
//! bad input), after the solver's construction.

mod common;

use common::*;
use quadbal_qp::{ActiveSet, Bound, Settings, Solver, Status};
use rand::Rng;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // const-initialised: reading them inside `alloc` must not allocate.
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ARMED.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if ARMED.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made on this thread by `f`.
fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    COUNT.with(|c| c.set(0));
    ARMED.with(|a| a.set(true));
    let r = f();
    ARMED.with(|a| a.set(false));
    (COUNT.with(Cell::get), r)
}

#[test]
fn the_counter_counts() {
    let (n, v) = allocations(|| vec![1u8; 100]);
    assert_eq!(n, 1);
    drop(v);
}

#[test]
fn no_solve_allocates() {
    let mut rng = Rng8::seed_from_u64(131);
    // Problems drawn before arming (drawing allocates).
    let mut qps = Vec::new();
    for case in 0..400 {
        let n = [3, 6, 9, 12][case % 4];
        let m = rng.gen_range(1..=48);
        qps.push(if case % 2 == 0 {
            planted::<12, 48>(n, m, rng.gen_range(0..=n.min(m)), true, &mut rng).qp
        } else {
            natural::<12, 48>(n, m, &mut rng)
        });
    }
    let mut infeasible = qps[0].clone();
    infeasible.l[0] = 1.0;
    infeasible.u[0] = 0.0;
    let mut nan = qps[1].clone();
    nan.h[(0, 1)] = f64::NAN;
    let mut wrong = ActiveSet::<12>::new();
    wrong.push(0, Bound::Upper).unwrap();
    wrong.push(0, Bound::Upper).unwrap();
    let mut solver = Solver::<12, 48>::new(Settings::default()).unwrap();
    let mut limited = Solver::<12, 48>::new(Settings {
        max_iter: 2,
        ..Settings::default()
    })
    .unwrap();
    let mut statuses = Vec::with_capacity(8 * qps.len());
    let (count, ()) = allocations(|| {
        for qp in &qps {
            let cold = solver.solve(qp);
            let set = cold.active;
            statuses.push(cold.status);
            statuses.push(solver.solve_warm(qp, &set).status);
            statuses.push(solver.solve_from_last(qp).status);
            statuses.push(solver.solve_warm(qp, &wrong).status);
            statuses.push(limited.solve(qp).status);
            statuses.push(limited.solve_from_last(qp).status);
        }
        statuses.push(solver.solve(&infeasible).status);
        statuses.push(solver.solve(&nan).status);
    });
    assert_eq!(count, 0, "solves allocated {count} times");
    assert!(statuses.iter().filter(|&&s| s == Status::Solved).count() > 4 * qps.len());
    assert!(statuses.contains(&Status::MaxIterations));
    assert!(statuses.contains(&Status::Infeasible));
    assert!(statuses.contains(&Status::NonFiniteInput));
}
