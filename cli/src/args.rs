//! Parsing of the numeric command-line arguments, with errors that say which flag and item.

use quadbal::dynamics::VectorQ;
use quadbal::NQ;

/// A command-line value that could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--{flag}: {message}")]
pub struct ArgError {
    pub flag: &'static str,
    pub message: String,
}

/// Parses exactly `n` comma-separated finite numbers.
pub fn numbers(flag: &'static str, text: &str, n: usize) -> Result<Vec<f64>, ArgError> {
    let err = |message: String| ArgError { flag, message };
    let items: Vec<&str> = text.split(',').map(str::trim).collect();
    if items.len() != n {
        return Err(err(format!(
            "expected {n} comma-separated numbers, got {}",
            items.len()
        )));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, s)| match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(err(format!("item {} (`{s}`) is not finite", i + 1))),
            Err(_) => Err(err(format!("item {} (`{s}`) is not a number", i + 1))),
        })
        .collect()
}

/// Parses a configuration (or a reference configuration) of `NQ` numbers, each within its
/// physical bound ([`quadbal::bounds::check_configuration`]).
pub fn configuration(flag: &'static str, text: &str) -> Result<VectorQ, ArgError> {
    let q = numbers(flag, text, NQ)?;
    quadbal::bounds::check_configuration(&q).map_err(|message| ArgError { flag, message })?;
    Ok(VectorQ::from_column_slice(&q))
}

/// Parses a velocity (or a reference velocity) of `NQ` numbers, each within its physical
/// bound ([`quadbal::bounds::check_velocity`]).
pub fn velocity(flag: &'static str, text: &str) -> Result<VectorQ, ArgError> {
    let v = numbers(flag, text, NQ)?;
    quadbal::bounds::check_velocity(&v).map_err(|message| ArgError { flag, message })?;
    Ok(VectorQ::from_column_slice(&v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_items_are_checked() {
        assert!(numbers("q", "1,2,3", 3).is_ok());
        let e = numbers("q", "1,2", 3).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--q: expected 3 comma-separated numbers, got 2"
        );
        let e = numbers("v", "1,x,3", 3).unwrap_err();
        assert_eq!(e.to_string(), "--v: item 2 (`x`) is not a number");
        let e = numbers("v", "1,inf,3", 3).unwrap_err();
        assert_eq!(e.to_string(), "--v: item 2 (`inf`) is not finite");
        let mut v = vec!["0"; NQ];
        v[2] = "1e155";
        let e = velocity("v", &v.join(",")).unwrap_err();
        assert!(e.to_string().starts_with("--v: item 3 (1e155)"), "{e}");
        assert!(e.to_string().contains("100 m/s"), "{e}");
        let mut q = vec!["0"; NQ];
        q[0] = "1e154";
        let e = configuration("q-ref", &q.join(",")).unwrap_err();
        assert!(e.to_string().starts_with("--q-ref: item 1"), "{e}");
    }
}
