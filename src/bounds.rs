//! The physical bounds on every runtime input: scenario files, the sweep's settings and the
//! states given on the command line. Each is decided here once, as a named constant with why
//! it has its value; the validators (the scenario file's, [`SweepConfig::validate`], the
//! CLI's argument parser) check them and name the file or flag, the field and the bound.
//! `docs/input-bounds.md` tabulates them with the model file's
//! ([`quadbal_model::bounds`]).
//!
//! The aim: any input that passes is one the controller and the plants can run to finite
//! numbers in bounded time and memory, and one a quadruped can meet.
//!
//! [`SweepConfig::validate`]: crate::sweep::SweepConfig::validate

use std::sync::OnceLock;

use crate::NQ;

// ---------------------------------------------------------------- scenario: time

/// Most control ticks of one scenario (`duration * control_rate`): every tick's
/// [`Sample`](crate::report::record::Sample) is
/// held in memory (about 2 KB each) and written to `timeseries.csv` (about
/// [`CSV_BYTES_PER_TICK`]), so 100 000 ticks (100 s at 1 kHz) are about 0.2 GB of samples and
/// 0.3 GB of CSV.
pub const MAX_TICKS: usize = 100_000;
/// About how many bytes one tick adds to `timeseries.csv` (measured on the shipped scenarios),
/// for the size estimate in the message of a scenario over [`MAX_TICKS`].
pub const CSV_BYTES_PER_TICK: usize = 2_700;
/// Slowest control rate (Hz): a balance controller slower than 10 Hz does not balance.
pub const MIN_CONTROL_RATE: f64 = 10.0;
/// Fastest control rate (Hz): 100 kHz, a hundred times the paper's 1 kHz.
pub const MAX_CONTROL_RATE: f64 = 100_000.0;
/// Shortest integration substep of either plant (s): 1 us, well below the 0.1 ms the
/// convergence test uses; below it a run is all integration and no insight.
pub const MIN_SUBSTEP: f64 = 1e-6;
/// Most plant substeps per control tick (`control period / substep`, rounded up).
pub const MAX_SUBSTEPS_PER_TICK: usize = 1_000;
/// Shortest body shift or swing of a crawl (s): 10 ms, ten ticks at 1 kHz (a quintic over a
/// shorter time asks for accelerations no leg has).
pub const MIN_PHASE_DURATION: f64 = 0.01;

// ---------------------------------------------------------------- scenario: push

/// Largest push force, in weights of the built-in robot (|force| <= this * m g, about 4.9 kN
/// for its 50 kg): a kick or a collision, not a vehicle. The sweep's `max_push` has the same
/// bound.
pub const MAX_PUSH_WEIGHTS: f64 = 10.0;
/// Farthest push point from the body centre, in body diagonals (|point| <= this * |body.size|,
/// about 0.63 m): a push is applied to the robot, not to a lever.
pub const MAX_PUSH_POINT_DIAGONALS: f64 = 1.0;

/// The built-in robot's weight (N) and its body's diagonal (m): scenarios run on it.
pub fn builtin_weight_and_diagonal() -> (f64, f64) {
    static CELL: OnceLock<(f64, f64)> = OnceLock::new();
    *CELL.get_or_init(|| {
        let m = crate::builtin::model();
        (m.total_mass() * m.gravity, m.body.size.norm())
    })
}

/// Largest push force (N): [`MAX_PUSH_WEIGHTS`] weights of the built-in robot.
pub fn max_push_force() -> f64 {
    MAX_PUSH_WEIGHTS * builtin_weight_and_diagonal().0
}

// ---------------------------------------------------------------- scenario: ground, gains

/// Range of the compliant ground's stiffnesses (N/m): from 1e4 (the robot's weight sinks its
/// feet about 12 mm: soft soil) to 1e8 (concrete under a point foot). The default is 1.2e5.
pub const GROUND_STIFFNESS: (f64, f64) = (1e4, 1e8);
/// Largest ground damping (N s/m). The default is about 1.6e3.
pub const MAX_GROUND_DAMPING: f64 = 1e6;
/// Largest friction coefficient, of the ground or assumed by the controller (rubber on
/// concrete is about 1; the model's is 0.25).
pub const MAX_FRICTION_COEFFICIENT: f64 = 10.0;
/// Largest PD stiffness gain of the controller (1/s^2): a natural frequency of 1000 rad/s,
/// beyond any 1 kHz loop. The defaults are 100 to 400.
pub const MAX_STIFFNESS_GAIN: f64 = 1e6;
/// Largest PD damping gain of the controller (1/s): twice critical damping of
/// [`MAX_STIFFNESS_GAIN`].
pub const MAX_DAMPING_GAIN: f64 = 4e3;
/// Largest COP margin of the controller (m): larger than any support polygon of the robot.
/// Also the largest `integral.band` (m or rad).
pub const MAX_MARGIN: f64 = 1.0;
/// Largest `integral.limit` of the controller (m/s^2, rad/s^2): ten g.
pub const MAX_INTEGRAL: f64 = 100.0;

// ---------------------------------------------------------------- scenario: perturbed plant

/// Range of `perturbation.body_mass_scale` and `perturbation.link_mass_scale`: from a fifth to
/// five times the model's masses (a robot built of other materials, not a different robot).
pub const MASS_SCALE: (f64, f64) = (0.2, 5.0);
/// Heaviest `perturbation.payload_mass`, in the robot's total masses: a robot carries at most
/// about its own mass.
pub const MAX_PAYLOAD_MASSES: f64 = 1.0;
/// Farthest `perturbation.payload_position` from the body frame's origin, in body diagonals
/// (the payload sits on or in the body, as a push acts on it).
pub const MAX_PAYLOAD_DIAGONALS: f64 = 1.0;
/// Largest `perturbation.com_offset`, in body diagonals: the centre of mass stays inside the
/// body (a tenth of the diagonal is about 6 cm on the paper's robot, three times the issue's
/// 2 cm).
pub const MAX_COM_OFFSET_DIAGONALS: f64 = 0.5;
/// Range of `perturbation.ground_friction_scale`: from a hundredth of the model's mu (ice) up
/// to [`MAX_FRICTION_COEFFICIENT`] (checked on the scaled mu).
pub const MIN_FRICTION_SCALE: f64 = 0.01;
/// Largest noise standard deviation of a position or angle (`sensors.*_position`,
/// `sensors.base_orientation`; m or rad): 0.1, beyond any estimator worth running.
pub const MAX_POSITION_NOISE: f64 = 0.1;
/// Largest noise standard deviation of a velocity (`sensors.*_velocity`; m/s or rad/s).
pub const MAX_VELOCITY_NOISE: f64 = 10.0;
/// Longest `sensors.actuation_delay` (s): 0.1 s, a hundred ticks at 1 kHz; no balance loop
/// survives more.
pub const MAX_ACTUATION_DELAY: f64 = 0.1;

// ---------------------------------------------------------------- sweep

/// Most push directions of a sweep: one per degree.
pub const MAX_DIRECTIONS: usize = 360;
/// Most points (robots x controllers x push starts x directions) of a sweep, whole or all its
/// shards together: each is a bisection of up to about 15 simulations of a few seconds each.
pub const MAX_SWEEP_POINTS: usize = 1_440;
/// Finest bisection bracket, relative to `max_push` (`resolution >= this * max_push`): at
/// most 14 halvings, and always far above the float spacing of the force.
pub const MIN_RELATIVE_RESOLUTION: f64 = 1e-4;
/// Most worker threads of a sweep.
pub const MAX_THREADS: usize = 256;

// ---------------------------------------------------------------- states (CLI)

/// Largest body position coordinate |x|, |y|, |z| (m) of a state or a reference: the dynamics
/// do not depend on it (only the foot positions do, linearly), so the bound only keeps the
/// numbers where a robot can be.
pub const MAX_POSITION: f64 = 1e3;
/// Largest angle (rad), of the body (yaw, pitch, roll) or of a joint: one turn; every angle
/// enters the dynamics through its sine and cosine.
pub const MAX_ANGLE: f64 = std::f64::consts::TAU;
/// Largest body linear velocity (m/s): ten times the fastest legged robot's top speed. The
/// nonlinear effects are quadratic in v (h ~ m |v|^2 l), finite to |v| ~ 1e154, and stay
/// within a few MN here.
pub const MAX_LINEAR_VELOCITY: f64 = 100.0;
/// Largest angular velocity (rad/s), of the body or of a joint: about 16 turns per second,
/// above any actuator's no-load speed (about 30 rad/s).
pub const MAX_ANGULAR_VELOCITY: f64 = 100.0;

/// Whether coordinate `i` of q (or v) is a position (x, y, z) rather than an angle.
fn is_position(i: usize) -> bool {
    i < 3
}

/// Checks a configuration q (or a reference's): positions within [`MAX_POSITION`], angles
/// within [`MAX_ANGLE`]. The error names the item (1-based) and the bound.
pub fn check_configuration(q: &[f64]) -> Result<(), String> {
    check_state(q, MAX_POSITION, "m", MAX_ANGLE, "rad")
}

/// Checks a velocity v (or a reference's): linear within [`MAX_LINEAR_VELOCITY`], angular
/// within [`MAX_ANGULAR_VELOCITY`]. The error names the item (1-based) and the bound.
pub fn check_velocity(v: &[f64]) -> Result<(), String> {
    check_state(v, MAX_LINEAR_VELOCITY, "m/s", MAX_ANGULAR_VELOCITY, "rad/s")
}

fn check_state(
    x: &[f64],
    linear: f64,
    linear_unit: &str,
    angular: f64,
    angular_unit: &str,
) -> Result<(), String> {
    debug_assert!(x.len() <= NQ);
    for (i, &value) in x.iter().enumerate() {
        let (bound, unit, what) = if is_position(i) {
            (linear, linear_unit, "a linear coordinate")
        } else {
            (angular, angular_unit, "an angular coordinate")
        };
        if !value.is_finite() {
            return Err(format!("item {} ({value}) is not finite", i + 1));
        }
        if value.abs() > bound {
            return Err(format!(
                "item {} ({value:e}) is {what}, bounded by |x| <= {bound} {unit}",
                i + 1
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn states_are_checked_per_item() {
        let mut q = [0.0; NQ];
        assert!(check_configuration(&q).is_ok());
        q[3] = 7.0;
        assert!(check_configuration(&q).unwrap_err().contains("item 4"));
        let mut v = [0.0; NQ];
        v[0] = 1e155;
        assert!(check_velocity(&v).unwrap_err().contains("100 m/s"));
    }
}
