//! The `quadbal-codegen` command line: `model-json` writes the validated model as JSON, or on a
//! bad model names the file and the field, exits non-zero and writes nothing; `render` (and the
//! old `--ir .. --out ..` form) reads the IR and checks it against the model file it copies;
//! `index` writes the crates around the robots' crates, after checking them.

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

/// A generated tree holding the committed crate of the paper's robot (its manifest, its
/// `lib.rs` with the model's hash, its model copy), as `make codegen` leaves it before the index
/// is written.
fn tree_with_starleth(name: &str) -> PathBuf {
    let dir = scratch(name);
    copy_robot_crate("starleth", &dir.join("robots/starleth"));
    dir
}

/// The committed crate of `robot`, without its generated functions (the index reads only the
/// manifest, `lib.rs` and the model copy).
fn copy_robot_crate(robot: &str, to: &Path) {
    let from = root().join("generated/robots").join(robot);
    std::fs::create_dir_all(to.join("src")).unwrap();
    for file in ["Cargo.toml", "model.toml", "src/lib.rs"] {
        std::fs::copy(from.join(file), to.join(file)).unwrap();
    }
}

fn index(dir: &Path, models: &[&str]) -> Output {
    let mut args = vec!["index", "--out", dir.to_str().unwrap()];
    args.extend(models);
    run(&args)
}

#[test]
fn index_writes_the_crates_around_the_robot_crates_it_checked() {
    let dir = tree_with_starleth("index-good");
    let r = index(&dir, &["models/starleth.toml"]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert_eq!(listing(&dir), ["Cargo.toml", "robots", "src", "types"]);
    assert_eq!(listing(&dir.join("src")), ["lib.rs"]);
    assert_eq!(listing(&dir.join("types")), ["Cargo.toml", "src"]);
    assert_eq!(listing(&dir.join("types/src")), ["lib.rs"]);
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).unwrap();
    assert!(
        lib.contains("pub use quadbal_generated_starleth as starleth;")
            && lib.contains("Robot::Starleth => starleth::MODEL_TEXT"),
        "{lib}"
    );
    let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    assert!(
        manifest.contains("starleth = [\"dep:quadbal-generated-starleth\"]")
            && manifest.contains(
                "quadbal-generated-starleth = { path = \"robots/starleth\", version = \"0.1.0\", optional = true }"
            ),
        "{manifest}"
    );
    // The shared crate names no model: a robot's change must not rebuild every robot's crate.
    let types = std::fs::read_to_string(dir.join("types/src/lib.rs")).unwrap();
    assert!(
        !types.contains("starleth") && !types.contains("models/"),
        "{types}"
    );
    assert_eq!(
        types,
        std::fs::read_to_string(root().join("generated/types/src/lib.rs")).unwrap(),
        "the shared crate is the same whatever the robots"
    );
}

#[test]
fn index_refuses_a_missing_or_stale_robot_crate_and_writes_nothing() {
    // go1 has no crate here; a changed starleth file is not the one its crate came from.
    let dir = tree_with_starleth("index-bad");
    let r = index(&dir, &["models/starleth.toml", "models/go1.toml"]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("has no generated crate (run `make codegen ROBOT=go1`)"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), ["robots"]);

    let changed = dir.join("starleth.toml");
    std::fs::write(&changed, GOOD.replace("gravity = 9.81", "gravity = 9.8")).unwrap();
    let r = index(&dir, &[changed.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("generated from another version of"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), ["robots", "starleth.toml"]);

    // The crate's copy of the model must be the file itself (Robot::model_text serves it).
    std::fs::write(dir.join("robots/starleth/model.toml"), "# edited\n").unwrap();
    let r = index(&dir, &["models/starleth.toml"]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("model.toml: missing, or not a copy of models/starleth.toml"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), ["robots", "starleth.toml"]);
}

#[test]
fn index_removes_the_crate_of_a_robot_whose_model_file_is_gone() {
    let dir = tree_with_starleth("index-prune");
    copy_robot_crate("go1", &dir.join("robots/go1"));
    let r = index(&dir, &["models/starleth.toml"]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{stderr}");
    assert!(stderr.contains("removed "), "{stderr}");
    assert_eq!(listing(&dir.join("robots")), ["starleth"]);
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).unwrap();
    assert!(!lib.contains("go1"), "{lib}");
}

#[test]
fn index_refuses_a_directory_among_the_robots_that_it_did_not_write() {
    let dir = tree_with_starleth("index-foreign");
    let mine = dir.join("robots/mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("Cargo.toml"), "[package]\nname = \"mine\"\n").unwrap();
    let r = index(&dir, &["models/starleth.toml"]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("robots/mine: not a generated robot crate"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), ["robots"]);
    assert_eq!(listing(&mine), ["Cargo.toml"]);
}

/// A one-function IR (it parses; rendering stops before its functions) of the model `name` at
/// `path` with hash `sha256`.
fn toy_ir(name: &str, path: &str, sha256: &str) -> String {
    let dense = |n: usize| serde_json::json!({"name": "q", "nrow": n, "ncol": 1, "colind": [0, n], "row": (0..n).collect::<Vec<_>>()});
    serde_json::json!({
        "format": "quadbal-ir",
        "version": 3,
        "model": {"name": name, "path": path, "sha256": sha256},
        "generator": {"casadi": "3.8.2"},
        "dims": {"nq": 18, "nv": 18, "n_base": 6, "n_legs": 4, "joints_per_leg": 3},
        "legs": [{"name": "LF", "doc": ""}, {"name": "RF", "doc": ""}, {"name": "LH", "doc": ""}, {"name": "RH", "doc": ""}],
        "joints": [{"name": "HAA", "doc": ""}, {"name": "HFE", "doc": ""}, {"name": "KFE", "doc": ""}],
        "op_names": {"1": "OP_INPUT", "2": "OP_OUTPUT", "3": "OP_CONST", "4": "OP_SIN", "5": "OP_MUL"},
        "functions": [{
            "name": "gravity", "module": "dynamics", "doc": "toy", "kind": "gravity", "contact_set": null,
            "inputs": [dense(18)],
            "outputs": [{"name": "g", "nrow": 18, "ncol": 1, "colind": [0, 1], "row": [0]}],
            "n_instructions": 5,
            "instruction_id": [1, 4, 3, 5, 2],
            "instruction_input": [[0, 0], [0], [], [0, 1], [1]],
            "instruction_output": [[0], [0], [1], [1], [0, 0]],
            "instruction_constant": [0.0, 0.0, 2.5, 0.0, 0.0]
        }]
    })
    .to_string()
}

#[test]
fn render_refuses_a_model_file_that_is_not_the_one_the_ir_was_derived_from() {
    let dir = scratch("render-other-model");
    let ir = dir.join("ir.json");
    std::fs::write(&ir, toy_ir("starleth", "models/starleth.toml", "00")).unwrap();
    let out = dir.join("robots/starleth");
    // `--model` defaults to the IR's path; given, it is checked the same way.
    for model in [None, Some("models/starleth.toml")] {
        let mut args = vec![
            "render",
            "--ir",
            ir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(model.iter().flat_map(|m| ["--model", *m]));
        let r = run(&args);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains("is not the file the IR was derived from"),
            "{stderr}"
        );
        assert_eq!(listing(&dir), ["ir.json"]);
    }
}

#[test]
fn render_refuses_a_robot_named_like_the_shared_crate() {
    let dir = scratch("render-types");
    let model = dir.join("types.toml");
    std::fs::write(
        &model,
        GOOD.replacen("name = \"starleth\"", "name = \"types\"", 1),
    )
    .unwrap();
    let sha = quadbal_codegen::IndexedRobot::from_model_file(&model)
        .unwrap()
        .sha256;
    let ir = dir.join("ir.json");
    std::fs::write(&ir, toy_ir("types", model.to_str().unwrap(), &sha)).unwrap();
    let out = dir.join("robots/types");
    let r = run(&[
        "render",
        "--ir",
        ir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("a robot may not be named `types`"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), ["ir.json", "types.toml"]);
}
