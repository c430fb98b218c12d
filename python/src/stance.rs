//! Contact sets from Python: `"LF,RF,LH,RH"`, a sequence of leg names, or `None` (flight).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quadbal::{ContactSet, Leg};

/// The contact set `obj` names; an unknown leg is a ValueError naming it.
pub fn stance(obj: &Bound<'_, PyAny>) -> PyResult<ContactSet> {
    if obj.is_none() {
        return Ok(ContactSet::NONE);
    }
    if let Ok(text) = obj.extract::<String>() {
        return text
            .parse::<ContactSet>()
            .map_err(|e| PyValueError::new_err(format!("stance: {e}")));
    }
    let names: Vec<String> = obj.extract().map_err(|_| {
        PyValueError::new_err("stance: expected \"LF,RF,LH,RH\" or a sequence of leg names")
    })?;
    let mut set = ContactSet::NONE;
    for n in &names {
        let leg = Leg::ALL
            .into_iter()
            .find(|l| l.name() == n)
            .ok_or_else(|| {
                PyValueError::new_err(format!("stance: unknown leg `{n}` (legs: LF, RF, LH, RH)"))
            })?;
        set = set.with(leg);
    }
    Ok(set)
}

/// The names of the legs of `set`, in the order LF, RF, LH, RH.
pub fn names(set: ContactSet) -> Vec<&'static str> {
    set.stance_legs().map(|l| l.name()).collect()
}
