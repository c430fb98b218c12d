//! Shared by the integration tests: random QPs of the controller's sizes (planted ones, whose
//! solution and active set are known by construction, and natural ones), Clarabel as the
//! reference solver, and comparisons. Included by each test file with `mod common;`.

#![allow(dead_code)] // Each test binary uses a different part.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT::NonnegativeConeT,
    SupportedConeT::ZeroConeT,
};
use nalgebra::{DMatrix, SVector};
use quadbal_qp::{ActiveSet, Bound, Qp, Settings, Solution, Solver, Status};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

#[allow(unused_imports)] // Used by the tests that draw random problems.
pub use rand::SeedableRng;

pub type Rng8 = ChaCha8Rng;

/// A random symmetric positive definite n x n matrix Q diag(λ) Qᵀ, λ log-uniform in
/// [10^-k, 1] with k uniform in [0, 5): condition numbers up to 1e5, as the controller's
/// regularised Hessian (`force_regularization` = 1e-5 against a largest curvature of 1).
pub fn random_spd<const N: usize>(n: usize, rng: &mut Rng8) -> nalgebra::SMatrix<f64, N, N> {
    let b = DMatrix::<f64>::from_fn(n, n, |_, _| normal(rng));
    let q = b.qr().q();
    let k: f64 = rng.gen_range(0.0..5.0);
    let lambda: Vec<f64> = (0..n).map(|_| 10f64.powf(-k * rng.gen::<f64>())).collect();
    let mut h = nalgebra::SMatrix::<f64, N, N>::zeros();
    for i in 0..n {
        for j in 0..n {
            h[(i, j)] = (0..n).map(|t| q[(i, t)] * lambda[t] * q[(j, t)]).sum();
        }
    }
    // Exactly symmetric (the solver reads the upper triangle, Clarabel too, the KKT check both).
    for i in 0..n {
        for j in 0..i {
            h[(i, j)] = h[(j, i)];
        }
    }
    h
}

/// A standard normal sample (Box-Muller).
pub fn normal(rng: &mut Rng8) -> f64 {
    let u1: f64 = rng.gen_range(f64::EPSILON..1.0);
    let u2: f64 = rng.gen();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A QP with a known solution: x*, an active set of `k` random rows (independent with
/// probability one, k <= n) at random bounds with multipliers |y_i| in [0.1, 2] (strictly
/// complementary), the other rows inactive with slacks in [0.1, 2] (one-sided, two-sided or
/// free), g = -H x* - Aᵀ y*. x* is the unique minimiser and the active set the unique optimal
/// one. Equality rows are some of the active ones, if `equalities`.
pub struct Planted<const N: usize, const M: usize> {
    pub qp: Qp<N, M>,
    pub x: SVector<f64, N>,
    pub y: SVector<f64, M>,
    pub active: ActiveSet<N>,
}

pub fn planted<const N: usize, const M: usize>(
    n: usize,
    m: usize,
    k: usize,
    equalities: bool,
    rng: &mut Rng8,
) -> Planted<N, M> {
    assert!(k <= n.min(m));
    let mut qp = Qp::<N, M>::new(n, m).unwrap();
    qp.h = random_spd(n, rng);
    let mut x = SVector::<f64, N>::zeros();
    for c in 0..n {
        x[c] = normal(rng);
    }
    for i in 0..m {
        for c in 0..n {
            qp.a[(i, c)] = normal(rng);
        }
    }
    // The active rows: a random k-subset.
    let mut rows: Vec<usize> = (0..m).collect();
    for i in 0..k {
        let j = rng.gen_range(i..m);
        rows.swap(i, j);
    }
    let mut y = SVector::<f64, M>::zeros();
    let mut active = ActiveSet::new();
    for (t, &i) in rows.iter().enumerate() {
        let ax: f64 = (0..n).map(|c| qp.a[(i, c)] * x[c]).sum();
        if t < k {
            let mag = rng.gen_range(0.1..2.0);
            let bound = match rng.gen_range(0..10) {
                0 if equalities => Bound::Equality,
                0..=4 => Bound::Upper,
                _ => Bound::Lower,
            };
            match bound {
                Bound::Upper => {
                    qp.u[i] = ax;
                    qp.l[i] = if rng.gen() {
                        ax - rng.gen_range(0.1..2.0)
                    } else {
                        f64::NEG_INFINITY
                    };
                    y[i] = mag;
                }
                Bound::Lower => {
                    qp.l[i] = ax;
                    qp.u[i] = if rng.gen() {
                        ax + rng.gen_range(0.1..2.0)
                    } else {
                        f64::INFINITY
                    };
                    y[i] = -mag;
                }
                Bound::Equality => {
                    qp.l[i] = ax;
                    qp.u[i] = ax;
                    y[i] = if rng.gen() { mag } else { -mag };
                }
            }
            active.push(i, bound).unwrap();
        } else {
            let (lo, hi) = (rng.gen_range(0.1..2.0), rng.gen_range(0.1..2.0));
            match rng.gen_range(0..8) {
                0..=2 => qp.u[i] = ax + hi,
                3..=5 => qp.l[i] = ax - lo,
                6 => (qp.l[i], qp.u[i]) = (ax - lo, ax + hi),
                _ => {} // free
            }
        }
    }
    for c in 0..n {
        let hx: f64 = (0..n).map(|j| qp.h[(c, j)] * x[j]).sum();
        let aty: f64 = (0..m).map(|i| qp.a[(i, c)] * y[i]).sum();
        qp.g[c] = -hx - aty;
    }
    Planted { qp, x, y, active }
}

/// A QP without a planted solution: rows around a feasible point x_f (one-sided, two-sided,
/// a few equalities, some free), and g putting the unconstrained minimiser a random distance
/// away, so that a natural number of rows end up active (and sometimes none).
pub fn natural<const N: usize, const M: usize>(n: usize, m: usize, rng: &mut Rng8) -> Qp<N, M> {
    let mut qp = Qp::<N, M>::new(n, m).unwrap();
    qp.h = random_spd(n, rng);
    let xf: Vec<f64> = (0..n).map(|_| normal(rng)).collect();
    let mut n_eq = 0;
    for i in 0..m {
        for c in 0..n {
            qp.a[(i, c)] = normal(rng);
        }
        let ax: f64 = (0..n).map(|c| qp.a[(i, c)] * xf[c]).sum();
        let (lo, hi) = (rng.gen_range(0.0..1.0), rng.gen_range(0.0..1.0));
        match rng.gen_range(0..20) {
            0 if n_eq < n / 3 => {
                n_eq += 1;
                (qp.l[i], qp.u[i]) = (ax, ax);
            }
            0..=7 => qp.u[i] = ax + hi,
            8..=15 => qp.l[i] = ax - lo,
            16..=18 => (qp.l[i], qp.u[i]) = (ax - lo, ax + hi),
            _ => {}
        }
    }
    let scale = 10f64.powf(rng.gen_range(-1.0..1.5));
    for c in 0..n {
        qp.g[c] = scale * normal(rng);
    }
    qp
}

/// Clarabel's solution of `qp`, mapped to this crate's conventions.
pub struct Reference {
    pub status: SolverStatus,
    pub x: Vec<f64>,
    /// Multipliers, signed as `Solution::y`.
    pub y: Vec<f64>,
    /// Per row: the bound Clarabel has active (multiplier above slack), if any.
    pub active: Vec<Option<Bound>>,
    /// Whether some inequality's multiplier and slack are within a factor 100 of each other:
    /// Clarabel has not resolved whether that row is active (its complementarity s z is
    /// small, not s or z), so its active set is no reference.
    pub ambiguous: bool,
    pub objective: f64,
}

/// Clarabel's settings for a reference solution: tolerances far below the defaults (1e-8), so
/// that the comparisons at 1e-9 measure this crate, not Clarabel's stopping point.
pub fn reference_settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        max_iter: 400,
        tol_gap_abs: 1e-13,
        tol_gap_rel: 1e-13,
        tol_feas: 1e-13,
        tol_ktratio: 1e-10,
        ..DefaultSettings::default()
    }
}

/// Solves `qp` with Clarabel at [`reference_settings`]: equality rows in a zero cone, then each
/// finite upper bound as a_i x <= u_i and each finite lower bound as -a_i x <= -l_i in the
/// nonnegative cone.
pub fn clarabel<const N: usize, const M: usize>(qp: &Qp<N, M>) -> Reference {
    clarabel_with(qp, reference_settings())
}

/// [`clarabel`] with other settings.
pub fn clarabel_with<const N: usize, const M: usize>(
    qp: &Qp<N, M>,
    settings: DefaultSettings<f64>,
) -> Reference {
    let (n, m) = (qp.n(), qp.m());
    // (row of qp, sign, bound value) per Clarabel row.
    let mut rows: Vec<(usize, f64, f64)> = Vec::new();
    for i in 0..m {
        if qp.l[i] == qp.u[i] {
            rows.push((i, 1.0, qp.u[i]));
        }
    }
    let n_eq = rows.len();
    for i in 0..m {
        if qp.l[i] == qp.u[i] {
            continue;
        }
        if qp.u[i].is_finite() {
            rows.push((i, 1.0, qp.u[i]));
        }
        if qp.l[i].is_finite() {
            rows.push((i, -1.0, -qp.l[i]));
        }
    }
    let mut p_tri = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..=j {
            p_tri.0.push(i);
            p_tri.1.push(j);
            p_tri.2.push(qp.h[(i, j)]);
        }
    }
    let p = CscMatrix::new_from_triplets(n, n, p_tri.0, p_tri.1, p_tri.2);
    let mut a_tri = (Vec::new(), Vec::new(), Vec::new());
    for (r, &(i, sign, _)) in rows.iter().enumerate() {
        for c in 0..n {
            a_tri.0.push(r);
            a_tri.1.push(c);
            a_tri.2.push(sign * qp.a[(i, c)]);
        }
    }
    let a = CscMatrix::new_from_triplets(rows.len(), n, a_tri.0, a_tri.1, a_tri.2);
    let b: Vec<f64> = rows.iter().map(|r| r.2).collect();
    let mut cones = Vec::new();
    if n_eq > 0 {
        cones.push(ZeroConeT(n_eq));
    }
    if rows.len() > n_eq {
        cones.push(NonnegativeConeT(rows.len() - n_eq));
    }
    let q: Vec<f64> = (0..n).map(|c| qp.g[c]).collect();
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).unwrap();
    solver.solve();
    let s = &solver.solution;
    let mut y = vec![0.0; m];
    let mut active = vec![None; m];
    let mut ambiguous = false;
    for (r, &(i, sign, _)) in rows.iter().enumerate() {
        y[i] += sign * s.z[r];
        if r >= n_eq && s.z[r] < 1e2 * s.s[r] && s.s[r] < 1e2 * s.z[r] {
            ambiguous = true;
        }
        if r < n_eq {
            active[i] = Some(Bound::Equality);
        } else if s.z[r] > s.s[r] {
            active[i] = Some(if sign > 0.0 {
                Bound::Upper
            } else {
                Bound::Lower
            });
        }
    }
    Reference {
        status: s.status,
        x: s.x.clone(),
        y,
        active,
        ambiguous,
        objective: s.obj_val,
    }
}

/// The row values of `x`.
pub fn row_values<const N: usize, const M: usize>(qp: &Qp<N, M>, x: &SVector<f64, N>) -> Vec<f64> {
    (0..qp.m())
        .map(|i| (0..qp.n()).map(|c| qp.a[(i, c)] * x[c]).sum())
        .collect()
}

/// Whether the solution is strictly complementary with margin `delta` (every inequality row
/// either has |y_i| > delta max(1, |y|∞) or a slack > delta max(1, (|A||x|)_i), the scales at
/// which an interior-point solution tells them apart) and its active inequality rows, by the
/// multipliers' signs, as a per-row list.
pub fn strict_active_set<const N: usize, const M: usize>(
    qp: &Qp<N, M>,
    sol: &Solution<N, M>,
    delta: f64,
) -> Option<Vec<Option<Bound>>> {
    let ax = row_values(qp, &sol.x);
    let y_scale = sol.y.amax().max(1.0);
    let mut out = vec![None; qp.m()];
    for i in 0..qp.m() {
        let (l, u) = (qp.l[i], qp.u[i]);
        if l == u {
            out[i] = Some(Bound::Equality);
            continue;
        }
        let row_scale: f64 = (0..qp.n())
            .map(|c| (qp.a[(i, c)] * sol.x[c]).abs())
            .sum::<f64>()
            .max(1.0);
        let slack = (ax[i] - l).min(u - ax[i]);
        let y = sol.y[i];
        if y.abs() > delta * y_scale {
            out[i] = Some(if y > 0.0 { Bound::Upper } else { Bound::Lower });
        } else if slack <= delta * row_scale {
            return None;
        }
    }
    Some(out)
}

/// The solution's active set as a per-row list (equality rows always `Equality`, as Clarabel's
/// zero cone reports them, whether or not the dual method had to add them).
pub fn active_per_row<const N: usize, const M: usize>(
    qp: &Qp<N, M>,
    active: &ActiveSet<N>,
) -> Vec<Option<Bound>> {
    (0..qp.m())
        .map(|i| {
            if qp.l[i] == qp.u[i] {
                Some(Bound::Equality)
            } else {
                active.bound_of(i)
            }
        })
        .collect()
}

/// |a - b| / max(1, |a|, |b|).
pub fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / 1f64.max(a.abs()).max(b.abs())
}

/// The default solver.
pub fn solver<const N: usize, const M: usize>() -> Solver<N, M> {
    Solver::new(Settings::default()).unwrap()
}

/// Asserts a solve ended `Solved` with KKT residuals at most `tol`.
pub fn assert_solved<const N: usize, const M: usize>(
    what: &str,
    qp: &Qp<N, M>,
    sol: &Solution<N, M>,
    tol: f64,
) {
    assert_eq!(sol.status, Status::Solved, "{what}: {sol:?}");
    let kkt = qp.kkt_residual(&sol.x, &sol.y);
    assert!(kkt.within(tol), "{what}: KKT {kkt:?}");
}

/// The number of random cases per size: `QUADBAL_QP_CASES` if set, else `default`.
pub fn cases(default: usize) -> usize {
    std::env::var("QUADBAL_QP_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}
