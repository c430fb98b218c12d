//! `quadbal simulate --out`: a reused directory holds only the new run's outputs (the previous
//! run's plots are removed by name, other files kept); a regular file is refused by name.

use std::path::PathBuf;
use std::process::Command;

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadbal-out-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&dir);
    dir
}

fn quadbal(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn pngs(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    v.sort();
    v
}

#[test]
fn reusing_out_removes_the_previous_runs_outputs_only() {
    let dir = out_dir("reuse");
    let d = dir.to_str().unwrap();
    let first = quadbal(&["simulate", "walking-push", "--out", d]);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    assert!(dir.join("swing_tip.png").exists());
    // Files of the user's, one of them a PNG: quadbal removes only the names it writes.
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    std::fs::write(dir.join("mine.png"), "mine").unwrap();

    // A standing run has no swing plots.
    let second = quadbal(&["simulate", "standing-push", "--out", d]);
    assert!(
        second.status.success(),
        "{}",
        String::from_utf8_lossy(&second.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let mut listed: Vec<String> = summary["plots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_owned())
        .collect();
    listed.push("mine.png".to_owned());
    listed.sort();
    assert_eq!(pngs(&dir), listed);
    assert!(!dir.join("swing_tip.png").exists());

    // Without plots, none are left.
    let third = quadbal(&["simulate", "standing-push", "--no-plots", "--out", d]);
    assert!(
        third.status.success(),
        "{}",
        String::from_utf8_lossy(&third.stderr)
    );
    assert_eq!(pngs(&dir), vec!["mine.png".to_owned()]);
    assert!(dir.join("timeseries.csv").exists() && dir.join("summary.json").exists());
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn out_pointing_at_a_file_is_refused_by_name() {
    let file = out_dir("file");
    std::fs::write(&file, "not a directory").unwrap();
    let f = file.to_str().unwrap();
    let out = quadbal(&["simulate", "standing-push", "--no-plots", "--out", f]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(&format!("--out {f}: is a file, not a directory")),
        "{stderr}"
    );
    assert!(!stderr.contains("os error"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a directory");
    std::fs::remove_file(&file).unwrap();
}

/// `--friction-margin` and `--no-torque-limits` reach the run (its summary's friction bound and
/// the paper's faster settling), and a bad margin is refused naming the field.
#[test]
fn friction_margin_and_torque_limits_are_flags_of_simulate() {
    let dir = out_dir("settings");
    let d = dir.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "standing-push",
            "--out",
            d,
            "--no-plots",
            "--no-replay",
        ];
        args.extend_from_slice(extra);
        let out = quadbal(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap()
    };
    let defaults = run(&[]);
    let paper = run(&["--friction-margin", "0", "--no-torque-limits"]);
    let bound = |j: &serde_json::Value| j["controller_friction_bound"].as_f64().unwrap();
    assert!((bound(&defaults) - 0.25 * 0.9 / 2f64.sqrt()).abs() < 1e-15);
    assert!((bound(&paper) - 0.25 / 2f64.sqrt()).abs() < 1e-15);
    let settle = |j: &serde_json::Value| j["settle_time_s"].as_f64().unwrap();
    assert!(settle(&paper) < settle(&defaults), "{paper} {defaults}");
    let bad = quadbal(&[
        "simulate",
        "standing-push",
        "--out",
        d,
        "--friction-margin",
        "1.5",
    ]);
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("--friction-margin: must be in [0, 1) (is 1.5)"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
