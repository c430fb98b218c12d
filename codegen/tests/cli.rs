//! The `quadbal-codegen` command line: `model-json` writes the validated model as JSON, or on a
//! bad model names the file and the field, exits non-zero and writes nothing; `render` (and the
//! old `--ir .. --out ..` form) reads the IR.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use quadbal_model::Model;

const BIN: &str = env!("CARGO_BIN_EXE_quadbal-codegen");
const GOOD: &str = include_str!("../../models/starleth.toml");

/// The workspace root: the model path is given relative to it, as `make codegen` does.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A fresh, empty directory of this test's own.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn model_json_writes_the_validated_model_with_its_path_as_given() {
    let dir = scratch("good");
    let out = dir.join("nested/model.json");
    let r = run(&[
        "model-json",
        "--model",
        "models/starleth.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let expected = Model::from_toml_str(GOOD, "models/starleth.toml").unwrap();
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        quadbal_model::json::to_json(&expected)
    );
    assert_eq!(listing(out.parent().unwrap()), ["model.json"]);
}

/// Runs `model-json` on `text`, the output file holding earlier contents; returns stderr after
/// checking the exit code and that nothing was written.
fn rejected(name: &str, text: &str) -> String {
    let dir = scratch(name);
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, text).unwrap();
    let out = dir.join("model.json");
    std::fs::write(&out, "previous JSON\n").unwrap();
    let before = std::fs::metadata(&out).unwrap().modified().unwrap();
    let r = run(&[
        "model-json",
        "--model",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&r.stderr).into_owned();
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.starts_with(&format!("error: {}: field `", bad.display())),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous JSON\n");
    assert_eq!(std::fs::metadata(&out).unwrap().modified().unwrap(), before);
    assert_eq!(listing(&dir), ["bad.toml", "model.json"]);

    // Without an earlier file, none appears.
    std::fs::remove_file(&out).unwrap();
    let r = run(&[
        "model-json",
        "--model",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(1));
    assert_eq!(listing(&dir), ["bad.toml"]);
    stderr
}

#[test]
fn a_negative_mass_is_rejected_naming_the_field_and_nothing_is_written() {
    let text = GOOD.replacen("mass = 0.5", "mass = -0.5", 1);
    let stderr = rejected("negative-mass", &text);
    assert!(stderr.contains("field `legs.LF.shank.mass`"), "{stderr}");
    assert!(stderr.contains("must not be negative"), "{stderr}");
}

#[test]
fn an_unreachable_nominal_height_is_rejected_naming_the_field() {
    let text = GOOD.replace("base_height = 0.35", "base_height = 0.43");
    let stderr = rejected("unreachable", &text);
    assert!(stderr.contains("field `nominal.base_height`"), "{stderr}");
}

#[test]
fn an_unreadable_model_names_the_path() {
    let dir = scratch("unreadable");
    let out = dir.join("model.json");
    let r = run(&[
        "model-json",
        "--model",
        "models/does-not-exist.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.starts_with("error: models/does-not-exist.toml: cannot read model file"),
        "{stderr}"
    );
    assert!(listing(&dir).is_empty());
}

#[test]
fn render_and_the_old_flag_form_read_the_ir() {
    let dir = scratch("render");
    let out = dir.join("src");
    let missing = dir.join("missing-ir.json");
    for args in [
        vec!["render", "--ir", missing.to_str().unwrap()],
        vec!["--ir", missing.to_str().unwrap()],
    ] {
        let mut args = args;
        args.extend(["--out", out.to_str().unwrap()]);
        let r = run(&args);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.starts_with(&format!("error: cannot read {}", missing.display())),
            "{stderr}"
        );
        assert!(listing(&dir).is_empty());
    }
}

#[test]
fn a_malformed_command_line_is_a_usage_error() {
    for args in [
        &[][..],
        &["emit"][..],
        &["model-json", "--model", "models/starleth.toml"][..],
        &["model-json", "--ir", "x", "--out", "y"][..],
        &["render", "--ir", "x", "--out", "y", "--out", "z"][..],
        &["render", "--ir"][..],
    ] {
        let r = run(args);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("usage: quadbal-codegen"), "{stderr}");
    }
}

/// A crate directory holding the committed module of the paper's robot, as `make codegen` leaves
/// it before the index is written.
fn crate_with_starleth(name: &str) -> PathBuf {
    let dir = scratch(name);
    let module = dir.join("src/starleth");
    std::fs::create_dir_all(&module).unwrap();
    let committed = root().join("generated/src/starleth/mod.rs");
    std::fs::copy(committed, module.join("mod.rs")).unwrap();
    dir
}

#[test]
fn index_writes_the_crate_around_the_modules_it_checked() {
    let dir = crate_with_starleth("index-good");
    let r = run(&[
        "index",
        "--out",
        dir.to_str().unwrap(),
        "models/starleth.toml",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert_eq!(listing(&dir), ["Cargo.toml", "src"]);
    assert_eq!(
        listing(&dir.join("src")),
        ["lib.rs", "starleth", "types.rs"]
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("src/starleth/model.toml")).unwrap(),
        GOOD
    );
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).unwrap();
    assert!(lib.contains("pub mod starleth;") && lib.contains("Robot::Starleth =>"));
}

#[test]
fn index_refuses_a_missing_or_stale_module_and_writes_nothing() {
    // go1 has no module here; a changed starleth file is not the one its module came from.
    let dir = crate_with_starleth("index-bad");
    let r = run(&[
        "index",
        "--out",
        dir.to_str().unwrap(),
        "models/starleth.toml",
        "models/go1.toml",
    ]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("has no generated module (run `make codegen ROBOT=go1`)"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), ["src"]);

    let changed = dir.join("starleth.toml");
    std::fs::write(&changed, GOOD.replace("gravity = 9.81", "gravity = 9.8")).unwrap();
    let r = run(&[
        "index",
        "--out",
        dir.to_str().unwrap(),
        changed.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("generated from another version of"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), ["src", "starleth.toml"]);
}
