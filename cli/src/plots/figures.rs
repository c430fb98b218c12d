//! The time-series figures (body pose, accelerations, torques, contact forces, swing feet), each
//! as its panels.

use quadbal::report::{RunInfo, Sample};
use quadbal::Leg;

use super::draw::*;
use super::style::*;

pub(super) const COORD: [&str; 6] = ["x", "y", "z", "yaw", "pitch", "roll"];
pub(super) const UNIT: [&str; 6] = ["m", "m", "m", "rad", "rad", "rad"];

pub(super) fn body_pose(samples: &[Sample]) -> Vec<Panel> {
    (0..6)
        .map(|i| Panel {
            title: format!("body {}", COORD[i]),
            y_label: format!("{} ({})", COORD[i], UNIT[i]),
            min_span: 2e-3,
            series: vec![
                Series::new(
                    "desired",
                    ORANGE_,
                    true,
                    time_series(samples, |s| s.q_des[i]),
                ),
                Series::new("actual", BLUE_, false, time_series(samples, |s| s.q[i])),
            ],
        })
        .collect()
}

pub(super) fn accelerations(samples: &[Sample]) -> Vec<Panel> {
    let unit = ["m/s²", "m/s²", "m/s²", "rad/s²", "rad/s²", "rad/s²"];
    (0..6)
        .map(|i| Panel {
            title: format!("body {} acceleration", COORD[i]),
            y_label: format!("{} ({})", COORD[i], unit[i]),
            min_span: 0.05,
            series: vec![
                Series::new(
                    "desired (PD)",
                    ORANGE_,
                    true,
                    time_series(samples, |s| s.qdd_des[i]),
                ),
                Series::new(
                    "admissible",
                    BLUE_,
                    false,
                    time_series(samples, |s| s.qdd_adm[i]),
                ),
            ],
        })
        .collect()
}

pub(super) fn torques(samples: &[Sample]) -> Vec<Panel> {
    let colors = [BLUE_, ORANGE_, GREEN_];
    Leg::ALL
        .iter()
        .map(|&leg| Panel {
            title: format!("{} joint torques", leg.name()),
            y_label: "torque (N m)".into(),
            min_span: 1.0,
            series: ["HAA", "HFE", "KFE"]
                .iter()
                .enumerate()
                .map(|(k, name)| {
                    Series::new(
                        *name,
                        colors[k],
                        false,
                        time_series(samples, |s| s.tau[3 * leg.index() + k]),
                    )
                })
                .collect(),
        })
        .collect()
}

/// A value on the feet of the gait's stance set, NaN off it.
pub(super) fn on_stance(s: &Sample, leg: Leg, x: f64) -> f64 {
    if s.contacts.contains(leg) {
        x
    } else {
        f64::NAN
    }
}

pub(super) fn contact_forces(samples: &[Sample], info: &RunInfo) -> Vec<Panel> {
    let mut panels = Vec::new();
    for &leg in &Leg::ALL {
        let j = leg.index();
        let fz = |s: &Sample| on_stance(s, leg, s.force[(2, j)]);
        let mut series = vec![
            Series::new(
                "F_x",
                BLUE_,
                false,
                time_series(samples, |s| on_stance(s, leg, s.force[(0, j)])),
            ),
            Series::new(
                "F_y",
                GREEN_,
                false,
                time_series(samples, |s| on_stance(s, leg, s.force[(1, j)])),
            ),
            Series::new(
                format!("±μ F_z (μ = {})", info.mu),
                RED_,
                true,
                time_series(samples, |s| info.mu * fz(s)),
            ),
        ];
        series.push(Series::new(
            "",
            RED_,
            true,
            time_series(samples, |s| -info.mu * fz(s)),
        ));
        if (info.mu_controller - info.mu).abs() > 1e-12 {
            series.push(Series::new(
                format!("±μ_A F_z (μ_A = {:.3})", info.mu_controller),
                PURPLE_,
                true,
                time_series(samples, |s| info.mu_controller * fz(s)),
            ));
            series.push(Series::new(
                "",
                PURPLE_,
                true,
                time_series(samples, |s| -info.mu_controller * fz(s)),
            ));
        }
        panels.push(Panel {
            title: format!("{} tangential forces and slip limits", leg.name()),
            y_label: "force (N)".into(),
            min_span: 2.0,
            series,
        });
        panels.push(Panel {
            title: format!("{} normal force", leg.name()),
            y_label: "F_z (N)".into(),
            min_span: 2.0,
            series: vec![Series::new("F_z", BLUE_, false, time_series(samples, fz))],
        });
    }
    panels
}

pub(super) fn swing_tip(samples: &[Sample]) -> Vec<Panel> {
    let mut panels = Vec::new();
    for &leg in &Leg::ALL {
        let j = leg.index();
        if !samples.iter().any(|s| !s.contacts.contains(leg)) {
            continue;
        }
        for (a, axis) in ["x", "y", "z"].iter().enumerate() {
            panels.push(Panel {
                title: format!("{} foot {axis}", leg.name()),
                y_label: format!("{axis} (m)"),
                min_span: 2e-3,
                series: vec![
                    Series::new(
                        "target",
                        ORANGE_,
                        true,
                        time_series(samples, |s| s.swing_target[j][a]),
                    ),
                    Series::new(
                        "actual",
                        BLUE_,
                        false,
                        time_series(samples, |s| s.feet[(a, j)]),
                    ),
                ],
            });
        }
    }
    panels
}

pub(super) fn swing_accelerations(samples: &[Sample]) -> Vec<Panel> {
    let mut panels = Vec::new();
    for &leg in &Leg::ALL {
        let j = leg.index();
        if !samples.iter().any(|s| !s.contacts.contains(leg)) {
            continue;
        }
        for (a, axis) in ["x", "y", "z"].iter().enumerate() {
            panels.push(Panel {
                title: format!("{} foot {axis} acceleration", leg.name()),
                y_label: format!("{axis} (m/s²)"),
                min_span: 0.05,
                series: vec![
                    Series::new(
                        "desired (PD)",
                        ORANGE_,
                        true,
                        time_series(samples, |s| s.tip_acc_des[j][a]),
                    ),
                    Series::new(
                        "admissible",
                        BLUE_,
                        false,
                        time_series(samples, |s| s.tip_acc_adm[j][a]),
                    ),
                ],
            });
        }
    }
    panels
}
