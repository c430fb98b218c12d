//! Matrices as JSON.

/// Rows of a column-major matrix, for JSON output (matrices are printed as arrays of rows).
pub fn rows<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R)
        .map(|r| (0..C).map(|c| m[(r, c)]).collect())
        .collect()
}
