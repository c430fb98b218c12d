//! When the desired accelerations are not admissible (a large velocity error), the QP's answer
//! is checked for optimality independently: the problem of the paper's eq. (36-37) (docs/method.md, section 4) is rebuilt from the
//! numeric dynamics in its original variables T = [qdd_ind; F_leg] (the 6 dynamics equalities
//! kept, no scaling, the COP rows from a separate hull computation), and the KKT conditions are
//! verified at the returned T: stationarity with multipliers from a least-squares fit over the
//! active rows, dual feasibility (inequality multipliers >= 0), primal feasibility.

use crate::support::*;
use nalgebra::{DMatrix, DVector, Vector2};
use quadbal::controller::{BalanceController, FrictionModel, QpController, Reference, State};
use quadbal::dynamics::VectorQ;
use quadbal::ContactSet;
use rand::Rng;

fn kkt(contacts: ContactSet, q_ref: VectorQ, friction: FrictionModel, seed: u64) {
    let model = model();
    let mut s = settings();
    s.friction_model = friction;
    let mu = s.friction_coefficient;
    let margin = s.margin(contacts.n_stance());
    let weights: Vec<f64> = {
        let mut w = s.weight_body.to_vec();
        for _ in 0..contacts.n_swing() {
            w.extend_from_slice(&s.weight_swing);
        }
        w
    };
    let mut ctrl = QpController::new(dynamics(), s).unwrap();
    let d = dynamics();
    let reference = Reference::at_rest(q_ref);
    let p = contacts.n_stance();
    let n_ind = contacts.n_ind();
    let n = n_ind + 3 * p;
    let g = model.gravity;
    let f_ref = model.total_mass() * g / p as f64;
    let mut rng = rng(seed);
    for case in 0..30 {
        // A push: 0.6-1 m/s sideways and forwards, a yaw rate: the PD law asks for lateral
        // accelerations the friction cannot give.
        let mut v = VectorQ::zeros();
        v[0] = rng.gen_range(0.6..1.0);
        v[1] = rng.gen_range(-1.0..-0.6);
        v[3] = rng.gen_range(-1.0..1.0);
        let state = State { q: q_ref, v };
        let cmd = ctrl.step(&state, &reference, contacts).unwrap();
        let eps_phys = ctrl.last_force_weight();
        let e = eval(&d, contacts, &state);
        if std::env::var("KKT_DEBUG").is_ok() {
            for (l, f) in cmd.stance_forces() {
                eprintln!("case {case} {l}: {:?}", f.as_slice());
            }
        }
        let des = cmd.qdd_ind_desired;

        // T and the gradient of the cost (36) + regularisation at T.
        let mut t = DVector::zeros(n);
        for i in 0..n_ind {
            t[i] = cmd.qdd_ind[i];
        }
        let f = stacked_forces(&cmd);
        for i in 0..3 * p {
            t[n_ind + i] = f[i];
        }
        // F_0: the smallest forces producing the desired accelerations.
        let b_d = e.m.fixed_rows::<6>(0) * (e.chi * des + e.c) + e.h.fixed_rows::<6>(0);
        let mut jua = DMatrix::zeros(3 * p, 6);
        for (i, leg) in contacts.stance_legs().enumerate() {
            for r in 0..3 {
                for c in 0..6 {
                    jua[(3 * i + r, c)] = e.jac[(3 * leg.index() + r, c)];
                }
            }
        }
        let bd = DVector::from_column_slice(b_d.as_slice());
        let f0 = &jua * (jua.transpose() * &jua).cholesky().unwrap().solve(&bd);
        let mut grad = DVector::zeros(n);
        for i in 0..n_ind {
            grad[i] = 2.0 * weights[i] * (t[i] - des[i]);
        }
        for i in 0..3 * p {
            grad[n_ind + i] = 2.0 * eps_phys * (f[i] - f0[i]);
        }

        // Equalities (35): [M_1 chi, -J_ua^T] T = -M_1 chidot v - h_1.
        let m1chi = e.m.fixed_rows::<6>(0) * e.chi;
        let mut aeq = DMatrix::zeros(6, n);
        for r in 0..6 {
            for c in 0..n_ind {
                aeq[(r, c)] = m1chi[(r, c)];
            }
            for c in 0..3 * p {
                aeq[(r, n_ind + c)] = -jua[(c, r)];
            }
        }
        let beq = -(e.m.fixed_rows::<6>(0) * e.c + e.h.fixed_rows::<6>(0));
        let eq_res = (&aeq * &t - DVector::from_column_slice(beq.as_slice())).norm();
        assert!(
            eq_res <= 1e-8 * beq.norm(),
            "case {case}: equality residual {eq_res:e}"
        );

        // Active inequality rows (gradients of g(T) <= 0) with their values.
        let mut rows: Vec<(DVector<f64>, f64)> = Vec::new();
        let mut apex: Vec<DVector<f64>> = Vec::new();
        let fcol = |i: usize, c: usize| n_ind + 3 * i + c;
        for i in 0..p {
            let (fx, fy, fz) = (f[3 * i], f[3 * i + 1], f[3 * i + 2]);
            let mut r = DVector::zeros(n);
            r[fcol(i, 2)] = -1.0;
            rows.push((r, -fz));
            match friction {
                FrictionModel::Pyramid => {
                    let ma = mu / 2f64.sqrt();
                    for (comp, val) in [(0, fx), (1, fy)] {
                        for sign in [1.0, -1.0] {
                            let mut r = DVector::zeros(n);
                            r[fcol(i, comp)] = sign;
                            r[fcol(i, 2)] = -ma;
                            rows.push((r, sign * val - ma * fz));
                        }
                    }
                }
                FrictionModel::Cone if fz < 1e-4 * f_ref => {
                    // At the cone's apex (the foot unloaded) the normal cone of the constraint
                    // is full-dimensional: the foot's three force components get free
                    // multipliers (equality rows), so only stationarity is checked there.
                    for comp in 0..3 {
                        let mut r = DVector::zeros(n);
                        r[fcol(i, comp)] = 1.0;
                        apex.push(r);
                    }
                }
                FrictionModel::Cone => {
                    let ft = (fx * fx + fy * fy).sqrt();
                    if ft > 1e-9 {
                        let mut r = DVector::zeros(n);
                        r[fcol(i, 0)] = fx / ft;
                        r[fcol(i, 1)] = fy / ft;
                        r[fcol(i, 2)] = -mu;
                        rows.push((r, ft - mu * fz));
                    }
                }
            }
        }
        // COP rows of every hull edge shrunk by the margin, divided by sum F_z (metres).
        let pts: Vec<Vector2<f64>> = contacts
            .stance_legs()
            .map(|l| Vector2::new(e.feet[(0, l.index())], e.feet[(1, l.index())]))
            .collect();
        let total_fz: f64 = (0..p).map(|i| f[3 * i + 2]).sum();
        for a in 0..p {
            for b in 0..p {
                if a == b {
                    continue;
                }
                let dd = pts[b] - pts[a];
                let nrm = Vector2::new(dd.y, -dd.x).normalize();
                let off = -nrm.dot(&pts[a]);
                if pts.iter().any(|q| nrm.dot(q) + off > 1e-12) {
                    continue;
                }
                let mut r = DVector::zeros(n);
                let mut val = 0.0;
                for i in 0..p {
                    let c = nrm.dot(&pts[i]) + off + margin;
                    r[fcol(i, 2)] = c;
                    val += c * f[3 * i + 2];
                }
                rows.push((r / total_fz, val / total_fz));
            }
        }
        let worst = rows
            .iter()
            .map(|(_, v)| *v)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst <= 1e-7, "case {case}: primal infeasible by {worst:e}");
        // Distances to the boundary: force rows in N, COP rows in m. The interior-point solution
        // leaves active rows ~1e-7 inside and the others O(1) away: active within 1e-4.
        let active: Vec<&DVector<f64>> = rows
            .iter()
            .filter(|(r, v)| *v / r.norm() > -1e-4)
            .map(|(r, _)| r)
            .collect();
        assert!(
            !active.is_empty(),
            "case {case}: no active row (desired admissible?)"
        );
        let na = active.len();
        let ne = 6 + apex.len();
        let mut k = DMatrix::zeros(n, ne + na);
        k.view_mut((0, 0), (n, 6)).copy_from(&aeq.transpose());
        for (j, r) in apex.iter().enumerate() {
            k.set_column(6 + j, r);
        }
        for (j, r) in active.iter().enumerate() {
            k.set_column(ne + j, r);
        }
        let svd = k.clone().svd(true, true);
        let mult = svd.solve(&(-&grad), 1e-12).unwrap();
        let stationarity = (&k * &mult + &grad).norm() / grad.norm();
        let min_mu = mult.rows(ne, na).min();
        let max_mu = mult.rows(ne, na).amax();
        // With the pyramid the active-set polish makes the solution exact; with the cone (no
        // polish: its rows are not linear) it is the interior-point iterate at tol 1e-8, whose
        // unloaded feet sit ~1e-3 N off the apex.
        let tol = if cmd.polished { 1e-9 } else { 1e-4 };
        assert!(
            stationarity <= tol,
            "case {case}: stationarity residual {stationarity:e} ({na} active rows, polished {})",
            cmd.polished
        );
        assert!(
            min_mu >= -1e-6 * max_mu.max(1e-12),
            "case {case}: negative multiplier {min_mu:e} (max {max_mu:e})"
        );
        let gap = (cmd.qdd_ind - des).norm();
        assert!(gap > 0.1, "case {case}: desired was admissible ({gap})");
    }
}

#[test]
fn four_feet_pyramid() {
    kkt(four_feet(), nominal(), FrictionModel::Pyramid, 21);
}

#[test]
fn three_feet_pyramid() {
    kkt(
        three_feet(),
        shifted_stance(-0.06, -0.045),
        FrictionModel::Pyramid,
        22,
    );
}

#[test]
fn four_feet_cone() {
    kkt(four_feet(), nominal(), FrictionModel::Cone, 23);
}
