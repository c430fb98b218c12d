//! `quadbal simulate`: run a scenario and write `timeseries.csv`, `summary.json`, the plots and
//! the 3-D `replay.html`.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use quadbal::report::replay::ReplayOptions;
use quadbal::report::{self, Summary};
use quadbal::scenario::{self, ControllerKind, PlantKind, PushForce, Scenario, Simulation};
use quadbal::sim::Plant;

#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// A scenario name (`scenarios/<name>.toml`, or a shipped one: standing-push, oblique-push,
    /// walking-push) or the path of a scenario file.
    pub scenario: String,
    /// The plant, instead of the scenario's.
    #[arg(long, value_parser = crate::args::plant_parser())]
    pub plant: Option<PlantKind>,
    /// The controller, instead of the scenario's.
    #[arg(long, value_parser = crate::args::controller_parser())]
    pub controller: Option<ControllerKind>,
    /// The robot, instead of the scenario's (`robot`; the paper's by default): its pushes given
    /// as fractions of the weight and its crawl's lengths scale to it.
    #[arg(long, value_parser = crate::args::robot_parser())]
    pub robot: Option<String>,
    /// The push's magnitude in robot weights (m g), horizontal, along --push-direction: with
    /// it and --push-start, one point of a capability map (`quadbal sweep`) as a full run.
    #[arg(long, value_name = "WEIGHTS", requires = "push_direction")]
    pub push_weights: Option<f64>,
    /// The push's direction in the horizontal plane, degrees counter-clockwise from +x (the
    /// map's `direction_deg`); needs --push-weights.
    #[arg(long, value_name = "DEG", requires = "push_weights")]
    pub push_direction: Option<f64>,
    /// When the push starts (s, in the scenario's time, as the map's `push_start_s`).
    #[arg(long, value_name = "S")]
    pub push_start: Option<f64>,
    /// Output directory (created if missing). The files of a previous run there
    /// (timeseries.csv, summary.json, replay.html, the plots) are removed first; other files
    /// are kept.
    #[arg(long)]
    pub out: PathBuf,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Skip the 3-D replay (replay.html).
    #[arg(long)]
    pub no_replay: bool,
    /// The fraction of mu the QP keeps in reserve, instead of the scenario's (default 0.1; 0:
    /// the paper's QP, planning on the limit).
    #[arg(long)]
    pub friction_margin: Option<f64>,
    /// Leave out the QP's torque-limit rows (the paper has none). The verdict still counts a
    /// torque above the model's limits as not recovered.
    #[arg(long)]
    pub no_torque_limits: bool,
}

/// Which of the optional outputs `simulate_to` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outputs {
    /// The PNG plots.
    pub plots: bool,
    /// `replay.html`.
    pub replay: bool,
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
    #[error("--out {}: is a file, not a directory", path.display())]
    OutIsFile { path: PathBuf },
    #[error("plot {path}: {message}")]
    Plot { path: PathBuf, message: String },
    #[error("--{flag}: {message}")]
    Flag { flag: &'static str, message: String },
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
    if let Some(robot) = &args.robot {
        scenario = scenario.with_robot(robot)?;
    }
    override_push(&mut scenario, args)?;
    if let Some(margin) = args.friction_margin {
        scenario.controller_settings = scenario.controller_settings.with("friction_margin", margin);
    }
    if args.no_torque_limits {
        scenario.controller_settings = scenario.controller_settings.with("torque_limits", false);
    }
    // The flag's value within the settings' bounds, named as the flag.
    if let Err(e) = scenario.check() {
        return Err(match &e {
            scenario::ScenarioError::Invalid { field, message, .. }
                if args.friction_margin.is_some()
                    && field == "controller_settings.friction_margin" =>
            {
                SimulateError::Flag {
                    flag: "friction-margin",
                    message: message
                        .strip_prefix("`friction_margin` ")
                        .unwrap_or(message)
                        .to_owned(),
                }
            }
            _ => e.into(),
        });
    }
    let outputs = Outputs {
        plots: !args.no_plots,
        replay: !args.no_replay,
    };
    let (summary, _) = simulate_to(&scenario, &args.out, outputs)?;
    Ok(format!(
        "{}\nwrote {}",
        summary.verdict(),
        args.out.display()
    ))
}

/// The push flags on the scenario's push: the force as `quadbal sweep` sets it (horizontal,
/// per weight), the start in the scenario's time. Each value is checked here, naming its flag.
fn override_push(scenario: &mut Scenario, args: &SimulateArgs) -> Result<(), SimulateError> {
    if args.push_weights.is_none() && args.push_start.is_none() {
        return Ok(());
    }
    let flag = if args.push_weights.is_some() {
        "push-weights"
    } else {
        "push-start"
    };
    let duration = scenario.duration;
    let fail = |flag, message: String| SimulateError::Flag { flag, message };
    let Some(push) = scenario.push.as_mut() else {
        return Err(fail(
            flag,
            format!("the scenario {} has no push to change", scenario.name),
        ));
    };
    if let (Some(w), Some(deg)) = (args.push_weights, args.push_direction) {
        let max = quadbal::bounds::MAX_PUSH_WEIGHTS;
        if !(w.is_finite() && (0.0..=max).contains(&w)) {
            return Err(fail(
                "push-weights",
                format!("{w} is not within 0 to {max} weights"),
            ));
        }
        if !(deg.is_finite() && deg.abs() <= 360.0) {
            return Err(fail(
                "push-direction",
                format!("{deg} is not within -360 to 360 degrees"),
            ));
        }
        let a = deg.to_radians();
        push.force = PushForce::PerWeight(Vector3::new(a.cos(), a.sin(), 0.0) * w);
    }
    if let Some(start) = args.push_start {
        if !(start.is_finite() && (0.0..duration).contains(&start)) {
            return Err(fail(
                "push-start",
                format!("{start} s is not within the simulated 0 to {duration} s"),
            ));
        }
        push.start = start;
    }
    scenario.check()?;
    Ok(())
}

/// Runs `scenario` and writes its outputs into `out`; returns the summary and the run.
pub fn simulate_to(
    scenario: &Scenario,
    out: &std::path::Path,
    outputs: Outputs,
) -> Result<(Summary, scenario::Run), SimulateError> {
    prepare_out(out)?;
    write_run(Simulation::new(scenario)?, out, outputs)
}

/// Makes `out` ready for a run's outputs: creates it if missing, refuses a file, removes
/// what a previous run wrote there ([`OUTPUT_FILES`] and the plots its summary lists).
pub fn prepare_out(out: &Path) -> Result<(), SimulateError> {
    if out.exists() && !out.is_dir() {
        return Err(SimulateError::OutIsFile {
            path: out.to_owned(),
        });
    }
    std::fs::create_dir_all(out).map_err(|source| SimulateError::Io {
        path: out.to_owned(),
        source,
    })?;
    remove_previous_outputs(out)
}

/// Runs `sim` to its end on whatever plant it has and writes the outputs into `out` (made
/// ready by [`prepare_out`]): the CSV, the replay and the plots as `outputs` asks, and
/// `summary.json` last, so a summary on disk always describes the files beside it.
pub fn write_run<P: Plant>(
    mut sim: Simulation<P>,
    out: &Path,
    outputs: Outputs,
) -> Result<(Summary, scenario::Run), SimulateError> {
    let io = |path: PathBuf| move |source| SimulateError::Io { path, source };
    let mut samples = Vec::with_capacity(sim.ticks() + 1);
    // Each tick's sample is kept for the summary and the plots; a failure stops the loop and
    // is in the run's facts.
    match sim.run_to_end(&mut samples) {
        Ok(_) => {}
        Err(never) => match never {},
    }
    let model = sim.model().clone();
    // What the samples do not hold: the plant's ground, the push point, the friction model.
    let replay_options = ReplayOptions {
        ground_height: Some(sim.ground_height()),
        push_point: Some(sim.push().point),
        friction_model: sim.settings().friction_model,
        ..ReplayOptions::default()
    };
    let run = scenario::Run {
        info: sim.into_info(),
        samples,
    };
    let mut summary = Summary::new(&run.info, &run.samples);
    let csv = out.join("timeseries.csv");
    report::timeseries::write(&csv, &run.samples).map_err(io(csv.clone()))?;
    if outputs.replay {
        let html = out.join("replay.html");
        report::replay::write(&html, &run.info, &run.samples, &model, &replay_options)
            .map_err(io(html.clone()))?;
        summary.replay = Some("replay.html".to_owned());
    }
    if outputs.plots {
        summary.plots = crate::plots::write_all(out, &run.info, &run.samples)
            .map_err(|(path, message)| SimulateError::Plot { path, message })?;
    }
    let json = out.join("summary.json");
    report::write_atomic(&json, summary.to_json().as_bytes()).map_err(io(json.clone()))?;
    Ok((summary, run))
}

/// The files `quadbal simulate` writes into its output directory, besides the plots named in
/// its `summary.json`: every plot `plots::write_all` can write (keep in step with it).
pub const OUTPUT_FILES: [&str; 10] = [
    "timeseries.csv",
    "summary.json",
    "replay.html",
    "body_pose.png",
    "accelerations.png",
    "joint_torques.png",
    "contact_forces.png",
    "cop.png",
    "swing_tip.png",
    "swing_accelerations.png",
];

/// Removes what a previous run wrote into `out`, so that no stale plot sits beside the new
/// summary (a standing run after a walking one, a run with `--no-plots`): the files of
/// [`OUTPUT_FILES`] and the plain `.png` names listed in the old `summary.json`'s `plots`.
/// Only these names are touched; anything else in the directory is kept. Removal, not a
/// refusal, because rerunning into the same directory is the ordinary way to iterate on a
/// scenario.
fn remove_previous_outputs(out: &Path) -> Result<(), SimulateError> {
    let mut names: Vec<String> = OUTPUT_FILES.iter().map(|s| (*s).to_owned()).collect();
    if let Ok(text) = std::fs::read_to_string(out.join("summary.json")) {
        if let Ok(json) = serde_json::from_str::<serde_json::Value>(&text) {
            let listed = json["plots"].as_array().into_iter().flatten();
            for name in listed.filter_map(|v| v.as_str()) {
                let plain = Path::new(name).file_name() == Some(name.as_ref());
                if plain && name.ends_with(".png") && !names.iter().any(|n| n == name) {
                    names.push(name.to_owned());
                }
            }
        }
    }
    for name in names {
        let path = out.join(&name);
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => return Err(SimulateError::Io { path, source }),
        }
    }
    Ok(())
}
