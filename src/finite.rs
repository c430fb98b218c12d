//! The first non-finite value of a vector, for the errors that name it (the controller's
//! inputs and terms, the plants' states and torques).

/// The first NaN or infinite element of `values`: its index and value.
pub(crate) fn first_non_finite<'a>(
    values: impl IntoIterator<Item = &'a f64>,
) -> Option<(usize, f64)> {
    values
        .into_iter()
        .enumerate()
        .find(|(_, x)| !x.is_finite())
        .map(|(i, x)| (i, *x))
}
