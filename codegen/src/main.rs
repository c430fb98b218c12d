//! `quadbal-codegen --ir target/codegen/ir.json --out generated/src`
//!
//! Renders the IR into the generated crate. Exit code 1 and nothing written on any error.

use std::path::PathBuf;
use std::process::ExitCode;

use quadbal_codegen::{render, write_atomically, EmitError, Ir};

fn run(ir_path: PathBuf, out: PathBuf) -> Result<(), EmitError> {
    let text = std::fs::read_to_string(&ir_path).map_err(|source| EmitError::Read {
        path: ir_path.clone(),
        source,
    })?;
    let ir = Ir::parse(&text)?;
    let (files, report) = render(&ir)?;
    write_atomically(&out, &files)?;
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
    eprintln!("wrote {} files to {}", files.len(), out.display());
    Ok(())
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (mut ir, mut out) = (None, None);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--ir" => ir = args.next().map(PathBuf::from),
            "--out" => out = args.next().map(PathBuf::from),
            _ => {
                eprintln!("unknown argument `{a}`\nusage: quadbal-codegen --ir IR.json --out DIR");
                return ExitCode::from(2);
            }
        }
    }
    let (Some(ir), Some(out)) = (ir, out) else {
        eprintln!("usage: quadbal-codegen --ir IR.json --out DIR");
        return ExitCode::from(2);
    };
    match run(ir, out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
