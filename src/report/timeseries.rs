//! `timeseries.csv`: one row per control tick.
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
//! - `qp_status`, `qp_iterations`, `qp_solve_us`.

use std::fmt::Write as _;
use std::path::Path;

use super::record::Sample;
use crate::controller::QpStatus;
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
pub fn status_name(s: &QpStatus) -> &'static str {
    match s {
        QpStatus::Solved => "solved",
        QpStatus::AlmostSolved => "almost_solved",
        QpStatus::SolvedRelaxed(_) => "solved_relaxed",
        QpStatus::MaxIterations => "max_iterations",
        QpStatus::Inaccurate => "inaccurate",
        QpStatus::Unconstrained => "unconstrained",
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

fn num(out: &mut String, x: f64) {
    out.push(',');
    if x.is_finite() {
        let _ = write!(out, "{x}");
    } else if x.is_infinite() {
        out.push_str(if x > 0.0 { "inf" } else { "-inf" });
    }
}

/// The CSV text of `samples`.
pub fn to_csv(samples: &[Sample]) -> String {
    let mut out = String::with_capacity(samples.len() * 4096 + 4096);
    out.push_str(&header());
    out.push('\n');
    for s in samples {
        let _ = write!(out, "{}", s.t);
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
        let _ = writeln!(
            out,
            ",{},{},{}",
            status_name(&s.status),
            s.iterations,
            s.solve_us
        );
    }
    out
}

/// Writes `timeseries.csv` for `samples` at `path`, atomically.
pub fn write(path: &Path, samples: &[Sample]) -> std::io::Result<()> {
    super::write_atomic(path, to_csv(samples).as_bytes())
}
