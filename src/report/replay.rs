//! `replay.html`: the run in 3-D, one self-contained page that opens offline by double-click.
//!
//! The page is the template `assets/replay/replay.html` with three things inlined: the 3-D
//! library (three.js, one vendored minified file, `assets/replay/three.min.js`, version
//! [`THREE_VERSION`]), the viewer (`assets/replay/replay.js`, which has no per-robot logic) and
//! a JSON blob of the run that this module writes: the robot's geometry from its model file and
//! one frame per replayed tick. The browser does no physics and no kinematics; it places what
//! the blob says.
//!
//! What a frame holds, and where it comes from:
//!
//! - the body pose (position and a unit quaternion of the body frame) from the recorded q;
//! - per leg the world origins of its HAA, HFE and KFE joint frames, from the numeric forward
//!   kinematics ([`kinematics::link_poses`] on the model's tree: the generated code gives only
//!   the feet, and the numeric kinematics equal it to 1e-12 on the same model file,
//!   `tests/dynamics/generated_vs_numeric.rs`);
//! - the feet: [`Sample::feet`] as recorded, the run's own dynamics (the generated code in a
//!   `quadbal simulate` run), so they are the `foot_<leg>_{x,y,z}` of `timeseries.csv`, rounded;
//! - the plant's contact forces, the gait's stance set and the plant's feet on the ground, the
//!   centre of pressure, and the support polygon (the hull of the stance feet, unshrunk).
//!
//! Frames are the ticks at [`ReplayOptions::rate`] (100 Hz by default: smooth at any playback
//! speed up to real time, and a tenth of the ticks) plus the first and last tick and every tick
//! where the stance set changes or the push starts or ends, so a touch-down and the push are on
//! a frame. Numbers are rounded to what a picture needs: positions to 0.1 mm, quaternions to
//! 1e-5, forces to 0.1 N, times to 1 ns (exact for the tick times, as in the CSV). With the
//! library inlined (750 kB) a 3 s run's page is about 1 MB, a seventh of its `timeseries.csv`.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

use super::record::{RunInfo, Sample};
use super::summary::Summary;
use crate::controller::{FrictionModel, SupportPolygon};
use crate::dynamics::numeric::{kinematics, Tree};
use crate::{Leg, Model, JOINTS_PER_LEG, N_LEGS};

/// The three.js release inlined into every replay (npm `three`, bundled unmodified into one
/// classic script by `scripts/vendor_three.sh`).
pub const THREE_VERSION: &str = "0.187.0";

/// The identifier of the page's JSON blob (its `format` field), and its layout's version.
pub const FORMAT: &str = "quadbal-replay";
/// The version of the blob's layout (see [`to_json`]).
pub const FORMAT_VERSION: u32 = 1;

/// Decimal places of the written positions (m): 0.1 mm.
pub const POSITION_DECIMALS: usize = 4;
/// Decimal places of the written forces (N): 0.1 N.
pub const FORCE_DECIMALS: usize = 1;
/// Decimal places of the written quaternion components.
pub const QUATERNION_DECIMALS: usize = 5;

const TEMPLATE: &str = include_str!("../../assets/replay/replay.html");
const THREE_JS: &str = include_str!("../../assets/replay/three.min.js");
const VIEWER_JS: &str = include_str!("../../assets/replay/replay.js");

/// How a run is replayed: what the samples do not say.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayOptions {
    /// Frames per second of simulated time (Hz); at most one frame per tick.
    pub rate: f64,
    /// Height of the ground plane (m). `None`: the first sample's feet's sphere bottoms'
    /// mean, which is the rigid plant's ground; give the compliant ground's height, whose
    /// feet sink into it by about a millimetre.
    pub ground_height: Option<f64>,
    /// Where the push acts, in the body frame from the body frame's origin (m): the
    /// [`Push::point`](crate::sim::Push) of the run. `None`: the body's centre of mass.
    pub push_point: Option<Vector3<f64>>,
    /// The controller's friction model, drawn inside each stance foot's friction cone with
    /// [`RunInfo::mu_controller`]: the pyramid |F_x|, |F_y| <= mu_A F_z or the cone.
    pub friction_model: FrictionModel,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        ReplayOptions {
            rate: 100.0,
            ground_height: None,
            push_point: None,
            friction_model: FrictionModel::Pyramid,
        }
    }
}

/// The indices of the samples replayed: every k-th tick at `rate`, the first and the last, and
/// every tick where the stance set changes or the push starts or ends.
pub fn frame_indices(info: &RunInfo, samples: &[Sample], rate: f64) -> Vec<usize> {
    let n = samples.len();
    if n == 0 {
        return Vec::new();
    }
    let stride = if rate > 0.0 && rate.is_finite() {
        ((1.0 / (rate * info.control_period)).round() as usize).max(1)
    } else {
        1
    };
    let half = 0.5 * info.control_period;
    let mut keep: Vec<usize> = (0..n)
        .filter(|&i| {
            let s = &samples[i];
            let on_push_edge = info
                .push
                .is_some_and(|(start, end)| (s.t - start).abs() < half || (s.t - end).abs() < half);
            i % stride == 0
                || i + 1 == n
                || on_push_edge
                || (i > 0 && samples[i - 1].contacts != s.contacts)
        })
        .collect();
    keep.dedup();
    keep
}

/// Appends `x` rounded to `decimals` places, without trailing zeros (`null` if not finite,
/// `0` for a rounded negative zero). This is the text [`rounded`] gives.
fn push_rounded(out: &mut String, x: f64, decimals: usize) {
    if !x.is_finite() {
        out.push_str("null");
        return;
    }
    let start = out.len();
    let _ = write!(out, "{x:.decimals$}");
    if out[start..].contains('.') {
        let trimmed = out[start..]
            .trim_end_matches('0')
            .trim_end_matches('.')
            .len();
        out.truncate(start + trimmed);
    }
    if &out[start..] == "-0" {
        out.truncate(start);
        out.push('0');
    }
}

/// `x` as the replay writes it with `decimals` places: compare a CSV value with the replay's by
/// this text.
pub fn rounded(x: f64, decimals: usize) -> String {
    let mut s = String::new();
    push_rounded(&mut s, x, decimals);
    s
}

/// A JSON array of per-frame values, written as they come.
struct Array {
    text: String,
    first: bool,
}

impl Array {
    fn new() -> Self {
        Array {
            text: String::from("["),
            first: true,
        }
    }

    fn sep(&mut self) {
        if !self.first {
            self.text.push(',');
        }
        self.first = false;
    }

    fn number(&mut self, x: f64, decimals: usize) {
        self.sep();
        push_rounded(&mut self.text, x, decimals);
    }

    fn raw(&mut self, s: &str) {
        self.sep();
        self.text.push_str(s);
    }

    fn finish(mut self) -> String {
        self.text.push(']');
        self.text
    }
}

fn leg_bits(legs: impl Fn(Leg) -> bool) -> u8 {
    Leg::ALL
        .iter()
        .filter(|&&l| legs(l))
        .fold(0, |b, l| b | 1 << l.index())
}

/// The JSON blob of the run: `{"meta": {...}, "frames": {...}}`.
///
/// `meta`: `format`, `version`, `quadbal` (the crate's version), `three` ([`THREE_VERSION`]),
/// `robot`, `scenario`, `description`, `plant`, `controller`, `verdict` (the terminal's line),
/// `duration`, `control_period`, `mass` (kg), `gravity`, `weight` (N), `base_height` (the
/// nominal standing height, m), `ground` (m), `mu` (the plant's slip limit), `mu_controller`
/// and `friction_model` (`pyramid` or `cone`: the controller's bound), `body` (`size`, the
/// model's box, centred on the body frame's origin), `legs` (`name`, `foot_radius`, `foot`: the
/// foot point in the KFE frame), `push` (`start`, `end`, `force` N world, `point` m body frame)
/// or null, `events` (`touchdown`, `liftoff`: `[t, leg index]` pairs of the gait's stance
/// changes), `units`.
///
/// `frames`, arrays over the frames (`n` of them), flat in frame-major order: `t` (s), `base`
/// (7 per frame: x, y, z, qx, qy, qz, qw), `joints` (36: per leg in LF, RF, LH, RH order the
/// HAA, HFE, KFE origins, xyz), `feet` (12: per leg xyz, the sample's), `force` (12: per leg
/// the plant's force, N), `stance` and `down` (a bit per leg, 1 << leg index: the gait's stance
/// set, the plant's feet on the ground), `cop` (2; null without a COP), `support` (per frame an
/// array of the hull's x, y pairs, counter-clockwise).
pub fn to_json(
    info: &RunInfo,
    samples: &[Sample],
    model: &Model,
    options: &ReplayOptions,
) -> String {
    let frames = frame_indices(info, samples, options.rate);
    let tree = Tree::from_model(model);
    let weight = model.total_mass() * model.gravity;
    let ground = options.ground_height.unwrap_or_else(|| {
        samples.first().map_or(0.0, |s| {
            (0..N_LEGS)
                .map(|j| s.feet[(2, j)] - model.legs[j].foot_radius)
                .sum::<f64>()
                / N_LEGS as f64
        })
    });
    let push_point = options.push_point.unwrap_or(model.body.inertial.com);
    let mut touchdown = Vec::new();
    let mut liftoff = Vec::new();
    for w in samples.windows(2) {
        for leg in Leg::ALL {
            match (w[0].contacts.contains(leg), w[1].contacts.contains(leg)) {
                (false, true) => touchdown.push(serde_json::json!([w[1].t, leg.index()])),
                (true, false) => liftoff.push(serde_json::json!([w[1].t, leg.index()])),
                _ => {}
            }
        }
    }
    let v3 = |v: &Vector3<f64>| [v.x, v.y, v.z];
    let meta = serde_json::json!({
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "quadbal": env!("CARGO_PKG_VERSION"),
        "three": THREE_VERSION,
        "robot": info.robot,
        "scenario": info.scenario,
        "description": info.description,
        "plant": info.plant,
        "controller": info.controller,
        "verdict": Summary::new(info, samples).verdict(),
        "duration": info.duration,
        "control_period": info.control_period,
        "mass": model.total_mass(),
        "gravity": model.gravity,
        "weight": weight,
        "base_height": model.nominal.base_height,
        "ground": ground,
        "mu": info.mu,
        "mu_controller": info.mu_controller,
        "friction_model": match options.friction_model {
            FrictionModel::Pyramid => "pyramid",
            FrictionModel::Cone => "cone",
        },
        "body": { "size": v3(&model.body.size) },
        "legs": Leg::ALL.iter().map(|l| serde_json::json!({
            "name": l.name(),
            "foot_radius": model.legs[l.index()].foot_radius,
            "foot": v3(&model.legs[l.index()].foot),
        })).collect::<Vec<_>>(),
        "push": info.push.map(|(start, end)| serde_json::json!({
            "start": start,
            "end": end,
            "force": v3(&info.push_force),
            "point": v3(&push_point),
        })),
        "events": { "touchdown": touchdown, "liftoff": liftoff },
        "units": "SI: m, s, N; positions rounded to 0.1 mm, forces to 0.1 N",
    });

    let mut t = Array::new();
    let mut base = Array::new();
    let mut joints = Array::new();
    let mut feet = Array::new();
    let mut force = Array::new();
    let mut stance = Array::new();
    let mut down = Array::new();
    let mut cop = Array::new();
    let mut support = Array::new();
    for &i in &frames {
        let s = &samples[i];
        t.number(s.t, 9);
        // q = [x, y, z, yaw, pitch, roll, ...]: the body frame is Rz(yaw) Ry(pitch) Rx(roll).
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), s.q[3])
            * Rotation3::from_axis_angle(&Vector3::y_axis(), s.q[4])
            * Rotation3::from_axis_angle(&Vector3::x_axis(), s.q[5]);
        let quat = UnitQuaternion::from_rotation_matrix(&r);
        for k in 0..3 {
            base.number(s.q[k], POSITION_DECIMALS);
        }
        for x in [quat.i, quat.j, quat.k, quat.w] {
            base.number(x, QUATERNION_DECIMALS);
        }
        let poses = kinematics::link_poses(&tree, &s.q);
        for leg in Leg::ALL {
            for k in 0..JOINTS_PER_LEG {
                let p = poses.position[leg.first_coordinate() + k];
                for x in p.iter() {
                    joints.number(*x, POSITION_DECIMALS);
                }
            }
        }
        for x in s.feet.iter() {
            feet.number(*x, POSITION_DECIMALS);
        }
        for x in s.force.iter() {
            force.number(*x, FORCE_DECIMALS);
        }
        stance.raw(&leg_bits(|l| s.contacts.contains(l)).to_string());
        down.raw(&leg_bits(|l| s.plant_contacts.contains(l)).to_string());
        cop.number(s.cop.x, POSITION_DECIMALS);
        cop.number(s.cop.y, POSITION_DECIMALS);
        let hull = SupportPolygon::new(s.contacts, &s.feet, 0.0);
        let mut poly = Array::new();
        for v in hull.vertices() {
            poly.number(v.x, POSITION_DECIMALS);
            poly.number(v.y, POSITION_DECIMALS);
        }
        support.raw(&poly.finish());
    }
    let mut out = String::with_capacity(frames.len() * 700 + 4096);
    let _ = write!(
        out,
        "{{\"meta\":{meta},\"frames\":{{\"n\":{},\"t\":{},\"base\":{},\"joints\":{},\"feet\":{},\"force\":{},\"stance\":{},\"down\":{},\"cop\":{},\"support\":{}}}}}",
        frames.len(),
        t.finish(),
        base.finish(),
        joints.finish(),
        feet.finish(),
        force.finish(),
        stance.finish(),
        down.finish(),
        cop.finish(),
        support.finish(),
    );
    out
}

/// The whole page: the template with the library, the viewer and the run's blob inlined.
pub fn to_html(
    info: &RunInfo,
    samples: &[Sample],
    model: &Model,
    options: &ReplayOptions,
) -> String {
    // Inside a <script> element only "</" can end it early: a name with "</script>" in a
    // scenario's description must stay data. "<\/" is the same string to JSON.
    let json = to_json(info, samples, model, options).replace("</", "<\\/");
    let title = format!("quadbal replay: {} on {}", info.scenario, info.robot)
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    // Each slot is filled once, in the order the template has them, by splitting: no inlined
    // text is searched for a later slot (the library could contain one by chance).
    let mut out =
        String::with_capacity(TEMPLATE.len() + THREE_JS.len() + VIEWER_JS.len() + json.len());
    let mut rest = TEMPLATE;
    for (slot, text) in [
        ("{{TITLE}}", title.as_str()),
        ("{{DATA}}", json.as_str()),
        ("/*{{THREE}}*/", THREE_JS),
        ("/*{{VIEWER}}*/", VIEWER_JS),
    ] {
        let (before, after) = rest
            .split_once(slot)
            .expect("the template has every slot once, in this order (tested)");
        out.push_str(before);
        out.push_str(text);
        rest = after;
    }
    out.push_str(rest);
    out
}

/// Writes `replay.html` for the run at `path`, atomically (the geometry from `model`, the
/// run's robot).
pub fn write(
    path: &Path,
    info: &RunInfo,
    samples: &[Sample],
    model: &Model,
    options: &ReplayOptions,
) -> std::io::Result<()> {
    super::write_atomic(path, to_html(info, samples, model, options).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_rounded_without_trailing_zeros() {
        for (x, d, text) in [
            (0.0, 4, "0"),
            (-0.00001, 4, "0"),
            (1.0, 4, "1"),
            (0.12345678, 4, "0.1235"),
            (-0.25, 4, "-0.25"),
            (123.456, 1, "123.5"),
            (5.0, 0, "5"),
            (f64::NAN, 4, "null"),
            (f64::INFINITY, 4, "null"),
        ] {
            assert_eq!(rounded(x, d), text, "{x} to {d}");
        }
    }

    #[test]
    fn the_template_has_each_slot_once() {
        let mut at = 0;
        for slot in ["{{TITLE}}", "{{DATA}}", "/*{{THREE}}*/", "/*{{VIEWER}}*/"] {
            assert_eq!(TEMPLATE.matches(slot).count(), 1, "{slot}");
            let found = TEMPLATE.find(slot).unwrap();
            assert!(found > at, "{slot} out of order");
            at = found;
        }
        // The inlined scripts cannot end their <script> element early.
        assert!(!THREE_JS.contains("</script"));
        assert!(!VIEWER_JS.contains("</script"));
        assert!(THREE_JS.starts_with(&format!(
            "/*! three.js r{} (npm three@{THREE_VERSION})",
            THREE_VERSION.split('.').nth(1).unwrap()
        )));
    }
}
