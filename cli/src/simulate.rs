//! `quadbal simulate`: run a scenario and write `timeseries.csv`, `summary.json` and the plots.

use std::path::PathBuf;

use quadbal::report::{self, Summary};
use quadbal::scenario::{self, ControllerKind, PlantKind, Scenario, Simulation};

#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// A scenario name (`scenarios/<name>.toml`, or a shipped one: standing-push, oblique-push,
    /// walking-push) or the path of a scenario file.
    pub scenario: String,
    /// The plant, instead of the scenario's.
    #[arg(long)]
    pub plant: Option<PlantKind>,
    /// The controller, instead of the scenario's.
    #[arg(long)]
    pub controller: Option<ControllerKind>,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    #[error(transparent)]
    Run(#[from] scenario::RunError),
    #[error(transparent)]
    Scenario(#[from] scenario::ScenarioError),
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("plot {path}: {message}")]
    Plot { path: PathBuf, message: String },
}

/// Runs the scenario, writes the outputs and returns the one-line verdict.
pub fn run(args: &SimulateArgs) -> Result<String, SimulateError> {
    let mut scenario = Scenario::resolve(&args.scenario)?;
    if let Some(p) = args.plant {
        scenario.plant = p;
    }
    if let Some(c) = args.controller {
        scenario.controller = c;
    }
    let (summary, _) = simulate_to(&scenario, &args.out, !args.no_plots)?;
    Ok(format!(
        "{}\nwrote {}",
        summary.verdict(),
        args.out.display()
    ))
}

/// Runs `scenario` and writes its outputs into `out`; returns the summary and the run.
pub fn simulate_to(
    scenario: &Scenario,
    out: &std::path::Path,
    plots: bool,
) -> Result<(Summary, scenario::Run), SimulateError> {
    let io = |path: PathBuf| move |source| SimulateError::Io { path, source };
    std::fs::create_dir_all(out).map_err(io(out.to_owned()))?;
    let mut sim = Simulation::new(scenario)?;
    let mut samples = Vec::with_capacity(sim.ticks());
    // Each tick's sample is kept for the summary and the plots; a failure stops the loop and
    // is in the run's facts.
    match sim.run_to_end(&mut samples) {
        Ok(_) => {}
        Err(never) => match never {},
    }
    let run = scenario::Run {
        info: sim.into_info(),
        samples,
    };
    let mut summary = Summary::new(&run.info, &run.samples);
    let csv = out.join("timeseries.csv");
    report::timeseries::write(&csv, &run.samples).map_err(io(csv.clone()))?;
    if plots {
        summary.plots = crate::plots::write_all(out, &run.info, &run.samples)
            .map_err(|(path, message)| SimulateError::Plot { path, message })?;
    }
    let json = out.join("summary.json");
    report::write_atomic(&json, summary.to_json().as_bytes()).map_err(io(json.clone()))?;
    Ok((summary, run))
}
