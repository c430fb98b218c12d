//! The fused generated functions against the separate generated ones they stand for:
//! `all_terms` against M, h, foot positions, foot Jacobians and det J_L, and `contact_terms`
//! against chi and chidot v_ind for all 16 contact sets, on 1,000 seeded random states; and
//! `tick_terms` against `all_terms` and `contact_terms` (the two calls it replaces in the
//! controller's tick) for all 16 sets.
//!
//! Tolerance: the fused functions evaluate the same expressions as the separate ones (each term
//! by the formulation its own function kept, CSE only merging what they share), and today agree
//! bit for bit. 1e-12 relative leaves room only for a CasADi whose CSE regroups an equal-valued
//! subexpression; a different formulation, a swapped output or a stale element differs by
//! orders of magnitude more. Outputs are filled with NaN first and must hold none afterwards:
//! every element is written.

use crate::support::{models, random_state, rel_err, rng};
use quadbal::dynamics::{independent_velocity, AllTerms, Dynamics, MatrixV, VectorQ};
use quadbal::{ContactSet, GeneratedDynamics, Model};

const STATES: usize = 1000;
const TOL: f64 = 1e-12;

fn has_nan<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> bool {
    m.iter().any(|x| x.is_nan())
}

fn nan_terms() -> AllTerms {
    let mut t = AllTerms::default();
    t.mass_matrix.fill(f64::NAN);
    t.nonlinear_effects.fill(f64::NAN);
    t.foot_positions.fill(f64::NAN);
    t.foot_jacobians.fill(f64::NAN);
    t.leg_jacobian_determinants = [f64::NAN; 4];
    t
}

#[test]
fn all_terms_equals_the_five_separate_calls() {
    for model in models() {
        all_terms_equals_the_five_separate_calls_for(&model);
    }
}

fn all_terms_equals_the_five_separate_calls_for(model: &Model) {
    let model = model.clone();
    let robot = model.name.as_str();
    let gen = GeneratedDynamics::new(model.clone()).unwrap();
    let mut rng = rng(21);
    let mut worst = [0.0f64; 5];
    for _ in 0..STATES {
        let (q, v) = random_state(&mut rng, &model);
        let mut fused = nan_terms();
        gen.all_terms(&q, &v, &mut fused);
        assert!(
            !has_nan(&fused.mass_matrix)
                && !has_nan(&fused.nonlinear_effects)
                && !has_nan(&fused.foot_positions)
                && !has_nan(&fused.foot_jacobians)
                && !fused.leg_jacobian_determinants.iter().any(|x| x.is_nan()),
            "{robot}: all_terms left an element unwritten"
        );
        let mut separate = AllTerms::default();
        gen.mass_matrix(&q, &mut separate.mass_matrix);
        gen.nonlinear_effects(&q, &v, &mut separate.nonlinear_effects);
        gen.foot_positions(&q, &mut separate.foot_positions);
        gen.foot_jacobians(&q, &mut separate.foot_jacobians);
        separate.leg_jacobian_determinants = gen.leg_jacobian_determinants(&q);
        let det = |t: &AllTerms| nalgebra::Vector4::from(t.leg_jacobian_determinants);
        let errors = [
            rel_err(&fused.mass_matrix, &separate.mass_matrix),
            rel_err(&fused.nonlinear_effects, &separate.nonlinear_effects),
            rel_err(&fused.foot_positions, &separate.foot_positions),
            rel_err(&fused.foot_jacobians, &separate.foot_jacobians),
            rel_err(&det(&fused), &det(&separate)),
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
    }
    let names = ["M", "h", "foot positions", "J", "det J_L"];
    for (name, w) in names.iter().zip(worst) {
        assert!(
            w <= TOL,
            "{robot}: all_terms: {name} differs from the separate function by {w:e} (relative)"
        );
    }
}

#[test]
fn contact_terms_equals_chi_and_chidot_v_for_every_contact_set() {
    for model in models() {
        contact_terms_equals_chi_and_chidot_v_for_every_contact_set_for(&model);
    }
}

fn contact_terms_equals_chi_and_chidot_v_for_every_contact_set_for(model: &Model) {
    let model = model.clone();
    let robot = model.name.as_str();
    let gen = GeneratedDynamics::new(model.clone()).unwrap();
    let mut rng = rng(22);
    for _ in 0..STATES / 10 {
        let (q, v) = random_state(&mut rng, &model);
        for set in ContactSet::all() {
            let v_ind = independent_velocity(set, &v);
            let (mut chi, mut chidot_v) = (
                MatrixV::from_element(f64::NAN),
                VectorQ::from_element(f64::NAN),
            );
            gen.contact_terms(set, &q, &v_ind, &mut chi, &mut chidot_v);
            assert!(
                !has_nan(&chi) && !has_nan(&chidot_v),
                "{robot}: contact_terms of {set} left an element unwritten"
            );
            let (mut chi_ref, mut chidot_v_ref) = (MatrixV::zeros(), VectorQ::zeros());
            gen.chi(set, &q, &mut chi_ref);
            gen.chidot_v(set, &q, &v_ind, &mut chidot_v_ref);
            let e = rel_err(&chi, &chi_ref);
            assert!(
                e <= TOL,
                "{robot}: contact_terms of {set}: chi differs by {e:e}"
            );
            let e = rel_err(&chidot_v, &chidot_v_ref);
            assert!(
                e <= TOL,
                "{robot}: contact_terms of {set}: chidot v_ind differs by {e:e}"
            );
        }
    }
}

#[test]
fn tick_terms_equals_all_terms_and_contact_terms_for_every_contact_set() {
    for model in models() {
        tick_terms_equals_all_terms_and_contact_terms_for(&model);
    }
}

/// `tick_terms(set, q, v)` against `all_terms(q, v)` and `contact_terms(set, q, v_ind)` with
/// v_ind = `independent_velocity(set, v)`: the two calls it replaces in the controller's tick.
fn tick_terms_equals_all_terms_and_contact_terms_for(model: &Model) {
    let model = model.clone();
    let robot = model.name.as_str();
    let gen = GeneratedDynamics::new(model.clone()).unwrap();
    let mut rng = rng(23);
    for _ in 0..STATES / 10 {
        let (q, v) = random_state(&mut rng, &model);
        let mut all_ref = AllTerms::default();
        gen.all_terms(&q, &v, &mut all_ref);
        for set in ContactSet::all() {
            let mut all = nan_terms();
            let (mut chi, mut chidot_v) = (
                MatrixV::from_element(f64::NAN),
                VectorQ::from_element(f64::NAN),
            );
            gen.tick_terms(set, &q, &v, &mut all, &mut chi, &mut chidot_v);
            assert!(
                !has_nan(&all.mass_matrix)
                    && !has_nan(&all.nonlinear_effects)
                    && !has_nan(&all.foot_positions)
                    && !has_nan(&all.foot_jacobians)
                    && !all.leg_jacobian_determinants.iter().any(|x| x.is_nan())
                    && !has_nan(&chi)
                    && !has_nan(&chidot_v),
                "{robot}: tick_terms of {set} left an element unwritten"
            );
            let v_ind = independent_velocity(set, &v);
            let (mut chi_ref, mut chidot_v_ref) = (MatrixV::zeros(), VectorQ::zeros());
            gen.contact_terms(set, &q, &v_ind, &mut chi_ref, &mut chidot_v_ref);
            let det = |t: &AllTerms| nalgebra::Vector4::from(t.leg_jacobian_determinants);
            let errors = [
                ("M", rel_err(&all.mass_matrix, &all_ref.mass_matrix)),
                (
                    "h",
                    rel_err(&all.nonlinear_effects, &all_ref.nonlinear_effects),
                ),
                (
                    "foot positions",
                    rel_err(&all.foot_positions, &all_ref.foot_positions),
                ),
                ("J", rel_err(&all.foot_jacobians, &all_ref.foot_jacobians)),
                ("det J_L", rel_err(&det(&all), &det(&all_ref))),
                ("chi", rel_err(&chi, &chi_ref)),
                ("chidot v_ind", rel_err(&chidot_v, &chidot_v_ref)),
            ];
            for (name, e) in errors {
                assert!(
                    e <= TOL,
                    "{robot}: tick_terms of {set}: {name} differs from all_terms + \
                     contact_terms by {e:e} (relative)"
                );
            }
        }
    }
}
