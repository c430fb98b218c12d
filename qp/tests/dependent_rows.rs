//! Redundant, linearly dependent active rows: more rows hold with equality at the optimum than
//! are independent, so the multipliers are not unique and a factor of all of them would be
//! singular. The dual method keeps an independent subset active (a dependent row it tries to
//! add gets a pure dual step). The friction pyramid at its apex (F = 0, four facets in three
//! variables), rows that are combinations of active ones, on hand-made and planted random QPs.

mod common;

use common::*;
use nalgebra::SVector;
use quadbal_qp::Qp;
use rand::Rng;

/// One foot's force (F_x, F_y, F_z) pulled below the ground: the optimum is the apex F = 0,
/// where all four facets +-F_x - mu F_z <= 0, +-F_y - mu F_z <= 0 and F_z >= 0 hold (the
/// targets are in the pyramid's polar cone: every facet normal pulls the same way).
#[test]
fn friction_pyramid_apex() {
    let mu = 0.25 / 2f64.sqrt();
    for (k, target) in [[0.3, -0.2, -1.0], [0.0, 0.0, -1.0], [2.0, 2.0, -1.0]]
        .into_iter()
        .enumerate()
    {
        let mut qp = Qp::<3, 5>::new(3, 5).unwrap();
        qp.g = -nalgebra::Vector3::from(target);
        for (r, (comp, sign)) in [(0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)]
            .iter()
            .enumerate()
        {
            qp.a[(r, *comp)] = *sign;
            qp.a[(r, 2)] = -mu;
            qp.u[r] = 0.0;
        }
        qp.a[(4, 2)] = 1.0;
        qp.l[4] = 0.0;
        let sol = solver::<3, 5>().solve(&qp).clone();
        assert_solved("apex", &qp, &sol, 1e-12);
        assert!(sol.x.amax() < 1e-14, "case {k}: {:?}", sol.x);
        assert!(sol.active.len() <= 3, "case {k}: independent rows only");
        let reference = clarabel(&qp);
        let xr = SVector::<f64, 3>::from_fn(|i, _| reference.x[i]);
        assert!(
            rel_diff(sol.objective, qp.objective(&xr)) <= 1e-9,
            "case {k}"
        );
    }
}

/// Rows through the planted optimum that are combinations of its active rows: x* stays the
/// optimum, the extra rows hold with equality, and the active set holds at most n rows.
#[test]
fn combinations_of_active_rows() {
    let mut rng = Rng8::seed_from_u64(41);
    let mut solver = solver::<12, 48>();
    let mut weakly_active = 0;
    for case in 0..cases(2000) {
        let n = [3, 6, 9, 12][case % 4];
        let k = rng.gen_range(2..=n);
        let m0 = rng.gen_range(k..=36);
        let mut p = planted::<12, 48>(n, m0, k, false, &mut rng);
        let rows: Vec<usize> = p.active.iter().map(|(r, _)| r).collect();
        let extra = rng.gen_range(1..=(48 - m0).min(n));
        p.qp.set_dimensions(n, m0 + extra).unwrap();
        for e in 0..extra {
            let r = m0 + e;
            // a = sum of two or three active rows with random weights; its bound is its value
            // at x*, on a random side, the other side open or far.
            let mut value = 0.0;
            for _ in 0..rng.gen_range(2..=3.min(k)) {
                let src = rows[rng.gen_range(0..k)];
                let w = normal(&mut rng);
                for c in 0..n {
                    p.qp.a[(r, c)] += w * p.qp.a[(src, c)];
                }
            }
            for c in 0..n {
                value += p.qp.a[(r, c)] * p.x[c];
            }
            p.qp.l[r] = f64::NEG_INFINITY;
            p.qp.u[r] = f64::INFINITY;
            if rng.gen() {
                p.qp.u[r] = value;
            } else {
                p.qp.l[r] = value;
            }
        }
        let what = format!("case {case}: n {n}, {k} active, {extra} combinations");
        let sol = solver.solve(&p.qp).clone();
        assert_solved(&what, &p.qp, &sol, 1e-9);
        let err = (sol.x - p.x).amax() / p.x.amax().max(1.0);
        assert!(err <= 1e-7, "{what}: x off the planted one by {err:e}");
        assert!(sol.active.len() <= n, "{what}");
        let ax = row_values(&p.qp, &sol.x);
        weakly_active += (m0..m0 + extra)
            .filter(|&r| sol.active.bound_of(r).is_none())
            .filter(|&r| (ax[r] - p.qp.l[r].max(-1e300).min(p.qp.u[r])).abs() < 1e-9)
            .count();
        if case % 10 == 0 {
            let reference = clarabel(&p.qp);
            let xr = SVector::<f64, 12>::from_fn(|i, _| reference.x.get(i).copied().unwrap_or(0.0));
            let diff = rel_diff(sol.objective, p.qp.objective(&xr));
            assert!(diff <= 1e-9, "{what}: objective vs Clarabel {diff:e}");
        }
    }
    // Most combination rows end up held with equality outside the active set.
    assert!(weakly_active > cases(2000) / 2, "{weakly_active}");
}
