//! Small dense Cholesky factorizations on fixed-size arrays, for the sizes of the hot loops
//! (3 to 12): the leg blocks and the body's Schur complement of the compliant plant, the QP's
//! Hessian and the active-set Schur complement of the polish. nalgebra's generic versions
//! spend most of their time in strided, bounds-checked loops at these sizes; these keep the
//! reciprocal pivots so the substitutions multiply instead of divide, and unroll.

// Index loops are the clearest way to write small dense factorizations.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector};

/// The Cholesky factor L (lower triangle, row-major `l[i][j]`, j <= i) of a symmetric positive
/// definite N x N matrix A = L L^T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cholesky<const N: usize> {
    l: [[f64; N]; N],
    inv_diag: [f64; N],
}

impl<const N: usize> Cholesky<N> {
    /// A placeholder factor (of the zero matrix); solving with it gives NaN.
    pub const EMPTY: Self = Cholesky {
        l: [[0.0; N]; N],
        inv_diag: [f64::NAN; N],
    };

    /// The factor of the symmetric matrix whose lower triangle is `a` (`a[i][j]`, j <= i; the
    /// rest is not read), or `None` at a pivot that is not positive and finite (A is not
    /// positive definite, or has a non-finite entry).
    pub fn new(a: &[[f64; N]; N]) -> Option<Self> {
        let mut l = [[0.0; N]; N];
        let mut inv_diag = [0.0; N];
        for i in 0..N {
            for j in 0..=i {
                let mut s = a[i][j];
                for k in 0..j {
                    s -= l[i][k] * l[j][k];
                }
                if i == j {
                    // Also rejects NaN.
                    if !(s > 0.0 && s.is_finite()) {
                        return None;
                    }
                    l[i][i] = s.sqrt();
                    inv_diag[i] = 1.0 / l[i][i];
                } else {
                    l[i][j] = s * inv_diag[j];
                }
            }
        }
        Some(Cholesky { l, inv_diag })
    }

    /// The factor of the symmetric matrix `a` (its lower triangle is read).
    pub fn from_matrix(a: &SMatrix<f64, N, N>) -> Option<Self> {
        Self::new(&std::array::from_fn(|i| std::array::from_fn(|j| a[(i, j)])))
    }

    /// L^-1 b.
    pub fn solve_lower(&self, mut b: [f64; N]) -> [f64; N] {
        let l = &self.l;
        for i in 0..N {
            for k in 0..i {
                b[i] -= l[i][k] * b[k];
            }
            b[i] *= self.inv_diag[i];
        }
        b
    }

    /// L^-T b.
    pub fn solve_upper(&self, mut b: [f64; N]) -> [f64; N] {
        let l = &self.l;
        for i in (0..N).rev() {
            for k in i + 1..N {
                b[i] -= l[k][i] * b[k];
            }
            b[i] *= self.inv_diag[i];
        }
        b
    }

    /// A^-1 b.
    pub fn solve(&self, b: [f64; N]) -> [f64; N] {
        self.solve_upper(self.solve_lower(b))
    }

    /// A^-1 b for a nalgebra vector.
    pub fn solve_vector(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from(self.solve(b.data.0[0]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spd<const N: usize>() -> SMatrix<f64, N, N> {
        let b = SMatrix::<f64, N, N>::from_fn(|i, j| ((i * 5 + j * 3) as f64).sin());
        b * b.transpose() + SMatrix::<f64, N, N>::identity() * 0.5
    }

    fn check<const N: usize>() {
        let a = spd::<N>();
        let b = SVector::<f64, N>::from_fn(|i, _| (i as f64 * 0.9).cos());
        let f = Cholesky::from_matrix(&a).unwrap();
        let x = f.solve_vector(&b);
        let reference = a.cholesky().unwrap().solve(&b);
        assert!((x - reference).norm() < 1e-12 * reference.norm(), "N = {N}");
        assert!((a * x - b).norm() < 1e-12 * b.norm(), "N = {N}");
        // The two triangular halves: L (L^-1 b) = b.
        let l = a.cholesky().unwrap().l();
        let y = SVector::<f64, N>::from(f.solve_lower(b.data.0[0]));
        assert!((l * y - b).norm() < 1e-12 * b.norm(), "N = {N}");
        let z = SVector::<f64, N>::from(f.solve_upper(b.data.0[0]));
        assert!((l.transpose() * z - b).norm() < 1e-12 * b.norm(), "N = {N}");
    }

    #[test]
    fn agrees_with_nalgebra() {
        check::<1>();
        check::<3>();
        check::<6>();
        check::<12>();
    }

    #[test]
    fn refuses_what_is_not_positive_definite() {
        let mut a = spd::<6>();
        a[(3, 3)] = -1.0;
        assert!(Cholesky::from_matrix(&a).is_none());
        let mut a = spd::<6>();
        a[(4, 1)] = f64::NAN;
        assert!(Cholesky::from_matrix(&a).is_none());
        assert!(Cholesky::from_matrix(&SMatrix::<f64, 3, 3>::zeros()).is_none());
    }
}
