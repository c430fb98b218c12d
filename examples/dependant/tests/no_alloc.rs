//! A dependant's control tick does not allocate: the same check as the library's own
//! `tests/no_alloc/controller.rs`, but from a crate outside the quadbal workspace, where a
//! `[patch]` of the library's workspace would not apply. Ticks are counted by the solver that
//! answered them: the dense active-set solver (the pyramid's default), Clarabel (the case that
//! allocated with stock Clarabel 0.11.1; `solver.active_set = false` sends the pyramid's QP
//! there), and the previous active set reused as it was.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use quadbal::controller::{BalanceController, QpController, QpSolvers, Reference, Settings, State};
use quadbal::{ContactSet, Dynamics, Leg, VectorQ};

struct Counting;

static ARMED: AtomicBool = AtomicBool::new(false);
static COUNT: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ARMED.load(Ordering::Relaxed) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if ARMED.load(Ordering::Relaxed) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Body velocities that make the QP's active set change from tick to tick (so a solver runs),
/// over four and three feet, with each solver.
#[test]
fn control_ticks_do_not_allocate_in_a_dependant() {
    let dynamics = quadbal::builtin::dynamics();
    let model = dynamics.model().clone();
    let q0 = model.nominal_configuration();
    let reference = Reference::at_rest(q0);
    let sets = [ContactSet::ALL, ContactSet::ALL.without(Leg::LF)];
    let states: Vec<State> = (0..200)
        .map(|k| {
            let a = k as f64 * 0.7;
            let mut v = VectorQ::zeros();
            v[0] = 0.8 * a.cos();
            v[1] = 0.8 * a.sin();
            v[5] = 0.5 * (1.3 * a).sin();
            State { q: q0, v }
        })
        .collect();
    for (active_set, solver) in [(true, QpSolvers::ActiveSet), (false, QpSolvers::Clarabel)] {
        let mut settings = Settings::for_model(&model);
        settings.solver.active_set = active_set;
        let mut controller = QpController::new(dynamics.clone(), settings).unwrap();
        for &set in &sets {
            controller.step(&states[0], &reference, set).unwrap();
        }
        let (mut solved, mut allocations) = (0, 0);
        for state in &states {
            for &set in &sets {
                COUNT.store(0, Ordering::Relaxed);
                ARMED.store(true, Ordering::Relaxed);
                let command = controller.step(state, &reference, set);
                ARMED.store(false, Ordering::Relaxed);
                allocations += COUNT.load(Ordering::Relaxed);
                let command = command.unwrap();
                assert!(command.tau.iter().all(|t| t.is_finite()));
                let moved = command.iterations > 0 || command.active_set_iterations > 0;
                if command.solvers == solver && moved {
                    solved += 1;
                }
            }
        }
        eprintln!(
            "{solver:?}: {solved} of {} ticks solved by it, {allocations} allocations",
            2 * states.len()
        );
        assert!(
            solved >= 50,
            "only {solved} ticks ran {solver:?}: the test would prove nothing"
        );
        assert_eq!(allocations, 0, "ticks with {solver:?} allocated");
    }
}
