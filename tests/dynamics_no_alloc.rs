//! No method of `NumericDynamics` or `GeneratedDynamics` touches the heap: a counting global allocator, armed on this
//! thread only, around calls of every method of the `Dynamics` trait and of the extra ones.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use quadbal::dynamics::{FootJacobians, FootPositions, FootVector, MatrixV, VectorQ};
use quadbal::numeric::nominal_configuration;
use quadbal::{ContactSet, Dynamics, Model, NumericDynamics};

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
fn numeric_dynamics_never_allocates() {
    let model =
        Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml")).unwrap();
    let q0 = nominal_configuration(&model).unwrap();
    let d = NumericDynamics::new(model);
    let mut q = q0;
    q[4] = 0.1;
    q[7] += 0.2;
    let v = VectorQ::from_fn(|i, _| 0.1 * (i as f64 + 1.0).sin());
    let (mut m, mut h, mut p) = (MatrixV::zeros(), VectorQ::zeros(), FootPositions::zeros());
    let (mut j, mut a, mut out) = (
        FootJacobians::zeros(),
        FootVector::zeros(),
        VectorQ::zeros(),
    );
    let mut straight = VectorQ::zeros();
    straight[2] = 0.42;
    let n = allocations(|| {
        d.mass_matrix(&q, &mut m);
        d.nonlinear_effects(&q, &v, &mut h);
        d.gravity(&q, &mut h);
        d.foot_positions(&q, &mut p);
        d.foot_jacobians(&q, &mut j);
        d.foot_jdot_v(&q, &v, &mut a);
        std::hint::black_box(d.leg_jacobian_determinants(&q));
        std::hint::black_box(d.rnea(&q, &v, &v));
        for set in ContactSet::all() {
            d.chi(set, &q, &mut m);
            d.chidot_v(set, &q, &v, &mut out);
            // the singular path too
            d.chi(set, &straight, &mut m);
            d.chidot_v(set, &straight, &v, &mut out);
        }
    });
    assert_eq!(n, 0, "heap allocations in NumericDynamics methods");
}

#[test]
fn generated_dynamics_never_allocates() {
    let model =
        Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml")).unwrap();
    let mut q = nominal_configuration(&model).unwrap();
    q[4] = 0.1;
    let d = quadbal::GeneratedDynamics::new(model).unwrap();
    let v = VectorQ::from_fn(|i, _| 0.1 * (i as f64 + 1.0).sin());
    let (mut m, mut h, mut p) = (MatrixV::zeros(), VectorQ::zeros(), FootPositions::zeros());
    let (mut j, mut a, mut out) = (
        FootJacobians::zeros(),
        FootVector::zeros(),
        VectorQ::zeros(),
    );
    let n = allocations(|| {
        d.mass_matrix(&q, &mut m);
        d.nonlinear_effects(&q, &v, &mut h);
        d.gravity(&q, &mut h);
        d.foot_positions(&q, &mut p);
        d.foot_jacobians(&q, &mut j);
        d.foot_jdot_v(&q, &v, &mut a);
        std::hint::black_box(d.leg_jacobian_determinants(&q));
        for set in ContactSet::all() {
            d.chi(set, &q, &mut m);
            d.chidot_v(set, &q, &v, &mut out);
        }
    });
    assert_eq!(n, 0, "heap allocations in GeneratedDynamics methods");
}
