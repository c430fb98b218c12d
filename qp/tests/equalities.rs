//! Equality rows (l = u): added when violated, never dropped, multipliers of either sign.
//! Against the closed-form solution of the equality-constrained QP (its KKT system, by LU),
//! mixed with inequalities (planted QPs whose active rows include equalities), and redundant
//! but consistent equalities.

mod common;

use common::*;
use nalgebra::{DMatrix, DVector};
use quadbal_qp::{Bound, Qp};
use rand::Rng;

/// min 1/2 xᵀHx + gᵀx s.t. A x = b for k <= n random independent rows: x and y from
/// [H Aᵀ; A 0] [x; y] = [-g; b].
#[test]
fn equality_constrained_qps_match_their_kkt_system() {
    let mut rng = Rng8::seed_from_u64(61);
    let mut solver = solver::<12, 12>();
    for case in 0..cases(2000) {
        let n = 1 + case % 12;
        let k = rng.gen_range(0..=n);
        let mut qp = Qp::<12, 12>::new(n, k).unwrap();
        qp.h = random_spd(n, &mut rng);
        for c in 0..n {
            qp.g[c] = normal(&mut rng);
        }
        for r in 0..k {
            for c in 0..n {
                qp.a[(r, c)] = normal(&mut rng);
            }
            let b = normal(&mut rng);
            (qp.l[r], qp.u[r]) = (b, b);
        }
        let mut kkt = DMatrix::<f64>::zeros(n + k, n + k);
        let mut rhs = DVector::<f64>::zeros(n + k);
        for i in 0..n {
            for j in 0..n {
                kkt[(i, j)] = qp.h[(i, j)];
            }
            rhs[i] = -qp.g[i];
        }
        for r in 0..k {
            for c in 0..n {
                kkt[(n + r, c)] = qp.a[(r, c)];
                kkt[(c, n + r)] = qp.a[(r, c)];
            }
            rhs[n + r] = qp.l[r];
        }
        let exact = kkt.lu().solve(&rhs).unwrap();
        let what = format!("case {case}: n {n}, k {k}");
        let sol = solver.solve(&qp).clone();
        assert_solved(&what, &qp, &sol, 1e-9);
        let scale = exact.amax().max(1.0);
        for c in 0..n {
            assert!((sol.x[c] - exact[c]).abs() <= 1e-8 * scale, "{what}: x");
        }
        for r in 0..k {
            // Every equality row is violated at the unconstrained minimiser (with probability
            // one) and so active, with the KKT system's multiplier.
            assert_eq!(sol.active.bound_of(r), Some(Bound::Equality), "{what}");
            assert!((sol.y[r] - exact[n + r]).abs() <= 1e-7 * scale, "{what}: y");
        }
    }
}

/// Planted QPs whose active rows include equalities (about one in ten), both signs of
/// multiplier: the planted solution, equality rows reported as `Equality`.
#[test]
fn equalities_among_inequalities() {
    let mut rng = Rng8::seed_from_u64(62);
    let mut solver = solver::<12, 48>();
    let mut equalities = 0;
    for case in 0..cases(2000) {
        let n = [3, 6, 9, 12][case % 4];
        let m = rng.gen_range(n..=48);
        let p = planted::<12, 48>(n, m, rng.gen_range(1..=n), true, &mut rng);
        let sol = solver.solve(&p.qp).clone();
        let what = format!("case {case}");
        assert_solved(&what, &p.qp, &sol, 1e-9);
        let err = (sol.x - p.x).amax() / p.x.amax().max(1.0);
        assert!(err <= 1e-7, "{what}: {err:e}");
        for (r, b) in p.active.iter() {
            assert_eq!(sol.active.bound_of(r), Some(b), "{what}: row {r}");
            if b == Bound::Equality {
                equalities += 1;
                let dy = (sol.y[r] - p.y[r]).abs();
                assert!(dy <= 1e-6 * p.y.amax().max(1.0), "{what}: y {dy:e}");
            }
        }
    }
    assert!(equalities > cases(2000) / 4, "{equalities}");
}

/// An equality repeated, and one that is the sum of two others (consistent): solved, the
/// redundant copies satisfied outside the active set.
#[test]
fn redundant_consistent_equalities() {
    let mut qp = Qp::<3, 4>::new(3, 4).unwrap();
    qp.g[0] = 1.0;
    qp.g[1] = -2.0;
    qp.g[2] = 0.5;
    let rows = [
        [1.0, 1.0, 0.0],
        [0.0, 1.0, -1.0],
        [1.0, 1.0, 0.0],
        [1.0, 2.0, -1.0],
    ];
    let b = [1.0, 0.5, 1.0, 1.5];
    for (r, row) in rows.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            qp.a[(r, c)] = *v;
        }
        (qp.l[r], qp.u[r]) = (b[r], b[r]);
    }
    let sol = solver::<3, 4>().solve(&qp).clone();
    assert_solved("redundant equalities", &qp, &sol, 1e-12);
    assert_eq!(sol.active.len(), 2);
    let ax = row_values(&qp, &sol.x);
    for r in 0..4 {
        assert!((ax[r] - b[r]).abs() < 1e-14, "row {r}");
    }
}
