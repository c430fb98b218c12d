//! The KKT residual check certifies solutions and only solutions: zero-level at the solver's
//! and at the planted solutions, and each of its four conditions catches its own kind of
//! wrong candidate (a moved x, a wrong-signed multiplier, a multiplier on an inactive row, a
//! NaN).

mod common;

use common::*;
use rand::Rng;

#[test]
fn each_condition_catches_its_defect() {
    let mut rng = Rng8::seed_from_u64(121);
    let mut solver = solver::<12, 48>();
    for case in 0..cases(500) {
        let n = [3, 6, 9, 12][case % 4];
        let m = rng.gen_range(n..=48);
        let k = rng.gen_range(1..=n);
        let p = planted::<12, 48>(n, m, k, false, &mut rng);
        let what = format!("case {case}");
        // The planted solution itself: rounding level.
        let kkt = p.qp.kkt_residual(&p.x, &p.y);
        assert!(kkt.within(1e-12), "{what}: planted {kkt:?}");
        let sol = solver.solve(&p.qp).clone();
        assert!(p.qp.kkt_residual(&sol.x, &sol.y).within(1e-9), "{what}");

        // x moved along the variable of H's largest diagonal entry: stationarity.
        let j = (0..n)
            .max_by(|&a, &b| p.qp.h[(a, a)].total_cmp(&p.qp.h[(b, b)]))
            .unwrap();
        let mut x = sol.x;
        x[j] += 1e-3;
        let kkt = p.qp.kkt_residual(&x, &sol.y);
        assert!(kkt.stationarity > 1e-9, "{what}: {kkt:?}");
        // An active row's multiplier with the wrong sign: dual feasibility.
        let (r, _) = sol.active.iter().next().unwrap();
        let mut y = sol.y;
        y[r] = -y[r];
        let (lo, hi) = (p.qp.l[r], p.qp.u[r]);
        let kkt = p.qp.kkt_residual(&sol.x, &y);
        assert!(kkt.stationarity > 1e-9, "{what}: {kkt:?}");
        if !lo.is_finite() || !hi.is_finite() {
            assert!(kkt.dual > 1e-3, "{what}: {kkt:?}");
        } else {
            // Both sides bounded: the flipped multiplier refers to the far side, whose slack
            // is at least 0.1.
            assert!(kkt.complementarity > 1e-3, "{what}: {kkt:?}");
        }
        // A multiplier on an inactive, bounded row: complementarity.
        if let Some(i) = (0..m).find(|&i| sol.active.bound_of(i).is_none() && p.qp.u[i].is_finite())
        {
            let mut y = sol.y;
            y[i] = 0.5;
            let kkt = p.qp.kkt_residual(&sol.x, &y);
            assert!(kkt.complementarity > 1e-3, "{what}: {kkt:?}");
        }
        // A primal point outside a row.
        let mut x = sol.x;
        let row: Vec<f64> = (0..n).map(|c| p.qp.a[(r, c)]).collect();
        let norm2: f64 = row.iter().map(|v| v * v).sum();
        let out = if p.qp.u[r].is_finite() && sol.y[r] > 0.0 {
            1.0
        } else {
            -1.0
        };
        for c in 0..n {
            x[c] += out * 1e-3 * row[c] / norm2;
        }
        assert!(p.qp.kkt_residual(&x, &sol.y).primal > 1e-6, "{what}");
        // NaN anywhere: no certificate.
        let mut y = sol.y;
        y[m - 1] = f64::NAN;
        let kkt = p.qp.kkt_residual(&sol.x, &y);
        assert!(kkt.max().is_nan() && !kkt.within(1.0), "{what}: {kkt:?}");
    }
}
