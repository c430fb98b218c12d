//! The bounds a scenario's values are checked against, shared by the reader, [`Scenario::check`]
//! and the sweeps.

use nalgebra::Vector3;

use crate::bounds;
use crate::controller::{ControlError, Settings, SettingsOverlay};
use crate::Model;

use super::spec::*;

/// The number of control ticks of `duration` s at `control_rate` Hz, refused over
/// [`bounds::MAX_TICKS`] with the size the run would have.
pub fn check_ticks(duration: f64, control_rate: f64) -> Result<usize, String> {
    let ticks = (duration * control_rate - 1e-9).ceil().max(0.0);
    if ticks.is_finite() && ticks <= bounds::MAX_TICKS as f64 {
        return Ok(ticks as usize);
    }
    let (samples, csv) = run_size_gb(ticks);
    Err(format!(
        "{duration} s at {control_rate} Hz is {ticks:e} control ticks, more than the {} a run may \
         have (its samples, held in memory, would take {samples:.3e} GB and its CSV \
         {csv:.3e} GB)",
        bounds::MAX_TICKS
    ))
}

/// Checks a plant substep `h` (s) against the control period `period` (s): at least
/// [`bounds::MIN_SUBSTEP`], at most the period, and at most [`bounds::MAX_SUBSTEPS_PER_TICK`]
/// substeps per tick. The one rule for the scenario file, `quadbal simulate` and the sweep.
pub fn check_substep(h: f64, period: f64) -> Result<(), String> {
    crate::model::toml_file::positive(h)?;
    if h < bounds::MIN_SUBSTEP {
        return Err(format!(
            "{h} s is shorter than the shortest substep, {} s",
            bounds::MIN_SUBSTEP
        ));
    }
    if h > period * (1.0 + 1e-9) {
        return Err(format!(
            "{h} s is longer than the control period ({period} s)"
        ));
    }
    let per_tick = (period / h - 1e-9).ceil();
    if per_tick > bounds::MAX_SUBSTEPS_PER_TICK as f64 {
        return Err(format!(
            "{h} s makes {per_tick} substeps per control period ({period} s), more than {}",
            bounds::MAX_SUBSTEPS_PER_TICK
        ));
    }
    Ok(())
}

/// Checks a push force on `model` against [`bounds::MAX_PUSH_WEIGHTS`] of its weights.
pub fn check_push_force(force: &PushForce, model: &Model) -> Result<(), String> {
    let weight = model.total_mass() * model.gravity;
    let f = force.newtons(weight);
    crate::model::toml_file::finite(f.as_slice())?;
    let max = bounds::MAX_PUSH_WEIGHTS * weight;
    if f.norm() > max {
        return Err(format!(
            "|force| = {:e} N is more than {} weights of the robot {} ({max:.0} N)",
            f.norm(),
            bounds::MAX_PUSH_WEIGHTS,
            model.name
        ));
    }
    Ok(())
}

/// Checks a push point (m, body frame) against [`bounds::MAX_PUSH_POINT_DIAGONALS`] of the
/// body's diagonal.
pub fn check_push_point(point: &Vector3<f64>, model: &Model) -> Result<(), String> {
    crate::model::toml_file::finite(point.as_slice())?;
    let max = bounds::MAX_PUSH_POINT_DIAGONALS * model.body.size.norm();
    if point.norm() > max {
        return Err(format!(
            "|point| = {:e} m is farther from the body centre than {} body diagonals ({max:.3} m)",
            point.norm(),
            bounds::MAX_PUSH_POINT_DIAGONALS
        ));
    }
    Ok(())
}

/// `overlay` on `model`'s defaults within [`Settings::validate`]'s bounds; the error names
/// the key (`controller_settings.kp_body`) and the element (`kp_body[2]`).
pub(crate) fn check_settings(
    overlay: &SettingsOverlay,
    model: &Model,
) -> Result<(), (String, String)> {
    match overlay.apply(&Settings::for_model(model)).validate() {
        Ok(()) => Ok(()),
        Err(ControlError::InvalidSettings { field, reason }) => Err((
            format!(
                "controller_settings.{}",
                field.split('[').next().unwrap_or(&field)
            ),
            format!("`{field}` {reason}"),
        )),
        Err(other) => Err(("controller_settings".into(), other.to_string())),
    }
}

/// Samples' and CSV's sizes of `ticks` ticks, in GB, for messages.
pub(super) fn run_size_gb(ticks: f64) -> (f64, f64) {
    let sample = std::mem::size_of::<crate::report::record::Sample>() as f64;
    (
        ticks * sample / 1e9,
        ticks * bounds::CSV_BYTES_PER_TICK as f64 / 1e9,
    )
}

#[cfg(test)]
mod run_size_tests {
    use super::*;

    #[test]
    fn sizes_of_the_longest_run_are_reasonable() {
        let (samples, csv) = run_size_gb(bounds::MAX_TICKS as f64);
        assert!(samples < 0.5 && csv < 0.5, "{samples} {csv}");
    }
}
