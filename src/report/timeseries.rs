//! `timeseries.csv`: one row per control tick; a run that stopped early has one row more, the
//! state it stopped at (at `stopped_at_s` of `summary.json`, [`Sample::at_stop`]), with what a
//! state has: `q_*`, `v_*`, `qd_*`, `stance_*`, `down_*`, `foot_*` and `target_*`; everything
//! of a plant step empty (`F_*`, `ratio_*`, `slip_*`, `cop_x`, `cop_y`, `cop_margin`), and of a
//! command too (`qp_status` included) unless the plant's step under it is what failed.
//!
//! Columns (units SI; forces world frame, ground on robot; an empty field is a value that does
//! not exist at that tick, e.g. the acceleration of a stance leg's joint):
//!
//! - `t`; `q_*`, `v_*` (18 each: x, y, z, yaw, pitch, roll, then `LF_HAA` ... `RH_KFE`);
//!   `qd_*`: the desired body pose (6);
//! - `tau_*` (12 joint torques);
//! - `F_<leg>_{x,y,z}`: the plant's contact forces; `Fcmd_<leg>_{x,y,z}`: the controller's;
//!   `stance_<leg>`: in the gait's stance set (1/0); `down_<leg>`: on the ground in the plant;
//!   `ratio_<leg>`: |F_t| / F_z; `slip_<leg>`: slip from the touch-down point (m);
//! - `cop_x`, `cop_y`: COP of the plant's forces; `cop_margin`: its distance inside the support
//!   polygon (m, negative outside); `cop_cmd_x`, `cop_cmd_y`: the controller's COP;
//! - `qdd_des_*`, `qdd_adm_*` (18 each): desired (PD law) and admissible (QP) accelerations of
//!   the independent coordinates (the body and the swing legs' joints);
//! - `foot_<leg>_{x,y,z}`: foot positions; `target_<leg>_{x,y,z}`: swing-foot targets;
//!   `tip_acc_des_<leg>_*`, `tip_acc_adm_<leg>_*`: desired and admissible swing-foot
//!   accelerations;
//! - `qp_status`, `qp_iterations` (the active-set solver's rows added and dropped plus
//!   Clarabel's interior-point iterations, of the solvers that ran), `qp_solve_us`.
//!
//! Numbers are written in the shortest form that parses back to the same `f64`: Rust's
//! shortest round-trip digits, as a plain decimal (`0.0322865`) or with an exponent
//! (`-2.835872876655282e-20`), whichever is shorter (a tie goes to the plain decimal). `inf` and
//! `-inf` are written as such. The time `t` is written from whole nanoseconds (`0.815`, not
//! `0.8150000000000001`, the product of the tick index and a period of 0.001 s that is not exact
//! in binary): at any control rate whose period is a whole number of nanoseconds it is the
//! exact decimal tick time.

use std::fmt::Write as _;
use std::path::Path;

use super::record::Sample;
use crate::controller::TickStatus;
use crate::{Joint, Leg};

/// The names of the 18 coordinates.
pub fn coordinate_names() -> Vec<String> {
    let mut names: Vec<String> = ["x", "y", "z", "yaw", "pitch", "roll"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for leg in Leg::ALL {
        for joint in Joint::ALL {
            names.push(format!("{}_{}", leg.name(), joint.name()));
        }
    }
    names
}

/// The status name written in `qp_status`.
pub fn status_name(s: &TickStatus) -> &'static str {
    match s {
        TickStatus::Solved => "solved",
        TickStatus::AlmostSolved => "almost_solved",
        TickStatus::SolvedRelaxed(_) => "solved_relaxed",
        TickStatus::MaxIterations => "max_iterations",
        TickStatus::Inaccurate => "inaccurate",
        TickStatus::Unconstrained => "unconstrained",
        TickStatus::SingularLegHold(_) => "singular_leg_hold",
        TickStatus::InteriorPoint => "interior_point",
        TickStatus::Fallback(_) => "fallback",
    }
}

fn header() -> String {
    let coords = coordinate_names();
    let mut h: Vec<String> = vec!["t".into()];
    for p in ["q", "v"] {
        h.extend(coords.iter().map(|c| format!("{p}_{c}")));
    }
    h.extend(coords[..6].iter().map(|c| format!("qd_{c}")));
    h.extend(coords[6..].iter().map(|c| format!("tau_{c}")));
    for p in ["F", "Fcmd"] {
        for leg in Leg::ALL {
            for a in ["x", "y", "z"] {
                h.push(format!("{p}_{}_{a}", leg.name()));
            }
        }
    }
    for p in ["stance", "down", "ratio", "slip"] {
        h.extend(Leg::ALL.iter().map(|l| format!("{p}_{}", l.name())));
    }
    for c in ["cop_x", "cop_y", "cop_margin", "cop_cmd_x", "cop_cmd_y"] {
        h.push(c.into());
    }
    for p in ["qdd_des", "qdd_adm"] {
        h.extend(coords.iter().map(|c| format!("{p}_{c}")));
    }
    for p in ["foot", "target", "tip_acc_des", "tip_acc_adm"] {
        for leg in Leg::ALL {
            for a in ["x", "y", "z"] {
                h.push(format!("{p}_{}_{a}", leg.name()));
            }
        }
    }
    for c in ["qp_status", "qp_iterations", "qp_solve_us"] {
        h.push(c.into());
    }
    h.join(",")
}

/// Appends `x` in the shortest text that parses back to it (nothing for NaN).
fn push_number(out: &mut String, x: f64) {
    if x.is_finite() {
        // Both forms carry the same shortest round-trip digits; they differ in how the
        // exponent is spelled, plain decimals growing with leading or trailing zeros.
        let start = out.len();
        let _ = write!(out, "{x}");
        let plain = out.len() - start;
        let _ = write!(out, "{x:e}");
        let exp = out.len() - start - plain;
        if exp < plain {
            out.replace_range(start..start + plain, "");
        } else {
            out.truncate(start + plain);
        }
    } else if x.is_infinite() {
        out.push_str(if x > 0.0 { "inf" } else { "-inf" });
    }
}

fn num(out: &mut String, x: f64) {
    out.push(',');
    push_number(out, x);
}

/// Appends the time `t` (s) rounded to whole nanoseconds, with no trailing zeros: the tick
/// index times the period, without the binary rounding error of that product.
fn push_time(out: &mut String, t: f64) {
    if !(t.is_finite() && t.abs() < 9e9) {
        push_number(out, t);
        return;
    }
    let ns = (t * 1e9).round() as i64;
    let (sign, ns) = (if ns < 0 { "-" } else { "" }, ns.unsigned_abs());
    let (whole, frac) = (ns / 1_000_000_000, ns % 1_000_000_000);
    if frac == 0 {
        let _ = write!(out, "{sign}{whole}");
    } else {
        let digits = format!("{frac:09}");
        let _ = write!(out, "{sign}{whole}.{}", digits.trim_end_matches('0'));
    }
}

/// The CSV text of `samples`.
pub fn to_csv(samples: &[Sample]) -> String {
    let mut out = String::with_capacity(samples.len() * 4096 + 4096);
    out.push_str(&header());
    out.push('\n');
    for s in samples {
        push_time(&mut out, s.t);
        s.q.iter().for_each(|&x| num(&mut out, x));
        s.v.iter().for_each(|&x| num(&mut out, x));
        s.q_des.iter().take(6).for_each(|&x| num(&mut out, x));
        s.tau.iter().for_each(|&x| num(&mut out, x));
        s.force.iter().for_each(|&x| num(&mut out, x));
        s.force_cmd.iter().for_each(|&x| num(&mut out, x));
        for leg in Leg::ALL {
            num(&mut out, s.contacts.contains(leg) as u8 as f64);
        }
        for leg in Leg::ALL {
            num(&mut out, s.plant_contacts.contains(leg) as u8 as f64);
        }
        s.friction_ratio.iter().for_each(|&x| num(&mut out, x));
        s.slip.iter().for_each(|&x| num(&mut out, x));
        for x in [s.cop.x, s.cop.y, s.cop_margin, s.cop_cmd.x, s.cop_cmd.y] {
            num(&mut out, x);
        }
        s.qdd_des.iter().for_each(|&x| num(&mut out, x));
        s.qdd_adm.iter().for_each(|&x| num(&mut out, x));
        s.feet.iter().for_each(|&x| num(&mut out, x));
        for v in s
            .swing_target
            .iter()
            .chain(&s.tip_acc_des)
            .chain(&s.tip_acc_adm)
        {
            v.iter().for_each(|&x| num(&mut out, x));
        }
        match &s.status {
            Some(status) => {
                let _ = writeln!(
                    out,
                    ",{},{},{}",
                    status_name(status),
                    s.iterations,
                    s.solve_us
                );
            }
            None => out.push_str(",,,\n"),
        }
    }
    out
}

/// Writes `timeseries.csv` for `samples` at `path`, atomically.
pub fn write(path: &Path, samples: &[Sample]) -> std::io::Result<()> {
    super::write_atomic(path, to_csv(samples).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn number(x: f64) -> String {
        let mut s = String::new();
        push_number(&mut s, x);
        s
    }

    fn time(t: f64) -> String {
        let mut s = String::new();
        push_time(&mut s, t);
        s
    }

    #[test]
    fn numbers_are_shortest_and_round_trip() {
        for (x, text) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0, "1"),
            (0.815, "0.815"),
            (0.032286548177816315, "0.032286548177816315"),
            (-2.835872876655282e-20, "-2.835872876655282e-20"),
            (0.001, "1e-3"),
            (0.01, "0.01"),
            (1.5e-5, "1.5e-5"),
            (120.0, "120"),
            (1e16, "1e16"),
            (123456.0, "123456"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (5e-324, "5e-324"),
        ] {
            assert_eq!(number(x), text, "{x:?}");
        }
        assert_eq!(number(f64::INFINITY), "inf");
        assert_eq!(number(f64::NEG_INFINITY), "-inf");
        assert_eq!(number(f64::NAN), "");
        // A spread of magnitudes and digit counts, from a fixed generator.
        let mut bits: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            bits ^= bits << 13;
            bits ^= bits >> 7;
            bits ^= bits << 17;
            let x = f64::from_bits(bits);
            if !x.is_finite() {
                continue;
            }
            let text = number(x);
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x:?} written as {text}");
            assert!(text.len() <= 24, "{x:?} written as {text}");
            assert!(
                text.len() <= format!("{x}").len(),
                "{x:?} written as {text}"
            );
        }
    }

    #[test]
    fn tick_times_are_exact_decimals() {
        for (k, text) in [
            (0, "0"),
            (1, "0.001"),
            (815, "0.815"),
            (1000, "1"),
            (2999, "2.999"),
        ] {
            assert_eq!(time(k as f64 * 0.001), text);
        }
        assert_eq!(time(0.8150000000000001), "0.815");
        assert_eq!(time(3.0 * 0.1), "0.3");
        assert_eq!(time(7.0 * 0.0025), "0.0175");
        assert_eq!(time(1.0 / 3.0), "0.333333333");
    }
}
