//! Ties and duplicated rows: rows repeated exactly (as the controller's support polygon repeats
//! an edge when its hull degenerates), repeated with a looser bound, and rows tied in their
//! violation. Only one copy can be in the (independent) active set; the other is satisfied
//! with equality and keeps a zero multiplier. Checked on hand-made QPs and on planted random
//! ones with their active rows duplicated, against the planted solution and Clarabel.

mod common;

use common::*;
use nalgebra::SVector;
use quadbal_qp::{Bound, Qp};
use rand::Rng;

#[test]
fn an_exactly_repeated_active_row() {
    // minimise 1/2 |x|^2 - 2 x_0 - x_1 subject to x_0 + x_1 <= 1 (three times).
    let mut qp = Qp::<2, 3>::new(2, 3).unwrap();
    qp.g[0] = -2.0;
    qp.g[1] = -1.0;
    for r in 0..3 {
        qp.a[(r, 0)] = 1.0;
        qp.a[(r, 1)] = 1.0;
        qp.u[r] = 1.0;
    }
    let sol = solver::<2, 3>().solve(&qp).clone();
    assert_solved("repeated row", &qp, &sol, 1e-12);
    // x = (1, 0): the projection of (2, 1) onto x_0 + x_1 = 1; total multiplier 1.
    assert!(
        (sol.x[0] - 1.0).abs() < 1e-14 && sol.x[1].abs() < 1e-14,
        "{:?}",
        sol.x
    );
    assert_eq!(sol.active.len(), 1);
    assert!((sol.y.sum() - 1.0).abs() < 1e-14, "{:?}", sol.y);
}

#[test]
fn a_repeated_row_with_a_looser_bound_stays_inactive() {
    let mut qp = Qp::<2, 2>::new(2, 2).unwrap();
    qp.g[0] = -2.0;
    qp.g[1] = -1.0;
    for (r, u) in [(0, 1.5), (1, 1.0)] {
        qp.a[(r, 0)] = 1.0;
        qp.a[(r, 1)] = 1.0;
        qp.u[r] = u;
    }
    let sol = solver::<2, 2>().solve(&qp).clone();
    assert_solved("looser copy", &qp, &sol, 1e-12);
    assert_eq!(sol.active.bound_of(1), Some(Bound::Upper));
    assert_eq!(sol.active.bound_of(0), None);
    assert_eq!(sol.y[0], 0.0);
}

#[test]
fn rows_tied_in_their_violation() {
    // minimise 1/2 |x|^2 - x_0 - x_1 - x_2 subject to x_i <= 0: the three rows are violated
    // by exactly the same amount at the unconstrained minimiser, and all three end active.
    let mut qp = Qp::<3, 3>::new(3, 3).unwrap();
    for i in 0..3 {
        qp.g[i] = -1.0;
        qp.a[(i, i)] = 1.0;
        qp.u[i] = 0.0;
    }
    let sol = solver::<3, 3>().solve(&qp).clone();
    assert_solved("ties", &qp, &sol, 1e-12);
    assert_eq!(sol.iterations, 3);
    assert_eq!(sol.x, SVector::<f64, 3>::zeros());
    assert_eq!(sol.y, SVector::<f64, 3>::from_element(1.0));
}

#[test]
fn planted_qps_with_duplicated_active_rows() {
    let mut rng = Rng8::seed_from_u64(31);
    let mut solver = solver::<12, 48>();
    for case in 0..cases(2000) {
        let n = [3, 6, 9, 12][case % 4];
        let k = rng.gen_range(1..=n);
        let m0 = rng.gen_range(k..=30);
        let mut p = planted::<12, 48>(n, m0, k, true, &mut rng);
        // Append copies of active rows (and of some inactive ones), up to 48 rows.
        let rows: Vec<(usize, _)> = p.active.iter().collect();
        let copies = rng.gen_range(1..=(48 - m0).min(2 * k));
        p.qp.set_dimensions(n, m0 + copies).unwrap();
        for m in m0..m0 + copies {
            let src = if rng.gen_bool(0.8) {
                rows[rng.gen_range(0..rows.len())].0
            } else {
                rng.gen_range(0..m0)
            };
            for c in 0..n {
                p.qp.a[(m, c)] = p.qp.a[(src, c)];
            }
            p.qp.l[m] = p.qp.l[src];
            p.qp.u[m] = p.qp.u[src];
        }
        let what = format!("case {case}: n {n}, {k} active, {copies} copies");
        let sol = solver.solve(&p.qp).clone();
        assert_solved(&what, &p.qp, &sol, 1e-9);
        let err = (sol.x - p.x).amax() / p.x.amax().max(1.0);
        assert!(err <= 1e-7, "{what}: x off the planted one by {err:e}");
        assert_eq!(sol.active.len(), k, "{what}: one copy of each active row");
        if case % 10 == 0 {
            let reference = clarabel(&p.qp);
            let xr = SVector::<f64, 12>::from_fn(|i, _| reference.x.get(i).copied().unwrap_or(0.0));
            let diff = rel_diff(sol.objective, p.qp.objective(&xr));
            assert!(diff <= 1e-9, "{what}: objective vs Clarabel {diff:e}");
        }
    }
}
