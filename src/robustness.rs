//! The robustness map beside the capability map: for each kind of model error or sensor
//! imperfection, the largest one under which the paper's three pushes (standing, oblique,
//! walking) all still recover by the recovery criteria (docs/method.md, section 6) on the
//! compliant plant, found by bisection like the sweep's, for the controller with and without
//! its real-robot terms (the integral action, the minimum normal force, the slip reaction, the
//! velocity filter).
//!
//! Each probe is three full scenario runs with the plant perturbed through the scenario's
//! `[perturbation]` and `[sensors]` (seed 1), judged by the scenario's own criteria, so the map
//! answers "how wrong may the model be" with the same yardstick as `quadbal simulate`.

use serde::Serialize;

use crate::controller::SettingsOverlay;
use crate::report::Summary;
use crate::scenario::{self, PlantKind, RunError, Scenario};

/// The pushes every probe must survive: the paper's three scenarios.
pub const PUSHES: [&str; 3] = ["standing-push", "oblique-push", "walking-push"];

/// A kind of perturbation, measured by one nonnegative magnitude (0: the exact model).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// An unknown payload at the body frame's origin (kg).
    Payload,
    /// The body's COM off the model's along +x (m).
    ComX,
    /// The body's COM off the model's along +y (m).
    ComY,
    /// The body heavier than the model: `body_mass_scale` 1 + magnitude.
    MassUp,
    /// The body lighter than the model: `body_mass_scale` 1 - magnitude.
    MassDown,
    /// The ground more slippery than the controller assumes: `ground_friction_scale`
    /// 1 - magnitude.
    FrictionDown,
    /// Noise on the base's linear velocity (standard deviation, m/s).
    VelocityNoise,
    /// The actuation delay (s, rounded to whole control ticks).
    Delay,
}

impl Kind {
    /// Every kind, in the map's order.
    pub const ALL: [Kind; 8] = [
        Kind::Payload,
        Kind::ComX,
        Kind::ComY,
        Kind::MassUp,
        Kind::MassDown,
        Kind::FrictionDown,
        Kind::VelocityNoise,
        Kind::Delay,
    ];

    /// Its name in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Payload => "payload",
            Kind::ComX => "com-x",
            Kind::ComY => "com-y",
            Kind::MassUp => "mass-up",
            Kind::MassDown => "mass-down",
            Kind::FrictionDown => "friction-down",
            Kind::VelocityNoise => "velocity-noise",
            Kind::Delay => "delay",
        }
    }

    /// What the magnitude is, with its unit.
    pub fn unit(self) -> &'static str {
        match self {
            Kind::Payload => "kg",
            Kind::ComX | Kind::ComY => "m",
            Kind::MassUp | Kind::MassDown | Kind::FrictionDown => "fraction",
            Kind::VelocityNoise => "m/s",
            Kind::Delay => "s",
        }
    }

    /// The largest magnitude probed (the bisection's upper end).
    pub fn max(self) -> f64 {
        match self {
            Kind::Payload => 40.0,
            Kind::ComX | Kind::ComY => 0.1,
            Kind::MassUp => 1.0,
            Kind::MassDown => 0.7,
            Kind::FrictionDown => 0.7,
            Kind::VelocityNoise => 0.4,
            Kind::Delay => 0.05,
        }
    }

    /// The bisection's final bracket width.
    pub fn resolution(self) -> f64 {
        match self {
            Kind::Payload => 0.5,
            Kind::ComX | Kind::ComY => 0.002,
            Kind::MassUp | Kind::MassDown | Kind::FrictionDown => 0.01,
            Kind::VelocityNoise => 0.005,
            Kind::Delay => 0.001,
        }
    }

    /// `scenario` with this perturbation of `magnitude`.
    pub fn apply(self, magnitude: f64, scenario: &mut Scenario) {
        let p = &mut scenario.perturbation;
        let s = &mut scenario.sensors;
        match self {
            Kind::Payload => p.payload_mass = magnitude,
            Kind::ComX => p.com_offset = [magnitude, 0.0, 0.0],
            Kind::ComY => p.com_offset = [0.0, magnitude, 0.0],
            Kind::MassUp => p.body_mass_scale = 1.0 + magnitude,
            Kind::MassDown => p.body_mass_scale = 1.0 - magnitude,
            Kind::FrictionDown => p.ground_friction_scale = 1.0 - magnitude,
            Kind::VelocityNoise => {
                s.seed = 1;
                s.noise.base_linear_velocity = magnitude;
            }
            Kind::Delay => s.delay_ticks = (magnitude * scenario.control_rate).round() as usize,
        }
    }
}

/// The controller a probe runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// The real-robot defaults without the terms against model errors (torque limits and the
    /// friction margin 0.1 kept): no integral, no minimum normal force, no slip reaction, no
    /// velocity filter.
    Without,
    /// The real-robot defaults ([`Settings::for_model`](crate::controller::Settings::for_model):
    /// the integral action, the minimum normal force, the slip reaction) with a 20 Hz velocity
    /// filter.
    With,
}

impl Variant {
    /// Both, in the map's order.
    pub const ALL: [Variant; 2] = [Variant::Without, Variant::With];

    /// Its name in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Without => "without",
            Variant::With => "with",
        }
    }

    /// The settings overrides of the variant.
    pub fn overrides(self) -> SettingsOverlay {
        match self {
            Variant::Without => SettingsOverlay::new()
                .with("integral.gain", vec![0.0; 6])
                .with("min_normal_force", 0.0)
                .with("slip.speed", 0.0)
                .with("velocity_filter", 0.0),
            Variant::With => SettingsOverlay::new().with("velocity_filter", 20.0),
        }
    }
}

/// One point of the map: the largest magnitude of `kind` under which `variant` recovers from
/// all three pushes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustnessPoint {
    /// The perturbation.
    pub kind: Kind,
    /// The controller.
    pub variant: Variant,
    /// The largest magnitude recovered (its [`Kind::unit`]); 0 if even the exact model fails.
    pub largest: f64,
    /// The smallest magnitude that failed (`None`: the whole range recovered).
    pub failed_at: Option<f64>,
    /// The push that failed at `failed_at`.
    pub failed_push: Option<&'static str>,
    /// Simulations run.
    pub runs: usize,
}

/// The first of the three pushes that `variant` does not recover from with `kind` of
/// `magnitude` on `plant`, and the runs it took; `None` when all recover.
pub fn first_failure(
    kind: Kind,
    variant: Variant,
    magnitude: f64,
    plant: PlantKind,
) -> Result<(Option<&'static str>, usize), RunError> {
    let mut runs = 0;
    for name in PUSHES {
        let mut s = Scenario::resolve(name)?;
        s.plant = plant;
        s.controller_settings = variant.overrides();
        kind.apply(magnitude, &mut s);
        let run = scenario::run(&s)?;
        runs += 1;
        if !Summary::new(&run.info, &run.samples).recovered {
            return Ok((Some(name), runs));
        }
    }
    Ok((None, runs))
}

/// Bisection of one point.
fn point(kind: Kind, variant: Variant, plant: PlantKind) -> Result<RobustnessPoint, RunError> {
    let mut total = 0;
    let mut probe = |x: f64| -> Result<Option<&'static str>, RunError> {
        let (failed, runs) = first_failure(kind, variant, x, plant)?;
        total += runs;
        Ok(failed)
    };
    let done = |largest, failed_at, failed_push, runs| RobustnessPoint {
        kind,
        variant,
        largest,
        failed_at,
        failed_push,
        runs,
    };
    if let Some(push) = probe(0.0)? {
        return Ok(done(0.0, Some(0.0), Some(push), total));
    }
    let top = probe(kind.max())?;
    let Some(mut failed_push) = top else {
        return Ok(done(kind.max(), None, None, total));
    };
    let (mut lo, mut hi) = (0.0, kind.max());
    while hi - lo > kind.resolution() {
        let mid = 0.5 * (lo + hi);
        match probe(mid)? {
            None => lo = mid,
            Some(push) => {
                hi = mid;
                failed_push = push;
            }
        }
    }
    Ok(done(lo, Some(hi), Some(failed_push), total))
}

/// The whole map on `plant` (the compliant one in the README), every kind for both variants,
/// on `threads` threads, calling `progress(done, total)` after each point.
pub fn robustness(
    plant: PlantKind,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<RobustnessPoint>, RunError> {
    let jobs: Vec<(Kind, Variant)> = Kind::ALL
        .into_iter()
        .flat_map(|k| Variant::ALL.into_iter().map(move |v| (k, v)))
        .collect();
    crate::sweep::parallel::map_jobs(&jobs, threads, progress, |&(kind, variant)| {
        point(kind, variant, plant)
    })
    .into_iter()
    .collect()
}

/// The CSV of the map: `kind,unit,variant,largest,failed_at,failed_push,runs`, one row per
/// point (empty fields for none).
pub fn to_csv(points: &[RobustnessPoint]) -> String {
    let mut out = String::from("kind,unit,variant,largest,failed_at,failed_push,runs\n");
    for p in points {
        out.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            p.kind.name(),
            p.kind.unit(),
            p.variant.name(),
            p.largest,
            p.failed_at.map_or(String::new(), |x| x.to_string()),
            p.failed_push.unwrap_or(""),
            p.runs
        ));
    }
    out
}
