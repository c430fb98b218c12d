//! The QP's data, [`Qp`], in fixed-capacity dense storage, and the KKT residuals of a candidate
//! solution, [`KktResidual`].

use nalgebra::{SMatrix, SVector};

use crate::Error;

/// A dense QP with at most `N` variables and `M` rows:
///
/// ```text
/// minimise  1/2 x^T H x + g^T x   subject to   l <= A x <= u
/// ```
///
/// with `n <= N` variables and `m <= M` rows at run time (the leading `n x n` block of `h`, the
/// leading `m x n` block of `a`, and so on; the rest of the storage is ignored, whatever it
/// holds). H must be symmetric positive definite; only its upper triangle (`h[(i, j)]`, i <= j)
/// is read, as Clarabel reads P. A row may be two-sided, one-sided (the other bound infinite),
/// an equality (`l[i] == u[i]`) or free (both infinite: ignored).
///
/// The fields are public so that a caller rewrites them in place every tick; the storage never
/// changes size and nothing allocates.
#[derive(Debug, Clone, PartialEq)]
pub struct Qp<const N: usize, const M: usize> {
    /// The Hessian H (upper triangle read).
    pub h: SMatrix<f64, N, N>,
    /// The linear term g.
    pub g: SVector<f64, N>,
    /// The constraint matrix A, one row per constraint.
    pub a: SMatrix<f64, M, N>,
    /// Lower bounds (`f64::NEG_INFINITY`: none).
    pub l: SVector<f64, M>,
    /// Upper bounds (`f64::INFINITY`: none).
    pub u: SVector<f64, M>,
    n: usize,
    m: usize,
}

impl<const N: usize, const M: usize> Qp<N, M> {
    /// A QP with `n` variables and `m` rows: H = I, g = 0, A = 0 and every row free (l = -inf,
    /// u = +inf). Errors if `n` is 0 or above `N`, or `m` above `M`.
    pub fn new(n: usize, m: usize) -> Result<Self, Error> {
        check_dimensions::<N, M>(n, m)?;
        Ok(Qp {
            h: SMatrix::identity(),
            g: SVector::zeros(),
            a: SMatrix::zeros(),
            l: SVector::from_element(f64::NEG_INFINITY),
            u: SVector::from_element(f64::INFINITY),
            n,
            m,
        })
    }

    /// Variables at run time.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Rows at run time.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Changes the run-time dimensions (the data are kept; entries that come into use hold
    /// whatever they held). Errors as [`Qp::new`].
    pub fn set_dimensions(&mut self, n: usize, m: usize) -> Result<(), Error> {
        check_dimensions::<N, M>(n, m)?;
        self.n = n;
        self.m = m;
        Ok(())
    }

    /// 1/2 x^T H x + g^T x over the leading n entries of `x` (H symmetric from its upper
    /// triangle).
    pub fn objective(&self, x: &SVector<f64, N>) -> f64 {
        self.objective_inline(x)
    }

    /// [`Qp::objective`], inlined into the solver's (multiversioned) solve.
    #[inline(always)]
    pub(crate) fn objective_inline(&self, x: &SVector<f64, N>) -> f64 {
        let n = self.n;
        let (h, x) = (self.h.as_slice(), x.as_slice());
        // By columns of the upper triangle: the diagonal once, each off-diagonal entry twice.
        let mut f = 0.0;
        for c in 0..n {
            let col = &h[N * c..N * c + c];
            let off: f64 = col.iter().zip(&x[..c]).map(|(hc, xi)| hc * xi).sum();
            f += x[c] * (off + 0.5 * h[N * c + c] * x[c] + self.g[c]);
        }
        f
    }

    /// H[(i, j)] from the upper triangle.
    #[inline]
    pub(crate) fn h_sym(&self, i: usize, j: usize) -> f64 {
        if i <= j {
            self.h[(i, j)]
        } else {
            self.h[(j, i)]
        }
    }

    /// The KKT residuals of the primal-dual pair (`x`, `y`) (leading n and m entries), with `y`
    /// signed as in [`Solution::y`](crate::Solution::y): H x + g + A^T y = 0, y_i >= 0 on a row
    /// at its upper bound, y_i <= 0 at its lower bound. Works for any candidate, e.g. Clarabel's.
    /// See [`KktResidual`] for the scaling of each condition.
    pub fn kkt_residual(&self, x: &SVector<f64, N>, y: &SVector<f64, M>) -> KktResidual {
        let (n, m) = (self.n, self.m);
        // Row values and their magnitudes sum_c |a_ic x_c|: the scale at which a_i x is
        // computed, and so at which it can be right.
        let (mut ax, mut ax_abs) = ([0.0; M], [0.0; M]);
        for i in 0..m {
            for c in 0..n {
                let t = self.a[(i, c)] * x[c];
                ax[i] += t;
                ax_abs[i] += t.abs();
            }
        }
        // Stationarity, against the magnitude of its terms, (|H| |x| + |g| + |A|ᵀ |y|)_j.
        let (mut r_inf, mut scale) = (0.0f64, 0.0f64);
        for j in 0..n {
            let (mut r, mut mag) = (self.g[j], self.g[j].abs());
            for i in 0..n {
                let t = self.h_sym(j, i) * x[i];
                r += t;
                mag += t.abs();
            }
            for i in 0..m {
                let t = self.a[(i, j)] * y[i];
                r += t;
                mag += t.abs();
            }
            r_inf = nan_max(r_inf, r.abs());
            scale = nan_max(scale, mag);
        }
        let stationarity = r_inf / nan_max(1.0, scale);
        let y_scale = nan_max(1.0, (0..m).fold(0.0, |s, i| nan_max(s, y[i].abs())));
        let (mut primal, mut dual, mut complementarity) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..m {
            let (l, u, yi, axi) = (self.l[i], self.u[i], y[i], ax[i]);
            let row_scale = nan_max(1.0, ax_abs[i]);
            let violation = nan_max(0.0, nan_max(l - axi, axi - u));
            primal = nan_max(primal, violation / row_scale);
            // A multiplier of a side with no bound is dual infeasible; of a side with one, it
            // must be complementary to that bound's slack.
            let (up, down) = (yi.max(0.0), (-yi).max(0.0));
            let mut wrong = 0.0;
            let mut gap = 0.0;
            if u == f64::INFINITY {
                wrong += up;
            } else {
                gap += up * (u - axi).abs();
            }
            if l == f64::NEG_INFINITY {
                wrong += down;
            } else {
                gap += down * (axi - l).abs();
            }
            if yi.is_nan() {
                wrong = f64::NAN;
            }
            dual = nan_max(dual, wrong / y_scale);
            complementarity = nan_max(complementarity, gap / (y_scale * row_scale));
        }
        KktResidual {
            stationarity,
            primal,
            dual,
            complementarity,
        }
    }
}

fn check_dimensions<const N: usize, const M: usize>(n: usize, m: usize) -> Result<(), Error> {
    if n == 0 || n > N {
        return Err(Error::Dimension {
            what: "n",
            value: n,
            capacity: N,
        });
    }
    if m > M {
        return Err(Error::Dimension {
            what: "m",
            value: m,
            capacity: M,
        });
    }
    Ok(())
}

/// max that propagates NaN (`f64::max` drops it), so a NaN residual never certifies.
fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The KKT conditions of a candidate (x, y), each as a relative residual (0 at an exact
/// solution, rounding-level at a solution computed in floating point). Each residual is
/// divided by the magnitude of the terms it sums, floored at 1, i.e. the scale at which
/// floating point can compute it at all (a componentwise backward error):
///
/// - `stationarity`: ‖Hx + g + Aᵀy‖∞ / max(1, ‖|H||x| + |g| + |A|ᵀ|y|‖∞);
/// - `primal`: max_i of row i's bound violation / max(1, (|A||x|)_i);
/// - `dual`: max_i of the multiplier on a side without a bound (y_i > 0 with u_i = +inf,
///   y_i < 0 with l_i = -inf) / max(1, ‖y‖∞);
/// - `complementarity`: max_i of |y_i| times the slack of the bound its sign refers to,
///   / (max(1, ‖y‖∞) max(1, (|A||x|)_i)).
///
/// For the controller's QP, whose data and solution are O(1) in its scaled units, the floors
/// apply and these are absolute residuals in those units; "KKT to 1e-9" is
/// [`KktResidual::max`] `<= 1e-9`. (With a large x, |A||x| can be far above |Ax|: a row value
/// of order one summed from terms of order 1e4 is known only to about 1e-12 in absolute terms,
/// and the scaling says so.) Every field is NaN if the candidate or the data hold a NaN, and
/// then `max` is NaN too (no certificate).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KktResidual {
    /// ‖Hx + g + Aᵀy‖∞, relative.
    pub stationarity: f64,
    /// Largest bound violation, relative.
    pub primal: f64,
    /// Largest wrong-signed multiplier, relative.
    pub dual: f64,
    /// Largest multiplier times slack, relative.
    pub complementarity: f64,
}

impl KktResidual {
    /// The largest of the four residuals (NaN if any is NaN).
    pub fn max(&self) -> f64 {
        nan_max(
            nan_max(self.stationarity, self.primal),
            nan_max(self.dual, self.complementarity),
        )
    }

    /// Whether every residual is at most `tol` (false if any is NaN).
    pub fn within(&self, tol: f64) -> bool {
        self.max() <= tol
    }
}
