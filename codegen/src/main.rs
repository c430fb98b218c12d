//! The Rust ends of `make codegen`:
//!
//! * `quadbal-codegen model-json --model models/starleth.toml --out target/codegen/model.json`
//!   reads and validates the model file with `quadbal-model` (the one validator) and writes the
//!   validated model as the JSON the derivation reads (`quadbal_model::json`);
//! * `quadbal-codegen render --ir target/codegen/ir.json --out generated/robots/starleth
//!   [--model models/starleth.toml]` renders the derivation's IR into the robot's crate, with a
//!   copy of the model file (by default the one the IR names), which must be the file the IR
//!   was derived from (`--ir .. --out ..` without the subcommand is the same);
//! * `quadbal-codegen index --out generated models/*.toml` writes what ties the robots' crates
//!   together: the index crate (`Cargo.toml`, a dependency and feature per robot; `src/lib.rs`,
//!   the robots' crates as modules and `Robot`, which dispatches to them) and the shared crate
//!   `types/`, after checking that each model's crate exists and was generated from that very
//!   file; it removes the crates of robots whose model file is gone.
//!
//! On any error: the message on stderr (for a model, naming the file and the field), exit code
//! 1, and nothing written. Exit code 2 for a malformed command line.

use std::error::Error;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use quadbal_codegen::{
    render, render_index, stale_robot_crates, write_atomically, write_file_atomically,
    write_file_if_changed, EmitError, IndexedRobot, Ir,
};
use quadbal_model::Model;

const USAGE: &str = "usage: quadbal-codegen model-json --model MODEL.toml --out MODEL.json
       quadbal-codegen render --ir IR.json --out ROBOT_CRATE_DIR [--model MODEL.toml]
       quadbal-codegen index --out GENERATED_DIR MODEL.toml...";

fn model_json(model_path: &Path, out: &Path) -> Result<(), Box<dyn Error>> {
    // The path is recorded as given: the generated code's banner shows it.
    let model = Model::from_file(model_path)?;
    write_file_atomically(out, &quadbal_model::json::to_json(&model))?;
    eprintln!(
        "validated {} (sha256 {}...), wrote {}",
        model_path.display(),
        &model.source.sha256[..12],
        out.display()
    );
    Ok(())
}

fn render_ir(ir_path: &Path, out: &Path, model: Option<&Path>) -> Result<(), Box<dyn Error>> {
    let text = std::fs::read_to_string(ir_path).map_err(|source| EmitError::Read {
        path: ir_path.to_owned(),
        source,
    })?;
    let ir = Ir::parse(&text)?;
    // The IR records the model's path as `model-json` was given it (relative to the
    // repository, where `make codegen` runs).
    let model_path = model.map_or_else(|| PathBuf::from(&ir.model.path), Path::to_owned);
    let model = IndexedRobot::from_model_file(&model_path)?;
    let (files, report) = render(&ir, &model)?;
    let changed = write_atomically(out, &files)?;
    let (mut instr, mut ops, mut lines) = (0, 0, 0);
    eprintln!(
        "{:<44} {:>12} {:>8} {:>8}",
        "function", "instructions", "ops", "lines"
    );
    for r in &report {
        eprintln!(
            "{:<44} {:>12} {:>8} {:>8}",
            r.path, r.n_instructions, r.n_ops, r.n_lines
        );
        instr += r.n_instructions;
        ops += r.n_ops;
        lines += r.n_lines;
    }
    eprintln!("{:<44} {instr:>12} {ops:>8} {lines:>8}", "total");
    if changed {
        eprintln!("wrote {} files to {}", files.len(), out.display());
    } else {
        eprintln!("{} is up to date ({} files)", out.display(), files.len());
    }
    Ok(())
}

fn index(out: &Path, models: &[PathBuf]) -> Result<(), Box<dyn Error>> {
    let robots = models
        .iter()
        .map(|m| IndexedRobot::from_model_file(m))
        .collect::<Result<Vec<_>, _>>()?;
    // Rendered (and every robot's crate checked) before anything is written.
    let files = render_index(out, &robots)?;
    let stale = stale_robot_crates(out, &robots)?;
    // Only the files that change are rewritten: the shared crate's text, say, stays the same
    // when a robot changes, and a rewrite would make Cargo rebuild every robot's crate on it.
    for f in &files {
        write_file_if_changed(&out.join(&f.path), &f.text)?;
    }
    for dir in &stale {
        std::fs::remove_dir_all(dir).map_err(|source| EmitError::Write {
            path: dir.clone(),
            source,
        })?;
        eprintln!("removed {} (no model file names it)", dir.display());
    }
    let names: Vec<&str> = robots.iter().map(|r| r.name.as_str()).collect();
    eprintln!(
        "wrote the index of {} robots ({}) to {}",
        names.len(),
        names.join(", "),
        out.display()
    );
    Ok(())
}

/// `--out DIR` and at least one model path, in any order.
fn index_args(args: &[String]) -> Result<(PathBuf, Vec<PathBuf>), String> {
    let (mut out, mut models) = (None, Vec::new());
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--out" {
            let v = it.next().ok_or("`--out` needs a value")?;
            if out.replace(PathBuf::from(v)).is_some() {
                return Err("`--out` given twice".to_owned());
            }
        } else if a.starts_with("--") {
            return Err(format!("unknown argument `{a}`"));
        } else {
            models.push(PathBuf::from(a));
        }
    }
    let out = out.ok_or("missing `--out`")?;
    if models.is_empty() {
        return Err("no model files".to_owned());
    }
    Ok((out, models))
}

/// The values of exactly the flags `names`, each given once, in the order of `names`.
fn flags<const N: usize>(args: &[String], names: [&str; N]) -> Result<[PathBuf; N], String> {
    let values = optional_flags(args, names)?;
    let mut missing = names.iter().zip(&values).filter(|(_, v)| v.is_none());
    if let Some((name, _)) = missing.next() {
        return Err(format!("missing `{name}`"));
    }
    Ok(values.map(|v| v.unwrap_or_default()))
}

/// `render`'s flags: `--ir` and `--out`, and optionally `--model`.
fn render_flags(args: &[String]) -> Result<(PathBuf, PathBuf, Option<PathBuf>), String> {
    let [ir, out, model] = optional_flags(args, ["--ir", "--out", "--model"])?;
    match (ir, out) {
        (Some(ir), Some(out)) => Ok((ir, out, model)),
        (None, _) => Err("missing `--ir`".to_owned()),
        (_, None) => Err("missing `--out`".to_owned()),
    }
}

/// The values of the flags `names` that are given, each at most once; no other argument.
fn optional_flags<const N: usize>(
    args: &[String],
    names: [&str; N],
) -> Result<[Option<PathBuf>; N], String> {
    let mut values: [Option<PathBuf>; N] = std::array::from_fn(|_| None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let i = names
            .iter()
            .position(|n| a == n)
            .ok_or_else(|| format!("unknown argument `{a}`"))?;
        let v = it.next().ok_or_else(|| format!("`{a}` needs a value"))?;
        if values[i].replace(PathBuf::from(v)).is_some() {
            return Err(format!("`{a}` given twice"));
        }
    }
    Ok(values)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let run = match args.first().map(String::as_str) {
        Some("model-json") => {
            flags(&args[1..], ["--model", "--out"]).map(|[model, out]| model_json(&model, &out))
        }
        Some("render") => {
            render_flags(&args[1..]).map(|(ir, out, model)| render_ir(&ir, &out, model.as_deref()))
        }
        Some("index") => index_args(&args[1..]).map(|(out, models)| index(&out, &models)),
        // The form from before the subcommands.
        Some(a) if a.starts_with("--") => {
            render_flags(&args).map(|(ir, out, model)| render_ir(&ir, &out, model.as_deref()))
        }
        Some(a) => Err(format!("unknown command `{a}`")),
        None => Err("no command".to_owned()),
    };
    match run {
        Err(usage) => {
            eprintln!("{usage}\n{USAGE}");
            ExitCode::from(2)
        }
        Ok(Err(e)) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
        Ok(Ok(())) => ExitCode::SUCCESS,
    }
}
