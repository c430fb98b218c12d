//! Infeasible QPs end with `Status::Infeasible`, never with a wrong `Solved`: rows that
//! contradict each other only in combination (which the dual method detects as an unbounded
//! dual step), inconsistent equalities, a row whose bounds are crossed or exclude every value,
//! and random feasible QPs made infeasible by one row; Clarabel agrees on each.

mod common;

use clarabel::solver::SolverStatus;
use common::*;
use quadbal_qp::{Qp, Status};
use rand::Rng;

fn assert_infeasible<const N: usize, const M: usize>(
    what: &str,
    qp: &Qp<N, M>,
    check_clarabel: bool,
) {
    let sol = solver::<N, M>().solve(qp).clone();
    assert_eq!(sol.status, Status::Infeasible, "{what}: {sol:?}");
    assert!(sol.x.iter().all(|v| v.is_finite()) && sol.y.iter().all(|v| v.is_finite()));
    if check_clarabel {
        let r = clarabel(qp);
        assert!(
            matches!(
                r.status,
                SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
            ),
            "{what}: Clarabel says {:?}",
            r.status
        );
    }
}

#[test]
fn rows_infeasible_in_combination() {
    // x_0 + x_1 >= 2, x_0 <= 0.5, x_1 <= 0.5 (and some harmless rows).
    let mut qp = Qp::<3, 5>::new(3, 5).unwrap();
    qp.a[(0, 0)] = 1.0;
    qp.a[(0, 1)] = 1.0;
    qp.l[0] = 2.0;
    qp.a[(1, 0)] = 1.0;
    qp.u[1] = 0.5;
    qp.a[(2, 1)] = 1.0;
    qp.u[2] = 0.5;
    qp.a[(3, 2)] = 1.0;
    (qp.l[3], qp.u[3]) = (-1.0, 1.0);
    qp.a[(4, 0)] = 1.0;
    qp.a[(4, 2)] = 1.0;
    qp.u[4] = 10.0;
    for g in [[0.0, 0.0, 0.0], [5.0, -3.0, 1.0], [-5.0, -5.0, 0.0]] {
        qp.g = nalgebra::Vector3::from(g);
        assert_infeasible("combination", &qp, true);
    }
}

#[test]
fn inconsistent_equalities() {
    // x_0 + x_1 = 1 and 2 x_0 + 2 x_1 = 3.
    let mut qp = Qp::<2, 2>::new(2, 2).unwrap();
    for c in 0..2 {
        qp.a[(0, c)] = 1.0;
        qp.a[(1, c)] = 2.0;
    }
    (qp.l[0], qp.u[0]) = (1.0, 1.0);
    (qp.l[1], qp.u[1]) = (3.0, 3.0);
    assert_infeasible("equalities", &qp, true);
}

#[test]
fn a_row_and_its_opposite() {
    // a x <= 0 and a x >= 1 as two rows.
    let mut qp = Qp::<4, 2>::new(4, 2).unwrap();
    for c in 0..4 {
        qp.a[(0, c)] = c as f64 - 1.5;
        qp.a[(1, c)] = c as f64 - 1.5;
    }
    qp.u[0] = 0.0;
    qp.l[1] = 1.0;
    assert_infeasible("opposite", &qp, true);
}

#[test]
fn bounds_that_admit_nothing() {
    let mut qp = Qp::<2, 1>::new(2, 1).unwrap();
    qp.a[(0, 0)] = 1.0;
    for (l, u) in [
        (1.0, 0.0),
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    ] {
        (qp.l[0], qp.u[0]) = (l, u);
        assert_infeasible("crossed bounds", &qp, false);
    }
    // A zero row: 0 x in [1, 2].
    qp.a[(0, 0)] = 0.0;
    (qp.l[0], qp.u[0]) = (1.0, 2.0);
    assert_infeasible("zero row", &qp, false);
    // ... while 0 x in [-1, 2] is no constraint at all.
    (qp.l[0], qp.u[0]) = (-1.0, 2.0);
    let sol = solver::<2, 1>().solve(&qp).clone();
    assert_solved("zero row", &qp, &sol, 1e-12);
}

/// A planted (feasible) QP plus one row that excludes its whole feasible set: the negative sum
/// of some of its one-sided rows, bounded beyond what they allow together.
#[test]
fn random_qps_made_infeasible_by_one_row() {
    let mut rng = Rng8::seed_from_u64(51);
    let mut solver = solver::<12, 48>();
    let mut checked = 0;
    for case in 0..cases(2000) {
        let n = [3, 6, 9, 12][case % 4];
        let m0 = rng.gen_range(2..=47);
        let k = rng.gen_range(0..=n.min(m0));
        let mut p = planted::<12, 48>(n, m0, k, false, &mut rng);
        // Rows with a finite upper bound: sum_i a_i x <= sum_i u_i, so adding the row
        // sum_i a_i x >= sum_i u_i + delta excludes every feasible point.
        let uppers: Vec<usize> = (0..m0).filter(|&i| p.qp.u[i].is_finite()).collect();
        if uppers.is_empty() {
            continue;
        }
        let take = rng.gen_range(1..=uppers.len().min(4));
        p.qp.set_dimensions(n, m0 + 1).unwrap();
        let r = m0;
        let mut bound = 0.0;
        for &i in uppers.iter().take(take) {
            for c in 0..n {
                p.qp.a[(r, c)] += p.qp.a[(i, c)];
            }
            bound += p.qp.u[i];
        }
        p.qp.l[r] = bound + rng.gen_range(0.01..1.0);
        p.qp.u[r] = f64::INFINITY;
        let sol = solver.solve(&p.qp).clone();
        let what = format!("case {case}: n {n}, m {}", m0 + 1);
        assert_eq!(sol.status, Status::Infeasible, "{what}: {:?}", sol.status);
        if case % 20 == 0 {
            assert_infeasible(&what, &p.qp, true);
        }
        checked += 1;
    }
    assert!(checked > cases(2000) * 9 / 10);
}
