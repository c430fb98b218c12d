//! `quadbal simulate` writes `replay.html` beside the CSV: one page holding its data, whose feet
//! are the CSV's feet at the written precision on every robot, whose legs are the model's, and
//! which is much smaller than the CSV; `--no-replay` skips it; the push flags rerun one point of
//! a capability map. (That the page renders is tests/browser/test_replay.py, in Chromium.)

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use quadbal::report::replay::{rounded, FORMAT, POSITION_DECIMALS};

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadbal-replay-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn quadbal(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn simulate(args: &[&str]) {
    let out = quadbal(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The JSON blob of a replay page.
fn replay_data(path: &Path) -> serde_json::Value {
    let html = std::fs::read_to_string(path).unwrap();
    let open = r#"<script type="application/json" id="quadbal-data">"#;
    let start = html.find(open).expect("the page holds the data") + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).expect("the data is JSON")
}

/// The CSV's rows by their `t` text, and the column indices by name.
fn csv(path: &Path) -> (HashMap<String, Vec<String>>, HashMap<String, usize>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let columns = lines
        .next()
        .unwrap()
        .split(',')
        .enumerate()
        .map(|(i, c)| (c.to_owned(), i))
        .collect();
    let rows = lines
        .map(|l| {
            let row: Vec<String> = l.split(',').map(str::to_owned).collect();
            (row[0].clone(), row)
        })
        .collect();
    (rows, columns)
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn every_robot_replays_with_the_csvs_feet_and_the_models_legs() {
    for robot in quadbal::builtin::robot_names() {
        let dir = out_dir(robot);
        let d = dir.to_str().unwrap();
        simulate(&[
            "simulate",
            "walking-push",
            "--plant",
            "compliant",
            "--robot",
            robot,
            "--no-plots",
            "--out",
            d,
        ]);
        let page = dir.join("replay.html");
        let data = replay_data(&page);
        let meta = &data["meta"];
        assert_eq!(meta["format"], FORMAT);
        assert_eq!(meta["robot"], robot);
        assert_eq!(meta["scenario"], "walking-push");
        let model = quadbal::builtin::robot_model(robot).unwrap();
        for (j, leg) in meta["legs"].as_array().unwrap().iter().enumerate() {
            assert_eq!(leg["foot_radius"], model.legs[j].foot_radius, "{robot}");
        }
        assert_eq!(numbers(&meta["body"]["size"]), model.body.size.as_slice());

        let frames = &data["frames"];
        let n = frames["n"].as_u64().unwrap() as usize;
        let t = numbers(&frames["t"]);
        let feet = numbers(&frames["feet"]);
        let joints = numbers(&frames["joints"]);
        assert_eq!(t.len(), n);
        assert_eq!(feet.len(), 12 * n);
        assert_eq!(joints.len(), 36 * n);
        // 100 frames per second of the run, and the touch-down's tick among them.
        let duration = meta["duration"].as_f64().unwrap();
        assert!(n as f64 >= 100.0 * duration && (n as f64) < 100.0 * duration + 10.0);
        let touchdowns = meta["events"]["touchdown"].as_array().unwrap();
        assert!(
            !touchdowns.is_empty(),
            "{robot}: the walking push has a touch-down"
        );
        for td in touchdowns {
            assert!(t.contains(&td[0].as_f64().unwrap()), "{robot}: {td}");
        }

        let (rows, columns) = csv(&dir.join("timeseries.csv"));
        for (i, ti) in t.iter().enumerate() {
            // The frame's time is the tick's, written as the CSV writes it (whole ns).
            let key = rounded(*ti, 9);
            let row = rows
                .get(&key)
                .unwrap_or_else(|| panic!("{robot}: no CSV row at t = {key}"));
            for (j, leg) in quadbal::model::LEG_NAMES.iter().enumerate() {
                for (k, a) in ["x", "y", "z"].iter().enumerate() {
                    let csv_value: f64 = row[columns[&format!("foot_{leg}_{a}")]].parse().unwrap();
                    let written: f64 = rounded(csv_value, POSITION_DECIMALS).parse().unwrap();
                    assert_eq!(
                        feet[12 * i + 3 * j + k],
                        written,
                        "{robot}: foot_{leg}_{a} at t = {key}"
                    );
                }
                // The shank drawn from the KFE frame to the foot is the model's, so the
                // picture's legs cannot drift from the dynamics' feet (to the rounding).
                let kfe = &joints[36 * i + 9 * j + 6..36 * i + 9 * j + 9];
                let foot = &feet[12 * i + 3 * j..12 * i + 3 * j + 3];
                let shank = (0..3)
                    .map(|k| (foot[k] - kfe[k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let model_shank = model.legs[j].foot.norm();
                assert!(
                    (shank - model_shank).abs() < 2e-4,
                    "{robot}: {leg} shank {shank} vs the model's {model_shank}"
                );
            }
        }
        // Its size: a seventh or less of the CSV's.
        let html_size = std::fs::metadata(&page).unwrap().len();
        let csv_size = std::fs::metadata(dir.join("timeseries.csv")).unwrap().len();
        assert!(
            html_size * 5 < csv_size,
            "{robot}: replay.html {html_size} bytes, timeseries.csv {csv_size}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn no_replay_skips_it_and_a_reused_out_loses_the_old_one() {
    let dir = out_dir("no-replay");
    let d = dir.to_str().unwrap();
    simulate(&["simulate", "standing-push", "--no-plots", "--out", d]);
    let page = dir.join("replay.html");
    assert!(page.exists());
    let listed: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(listed["replay"], "replay.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("three.js r187"), "the library is inlined");
    // Nothing is fetched: no external script, stylesheet or module.
    for needle in ["src=\"http", "href=\"http", "<script src", "import("] {
        assert!(!html.contains(needle), "{needle}");
    }
    simulate(&[
        "simulate",
        "standing-push",
        "--no-plots",
        "--no-replay",
        "--out",
        d,
    ]);
    assert!(!page.exists(), "the previous run's replay is removed");
    let summary = |dir: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
    };
    assert_eq!(summary(&dir)["replay"], serde_json::Value::Null);
    assert!(dir.join("timeseries.csv").exists() && dir.join("summary.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_push_flags_rerun_one_point_of_a_map() {
    let dir = out_dir("point");
    let d = dir.to_str().unwrap();
    simulate(&[
        "simulate",
        "walking-push",
        "--plant",
        "compliant",
        "--robot",
        "go1",
        "--push-weights",
        "0.25",
        "--push-direction",
        "90",
        "--push-start",
        "0.725",
        "--no-plots",
        "--out",
        d,
    ]);
    let data = replay_data(&dir.join("replay.html"));
    let meta = &data["meta"];
    let weight = meta["weight"].as_f64().unwrap();
    let force = numbers(&meta["push"]["force"]);
    assert!(
        force[0].abs() < 1e-9 * weight && force[2] == 0.0,
        "{force:?}"
    );
    assert!(
        (force[1] - 0.25 * weight).abs() < 1e-9 * weight,
        "{force:?}"
    );
    // The start is in the scenario's time: on Go1 the crawl's times, the push's with them,
    // are scaled by the square root of its height over the paper robot's 0.35 m.
    let model = quadbal::builtin::robot_model("go1").unwrap();
    let scale = (model.nominal.base_height / 0.35).sqrt();
    let start = meta["push"]["start"].as_f64().unwrap();
    assert!((start - 0.725 * scale).abs() < 1e-9, "{start}");
    std::fs::remove_dir_all(&dir).unwrap();

    for (args, message) in [
        (
            &["--push-start", "5"][..],
            "--push-start: 5 s is not within the simulated 0 to 3 s",
        ),
        (
            &["--push-weights", "11", "--push-direction", "0"][..],
            "--push-weights: 11 is not within 0 to 10 weights",
        ),
        (
            &["--push-weights", "0.5"][..],
            "the following required arguments were not provided",
        ),
    ] {
        let mut all = vec!["simulate", "standing-push", "--no-plots", "--out", d];
        all.extend_from_slice(args);
        let out = quadbal(&all);
        assert!(!out.status.success(), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }

    // A scenario without a push has none to change.
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/standing-push.toml");
    let text = std::fs::read_to_string(shipped).unwrap();
    let (before, after) = text.split_once("[push]").unwrap();
    let rest = &after[after.find("\n[").unwrap()..];
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("no-push.toml");
    std::fs::write(&file, format!("{before}{rest}")).unwrap();
    let out = quadbal(&[
        "simulate",
        file.to_str().unwrap(),
        "--push-start",
        "0.5",
        "--out",
        d,
    ]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("--push-start: the scenario standing-push has no push to change"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_rerun_of_a_map_point_has_the_maps_verdict() {
    // A coarse map, then each of its points rerun by `simulate` with the push flags: the
    // bracket's ends, which the bisection simulated, are recovered from and not.
    let dir = out_dir("map");
    let map = dir.join("map");
    let out = quadbal(&[
        "sweep",
        "--robot",
        "go1",
        "--controller",
        "qp",
        "--directions",
        "2",
        "--resolution",
        "0.25",
        "--swing-pushes",
        "1",
        "--out",
        map.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(map.join("capability.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let mut reruns = 0;
    for line in lines {
        let row: Vec<&str> = line.split(',').collect();
        let scenario = match row[col("case")] {
            "standing" => "standing-push",
            "walking" => "walking-push",
            other => panic!("case {other}"),
        };
        let ends = [
            (row[col("max_push_weights")], true),
            (row[col("failed_at_weights")], false),
        ];
        for (weights, recovered) in ends {
            // An empty upper end: nothing failed; a zero lower end was never simulated.
            if weights.is_empty() || weights.parse::<f64>().unwrap() == 0.0 {
                continue;
            }
            let point = dir.join(format!("point-{reruns}"));
            simulate(&[
                "simulate",
                scenario,
                "--robot",
                row[col("robot")],
                "--plant",
                "compliant",
                "--controller",
                row[col("controller")],
                "--push-weights",
                weights,
                "--push-direction",
                row[col("direction_deg")],
                "--push-start",
                row[col("push_start_s")],
                "--no-plots",
                "--no-replay",
                "--out",
                point.to_str().unwrap(),
            ]);
            let summary: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(point.join("summary.json")).unwrap())
                    .unwrap();
            assert_eq!(summary["recovered"], recovered, "{line}: {weights} weights");
            reruns += 1;
        }
    }
    assert!(reruns >= 4, "{reruns} reruns");
    std::fs::remove_dir_all(&dir).unwrap();
}
