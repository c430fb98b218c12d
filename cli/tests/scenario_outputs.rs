//! `quadbal simulate`: the files it writes (timeseries.csv, summary.json, the plots), its
//! errors, and determinism (the same scenario twice gives the same samples).

use std::path::PathBuf;
use std::process::Command;

use quadbal::scenario::{run, PlantKind, Scenario};

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadbal-scenario-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn quadbal(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A palette PNG of a plot (not blank, not bloated); its size in pixels.
fn is_png(path: &std::path::Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(bytes.as_slice())
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let info = reader.info();
    let (w, h) = (info.width, info.height);
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Indexed, png::BitDepth::Eight),
        "{}",
        path.display()
    );
    let colours = info.palette.as_ref().map_or(0, |p| p.len() / 3);
    let mut pixels = vec![0; reader.output_buffer_size()];
    reader.next_frame(&mut pixels).unwrap();
    // Drawn on: most pixels are the background, many are not.
    let background = pixels.iter().filter(|&&i| i == pixels[0]).count();
    let drawn = pixels.len() - background;
    assert!(
        colours > 16 && drawn > pixels.len() / 20,
        "{}: {colours} colours, {drawn} of {} pixels drawn",
        path.display(),
        pixels.len()
    );
    assert!(
        bytes.len() < 150_000,
        "{}: {} bytes",
        path.display(),
        bytes.len()
    );
    (w, h)
}

#[test]
fn simulate_writes_the_time_series_the_summary_and_the_plots() {
    let dir = out_dir("walking");
    let out = quadbal(&[
        "simulate",
        "walking-push",
        "--plant",
        "compliant",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("walking-push (starleth) on compliant with qp: recovered"),
        "{stdout}"
    );

    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "t",
        "q_x",
        "q_pitch",
        "v_RH_KFE",
        "qd_y",
        "tau_LF_HAA",
        "F_LF_z",
        "Fcmd_RH_x",
        "cop_x",
        "cop_margin",
        "qdd_des_x",
        "qdd_adm_LF_KFE",
        "target_LF_z",
        "tip_acc_adm_LF_z",
        "qp_status",
        "qp_solve_us",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 3000);
    let status = header.iter().position(|c| *c == "qp_status").unwrap();
    assert!(rows.iter().all(|r| r.split(',').count() == header.len()));
    assert!(rows
        .iter()
        .all(|r| r.split(',').nth(status) == Some("solved")));
    // The swing target exists while LF swings only.
    let target = header.iter().position(|c| *c == "target_LF_z").unwrap();
    assert_eq!(rows[100].split(',').nth(target), Some(""));
    assert_ne!(rows[700].split(',').nth(target), Some(""));

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for key in [
        "recovered",
        "settle_time_s",
        "max_position_error_m",
        "max_angle_error_rad",
        "max_friction_ratio",
        "min_normal_force_n",
        "min_cop_margin_m",
        "max_foot_slip_m",
        "lift_off",
        "realtime_factor",
    ] {
        assert!(summary.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(summary["recovered"], true);
    assert_eq!(summary["lift_off"], false);
    for p in ["median", "p99", "max"] {
        assert!(summary["qp_solve_us"][p].as_f64().unwrap() > 0.0);
    }
    let plots: Vec<String> = summary["plots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().unwrap().to_owned())
        .collect();
    for name in [
        "body_pose.png",
        "accelerations.png",
        "joint_torques.png",
        "contact_forces.png",
        "cop.png",
        "swing_tip.png",
        "swing_accelerations.png",
    ] {
        assert!(plots.iter().any(|p| p == name), "{name} not listed");
        let (w, h) = is_png(&dir.join(name));
        assert!(w >= 600 && h >= 300, "{name}: {w}x{h}");
    }
    // Nothing temporary is left behind.
    for entry in std::fs::read_dir(&dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "left {name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn standing_scenarios_have_no_swing_plots_and_a_scenario_file_path_works() {
    let dir = out_dir("standing");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/standing-push.toml"
    );
    let out = quadbal(&[
        "simulate",
        path,
        "--controller",
        "pseudo-inverse",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.contains("standing-push (starleth) on rigid with pseudo-inverse: NOT recovered"),
        "{stdout}"
    );
    assert!(dir.join("cop.png").is_file());
    assert!(!dir.join("swing_tip.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_are_errors() {
    let dir = out_dir("bad");
    let out = quadbal(&[
        "simulate",
        "no-such-scenario",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no scenario `no-such-scenario`"));
    let out = quadbal(&[
        "simulate",
        "standing-push",
        "--plant",
        "soft",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("soft"));
    assert!(!dir.exists());
}

#[test]
fn the_same_scenario_twice_gives_the_same_samples() {
    let mut s = Scenario::resolve("walking-push").unwrap();
    s.plant = PlantKind::Compliant;
    s.duration = 1.2;
    let (a, b) = (run(&s).unwrap(), run(&s).unwrap());
    assert_eq!(a.samples.len(), 1200);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!((x.q, x.v, x.tau), (y.q, y.v, y.tau), "t = {}", x.t);
        assert_eq!(
            (x.force, x.force_cmd),
            (y.force, y.force_cmd),
            "t = {}",
            x.t
        );
        assert_eq!(x.contacts, y.contacts);
    }
    let strip = |csv: String| -> Vec<String> {
        csv.lines()
            .map(|l| l.rsplit_once(',').unwrap().0.to_owned())
            .collect()
    };
    let csv = |r: &quadbal::scenario::Run| quadbal::report::timeseries::to_csv(&r.samples);
    assert_eq!(
        strip(csv(&a)),
        strip(csv(&b)),
        "CSV differs beyond the timing column"
    );
}
