//! `quadbal robustness`: the robustness map — for each kind of model error or sensor
//! imperfection, the largest under which the paper's three pushes still recover, with and
//! without the new controller terms — as robustness.csv, robustness.json and robustness.png.

use std::path::{Path, PathBuf};
use std::time::Instant;

use plotters::prelude::*;
use quadbal::report::write_atomic;
use quadbal::robustness::{robustness, to_csv, Kind, RobustnessPoint, Variant, PUSHES};
use quadbal::scenario::PlantKind;

use crate::plots::{head, render, Entry, Key, PlotError, FAMILY};

#[derive(Debug, clap::Args)]
pub struct RobustnessArgs {
    /// The plant (the README's map: compliant).
    #[arg(long, value_parser = crate::args::plant_parser(), default_value = "compliant")]
    pub plant: PlantKind,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output directory (created if missing): robustness.csv, robustness.json, robustness.png.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: &RobustnessArgs) -> Result<String, String> {
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    if threads == 0 || threads > quadbal::bounds::MAX_THREADS {
        return Err(format!(
            "--threads: {threads} is outside [1, {}]",
            quadbal::bounds::MAX_THREADS
        ));
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("{}: cannot create: {e}", args.out.display()))?;
    let started = Instant::now();
    let progress = |done: usize, total: usize| eprint!("\r{done}/{total} points");
    let points = robustness(args.plant, threads, &progress).map_err(|e| e.to_string())?;
    eprintln!();
    let wall = started.elapsed().as_secs_f64();
    let csv = args.out.join("robustness.csv");
    write_atomic(&csv, to_csv(&points).as_bytes())
        .map_err(|e| format!("{}: {e}", csv.display()))?;
    let json = args.out.join("robustness.json");
    let record = serde_json::json!({
        "plant": args.plant.name(),
        "pushes": PUSHES,
        "variants": {
            "without": "Settings::for_model without the issue-14 terms: integral.gain 0, min_normal_force 0, slip.speed 0, velocity_filter 0",
            "with": "Settings::for_model (integral action, minimum normal force, slip reaction) with velocity_filter 20 Hz",
        },
        "wall_time_s": wall,
        "points": points,
    });
    let text = serde_json::to_string_pretty(&record).map_err(|e| e.to_string())?;
    write_atomic(&json, text.as_bytes()).map_err(|e| format!("{}: {e}", json.display()))?;
    let png = args.out.join("robustness.png");
    write_bars(&png, &points).map_err(|(p, e)| format!("{}: {e}", p.display()))?;
    let runs: usize = points.iter().map(|p| p.runs).sum();
    Ok(format!(
        "robustness map: {} points, {runs} runs in {wall:.1} s; wrote {}, {}, {}",
        points.len(),
        csv.display(),
        json.display(),
        png.display()
    ))
}

const WITHOUT: RGBColor = RGBColor(150, 150, 150);
const WITH: RGBColor = RGBColor(31, 119, 180);

/// What a kind's bar says, in the plot: its title and how its magnitude reads.
fn label(kind: Kind, x: f64) -> String {
    match kind {
        Kind::Payload => format!("{x:.1} kg"),
        Kind::ComX | Kind::ComY => format!("{:.0} mm", x * 1e3),
        Kind::MassUp => format!("x{:.2}", 1.0 + x),
        Kind::MassDown => format!("x{:.2}", 1.0 - x),
        Kind::FrictionDown => format!("mu x{:.2}", 1.0 - x),
        Kind::VelocityNoise => format!("{:.0} mm/s", x * 1e3),
        Kind::Delay => format!("{:.0} ms", x * 1e3),
    }
}

fn title(kind: Kind) -> &'static str {
    match kind {
        Kind::Payload => "payload",
        Kind::ComX => "COM error x",
        Kind::ComY => "COM error y",
        Kind::MassUp => "body heavier",
        Kind::MassDown => "body lighter",
        Kind::FrictionDown => "ground slipperier",
        Kind::VelocityNoise => "velocity noise",
        Kind::Delay => "actuation delay",
    }
}

/// Horizontal bars, one pair per kind, as a fraction of the range probed (its end: the bar's
/// full length), each labelled with its magnitude ("+" when the whole range recovered).
fn write_bars(path: &Path, points: &[RobustnessPoint]) -> Result<(), PlotError> {
    let kinds = Kind::ALL;
    render(path, (1000, 120 + 70 * kinds.len() as u32), |root| {
        let entries = vec![
            Entry::new(
                "without the new terms",
                Key::Line {
                    color: WITHOUT,
                    width: 10,
                    dashed: false,
                },
            ),
            Entry::new(
                "with them (integral, min. normal force, slip reaction, 20 Hz filter)",
                Key::Line {
                    color: WITH,
                    width: 10,
                    dashed: false,
                },
            ),
        ];
        let caption =
            "Largest perturbation under which the standing, oblique and walking pushes recover";
        let body = head(root, (caption, 20), (&entries, 15), (16 + 10, 40))?;
        let n = kinds.len() as f64;
        let mut chart = ChartBuilder::on(&body)
            .margin(16)
            .margin_right(150)
            .x_label_area_size(36)
            .y_label_area_size(10)
            .build_cartesian_2d(0.0..1.0, 0.0..n)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_desc("fraction of the range probed")
            .label_style((FAMILY, 14))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, kind) in kinds.iter().enumerate() {
            let y0 = n - k as f64 - 1.0;
            chart
                .draw_series(std::iter::once(Text::new(
                    title(*kind).to_owned(),
                    (0.003, y0 + 0.98),
                    (FAMILY, 15).into_font(),
                )))
                .map_err(|e| e.to_string())?;
            for (v, (variant, color)) in [(Variant::Without, WITHOUT), (Variant::With, WITH)]
                .into_iter()
                .enumerate()
            {
                let Some(p) = points
                    .iter()
                    .find(|p| p.kind == *kind && p.variant == variant)
                else {
                    continue;
                };
                let top = y0 + 0.72 - 0.36 * v as f64;
                let frac = (p.largest / kind.max()).clamp(0.0, 1.0);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(0.0, top - 0.26), (frac, top)],
                        color.filled(),
                    )))
                    .map_err(|e| e.to_string())?;
                let text = format!(
                    "{}{}",
                    label(*kind, p.largest),
                    if p.failed_at.is_none() { "+" } else { "" }
                );
                chart
                    .draw_series(std::iter::once(Text::new(
                        text,
                        (frac + 0.01, top - 0.02),
                        (FAMILY, 14).into_font(),
                    )))
                    .map_err(|e| e.to_string())?;
            }
        }
        Ok(())
    })
}
