//! Input the solver cannot use is a status, not a panic and not a NaN: a NaN or infinity in H
//! (upper triangle), g or A, or a NaN bound, is `NonFiniteInput`; an H that is not positive
//! definite is `NotPositiveDefinite`. What the solver does not read (H's lower triangle, the
//! storage beyond n and m) may hold anything. Misuse of the API (dimensions beyond the
//! capacity, invalid settings) is an `Error`.

mod common;

use common::*;
use quadbal_qp::{ActiveSet, Bound, Error, Qp, Settings, Solver, Status};

fn base() -> Qp<4, 6> {
    let mut rng = Rng8::seed_from_u64(111);
    planted::<4, 6>(4, 5, 2, false, &mut rng).qp
}

#[test]
fn non_finite_data() {
    let mut solver = solver::<4, 6>();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut cases: Vec<(&str, Qp<4, 6>)> = Vec::new();
        let mut qp = base();
        qp.h[(1, 2)] = bad;
        cases.push(("H off-diagonal", qp));
        let mut qp = base();
        qp.h[(3, 3)] = bad;
        cases.push(("H diagonal", qp));
        let mut qp = base();
        qp.h[(0, 0)] = bad;
        cases.push(("H first diagonal", qp));
        let mut qp = base();
        qp.g[2] = bad;
        cases.push(("g", qp));
        let mut qp = base();
        qp.a[(4, 1)] = bad;
        cases.push(("A", qp));
        for (what, qp) in cases {
            let sol = solver.solve(&qp).clone();
            assert_eq!(sol.status, Status::NonFiniteInput, "{what} = {bad}");
            assert!(
                sol.x.iter().all(|v| *v == 0.0) && sol.active.is_empty(),
                "{what}"
            );
        }
    }
    let mut qp = base();
    qp.l[3] = f64::NAN;
    assert_eq!(solver.solve(&qp).status, Status::NonFiniteInput);
    let mut qp = base();
    qp.u[0] = f64::NAN;
    assert_eq!(solver.solve(&qp).status, Status::NonFiniteInput);
}

#[test]
fn hessians_that_are_not_positive_definite() {
    let mut solver = solver::<4, 6>();
    // Semidefinite: rank 3.
    let mut qp = base();
    qp.h = nalgebra::SMatrix::<f64, 4, 4>::identity();
    qp.h[(3, 3)] = 0.0;
    assert_eq!(solver.solve(&qp).status, Status::NotPositiveDefinite);
    // Semidefinite with full support: v vᵀ + w wᵀ.
    let v = [1.0, 2.0, -1.0, 0.5];
    let w = [0.0, 1.0, 1.0, -2.0];
    for i in 0..4 {
        for j in 0..4 {
            qp.h[(i, j)] = v[i] * v[j] + w[i] * w[j];
        }
    }
    assert_eq!(solver.solve(&qp).status, Status::NotPositiveDefinite);
    // Indefinite, and negative definite, and zero.
    let mut qp = base();
    qp.h[(2, 2)] = -1.0;
    assert_eq!(solver.solve(&qp).status, Status::NotPositiveDefinite);
    qp.h = -nalgebra::SMatrix::<f64, 4, 4>::identity();
    assert_eq!(solver.solve(&qp).status, Status::NotPositiveDefinite);
    qp.h = nalgebra::SMatrix::<f64, 4, 4>::zeros();
    let sol = solver.solve(&qp).clone();
    assert_eq!(sol.status, Status::NotPositiveDefinite);
    assert!(sol.x.iter().all(|v| v.is_finite()));
    // Positive definite but with a condition number of 1e13: still solved.
    let mut qp = base();
    qp.h = nalgebra::SMatrix::<f64, 4, 4>::identity();
    qp.h[(3, 3)] = 1e-13;
    let sol = solver.solve(&qp).clone();
    assert_eq!(sol.status, Status::Solved);
}

#[test]
fn unread_storage_may_hold_anything() {
    let qp = base();
    let reference = solver::<4, 6>().solve(&qp).clone();
    assert_solved("base", &qp, &reference, 1e-9);
    // NaN in H's strict lower triangle, in A's rows beyond m, in l, u beyond m; n = 4 = N.
    let mut dirty = qp.clone();
    for i in 0..4 {
        for j in 0..i {
            dirty.h[(i, j)] = f64::NAN;
        }
    }
    for c in 0..4 {
        dirty.a[(5, c)] = f64::NAN;
    }
    (dirty.l[5], dirty.u[5]) = (f64::NAN, f64::NAN);
    let sol = solver::<4, 6>().solve(&dirty).clone();
    assert_eq!(sol.status, Status::Solved);
    assert_eq!(sol.x, reference.x);
    // Beyond n: the same QP in a larger capacity with garbage in the unused columns.
    let mut wide = Qp::<7, 9>::new(4, 5).unwrap();
    wide.h.fill(f64::NAN);
    wide.a.fill(f64::INFINITY);
    wide.g.fill(f64::NAN);
    for i in 0..4 {
        for j in 0..4 {
            wide.h[(i, j)] = qp.h[(i, j)];
        }
        wide.g[i] = qp.g[i];
    }
    for r in 0..5 {
        for c in 0..4 {
            wide.a[(r, c)] = qp.a[(r, c)];
        }
        (wide.l[r], wide.u[r]) = (qp.l[r], qp.u[r]);
    }
    let sol = solver::<7, 9>().solve(&wide).clone();
    assert_eq!(sol.status, Status::Solved);
    for c in 0..4 {
        assert!((sol.x[c] - reference.x[c]).abs() <= 1e-12);
    }
    assert!(sol.x.iter().skip(4).all(|v| *v == 0.0));
}

#[test]
fn misuse_is_an_error() {
    assert!(matches!(
        Qp::<4, 6>::new(0, 2),
        Err(Error::Dimension { what: "n", .. })
    ));
    assert!(matches!(
        Qp::<4, 6>::new(5, 2),
        Err(Error::Dimension { what: "n", .. })
    ));
    assert!(matches!(
        Qp::<4, 6>::new(4, 7),
        Err(Error::Dimension { what: "m", .. })
    ));
    assert!(Qp::<4, 6>::new(4, 0).is_ok());
    let mut qp = Qp::<4, 6>::new(2, 2).unwrap();
    assert!(qp.set_dimensions(4, 6).is_ok());
    assert!(qp.set_dimensions(4, 7).is_err());
    assert_eq!((qp.n(), qp.m()), (4, 6));
    let mut set = ActiveSet::<2>::new();
    set.push(0, Bound::Upper).unwrap();
    set.push(1, Bound::Lower).unwrap();
    assert!(matches!(
        set.push(2, Bound::Upper),
        Err(Error::Dimension {
            what: "active set",
            ..
        })
    ));
    for (settings, field) in [
        (
            Settings {
                max_iter: 0,
                ..Settings::default()
            },
            "max_iter",
        ),
        (
            Settings {
                tol_feas: 0.0,
                ..Settings::default()
            },
            "tol_feas",
        ),
        (
            Settings {
                tol_feas: f64::NAN,
                ..Settings::default()
            },
            "tol_feas",
        ),
        (
            Settings {
                tol_feas: 0.1,
                ..Settings::default()
            },
            "tol_feas",
        ),
        (
            Settings {
                tol_dependent: -1e-10,
                ..Settings::default()
            },
            "tol_dependent",
        ),
        (
            Settings {
                tol_dependent: f64::INFINITY,
                ..Settings::default()
            },
            "tol_dependent",
        ),
    ] {
        assert!(
            matches!(settings.validate(), Err(Error::InvalidSettings { field: f, .. }) if f == field)
        );
        assert!(Solver::<4, 6>::new(settings).is_err());
    }
    assert!(Settings::default().validate().is_ok());
}
