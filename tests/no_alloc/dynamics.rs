//! No method of `NumericDynamics` or `GeneratedDynamics` touches the heap: a counting global
//! allocator, armed on this thread only, around calls of every method of the `Dynamics` trait
//! (the fused `all_terms` and `contact_terms` included) and of the extra ones.

use crate::counting_alloc::allocations;
use quadbal::dynamics::{AllTerms, FootJacobians, FootPositions, FootVector, MatrixV, VectorQ};
use quadbal::{ContactSet, Dynamics, Model, NumericDynamics};

/// Heap allocations made by calling every `Dynamics` method at `q` (all 16 contact sets).
fn trait_allocations(d: &dyn Dynamics, q: &VectorQ) -> usize {
    let v = VectorQ::from_fn(|i, _| 0.1 * (i as f64 + 1.0).sin());
    let (mut m, mut h, mut p) = (MatrixV::zeros(), VectorQ::zeros(), FootPositions::zeros());
    let (mut j, mut a, mut out) = (
        FootJacobians::zeros(),
        FootVector::zeros(),
        VectorQ::zeros(),
    );
    let mut terms = AllTerms::default();
    let (allocated, ()) = allocations(|| {
        d.mass_matrix(q, &mut m);
        d.nonlinear_effects(q, &v, &mut h);
        d.gravity(q, &mut h);
        d.foot_positions(q, &mut p);
        d.foot_jacobians(q, &mut j);
        d.foot_jdot_v(q, &v, &mut a);
        std::hint::black_box(d.leg_jacobian_determinants(q));
        d.all_terms(q, &v, &mut terms);
        for set in ContactSet::all() {
            d.chi(set, q, &mut m);
            d.chidot_v(set, q, &v, &mut out);
            d.contact_terms(set, q, &v, &mut m, &mut out);
        }
    });
    allocated.count
}

fn model_and_state() -> (Model, VectorQ) {
    let model =
        Model::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/starleth.toml")).unwrap();
    let mut q = model.nominal_configuration();
    q[4] = 0.1;
    q[7] += 0.2;
    (model, q)
}

#[test]
fn numeric_dynamics_never_allocates() {
    let (model, q) = model_and_state();
    let d = NumericDynamics::new(model);
    assert_eq!(trait_allocations(&d, &q), 0, "NumericDynamics allocates");
    // The singular path (a straight knee) and the extra methods too.
    let mut straight = VectorQ::zeros();
    straight[2] = 0.42;
    assert_eq!(
        trait_allocations(&d, &straight),
        0,
        "singular path allocates"
    );
    let (allocated, _) = allocations(|| std::hint::black_box(d.rnea(&q, &q, &q)));
    assert_eq!(allocated.count, 0, "NumericDynamics::rnea allocates");
}

#[test]
fn generated_dynamics_never_allocates() {
    let (model, q) = model_and_state();
    let d = quadbal::GeneratedDynamics::new(model).unwrap();
    assert_eq!(trait_allocations(&d, &q), 0, "GeneratedDynamics allocates");
}

#[test]
fn the_counter_sees_an_allocation() {
    let (allocated, v) = allocations(|| std::hint::black_box(vec![0u8; 100]));
    assert_eq!(v.len(), 100);
    assert_eq!(allocated.count, 1);
    assert_eq!(allocated.bytes, 100);
}
