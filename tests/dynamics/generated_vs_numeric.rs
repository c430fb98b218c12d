//! The generated code against the hand-written numeric RNEA/CRBA, term by term, on 1,000 seeded
//! random states, and chi/chidot for all 16 contact sets; the fused calls (`all_terms`,
//! `contact_terms` and per contact set `tick_terms`: one generated function each, the numeric
//! side the trait's default of separate calls) likewise.

use crate::support::{models, random_state, rel_err, rng};
use quadbal::dynamics::{
    independent_velocity, AllTerms, Dynamics, FootJacobians, FootPositions, FootVector, MatrixV,
    VectorQ,
};
use quadbal::{ContactSet, GeneratedDynamics, Model, NumericDynamics};

const STATES: usize = 1000;
const TOL: f64 = 1e-9;

#[test]
fn generated_equals_numeric_on_random_states() {
    for model in models() {
        generated_equals_numeric_on_random_states_for(&model);
    }
}

fn generated_equals_numeric_on_random_states_for(model: &Model) {
    let model = model.clone();
    let robot = model.name.as_str();
    let gen = GeneratedDynamics::new(model.clone()).unwrap();
    let num = NumericDynamics::new(model.clone());
    let mut rng = rng(2);
    let mut worst = [0.0f64; 7];
    for _ in 0..STATES {
        let (q, v) = random_state(&mut rng, &model);
        let (mut a, mut b) = (MatrixV::zeros(), MatrixV::zeros());
        gen.mass_matrix(&q, &mut a);
        num.mass_matrix(&q, &mut b);
        worst[0] = worst[0].max(rel_err(&a, &b));
        let (mut a, mut b) = (VectorQ::zeros(), VectorQ::zeros());
        gen.nonlinear_effects(&q, &v, &mut a);
        num.nonlinear_effects(&q, &v, &mut b);
        worst[1] = worst[1].max(rel_err(&a, &b));
        gen.gravity(&q, &mut a);
        num.gravity(&q, &mut b);
        worst[2] = worst[2].max(rel_err(&a, &b));
        let (mut a, mut b) = (FootPositions::zeros(), FootPositions::zeros());
        gen.foot_positions(&q, &mut a);
        num.foot_positions(&q, &mut b);
        worst[3] = worst[3].max(rel_err(&a, &b));
        let (mut a, mut b) = (FootJacobians::zeros(), FootJacobians::zeros());
        gen.foot_jacobians(&q, &mut a);
        num.foot_jacobians(&q, &mut b);
        worst[4] = worst[4].max(rel_err(&a, &b));
        let (mut a, mut b) = (FootVector::zeros(), FootVector::zeros());
        gen.foot_jdot_v(&q, &v, &mut a);
        num.foot_jdot_v(&q, &v, &mut b);
        worst[5] = worst[5].max(rel_err(&a, &b));
        let (a, b) = (
            gen.leg_jacobian_determinants(&q),
            num.leg_jacobian_determinants(&q),
        );
        let e = (0..4)
            .map(|i| (a[i] - b[i]).abs() / b[i].abs().max(1.0))
            .fold(0.0, f64::max);
        worst[6] = worst[6].max(e);
    }
    let names = ["M", "h", "G", "foot positions", "J", "Jdot v", "det J_L"];
    for (name, w) in names.iter().zip(worst) {
        assert!(
            w < TOL,
            "{robot}: {name}: generated and numeric differ by {w:e} (relative)"
        );
    }
}

#[test]
fn generated_chi_equals_numeric_for_every_contact_set() {
    for model in models() {
        generated_chi_equals_numeric_for_every_contact_set_for(&model);
    }
}

fn generated_chi_equals_numeric_for_every_contact_set_for(model: &Model) {
    let model = model.clone();
    let robot = model.name.as_str();
    let gen = GeneratedDynamics::new(model.clone()).unwrap();
    let num = NumericDynamics::new(model.clone());
    let mut rng = rng(3);
    for _ in 0..STATES / 10 {
        let (q, v) = random_state(&mut rng, &model);
        for set in ContactSet::all() {
            let v_ind = independent_velocity(set, &v);
            let (mut a, mut b) = (MatrixV::zeros(), MatrixV::zeros());
            gen.chi(set, &q, &mut a);
            num.chi(set, &q, &mut b);
            let e = rel_err(&a, &b);
            assert!(e < TOL, "{robot}: chi of {set}: {e:e}");
            let (mut a, mut b) = (VectorQ::zeros(), VectorQ::zeros());
            gen.chidot_v(set, &q, &v_ind, &mut a);
            num.chidot_v(set, &q, &v_ind, &mut b);
            let e = rel_err(&a, &b);
            assert!(e < TOL, "{robot}: chidot v_ind of {set}: {e:e}");
        }
    }
}

#[test]
fn generated_fused_terms_equal_numeric() {
    for model in models() {
        generated_fused_terms_equal_numeric_for(&model);
    }
}

fn generated_fused_terms_equal_numeric_for(model: &Model) {
    let model = model.clone();
    let robot = model.name.as_str();
    let gen = GeneratedDynamics::new(model.clone()).unwrap();
    let num = NumericDynamics::new(model.clone());
    let mut rng = rng(4);
    let mut worst = [0.0f64; 5];
    for i in 0..STATES {
        let (q, v) = random_state(&mut rng, &model);
        let (mut a, mut b) = (AllTerms::default(), AllTerms::default());
        gen.all_terms(&q, &v, &mut a);
        num.all_terms(&q, &v, &mut b);
        let det = |t: &AllTerms| nalgebra::Vector4::from(t.leg_jacobian_determinants);
        let errors = [
            rel_err(&a.mass_matrix, &b.mass_matrix),
            rel_err(&a.nonlinear_effects, &b.nonlinear_effects),
            rel_err(&a.foot_positions, &b.foot_positions),
            rel_err(&a.foot_jacobians, &b.foot_jacobians),
            rel_err(&det(&a), &det(&b)),
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
        if i % 10 == 0 {
            for set in ContactSet::all() {
                let v_ind = independent_velocity(set, &v);
                let (mut chi_a, mut chi_b) = (MatrixV::zeros(), MatrixV::zeros());
                let (mut cv_a, mut cv_b) = (VectorQ::zeros(), VectorQ::zeros());
                gen.contact_terms(set, &q, &v_ind, &mut chi_a, &mut cv_a);
                num.contact_terms(set, &q, &v_ind, &mut chi_b, &mut cv_b);
                let e = rel_err(&chi_a, &chi_b);
                assert!(e < TOL, "{robot}: contact_terms of {set}: chi {e:e}");
                let e = rel_err(&cv_a, &cv_b);
                assert!(
                    e < TOL,
                    "{robot}: contact_terms of {set}: chidot v_ind {e:e}"
                );
                // The fused tick function against the numeric reference's (the trait's
                // default: all_terms, then contact_terms with v_ind from v).
                let (mut ta, mut tb) = (AllTerms::default(), AllTerms::default());
                gen.tick_terms(set, &q, &v, &mut ta, &mut chi_a, &mut cv_a);
                num.tick_terms(set, &q, &v, &mut tb, &mut chi_b, &mut cv_b);
                let errors = [
                    ("M", rel_err(&ta.mass_matrix, &tb.mass_matrix)),
                    ("h", rel_err(&ta.nonlinear_effects, &tb.nonlinear_effects)),
                    (
                        "foot positions",
                        rel_err(&ta.foot_positions, &tb.foot_positions),
                    ),
                    ("J", rel_err(&ta.foot_jacobians, &tb.foot_jacobians)),
                    ("det J_L", rel_err(&det(&ta), &det(&tb))),
                    ("chi", rel_err(&chi_a, &chi_b)),
                    ("chidot v_ind", rel_err(&cv_a, &cv_b)),
                ];
                for (name, e) in errors {
                    assert!(e < TOL, "{robot}: tick_terms of {set}: {name} {e:e}");
                }
            }
        }
    }
    let names = ["M", "h", "foot positions", "J", "det J_L"];
    for (name, w) in names.iter().zip(worst) {
        assert!(
            w < TOL,
            "{robot}: all_terms: {name}: generated and numeric differ by {w:e} (relative)"
        );
    }
}

#[test]
fn a_model_file_other_than_the_generated_one_is_refused() {
    let text = std::fs::read_to_string("models/starleth.toml").unwrap();
    let heavier = text.replacen("mass = 40.0", "mass = 41.0", 1);
    let model = quadbal::Model::from_toml_str(&heavier, "models/heavier.toml").unwrap();
    let err = GeneratedDynamics::new(model).unwrap_err();
    assert!(err.to_string().contains("make codegen"), "{err}");
}
