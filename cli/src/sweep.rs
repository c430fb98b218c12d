//! `quadbal sweep`: the push-recovery capability map (CSV and polar plot).

use std::path::PathBuf;
use std::time::Instant;

use crate::polar::write_polar_plot;
use quadbal::report::write_atomic;
use quadbal::scenario::ControllerKind;
use quadbal::sweep::{sweep, to_csv, SweepConfig};

#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Push directions in the horizontal plane, evenly spaced from +x.
    #[arg(long, default_value_t = 16)]
    pub directions: usize,
    /// Only this controller (default: both, to compare them).
    #[arg(long, value_parser = crate::args::controller_parser())]
    pub controller: Option<ControllerKind>,
    /// Upper end of the force bisection (N).
    #[arg(long, default_value_t = 2000.0)]
    pub max_force: f64,
    /// Width of the final force bracket (N).
    #[arg(long, default_value_t = 10.0)]
    pub resolution: f64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Substep of the compliant plant (s), instead of the scenarios' (0.0005): to see how the
    /// map depends on it.
    #[arg(long)]
    pub substep: Option<f64>,
    /// Output directory (created if missing): capability.csv, capability.png.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: &SweepArgs) -> Result<String, String> {
    let mut config = SweepConfig::new().map_err(|e| e.to_string())?;
    config.directions = args.directions;
    config.max_force = args.max_force;
    config.resolution = args.resolution;
    if let Some(c) = args.controller {
        config.controllers = vec![c];
    }
    if let Some(t) = args.threads {
        config.threads = t;
    }
    if let Some(h) = args.substep {
        for case in &mut config.cases {
            case.scenario.physics.compliant_substep = h;
        }
    }
    config.validate().map_err(|e| format!("sweep: {e}"))?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let started = Instant::now();
    let points = sweep(&config, &progress_bar(started)).map_err(|e| e.to_string())?;
    let wall = started.elapsed().as_secs_f64();
    let csv = args.out.join("capability.csv");
    write_atomic(&csv, to_csv(&points).as_bytes())
        .map_err(|e| format!("{}: {e}", csv.display()))?;
    let png = args.out.join("capability.png");
    write_polar_plot(&png, &points).map_err(|(p, e)| format!("{}: {e}", p.display()))?;
    let runs: usize = points.iter().map(|p| p.runs).sum();
    let mut text = format!(
        "{} points, {runs} simulations in {wall:.1} s on {} threads; wrote {} and {}",
        points.len(),
        config.threads,
        csv.display(),
        png.display()
    );
    for case in &config.cases {
        for c in &config.controllers {
            let forces: Vec<f64> = points
                .iter()
                .filter(|p| p.case == case.name && p.controller == c.name())
                .map(|p| p.max_force_n)
                .collect();
            let min = forces.iter().copied().fold(f64::INFINITY, f64::min);
            let mean = forces.iter().sum::<f64>() / forces.len() as f64;
            text.push_str(&format!(
                "\n{:<9} {:<15} weakest direction {min:.0} N, mean {mean:.0} N",
                case.name,
                c.name()
            ));
        }
    }
    Ok(text)
}

/// A one-line progress bar on stderr.
fn progress_bar(started: Instant) -> impl Fn(usize, usize) + Sync {
    move |done, total| {
        let width = 30;
        let filled = done * width / total.max(1);
        eprint!(
            "\rsweep [{}{}] {done}/{total} points, {:.0} s",
            "#".repeat(filled),
            ".".repeat(width - filled),
            started.elapsed().as_secs_f64()
        );
        if done == total {
            eprintln!();
        }
    }
}
