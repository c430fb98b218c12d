//! A warm start from a wrong active set still ends at the solution. A set that is consistent
//! with the QP but not optimal (random rows at random bounds) is used: its rows with negative
//! multipliers are dropped and the method continues. A set that is not consistent (rows out of
//! range, repeated, free, zero or linearly dependent; an infinite bound; an equality bound on
//! an inequality; more rows than variables) is rejected and the solve starts cold.

mod common;

use common::*;
use quadbal_qp::{ActiveSet, Bound, Qp, Status, WarmStart};
use rand::Rng;

#[test]
fn random_wrong_sets() {
    let mut rng = Rng8::seed_from_u64(91);
    let mut solver = solver::<12, 48>();
    let mut used = 0;
    for case in 0..cases(3000) {
        let n = [3, 6, 9, 12][case % 4];
        let m = rng.gen_range(1..=48);
        let qp = if case % 2 == 0 {
            planted::<12, 48>(n, m, rng.gen_range(0..=n.min(m)), true, &mut rng).qp
        } else {
            natural::<12, 48>(n, m, &mut rng)
        };
        let cold = solver.solve(&qp).clone();
        let mut set = ActiveSet::<12>::new();
        // Rows with a finite bound (a free row would make the set inconsistent).
        let mut rows: Vec<usize> = (0..m)
            .filter(|&r| qp.l[r].is_finite() || qp.u[r].is_finite())
            .collect();
        for i in (1..rows.len()).rev() {
            rows.swap(i, rng.gen_range(0..=i));
        }
        for &r in rows.iter().take(rng.gen_range(0..=n.min(rows.len()))) {
            let b = if qp.l[r] == qp.u[r] {
                Bound::Equality
            } else if qp.u[r].is_finite() && (rng.gen() || !qp.l[r].is_finite()) {
                Bound::Upper
            } else {
                Bound::Lower
            };
            set.push(r, b).unwrap();
        }
        let warm = solver.solve_warm(&qp, &set).clone();
        let what = format!("case {case}: {set:?}");
        assert_solved(&what, &qp, &warm, 1e-9);
        let dx = (warm.x - cold.x).amax() / cold.x.amax().max(1.0);
        assert!(dx <= 1e-8, "{what}: {dx:e}");
        if warm.warm_start == WarmStart::Used {
            used += 1;
        }
    }
    // Random rows at finite bounds, at most n of them, are independent (with probability
    // one) and so consistent: every set is used.
    assert_eq!(used, cases(3000));
}

#[test]
fn inconsistent_sets_fall_back_to_cold() {
    let mut rng = Rng8::seed_from_u64(92);
    let p = planted::<6, 12>(6, 10, 4, false, &mut rng);
    let mut qp = p.qp.clone();
    qp.set_dimensions(6, 12).unwrap();
    // Row 10: free. Row 11: a copy of row 0 (dependent on it).
    for c in 0..6 {
        qp.a[(10, c)] = 1.0;
        qp.a[(11, c)] = qp.a[(0, c)];
    }
    (qp.l[11], qp.u[11]) = (qp.l[0], qp.u[0]);
    let cold = solver::<6, 12>().solve(&qp).clone();
    assert_solved("cold", &qp, &cold, 1e-9);
    let finite_side = |r: usize| {
        if qp.u[r].is_finite() {
            Bound::Upper
        } else {
            Bound::Lower
        }
    };
    let open_side = |r: usize| {
        if qp.u[r].is_finite() {
            Bound::Lower
        } else {
            Bound::Upper
        }
    };
    // Row 0 must be one-sided for the open-side case; find one.
    let one_sided = (0..10)
        .find(|&r| !qp.l[r].is_finite() || !qp.u[r].is_finite())
        .unwrap();
    let sets: Vec<(&str, Vec<(usize, Bound)>)> = vec![
        (
            "row out of range",
            vec![(1, finite_side(1)), (12, Bound::Upper)],
        ),
        ("row beyond m", vec![(30, Bound::Upper)]),
        (
            "repeated row",
            vec![(2, finite_side(2)), (2, finite_side(2))],
        ),
        ("free row", vec![(10, Bound::Upper)]),
        (
            "dependent rows",
            vec![(0, finite_side(0)), (11, finite_side(11))],
        ),
        ("infinite bound", vec![(one_sided, open_side(one_sided))]),
        (
            "equality bound on an inequality",
            vec![(3, Bound::Equality)],
        ),
        (
            "more rows than variables",
            (0..7).map(|r| (r, finite_side(r))).collect(),
        ),
    ];
    for (what, rows) in sets {
        let mut set = ActiveSet::<12>::new();
        for (r, b) in rows {
            set.push(r, b).unwrap();
        }
        // An ActiveSet<6> holds at most 6 rows: the 7-row case is built in a wider set and
        // passed through a QP of capacity 12 below.
        if set.len() > 6 {
            let mut wide = Qp::<12, 12>::new(6, 12).unwrap();
            for r in 0..12 {
                for c in 0..6 {
                    wide.a[(r, c)] = qp.a[(r, c)];
                }
                (wide.l[r], wide.u[r]) = (qp.l[r], qp.u[r]);
            }
            for i in 0..6 {
                for j in 0..6 {
                    wide.h[(i, j)] = qp.h[(i, j)];
                }
                wide.g[i] = qp.g[i];
            }
            let sol = solver::<12, 12>().solve_warm(&wide, &set).clone();
            assert_eq!(sol.warm_start, WarmStart::Rejected, "{what}");
            assert_solved(what, &wide, &sol, 1e-9);
            continue;
        }
        let mut narrow = ActiveSet::<6>::new();
        for (r, b) in set.iter() {
            narrow.push(r, b).unwrap();
        }
        let sol = solver::<6, 12>().solve_warm(&qp, &narrow).clone();
        assert_eq!(sol.warm_start, WarmStart::Rejected, "{what}");
        assert_eq!(sol.status, Status::Solved, "{what}");
        assert_eq!(sol.x, cold.x, "{what}: the cold start's solve, bit for bit");
        assert_eq!(sol.iterations, cold.iterations, "{what}");
    }
}
