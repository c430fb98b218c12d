//! The figures of a capability map, from its points (`quadbal sweep`, or `sweep merge`):
//!
//! | file | panels | curves |
//! |---|---|---|
//! | `capability-ROBOT.png` | one per case (several push times: the weakest of them per direction) | one per controller |
//! | `capability-ROBOT-swing.png` | one per controller, for each case with several push times | one per push time |
//! | `capability-robots.png` (several robots) | one per case, as above | one per robot, the first controller |

use std::path::{Path, PathBuf};

use crate::plots::PlotError;
use crate::polar::{write_polar_plot, Curve, Panel};
use quadbal::scenario::ControllerKind;
use quadbal::sweep::{CaseRecord, ConfigRecord, SweepPoint};

/// Writes the figures into `dir`; returns their paths.
pub fn write_figures(
    dir: &Path,
    config: &ConfigRecord,
    points: &[SweepPoint],
) -> Result<Vec<PathBuf>, PlotError> {
    let map = Map { config, points };
    let mut written = Vec::new();
    for robot in &config.robots {
        let panels: Vec<Panel> = config
            .cases
            .iter()
            .map(|case| Panel {
                title: format!("{robot}: {}", case_title(case)),
                curves: config
                    .controllers
                    .iter()
                    .map(|&c| Curve {
                        label: c.name().to_owned(),
                        points: map.weakest(robot, c, case, None),
                    })
                    .collect(),
            })
            .collect();
        written.push(dir.join(format!("capability-{robot}.png")));
        write_polar_plot(written.last().expect("just pushed"), &panels)?;

        let swing: Vec<Panel> = config
            .cases
            .iter()
            .filter(|case| case.push_starts.len() > 1)
            .flat_map(|case| {
                config.controllers.iter().map(move |&c| Panel {
                    title: format!("{robot}: {}, {}, by push time", case.name, c.name()),
                    curves: case
                        .push_starts
                        .iter()
                        .map(|&t| Curve {
                            label: format!("push at {t} s"),
                            points: map.weakest(robot, c, case, Some(t)),
                        })
                        .collect(),
                })
            })
            .collect();
        if !swing.is_empty() {
            written.push(dir.join(format!("capability-{robot}-swing.png")));
            write_polar_plot(written.last().expect("just pushed"), &swing)?;
        }
    }
    if config.robots.len() > 1 {
        let controller = config.controllers[0];
        let panels: Vec<Panel> = config
            .cases
            .iter()
            .map(|case| Panel {
                title: format!("{}, {}", case_title(case), controller.name()),
                curves: config
                    .robots
                    .iter()
                    .map(|robot| Curve {
                        label: robot.clone(),
                        points: map.weakest(robot, controller, case, None),
                    })
                    .collect(),
            })
            .collect();
        written.push(dir.join("capability-robots.png"));
        write_polar_plot(written.last().expect("just pushed"), &panels)?;
    }
    Ok(written)
}

fn case_title(case: &CaseRecord) -> String {
    match case.push_starts.len() {
        1 => format!("{}, 0.1 s push", case.name),
        n => format!("{}, weakest of {n} push times", case.name),
    }
}

#[derive(Clone, Copy)]
struct Map<'a> {
    config: &'a ConfigRecord,
    points: &'a [SweepPoint],
}

impl Map<'_> {
    /// Per direction, the largest push recovered (weights) at push time `at`, or the smallest
    /// of those over all the case's push times.
    fn weakest(
        &self,
        robot: &str,
        controller: ControllerKind,
        case: &CaseRecord,
        at: Option<f64>,
    ) -> Vec<(f64, f64)> {
        let n = self.config.directions;
        (0..n)
            .filter_map(|k| {
                // The same arithmetic as the enumeration's, so the angles compare exactly.
                let deg = 360.0 * k as f64 / n as f64;
                let weakest = self
                    .points
                    .iter()
                    .filter(|p| {
                        let q = &p.point;
                        q.robot == robot
                            && q.controller == controller
                            && q.case == case.name
                            && q.direction_deg == deg
                            && at.map_or(true, |t| q.push_start == t)
                    })
                    .map(|p| p.max_push)
                    .reduce(f64::min)?;
                Some((deg, weakest))
            })
            .collect()
    }
}
