//! Issue 15: model text mutated at random (seeded) from `models/starleth.toml` through
//! `Model::from_toml_str` and `NumericDynamics`: every term at a few random q within the joint
//! limits and v within the state bounds is finite for every model the validator accepts, and
//! every refusal names the file and the field. The model reproducers run first.

use std::time::Instant;

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use quadbal::bounds;
use quadbal::dynamics::{
    independent_velocity, singular_stance_leg, AllTerms, MatrixV, SINGULAR_DET,
};
use quadbal::{ContactSet, Dynamics, Model, NumericDynamics, VectorQ, JOINTS_PER_LEG, NQ, N_BASE};

const MODEL: &str = quadbal::builtin::MODEL_TEXT;

/// A state within the bounds: `u` in [-1, 1] scaled to the body position (around the nominal
/// height), angles, joints within their limits, and velocities.
fn state(model: &Model, u: &[f64; 2 * NQ]) -> (VectorQ, VectorQ) {
    let mut q = model.nominal_configuration();
    let mut v = VectorQ::zeros();
    for i in 0..NQ {
        let x = u[i];
        if i < 3 {
            q[i] += x;
        } else if i < N_BASE {
            q[i] = x * bounds::MAX_ANGLE;
        } else {
            let j = i - N_BASE;
            let [lo, hi] = model.legs[j / JOINTS_PER_LEG].position_limits[j % JOINTS_PER_LEG];
            q[i] = lo + (hi - lo) * 0.5 * (x + 1.0);
        }
        let bound = if i < 3 {
            bounds::MAX_LINEAR_VELOCITY
        } else {
            bounds::MAX_ANGULAR_VELOCITY
        };
        v[i] = u[NQ + i] * bound;
    }
    (q, v)
}

fn all_finite(name: &str, x: &[f64]) -> Result<(), String> {
    match x.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(format!("{name} has {x}")),
        None => Ok(()),
    }
}

/// Every term of `d` at (q, v), for the stance sets that are not singular there.
fn terms(d: &NumericDynamics, q: &VectorQ, v: &VectorQ) -> Result<(), String> {
    let mut t = AllTerms::default();
    d.all_terms(q, v, &mut t);
    all_finite("M", t.mass_matrix.as_slice())?;
    all_finite("h", t.nonlinear_effects.as_slice())?;
    all_finite("foot positions", t.foot_positions.as_slice())?;
    all_finite("foot Jacobians", t.foot_jacobians.as_slice())?;
    let mut g = VectorQ::zeros();
    d.gravity(q, &mut g);
    all_finite("G", g.as_slice())?;
    let mut jdv = Default::default();
    d.foot_jdot_v(q, v, &mut jdv);
    all_finite("Jdot v", quadbal::dynamics::FootVector::as_slice(&jdv))?;
    for set in [
        ContactSet::ALL,
        "LF,RH".parse().unwrap(),
        "none".parse().unwrap(),
    ] {
        if singular_stance_leg(set, &t.leg_jacobian_determinants, SINGULAR_DET).is_some() {
            continue; // chi is undefined there, and said so (`dynamics` refuses it).
        }
        let v_ind = independent_velocity(set, v);
        let (mut chi, mut chidot_v) = (MatrixV::zeros(), VectorQ::zeros());
        d.contact_terms(set, q, &v_ind, &mut chi, &mut chidot_v);
        all_finite("chi", chi.as_slice())?;
        all_finite("chidot v", chidot_v.as_slice())?;
    }
    Ok(())
}

/// `Ok(true)` for a model that loads and has finite terms, `Ok(false)` for a clean refusal.
fn exercise(text: &str, states: &[[f64; 2 * NQ]]) -> Result<bool, String> {
    let model = match Model::from_toml_str(text, "fuzz.toml") {
        Ok(m) => m,
        Err(e) => {
            let m = e.to_string();
            return if crate::mutate::names_file_and_place(&m, "fuzz.toml") {
                Ok(false)
            } else {
                Err(format!("error does not name the file and field: {m}"))
            };
        }
    };
    let d = NumericDynamics::new(model.clone());
    for u in states {
        let (q, v) = state(&model, u);
        terms(&d, &q, &v).map_err(|e| format!("{e} at q = {q:?}, v = {v:?}"))?;
    }
    Ok(true)
}

#[test]
fn the_model_reproducers_are_refused_cleanly() {
    for (after, from, to) in [
        ("[legs.LH]", "[-0.25, 0.185, 0.0]", "[-0.25, 1e300, 0.0]"),
        (
            "[legs.LH]",
            "foot = [0.0, 0.0, -0.22]",
            "foot = [0.0, 1e300, -0.22]",
        ),
        ("[legs.LH]", "[0.0, 0.0, 0.0]", "[0.0, 1e9, 0.0]"),
    ] {
        let start = MODEL.find(after).unwrap();
        let at = start + MODEL[start..].find(from).unwrap();
        let text = format!("{}{}{}", &MODEL[..at], to, &MODEL[at + from.len()..]);
        assert_eq!(exercise(&text, &[[0.0; 2 * NQ]]), Ok(false), "{to}");
    }
}

#[test]
fn the_shipped_model_has_finite_terms_at_the_state_bounds() {
    let corners: Vec<[f64; 2 * NQ]> = [-1.0, 1.0, 0.3].iter().map(|&x| [x; 2 * NQ]).collect();
    assert_eq!(exercise(MODEL, &corners), Ok(true));
}

#[test]
fn mutated_models_have_finite_terms_or_are_refused_cleanly() {
    let cases = crate::mutate::cases(1500);
    let mut runner = crate::mutate::runner(cases, 2);
    let started = Instant::now();
    let counts = std::cell::RefCell::new((0usize, 0usize));
    let unit = proptest::array::uniform32(-1.0..=1.0f64);
    let one_state = (unit.clone(), proptest::array::uniform4(-1.0..=1.0f64)).prop_map(|(a, b)| {
        let mut u = [0.0; 2 * NQ];
        u[..32].copy_from_slice(&a);
        u[32..].copy_from_slice(&b);
        u
    });
    let strategy = (
        crate::mutate::mutations(),
        proptest::collection::vec(one_state, 3),
    );
    let result = runner.run(&strategy, |(ms, states)| {
        let text = crate::mutate::apply_all(MODEL, &ms);
        match exercise(&text, &states) {
            Ok(false) => counts.borrow_mut().0 += 1,
            Ok(true) => counts.borrow_mut().1 += 1,
            Err(finding) => return Err(TestCaseError::fail(format!("{finding}\n---\n{text}"))),
        }
        Ok(())
    });
    let (refused, loaded) = *counts.borrow();
    eprintln!(
        "model fuzz: {cases} cases ({refused} refused, {loaded} loaded) in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("{e}");
    }
}
