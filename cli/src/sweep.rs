//! `quadbal sweep`: the push-recovery capability map (CSV, JSON record, polar plots), whole or
//! one shard of it; `quadbal sweep merge`: the shards into the whole map.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::capability::write_figures;
use quadbal::report::write_atomic;
use quadbal::scenario::{ControllerKind, GaitSpec};
use quadbal::sweep::{
    merge, sweep, to_csv, Case, Part, Shard, SweepConfig, SweepPoint, SweepRecord, VERSION,
};

#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The robot to map; repeat the flag for several, or `all` for every robot of this build.
    #[arg(long = "robot", value_parser = crate::args::robot_or_all_parser(),
          default_value = quadbal::builtin::DEFAULT_ROBOT)]
    pub robots: Vec<String>,
    /// Push directions in the horizontal plane, evenly spaced from +x.
    #[arg(long, default_value_t = 16)]
    pub directions: usize,
    /// Only this controller (default: both, to compare them).
    #[arg(long, value_parser = crate::args::controller_parser())]
    pub controller: Option<ControllerKind>,
    /// Upper end of the push bisection, in robot weights (m g).
    #[arg(long, default_value_t = 3.0)]
    pub max_push: f64,
    /// Width of the final push bracket, in robot weights (0.02: about 10 N on the paper's
    /// robot).
    #[arg(long, default_value_t = 0.02)]
    pub resolution: f64,
    /// Push times spread over the LF swing of the walking case, each a map of its own.
    #[arg(long, default_value_t = quadbal::sweep::DEFAULT_SWING_PUSHES)]
    pub swing_pushes: usize,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Substep of the compliant plant (s), instead of the scenarios' (0.0005): to see how the
    /// map depends on it.
    #[arg(long)]
    pub substep: Option<f64>,
    /// Run only share I of N of the points (point k goes to share k mod N + 1) and write
    /// capability.shard-I-of-N.csv and .json, no plot; `quadbal sweep merge` joins the shares.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Output directory (created if missing): capability.csv, capability.json, the plots.
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, clap::Subcommand)]
pub enum SweepCommand {
    /// Join the shards of one map (`sweep --shard I/N` runs, same settings) into the map one
    /// run writes: capability.csv, capability.json and the plots.
    Merge(MergeArgs),
}

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// The shards' CSV (or JSON) files, each with its other file beside it, e.g.
    /// `DIR/capability.shard-*.csv`.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
}

pub fn run(args: &SweepArgs) -> Result<String, String> {
    if let Some(SweepCommand::Merge(m)) = &args.command {
        return run_merge(m);
    }
    let out = args
        .out
        .as_ref()
        .expect("clap requires --out without a subcommand");
    let config = config(args)?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let started = Instant::now();
    let points = sweep(&config, args.shard, &progress_bar(started)).map_err(|e| e.to_string())?;
    let record = SweepRecord {
        version: VERSION.to_owned(),
        config: config.record(),
        shard: args.shard,
        simulations: points.iter().map(|p| p.runs).sum(),
        wall_s: started.elapsed().as_secs_f64(),
    };
    let mut text = format!(
        "{} points, {} simulations in {:.1} s on {} threads",
        points.len(),
        record.simulations,
        record.wall_s,
        config.threads,
    );
    text.push_str(&write_map(out, &record, &points)?);
    Ok(text)
}

/// The configuration the flags ask for, validated.
fn config(args: &SweepArgs) -> Result<SweepConfig, String> {
    let mut config = SweepConfig::new().map_err(|e| e.to_string())?;
    config.robots = if args.robots.iter().any(|r| r == "all") {
        quadbal::builtin::robot_names()
            .into_iter()
            .map(str::to_owned)
            .collect()
    } else {
        args.robots.clone()
    };
    config.directions = args.directions;
    config.max_push = args.max_push;
    config.resolution = args.resolution;
    if let Some(c) = args.controller {
        config.controllers = vec![c];
    }
    if let Some(t) = args.threads {
        config.threads = t;
    }
    for case in &mut config.cases {
        if let Some(h) = args.substep {
            case.scenario.physics.compliant_substep = h;
        }
        // The crawl's case: its pushes across the swing.
        if matches!(case.scenario.gait, GaitSpec::Crawl(_)) {
            *case = Case::across_swing(&case.name, case.scenario.clone(), args.swing_pushes)
                .map_err(|e| format!("sweep: --swing-pushes: {e}"))?;
        }
    }
    config.validate().map_err(|e| format!("sweep: {e}"))?;
    Ok(config)
}

/// `capability` for a whole map, `capability.shard-I-of-N` for a share.
fn stem(shard: Option<Shard>) -> String {
    match shard {
        None => "capability".to_owned(),
        Some(s) => format!("capability.shard-{}-of-{}", s.index, s.count),
    }
}

/// Writes the CSV and the JSON record, and for a whole map the plots; says what it wrote and,
/// for a whole map, each curve's weakest direction.
fn write_map(out: &Path, record: &SweepRecord, points: &[SweepPoint]) -> Result<String, String> {
    let stem = stem(record.shard);
    let csv = out.join(format!("{stem}.csv"));
    write_atomic(&csv, to_csv(points).as_bytes()).map_err(|e| format!("{}: {e}", csv.display()))?;
    let json = out.join(format!("{stem}.json"));
    let text = serde_json::to_string_pretty(record).expect("a record serialises") + "\n";
    write_atomic(&json, text.as_bytes()).map_err(|e| format!("{}: {e}", json.display()))?;
    let mut written = vec![csv, json];
    if record.shard.is_none() {
        written.extend(
            write_figures(out, &record.config, points)
                .map_err(|(p, e)| format!("{}: {e}", p.display()))?,
        );
    }
    let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    let mut text = format!("; wrote {}", names.join(", "));
    if record.shard.is_none() {
        text.push_str(&weakest_directions(record, points));
    }
    Ok(text)
}

/// Per robot, case and controller: the weakest point and the mean over directions and push
/// times.
fn weakest_directions(record: &SweepRecord, points: &[SweepPoint]) -> String {
    let mut text = String::new();
    let c = &record.config;
    for robot in &c.robots {
        for case in &c.cases {
            for &controller in &c.controllers {
                let of: Vec<&SweepPoint> = points
                    .iter()
                    .filter(|p| {
                        p.point.robot == *robot
                            && p.point.case == case.name
                            && p.point.controller == controller
                    })
                    .collect();
                let Some(weakest) = of.iter().min_by(|a, b| a.max_push.total_cmp(&b.max_push))
                else {
                    continue;
                };
                let mean = of.iter().map(|p| p.max_push).sum::<f64>() / of.len() as f64;
                text.push_str(&format!(
                    "\n{robot:<9} {:<9} {:<15} weakest {:.2} weights ({:.0} N) toward {} deg, \
                     push at {} s; mean {mean:.2} weights",
                    case.name,
                    controller.name(),
                    weakest.max_push,
                    weakest.max_push_n(),
                    weakest.point.direction_deg,
                    weakest.point.push_start
                ));
            }
        }
    }
    text
}

fn run_merge(args: &MergeArgs) -> Result<String, String> {
    let parts = args
        .parts
        .iter()
        .map(|p| read_part(p))
        .collect::<Result<Vec<Part>, String>>()?;
    let (record, points) = merge(&parts).map_err(|e| format!("sweep merge: {e}"))?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let mut text = format!(
        "merged {} shards: {} points, {} simulations in {:.1} s of the shards' wall time",
        parts.len(),
        points.len(),
        record.simulations,
        record.wall_s
    );
    text.push_str(&write_map(&args.out, &record, &points)?);
    Ok(text)
}

/// A shard's CSV and JSON record, given either.
fn read_part(path: &Path) -> Result<Part, String> {
    let (csv, json) = (path.with_extension("csv"), path.with_extension("json"));
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|e| format!("sweep merge: {}: {e}", p.display()))
    };
    let record: SweepRecord = serde_json::from_str(&read(&json)?).map_err(|e| {
        format!(
            "sweep merge: {}: not a record of quadbal sweep: {e}",
            json.display()
        )
    })?;
    Ok(Part {
        name: csv.display().to_string(),
        record,
        csv: read(&csv)?,
    })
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

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        sweep: SweepArgs,
    }

    #[test]
    fn the_flags_defaults_are_the_library_defaults() {
        let args = Cli::parse_from(["quadbal", "--out", "x"]).sweep;
        let from_flags = config(&args).unwrap();
        let library = SweepConfig::new().unwrap();
        assert_eq!(from_flags.record(), library.record());
    }

    #[test]
    fn robots_are_one_several_or_all() {
        let robots = |flags: &[&str]| {
            let mut argv = vec!["quadbal", "--out", "x"];
            argv.extend(flags);
            config(&Cli::parse_from(argv).sweep).unwrap().robots
        };
        assert_eq!(robots(&[]), ["starleth"]);
        assert_eq!(
            robots(&["--robot", "go1", "--robot", "hyq"]),
            ["go1", "hyq"]
        );
        assert_eq!(robots(&["--robot", "all"]), quadbal::builtin::robot_names());
        let e = Cli::try_parse_from(["quadbal", "--robot", "spot", "--out", "x"]).unwrap_err();
        assert!(e.to_string().contains("possible values"), "{e}");
    }
}
