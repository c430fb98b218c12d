//! PNG plots of a run, reproducing the paper's figures 3-14 (the numbers are those of the
//! standing push; the oblique push's Fig. 8 is its `body_pose.png`, the walking push's Fig. 9-14
//! are its `body_pose`, `swing_tip`, `accelerations`, `swing_accelerations`, `contact_forces`
//! and `cop` plots):
//!
//! | file | paper | what |
//! |---|---|---|
//! | `body_pose.png` | Fig. 3, 8, 9 | body x, y, z, yaw, pitch, roll: desired vs actual |
//! | `accelerations.png` | Fig. 4, 11 | body accelerations: desired (PD) vs admissible (QP) |
//! | `joint_torques.png` | Fig. 5 | the 12 joint torques |
//! | `contact_forces.png` | Fig. 6, 13 | per foot F_x, F_y against the slip limits +-mu F_z (and the controller's +-mu_A F_z), and F_z |
//! | `cop.png` | Fig. 7, 14 | the COP path inside the support polygons (x-y), and its margin over time |
//! | `swing_tip.png` | Fig. 10 | swing-foot position: target vs actual (walking) |
//! | `swing_accelerations.png` | Fig. 12 | swing-foot accelerations: desired vs admissible (walking) |
//!
//! Drawn with `plotters`' bitmap backend and an embedded font (DejaVu Sans, `assets/fonts`), so
//! no system library or font is needed. Each figure is rendered into memory and written as a
//! palette PNG (`crate::indexed_png`), to a temporary name and renamed.

use std::path::Path;

use quadbal::report::{RunInfo, Sample};

mod cop;
mod draw;
mod figures;
mod style;

use cop::*;
use draw::*;
use figures::*;

pub use draw::PlotError;
pub(crate) use draw::{head, no_negative_zero, render, Entry, Key};
pub(crate) use style::FAMILY;
pub use style::FONT;

/// Writes every plot of the run into `dir`; returns the file names.
pub fn write_all(dir: &Path, info: &RunInfo, samples: &[Sample]) -> Result<Vec<String>, PlotError> {
    let tag = format!(
        "{} — {} plant, {} controller",
        info.scenario, info.plant, info.controller
    );
    let mut written = Vec::new();
    let mut out = |name: &str| {
        written.push(name.to_owned());
        dir.join(name)
    };
    figure(
        &out("body_pose.png"),
        &format!("Body pose: {tag}"),
        &body_pose(samples),
        3,
        info,
    )?;
    figure(
        &out("accelerations.png"),
        &format!("Body accelerations, desired vs admissible: {tag}"),
        &accelerations(samples),
        3,
        info,
    )?;
    figure(
        &out("joint_torques.png"),
        &format!("Joint torques: {tag}"),
        &torques(samples),
        2,
        info,
    )?;
    figure(
        &out("contact_forces.png"),
        &format!("Contact forces and slip limits: {tag}"),
        &contact_forces(samples, info),
        2,
        info,
    )?;
    cop_figure(
        &out("cop.png"),
        &format!("Centre of pressure: {tag}"),
        samples,
        info,
    )?;
    if info.walking {
        figure(
            &out("swing_tip.png"),
            &format!("Swing foot: {tag}"),
            &swing_tip(samples),
            3,
            info,
        )?;
        figure(
            &out("swing_accelerations.png"),
            &format!("Swing-foot accelerations, desired vs admissible: {tag}"),
            &swing_accelerations(samples),
            3,
            info,
        )?;
    }
    Ok(written)
}
