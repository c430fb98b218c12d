//! The `quadbal` command line.

use std::io::Write;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use quadbal_cli::{dynamics, robustness, simulate, solve, sweep};

#[derive(Debug, Parser)]
#[command(
    name = "quadbal",
    version,
    about = "Quadruped balance recovery: dynamics, controller, simulation"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print M, h, G, foot positions, Jacobians, chi and chidot v at one state as JSON.
    Dynamics(dynamics::DynamicsArgs),
    /// One control tick of the balance controller at a state, as JSON.
    Solve(solve::SolveArgs),
    /// Run a scenario; write timeseries.csv, summary.json and the plots into --out.
    Simulate(simulate::SimulateArgs),
    /// Push-recovery capability map: the largest push recovered from, per direction.
    Sweep(sweep::SweepArgs),
    /// Robustness map: the largest model error or sensor imperfection of each kind under which
    /// the paper's three pushes recover, with and without the real-robot terms.
    Robustness(robustness::RobustnessArgs),
}

fn main() -> ExitCode {
    // Before parsing: `--robot`'s error for a robot generated after this build says it.
    quadbal::rebuild::set_program(
        "the command line: `cargo build --release -p quadbal-cli` (target/release/quadbal), or \
         `cargo install --locked --path cli` for the `quadbal` on your PATH",
    );
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Dynamics(args) => dynamics::run(args).map_err(|e| e.to_string()),
        Command::Solve(args) => solve::run(args).map_err(|e| e.to_string()),
        Command::Simulate(args) => simulate::run(args).map_err(|e| e.to_string()),
        Command::Sweep(args) => sweep::run(args),
        Command::Robustness(args) => robustness::run(args),
    };
    match result {
        // A closed pipe (`quadbal ... | head`) is the reader's choice, not a crash.
        Ok(text) => match writeln!(std::io::stdout().lock(), "{text}") {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: cannot write the output: {e}");
                ExitCode::FAILURE
            }
        },
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
