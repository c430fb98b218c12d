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
//! palette PNG ([`crate::indexed_png`]), to a temporary name and renamed.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use quadbal::report::{RunInfo, Sample};
use quadbal::{ContactSet, Leg, N_LEGS};

mod cop;
mod draw;
mod figures;
mod style;

use cop::*;
use draw::*;
use figures::*;
use style::*;

pub(crate) use draw::{head, no_negative_zero, render, Entry, Key};
pub(crate) use style::FAMILY;
pub use style::FONT;

/// A plot error: the file and the message.
pub type PlotError = (PathBuf, String);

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

#[cfg(test)]
mod tests {
    use super::*;

    /// Draws with `f` on a white `w` x `h` image; returns its RGB bytes.
    fn drawn(w: u32, h: u32, f: impl FnOnce(&Area) -> Result<(), String>) -> Vec<u8> {
        register_font();
        let mut rgb = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            f(&root).unwrap();
            root.present().unwrap();
        }
        rgb
    }

    #[test]
    fn tick_labels_have_no_negative_zero() {
        assert_eq!(tick_label(-0.00001, 1.0), "0.0");
        assert_eq!(tick_label(-0.0, 0.5), "0.00");
        assert_eq!(tick_label(-0.004, 0.5), "0.00");
        assert_eq!(tick_label(-0.04, 0.5), "-0.04");
        assert_eq!(tick_label(0.2, 1.0), "0.2");
        assert_eq!(no_negative_zero("-0".into()), "0");
        assert_eq!(no_negative_zero("-10".into()), "-10");
    }

    #[test]
    fn a_dashed_series_has_a_dashed_legend_key() {
        let white_runs = |dashed: bool| {
            let key = Key::Line {
                color: RED_,
                width: 2,
                dashed,
            };
            let rgb = drawn(40, 12, |a| draw_key(a, key, (8, 6)));
            let row: Vec<bool> = (8..8 + KEY_WIDTH as usize)
                .map(|x| rgb[3 * (6 * 40 + x)..][..3] == [255, 255, 255])
                .collect();
            assert!(!row[0] && !row[row.len() - 3], "{row:?}");
            row.windows(2).filter(|w| !w[0] && w[1]).count()
        };
        assert_eq!(white_runs(false), 0);
        assert_eq!(white_runs(true), 2);
    }

    #[test]
    fn the_legend_wraps_and_stays_above_the_plotting_area() {
        let key = Key::Band(PUSH_BAND);
        let entries: Vec<Entry> = (0..4)
            .map(|k| Entry::new(format!("a rather long label {k}"), key))
            .collect();
        let mut body_top = 0;
        drawn(400, 300, |a| {
            let (_, rows) = legend_layout(a, &entries, LEGEND_FONT, 400 - 74 - 22);
            assert_eq!(rows, 2);
            let body = panel_head(a, "title", &entries)?;
            body_top = body.get_base_pixel().1;
            Ok(())
        });
        // The caption, then two legend rows, then the chart.
        let row = LEGEND_FONT as i32 + 5;
        assert!(body_top >= CAPTION_SIZE as i32 + 11 + 2 * row, "{body_top}");
    }

    #[test]
    fn the_shrunk_support_polygon_has_a_legend_entry() {
        let square = vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let small = vec![(0.1, 0.1), (0.9, 0.1), (0.9, 0.9), (0.1, 0.9)];
        let polygons = vec![(ContactSet::ALL, 0.0, square, small)];
        let labels: Vec<String> = cop_legend(&polygons).into_iter().map(|e| e.label).collect();
        assert_eq!(
            labels,
            [
                "support LF,RF,LH,RH from 0.00 s",
                "each shrunk by the controller's margin",
                "feet (start)",
                "feet (end)",
                "COP"
            ]
        );
    }
}
