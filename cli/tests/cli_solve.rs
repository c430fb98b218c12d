//! `quadbal solve`: one control tick as JSON, and clear errors for bad input.

use std::process::Command;

use serde_json::Value;

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .arg("solve")
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> Value {
    let (ok, out, err) = run(args);
    assert!(ok, "{err}");
    serde_json::from_str(&out).unwrap()
}

fn total_fz(j: &Value) -> f64 {
    j["forces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f[2].as_f64().unwrap())
        .sum()
}

#[test]
fn standing_at_rest_carries_the_weight() {
    for controller in ["qp", "pseudo-inverse"] {
        let j = json(&["--controller", controller]);
        assert_eq!(j["tau"].as_array().unwrap().len(), 12);
        assert_eq!(j["forces"].as_array().unwrap().len(), 4);
        assert!(
            (total_fz(&j) - 50.0 * 9.81).abs() < 1e-6,
            "{controller}: {}",
            total_fz(&j)
        );
        assert!(j["solve_time_us"].as_f64().unwrap() >= 0.0);
    }
    assert_eq!(json(&[])["status"]["kind"], "solved");
}

#[test]
fn three_feet_give_three_forces_and_nine_swing_accelerations() {
    let j = json(&["--stance", "RF,LH,RH"]);
    assert_eq!(j["forces"].as_array().unwrap().len(), 3);
    assert_eq!(j["qdd_ind"].as_array().unwrap().len(), 9);
    assert_eq!(j["stance"], "RF,LH,RH");
}

#[test]
fn a_fast_body_gets_bounded_forces() {
    // 1 m/s sideways: the PD law asks for 10 m/s^2, more than friction allows.
    let v = "0,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0";
    let j = json(&["--v", v]);
    let desired = j["qdd_ind_desired"][1].as_f64().unwrap();
    let admissible = j["qdd_ind"][1].as_f64().unwrap();
    assert!((desired + 10.0).abs() < 1e-9, "{desired}");
    assert!(
        admissible.abs() < desired.abs(),
        "the QP must limit the acceleration"
    );
    let mu_a = 0.25 / 2f64.sqrt();
    for f in j["forces"].as_array().unwrap() {
        let (fx, fy, fz) = (
            f[0].as_f64().unwrap(),
            f[1].as_f64().unwrap(),
            f[2].as_f64().unwrap(),
        );
        assert!(
            fz >= -1e-7 && fx.abs() <= mu_a * fz + 1e-7 && fy.abs() <= mu_a * fz + 1e-7,
            "{f}"
        );
    }
}

#[test]
fn bad_input_gets_a_clear_error() {
    let straight = "0,0,0.42,0,0,0,0,0,0,0,0.6,-1.2,0,0.6,-1.2,0,0.6,-1.2";
    for (args, expected) in [
        (
            vec!["--q", "1,2"],
            "--q: expected 18 comma-separated numbers, got 2",
        ),
        (
            vec!["--v", "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,nan"],
            "--v: item 18 (`nan`) is not finite",
        ),
        (
            vec!["--controller", "lqr"],
            "invalid value 'lqr' for '--controller <CONTROLLER>'\n  [possible values: qp, pseudo-inverse]",
        ),
        (vec!["--stance", "LF,XX"], "unknown leg `XX`"),
        (vec!["--q", straight, "--strict"], "stance leg LF is singular"),
    ] {
        let (ok, out, err) = run(&args);
        assert!(!ok, "{args:?} must fail");
        assert!(out.is_empty(), "nothing on stdout on error: {out}");
        assert!(err.contains(expected), "`{err}` lacks `{expected}`");
    }
}

#[test]
fn a_singular_stance_leg_holds_unless_strict() {
    let straight = "0,0,0.42,0,0,0,0,0,0,0,0.6,-1.2,0,0.6,-1.2,0,0.6,-1.2";
    for controller in ["qp", "pseudo-inverse"] {
        let (ok, out, err) = run(&["--q", straight, "--controller", controller]);
        assert!(ok, "{controller}: {err}");
        let j: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(j["status"]["kind"], "singular_leg_hold", "{out}");
        assert_eq!(j["status"]["leg"], "LF", "{out}");
        let tau = j["tau"].as_array().unwrap();
        assert!(tau.len() == 12 && tau.iter().all(|t| t.as_f64().unwrap().is_finite()));
        // The static forces carry the weight: sum F_z = m g (the paper's robot, 50 kg).
        let fz: f64 = j["forces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f[2].as_f64().unwrap())
            .sum();
        assert!((fz - 50.0 * 9.81).abs() < 1e-6, "{fz}");
    }
}

/// The largest |F_t| / F_z of the tick's forces.
fn friction_ratio(j: &Value) -> f64 {
    j["forces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let f: Vec<f64> = f
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            f[0].hypot(f[1]) / f[2]
        })
        .fold(0.0, f64::max)
}

#[test]
fn friction_and_its_margin_are_options() {
    // A sideways rush: the QP wants more friction than the feet have and takes all it may.
    let v = "0,2,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0";
    let default = friction_ratio(&json(&["--v", v]));
    let paper = friction_ratio(&json(&["--v", v, "--friction-margin", "0"]));
    let low = friction_ratio(&json(&[
        "--v",
        v,
        "--friction",
        "0.2",
        "--friction-margin",
        "0",
    ]));
    // The pyramid's corners touch the cone: per component mu / sqrt(2), the ratio at most mu.
    // The feet move with the body at 2 m/s, so the slip reaction (`slip.speed`, 0.1 m/s by
    // default) halves every foot's bound.
    let slip = 0.5;
    assert!(
        default <= slip * 0.9 * 0.25 + 1e-9 && default > slip * 0.9 * 0.25 / 2f64.sqrt() - 1e-9,
        "{default}"
    );
    assert!(
        paper <= slip * 0.25 + 1e-9 && paper > default,
        "{paper} vs {default}"
    );
    assert!(low <= slip * 0.2 + 1e-9 && low < paper, "{low} vs {paper}");
    let (ok, _, err) = run(&["--friction-margin", "1.5"]);
    assert!(
        !ok && err.contains("--friction-margin: must be in [0, 1)"),
        "{err}"
    );
    let (ok, _, err) = run(&["--friction", "100"]);
    assert!(
        !ok && err.contains("--friction: 100 is more than 10"),
        "{err}"
    );
}

#[test]
fn torque_limits_are_rows_unless_left_out() {
    // Solo12's 2.7 N m joints, the body falling at 5 m/s: stopping it needs more.
    let v = "0,0,-5,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0";
    let max_tau = |j: &Value| {
        j["tau"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t.as_f64().unwrap().abs())
            .fold(0.0, f64::max)
    };
    let limited = max_tau(&json(&["--robot", "solo12", "--v", v]));
    let free = max_tau(&json(&[
        "--robot",
        "solo12",
        "--v",
        v,
        "--no-torque-limits",
    ]));
    assert!(limited <= 2.7 * (1.0 + 1e-9), "{limited}");
    assert!(free > 2.7, "without the rows the QP asks for {free} N m");
}
