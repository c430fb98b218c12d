//! Stepping either plant (and changing the rigid plant's stance) never touches the heap: a
//! counting global allocator, armed on this thread only, around the step loop.

mod sim_support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::Vector3;
use quadbal::dynamics::VectorQ;
use quadbal::sim::{CompliantPlant, GroundParams, Plant, Push, RigidPlant};
use quadbal::{ContactSet, Dynamics, Leg};
use sim_support::*;

struct Counting;

thread_local! {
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
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    ARMED.with(|a| a.set(true));
    f();
    ARMED.with(|a| a.set(false));
    COUNT.with(Cell::get)
}

#[test]
fn plants_step_without_allocating() {
    let d = dynamics();
    let pd = JointPd::standing(&d, 100.0, 2.0);
    let push = Push::at_centre(Vector3::new(200.0, 0.0, 0.0), 0.02, 0.02);
    let ground = GroundParams::for_model(d.model());
    let mut q = nominal();
    let mut rigid = RigidPlant::new(d.clone(), q, VectorQ::zeros(), ContactSet::ALL).unwrap();
    q[2] -= 1e-3;
    let mut compliant = CompliantPlant::new(d, q, VectorQ::zeros(), ground).unwrap();
    let n = allocations(|| {
        for k in 0..50 {
            if k == 10 {
                rigid.set_stance(ContactSet::ALL.without(Leg::LF)).unwrap();
            }
            if k == 30 {
                rigid.set_stance(ContactSet::ALL).unwrap();
            }
            let tau = pd.torque(rigid.q(), rigid.v());
            rigid.step(&tau, &push, 1e-3).unwrap();
            let tau = pd.torque(compliant.q(), compliant.v());
            compliant.step(&tau, &push, 1e-3).unwrap();
        }
        // Failing steps do not allocate either.
        let _ = rigid.step(&(pd.tau0 * f64::NAN), &push, 1e-3);
        let _ = compliant.step(&pd.tau0, &push, -1.0);
    });
    assert_eq!(n, 0, "{n} allocations");
}
