//! Rows with infinite bounds: a free row (both infinite) is no constraint at all, a one-sided
//! row is bounded on its finite side only. Adding free rows anywhere, or opening a planted
//! QP's inactive sides, changes nothing: the same x bit for bit where the problem is the same,
//! zero multipliers on free rows.

mod common;

use common::*;
use quadbal_qp::Qp;
use rand::Rng;

/// The planted QP with free rows (random coefficients, some huge) inserted among its rows:
/// the same solution and iterations, zero multipliers on the free rows.
#[test]
fn free_rows_are_ignored() {
    let mut rng = Rng8::seed_from_u64(71);
    let mut solver = solver::<12, 64>();
    for case in 0..cases(2000) {
        let n = [3, 6, 9, 12][case % 4];
        let m0 = rng.gen_range(1..=40);
        let p = planted::<12, 64>(n, m0, rng.gen_range(0..=n.min(m0)), true, &mut rng);
        let base = solver.solve(&p.qp).clone();
        assert_solved("base", &p.qp, &base, 1e-9);
        // Interleave: each original row keeps its order; free rows go in between.
        let extra = rng.gen_range(1..=(64 - m0).min(24));
        let mut qp = Qp::<12, 64>::new(n, m0 + extra).unwrap();
        qp.h = p.qp.h;
        qp.g = p.qp.g;
        let mut free = vec![false; m0 + extra];
        for f in free.iter_mut().take(extra) {
            *f = true;
        }
        for i in (1..free.len()).rev() {
            free.swap(i, rng.gen_range(0..=i));
        }
        let mut src = 0;
        for (r, &is_free) in free.iter().enumerate() {
            if is_free {
                let scale = if rng.gen_bool(0.2) { 1e12 } else { 1.0 };
                for c in 0..n {
                    qp.a[(r, c)] = scale * normal(&mut rng);
                }
                continue; // l = -inf, u = +inf from Qp::new
            }
            for c in 0..n {
                qp.a[(r, c)] = p.qp.a[(src, c)];
            }
            (qp.l[r], qp.u[r]) = (p.qp.l[src], p.qp.u[src]);
            src += 1;
        }
        let sol = solver.solve(&qp).clone();
        let what = format!("case {case}");
        assert_solved(&what, &qp, &sol, 1e-9);
        assert_eq!(sol.x, base.x, "{what}: free rows changed x");
        assert_eq!(sol.iterations, base.iterations, "{what}");
        for (r, &is_free) in free.iter().enumerate() {
            if is_free {
                assert_eq!(sol.y[r], 0.0, "{what}: free row {r}");
                assert_eq!(sol.active.bound_of(r), None);
            }
        }
    }
}

/// Opening the inactive side of every two-sided row (making it one-sided) does not change
/// the solution; opening an active side (the other one closed) frees that row.
#[test]
fn one_sided_rows_bound_only_their_finite_side() {
    let mut rng = Rng8::seed_from_u64(72);
    let mut solver = solver::<12, 48>();
    for case in 0..cases(1000) {
        let n = [3, 6, 9, 12][case % 4];
        let m = rng.gen_range(1..=48);
        let p = planted::<12, 48>(n, m, rng.gen_range(0..=n.min(m)), false, &mut rng);
        let base = solver.solve(&p.qp).clone();
        let mut open = p.qp.clone();
        for r in 0..m {
            match p.active.bound_of(r) {
                Some(quadbal_qp::Bound::Upper) => open.l[r] = f64::NEG_INFINITY,
                Some(quadbal_qp::Bound::Lower) => open.u[r] = f64::INFINITY,
                _ => {}
            }
        }
        let sol = solver.solve(&open).clone();
        let what = format!("case {case}");
        assert_solved(&what, &open, &sol, 1e-9);
        let dx = (sol.x - base.x).amax() / base.x.amax().max(1.0);
        assert!(dx <= 1e-9, "{what}: {dx:e}");
        // Freeing one active row moves the optimum (its multiplier was at least 0.1).
        let first = p.active.iter().next();
        if let Some((r, _)) = first {
            let mut freed = p.qp.clone();
            (freed.l[r], freed.u[r]) = (f64::NEG_INFINITY, f64::INFINITY);
            let sol = solver.solve(&freed).clone();
            assert_solved(&what, &freed, &sol, 1e-9);
            assert!(
                (sol.x - base.x).amax() > 1e-6,
                "{what}: freeing row {r} changed nothing"
            );
            assert_eq!(sol.y[r], 0.0);
        }
    }
}
