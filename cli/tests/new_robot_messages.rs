//! A robot that this build has no code for: the command line says whether `make codegen` is
//! still to run or only the command line to rebuild (its code is in the repository's generated
//! tree but not in this binary), and how it is rebuilt. The repository is faked in a scratch
//! directory: `models/go1x.toml` (Go1's file under another name) and, for the second case, a
//! robot crate `generated/robots/go1x/` recording that file's hash, as `make codegen` writes it.
//! `make test-new-robot` runs the real path end to end.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const GO1: &str = include_str!("../../models/go1.toml");
const REBUILD: &str = "cargo build --release -p quadbal-cli";
const Q: &str = "0,0,0.3,0,0,0,0,0.6,-1.2,0,0.6,-1.2,0,0.6,-1.2,0,0.6,-1.2";
const V: &str = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0";

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("new-robot-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("models")).unwrap();
    std::fs::create_dir_all(dir.join("generated/robots")).unwrap();
    std::fs::write(
        dir.join("models/go1x.toml"),
        GO1.replacen("name = \"go1\"", "name = \"go1x\"", 1),
    )
    .unwrap();
    dir
}

/// The robot crate `make codegen ROBOT=go1x` would write, as far as the message reads it.
fn generate(repo: &Path) {
    let sha = quadbal::Model::from_file(repo.join("models/go1x.toml"))
        .unwrap()
        .source
        .sha256;
    let src = repo.join("generated/robots/go1x/src");
    std::fs::create_dir_all(&src).unwrap();
    std::fs::write(
        src.join("lib.rs"),
        format!("pub const MODEL_SHA256: &str = \"{sha}\";\n"),
    )
    .unwrap();
}

fn quadbal(repo: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .args(args)
        .current_dir(repo)
        .output()
        .unwrap()
}

fn failure(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "{err}");
    err
}

#[test]
fn a_model_file_without_generated_code_asks_for_codegen_then_the_rebuild() {
    let repo = scratch("codegen");
    let err = failure(&quadbal(
        &repo,
        &[
            "dynamics",
            "--model",
            "models/go1x.toml",
            "--q",
            Q,
            "--v",
            V,
        ],
    ));
    assert!(
        err.contains("no generated code was built from this model file"),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "run `make codegen ROBOT=go1x`; then rebuild the command line: `{REBUILD}`"
        )),
        "{err}"
    );
    let err = failure(&quadbal(
        &repo,
        &["simulate", "standing-push", "--robot", "go1x", "--out", "o"],
    ));
    assert!(
        err.contains("invalid value 'go1x' for '--robot <ROBOT>'"),
        "{err}"
    );
    assert!(
        err.contains(
            "tip: models/go1x.toml has no generated code yet: run `make codegen ROBOT=go1x`"
        ),
        "{err}"
    );
}

#[test]
fn generated_code_newer_than_the_build_asks_for_the_rebuild_only() {
    let repo = scratch("rebuild");
    generate(&repo);
    let err = failure(&quadbal(
        &repo,
        &[
            "dynamics",
            "--model",
            "models/go1x.toml",
            "--q",
            Q,
            "--v",
            V,
        ],
    ));
    assert!(
        err.contains("generated/robots/go1x has code for this very file: `make codegen` ran after this program was built. Rebuild the command line: `cargo build --release -p quadbal-cli`"),
        "{err}"
    );
    assert!(!err.contains("run `make codegen"), "{err}");
    for command in ["simulate", "solve", "sweep"] {
        let mut args = vec![command];
        if command == "simulate" {
            args.push("standing-push");
        }
        args.extend(["--robot", "go1x"]);
        if command != "solve" {
            args.extend(["--out", "o"]);
        }
        let err = failure(&quadbal(&repo, &args));
        assert!(
            err.contains("tip: generated/robots/go1x exists: `make codegen` ran after this program was built. Rebuild the command line"),
            "{command}: {err}"
        );
        // The robots of this build are still listed.
        assert!(
            err.contains("possible values: anymal_c, go1"),
            "{command}: {err}"
        );
    }
}
