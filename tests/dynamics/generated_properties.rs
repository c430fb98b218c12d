//! Properties the generated code must have on its own, whatever the reference says: M symmetric
//! positive definite and equal to RNEA column by column, G = h(q, 0), and for every contact set
//! J_stance chi = 0, chi^T J^T = 0 and chidot v_ind = d/dt chi v_ind (finite differences).

use crate::support::{models, random_state, rng};
use quadbal::dynamics::{independent_velocity, Dynamics, FootJacobians, MatrixV, VectorQ};
use quadbal::{ContactSet, GeneratedDynamics, Model, NumericDynamics};

#[test]
fn mass_matrix_is_spd_and_matches_rnea_columns() {
    for model in models() {
        mass_matrix_is_spd_and_matches_rnea_columns_for(&model);
    }
}

fn mass_matrix_is_spd_and_matches_rnea_columns_for(model: &Model) {
    let model = model.clone();
    let robot = model.name.as_str();
    let gen = GeneratedDynamics::new(model.clone()).unwrap();
    let num = NumericDynamics::new(model.clone());
    let mut rng = rng(11);
    for _ in 0..200 {
        let (q, v) = random_state(&mut rng, &model);
        let mut m = MatrixV::zeros();
        gen.mass_matrix(&q, &mut m);
        assert!(
            (m - m.transpose()).amax() <= 1e-12 * m.amax(),
            "{robot}: M not symmetric"
        );
        assert!(
            m.cholesky().is_some(),
            "{robot}: M not positive definite at {q:?}"
        );
        let mut h = VectorQ::zeros();
        gen.nonlinear_effects(&q, &v, &mut h);
        for i in 0..18 {
            let col = num.rnea(&q, &v, &VectorQ::from_fn(|r, _| f64::from(r == i))) - h;
            let e = (col - m.column(i)).amax() / m.amax();
            assert!(
                e < 1e-9,
                "{robot}: column {i} of M differs from RNEA(e_i) - h by {e:e}"
            );
        }
        let (mut g, mut h0) = (VectorQ::zeros(), VectorQ::zeros());
        gen.gravity(&q, &mut g);
        gen.nonlinear_effects(&q, &VectorQ::zeros(), &mut h0);
        assert!((g - h0).amax() <= 1e-12 * g.amax(), "{robot}: G != h(q, 0)");
    }
}

/// chi(q) v_ind, for finite differences.
fn chi_times(gen: &GeneratedDynamics, set: ContactSet, q: &VectorQ, v_ind: &VectorQ) -> VectorQ {
    let mut chi = MatrixV::zeros();
    gen.chi(set, q, &mut chi);
    chi * v_ind
}

#[test]
fn chi_eliminates_the_stance_feet_for_every_contact_set() {
    for model in models() {
        chi_eliminates_the_stance_feet_for_every_contact_set_for(&model);
    }
}

fn chi_eliminates_the_stance_feet_for_every_contact_set_for(model: &Model) {
    let model = model.clone();
    let robot = model.name.as_str();
    let gen = GeneratedDynamics::new(model.clone()).unwrap();
    let mut rng = rng(12);
    let mut worst_fd = 0.0f64;
    for _ in 0..50 {
        let (q, v) = random_state(&mut rng, &model);
        let mut j = FootJacobians::zeros();
        gen.foot_jacobians(&q, &mut j);
        for set in ContactSet::all() {
            let mut chi = MatrixV::zeros();
            gen.chi(set, &q, &mut chi);
            let n = set.n_ind();
            assert!(
                chi.columns(n, 18 - n).iter().all(|&x| x == 0.0),
                "{robot}: unused columns zeroed"
            );
            for leg in set.stance_legs() {
                let jl = j.fixed_rows::<3>(3 * leg.index());
                let e = (jl * chi).amax() / (jl.amax() * chi.amax());
                assert!(e < 1e-12, "{robot}: {set}: J_{leg} chi = {e:e}");
                let e = (chi.transpose() * jl.transpose()).amax() / (jl.amax() * chi.amax());
                assert!(e < 1e-12, "{robot}: {set}: chi^T J_{leg}^T = {e:e}");
            }
            // d/dt (chi v_ind) at fixed v_ind along qd = chi v_ind, five-point stencil.
            let v_ind = independent_velocity(set, &v);
            let qd = chi * v_ind;
            let dir = qd / qd.norm();
            let s = 1e-4;
            let f = |k: f64| chi_times(&gen, set, &(q + dir * (k * s)), &v_ind);
            let fd = (f(-2.0) - f(2.0) + (f(1.0) - f(-1.0)) * 8.0) / (12.0 * s) * qd.norm();
            let mut chidot_v = VectorQ::zeros();
            gen.chidot_v(set, &q, &v_ind, &mut chidot_v);
            let e = (fd - chidot_v).amax() / chidot_v.amax().max(1.0);
            worst_fd = worst_fd.max(e);
            assert!(
                e < 2e-8,
                "{robot}: {set}: chidot v_ind vs finite difference {e:e}"
            );
        }
    }
    eprintln!("{robot}: worst chidot v_ind finite-difference error: {worst_fd:e}");
}
