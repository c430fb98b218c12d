//! The factorisation Goldfarb and Idnani carry through the iterations (their section 4, as in
//! quadprog and eiquadprog): with H = L Lᵀ (computed here as Uᵀ U, U = Lᵀ) and N the q active
//! normals as columns, the QR factorisation L⁻¹ N = Q [R; 0] is kept implicitly as
//!
//! - J = L⁻ᵀ Q (n x n), whose first q columns J₁ span H⁻¹ N and whose last n - q columns J₂ span
//!   the null space of Nᵀ in the metric of H, and
//! - R (q x q, upper triangular), with Nᵀ H⁻¹ N = Rᵀ R.
//!
//! Adding a row appends d = Jᵀ n⁺ as R's new column after Givens rotations zero d's last
//! n - q - 1 entries (rotating J's columns alike); dropping one deletes R's column and restores
//! the triangle with Givens rotations on R's rows (and J's columns). Each update is O(n²); H is
//! factorised once per solve and never again.
//!
//! Every function here is `#[inline(always)]`: the solver compiles its whole solve twice, for
//! baseline x86-64 and for AVX2 (see `Solver::run`), and a kernel left out of line would run
//! at the baseline's width in both.
//!
//! Storage is by columns, `[[f64; N]; N]` with `j[c]` column c, so that the hot loops (dot
//! products with a column, rotations of two columns, J₂ d₂) run over contiguous arrays of the
//! compile-time length N, which the compiler unrolls and vectorises. Entries beyond the run-time
//! n are zero and stay zero under every operation, so the loops over N are exact.

#![allow(clippy::needless_range_loop)] // Triangular index ranges read clearer as indices.

/// Pivot floor of the Cholesky factorisation (the squared diagonal of L), relative to H's
/// largest diagonal entry: below it H is not numerically positive definite (a semidefinite H
/// gives pivots at rounding level, about n ε of that entry, or negative ones).
const PIVOT_FLOOR: f64 = 1e2 * f64::EPSILON;

/// J, R and the size q of the active set they factorise.
#[derive(Debug, Clone)]
pub(crate) struct Factor<const N: usize> {
    /// J = L⁻ᵀ Q by columns.
    pub(crate) j: [[f64; N]; N],
    /// R by columns: column c holds rows 0..=c, the rest zero.
    pub(crate) r: [[f64; N]; N],
    /// Active rows factorised.
    pub(crate) q: usize,
}

impl<const N: usize> Factor<N> {
    pub(crate) const fn new() -> Self {
        Factor {
            j: [[0.0; N]; N],
            r: [[0.0; N]; N],
            q: 0,
        }
    }

    /// Factorises the leading `n x n` block of `h` (column-major with leading dimension N,
    /// upper triangle read) as H = L Lᵀ and sets J = L⁻ᵀ (Q = I), R empty. Returns false if a
    /// pivot is below the floor or not finite (H not positive definite, or not finite), leaving
    /// the factor unusable.
    ///
    /// L itself is never stored: row c of L⁻¹, which is column c of J, and row c of L come out
    /// of one another column by column. With U = Lᵀ, column c of U above the diagonal solves
    /// Lᶜ u = h_c (Lᶜ the leading c x c block), so u_i = (row i of L⁻¹) · h_c = J[:, i] · h_c;
    /// then U_cc = sqrt(H_cc - |u|²) and row c of L⁻¹ = (e_c - sum_i u_i (row i of L⁻¹)) /
    /// U_cc. Every inner loop is a dot product or an axpy over whole columns of J (length N,
    /// unrolled and vectorised; J's columns are zero below their diagonal, so the products are
    /// exact), n³/3 multiply-adds in all.
    #[inline(always)]
    pub(crate) fn reset(&mut self, h: &[f64], n: usize) -> bool {
        debug_assert!(h.len() >= N * N && n <= N);
        self.q = 0;
        let mut max_diag = 0.0f64;
        for c in 0..n {
            max_diag = max_diag.max(h[N * c + c]);
        }
        // Never NaN (f64::max drops a NaN operand; a NaN pivot fails below).
        if max_diag <= 0.0 {
            return false;
        }
        let floor = PIVOT_FLOOR * max_diag;
        for c in 0..n {
            // Column c of H's upper triangle, zero below the diagonal (the strictly lower
            // triangle of `h` is not read).
            let mut hc = [0.0; N];
            hc[..=c].copy_from_slice(&h[N * c..N * c + c + 1]);
            let mut u = [0.0; N];
            let mut pivot = hc[c];
            for i in 0..c {
                u[i] = dot(&self.j[i], &hc);
                pivot -= u[i] * u[i];
            }
            // Also false for a NaN or infinite pivot: a non-finite entry of H reaches one (an
            // infinite diagonal entry directly, any other through u), so a true return means J
            // is finite.
            if !(pivot > floor && pivot < f64::INFINITY) {
                return false;
            }
            let inv = 1.0 / pivot.sqrt();
            let mut col = [0.0; N];
            col[c] = inv;
            for i in 0..c {
                axpy(-u[i] * inv, &self.j[i], &mut col);
            }
            self.j[c] = col;
        }
        for c in n..N {
            self.j[c] = [0.0; N];
        }
        true
    }

    /// d = Jᵀ v (entries beyond n zero).
    #[inline(always)]
    pub(crate) fn project(&self, v: &[f64; N], n: usize, d: &mut [f64; N]) {
        for c in 0..n {
            d[c] = dot(&self.j[c], v);
        }
        for dc in d.iter_mut().skip(n) {
            *dc = 0.0;
        }
    }

    /// d = Jᵀ v for a v whose nonzeros are at the indices `nz` only: the controller's rows
    /// touch one to four of the twelve variables (a friction facet two, a COP row one per
    /// foot), so this is several times cheaper than the dense product.
    #[inline(always)]
    pub(crate) fn project_sparse(&self, v: &[f64; N], nz: &[usize], n: usize, d: &mut [f64; N]) {
        // By nonzero, then over J's columns: a short fixed loop per nonzero rather than a
        // short variable one per column.
        *d = [0.0; N];
        for &k in nz {
            let vk = v[k];
            for c in 0..n {
                d[c] += self.j[c][k] * vk;
            }
        }
    }

    /// out = J₂ d₂ = sum over c in q..n of d_c J[:, c]: the primal step direction.
    #[inline(always)]
    pub(crate) fn null_space_step(&self, d: &[f64; N], n: usize, out: &mut [f64; N]) {
        *out = [0.0; N];
        for c in self.q..n {
            axpy(d[c], &self.j[c], out);
        }
    }

    /// out = J₁ w = sum over c < q of w_c J[:, c].
    #[inline(always)]
    pub(crate) fn range_space_step(&self, w: &[f64; N], out: &mut [f64; N]) {
        *out = [0.0; N];
        for c in 0..self.q {
            axpy(w[c], &self.j[c], out);
        }
    }

    /// out[..q] = R⁻¹ v[..q] (back substitution, by columns).
    #[inline(always)]
    pub(crate) fn solve_r(&self, v: &[f64; N], out: &mut [f64; N]) {
        *out = *v;
        for i in (0..self.q).rev() {
            out[i] /= self.r[i][i];
            let oi = out[i];
            for k in 0..i {
                out[k] -= oi * self.r[i][k];
            }
        }
    }

    /// out[..q] = R⁻ᵀ v[..q] (forward substitution: row i of Rᵀ is column i of R).
    #[inline(always)]
    pub(crate) fn solve_rt(&self, v: &[f64; N], out: &mut [f64; N]) {
        *out = *v;
        for i in 0..self.q {
            let mut s = out[i];
            for k in 0..i {
                s -= self.r[i][k] * out[k];
            }
            out[i] = s / self.r[i][i];
        }
    }

    /// Appends the row whose d = Jᵀ n⁺ is `d` (which this overwrites): Givens rotations from the
    /// bottom zero d[q+1..n] into d[q], rotating J's columns alike, and d[..=q] becomes R's
    /// column q. The caller has checked that d[q..n] is not (numerically) zero.
    #[inline(always)]
    pub(crate) fn add(&mut self, d: &mut [f64; N], n: usize) {
        let q = self.q;
        for c in (q + 1..n).rev() {
            if let Some((h, cs, sn)) = givens(d[c - 1], d[c]) {
                (d[c - 1], d[c]) = (h, 0.0);
                rotate_columns(&mut self.j, c - 1, c, cs, sn);
            }
        }
        let mut col = [0.0; N];
        col[..=q].copy_from_slice(&d[..=q]);
        self.r[q] = col;
        self.q += 1;
    }

    /// Removes the active row at position `k` (< q): deletes R's column k, shifting the later
    /// columns left, and restores the upper triangle with Givens rotations of rows (k, k+1),
    /// (k+1, k+2), ..., rotating J's columns alike (the freed column of J joins J₂).
    #[inline(always)]
    pub(crate) fn remove(&mut self, k: usize) {
        let q = self.q;
        debug_assert!(k < q);
        for c in k..q - 1 {
            self.r[c] = self.r[c + 1];
        }
        self.r[q - 1] = [0.0; N];
        self.q -= 1;
        let q = self.q;
        for c in k..q {
            // Column c (formerly c + 1) has a subdiagonal entry at row c + 1.
            let Some((h, cs, sn)) = givens(self.r[c][c], self.r[c][c + 1]) else {
                continue;
            };
            (self.r[c][c], self.r[c][c + 1]) = (h, 0.0);
            for later in self.r[c + 1..q].iter_mut() {
                let (t1, t2) = (later[c], later[c + 1]);
                let v = t1 * cs + t2 * sn;
                later[c] = v;
                later[c + 1] = sn / (1.0 + cs) * (t1 + v) - t2;
            }
            rotate_columns(&mut self.j, c, c + 1, cs, sn);
        }
    }
}

/// The Givens reflection [[c, s], [s, -c]] that maps (a, b) to (±h, 0), h = |(a, b)|: returns
/// (±h, c, s), with the sign chosen so that c >= 0, which keeps the update of the second
/// component in the form s / (1 + c) (t1 + new t1) - t2 free of cancellation (eiquadprog's
/// form, one multiplication fewer than the plain rotation). None when b is already 0.
#[inline(always)]
fn givens(a: f64, b: f64) -> Option<(f64, f64, f64)> {
    if b == 0.0 {
        return None;
    }
    let h = (a * a + b * b).sqrt();
    let (cs, sn) = (a / h, b / h);
    if cs < 0.0 {
        Some((-h, -cs, -sn))
    } else {
        Some((h, cs, sn))
    }
}

/// Applies the reflection of [`givens`] to columns `p` and `p + 1` of `j`.
#[inline(always)]
fn rotate_columns<const N: usize>(j: &mut [[f64; N]; N], p: usize, s: usize, cs: f64, sn: f64) {
    debug_assert_eq!(s, p + 1);
    let (head, tail) = j.split_at_mut(s);
    let (a, b) = (&mut head[p], &mut tail[0]);
    let xny = sn / (1.0 + cs);
    for k in 0..N {
        let (t1, t2) = (a[k], b[k]);
        let v = t1 * cs + t2 * sn;
        a[k] = v;
        b[k] = xny * (t1 + v) - t2;
    }
}

/// a · b over the whole capacity, in four interleaved partial sums (a single running sum is a
/// serial chain of additions the compiler may not reorder; four independent ones fill vector
/// registers), combined in a fixed order so that the result does not depend on the target.
#[inline(always)]
pub(crate) fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut s = [0.0; 4];
    let mut k = 0;
    while k + 4 <= N {
        s[0] += a[k] * b[k];
        s[1] += a[k + 1] * b[k + 1];
        s[2] += a[k + 2] * b[k + 2];
        s[3] += a[k + 3] * b[k + 3];
        k += 4;
    }
    let mut r = 0.0;
    while k < N {
        r += a[k] * b[k];
        k += 1;
    }
    (s[0] + s[1]) + (s[2] + s[3]) + r
}

/// y += alpha x over the whole capacity.
#[inline(always)]
pub(crate) fn axpy<const N: usize>(alpha: f64, x: &[f64; N], y: &mut [f64; N]) {
    for k in 0..N {
        y[k] += alpha * x[k];
    }
}
