//! `quadbal dynamics`: JSON of the documented shape, the same numbers from both
//! implementations, and clear errors for bad input.

use std::process::Command;

use serde_json::Value;

const Q: &str = "0.01,-0.02,0.35,0.1,0.05,-0.03,0,0.6,-1.2,0,0.6,-1.2,0,0.6,-1.2,0,0.6,-1.2";
const V: &str = "0.1,0,0,0.2,0,0,0.3,0,0,0,0,0,0,0,0.5,0,0,0";
const GO1: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/go1.toml");

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .arg("dynamics")
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn shape(v: &Value) -> (usize, usize) {
    let rows = v.as_array().expect("an array of rows");
    (rows.len(), rows[0].as_array().map_or(0, Vec::len))
}

#[test]
fn prints_every_term_with_its_shape() {
    let (ok, out, err) = run(&["--q", Q, "--v", V, "--stance", "RF,LH,RH"]);
    assert!(ok, "{err}");
    let j: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(shape(&j["M"]), (18, 18));
    assert_eq!(j["h"].as_array().unwrap().len(), 18);
    assert_eq!(j["G"].as_array().unwrap().len(), 18);
    assert_eq!(shape(&j["foot_positions"]), (4, 3));
    assert_eq!(shape(&j["J"]), (9, 18));
    assert_eq!(shape(&j["chi"]), (18, 9));
    assert_eq!(j["chidot_v"].as_array().unwrap().len(), 18);
    assert_eq!(j["stance"], "RF,LH,RH");
}

#[test]
fn generated_and_numeric_agree() {
    let (ok, gen, err) = run(&["--q", Q, "--v", V]);
    assert!(ok, "{err}");
    let (ok, num, err) = run(&["--q", Q, "--v", V, "--numeric"]);
    assert!(ok, "{err}");
    let (gen, num): (Value, Value) = (
        serde_json::from_str(&gen).unwrap(),
        serde_json::from_str(&num).unwrap(),
    );
    for key in ["M", "h", "G", "foot_positions", "J", "chi", "chidot_v"] {
        let flat = |v: &Value| -> Vec<f64> {
            let mut out = Vec::new();
            let mut stack = vec![v.clone()];
            while let Some(x) = stack.pop() {
                match x {
                    Value::Array(a) => stack.extend(a),
                    Value::Number(n) => out.push(n.as_f64().unwrap()),
                    _ => panic!("non-number in {key}"),
                }
            }
            out
        };
        let (a, b) = (flat(&gen[key]), flat(&num[key]));
        assert_eq!(a.len(), b.len());
        let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let diff = a
            .iter()
            .zip(&b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(diff / scale < 1e-9, "{key}: {diff:e}");
    }
}

/// Without --q and --v, as `quadbal solve`: the model's nominal stance at rest.
#[test]
fn the_state_defaults_to_the_nominal_stance_at_rest() {
    let join = |x: &[f64]| x.iter().map(f64::to_string).collect::<Vec<_>>().join(",");
    let zeros = join(&[0.0; 18]);
    for (args, model) in [
        (vec![], quadbal::builtin::model()),
        (
            vec!["--model", GO1],
            quadbal::Model::from_file(GO1).unwrap(),
        ),
    ] {
        let nominal = join(model.nominal_configuration().as_slice());
        let (ok, default, err) = run(&args);
        assert!(ok, "{args:?}: {err}");
        let mut explicit = args.clone();
        explicit.extend(["--q", &nominal, "--v", &zeros]);
        let (ok, given, err) = run(&explicit);
        assert!(ok, "{err}");
        assert_eq!(default, given, "{args:?}");
        // Only the velocity given: the configuration is still the nominal one.
        let mut v_only = args.clone();
        v_only.extend(["--v", V]);
        let (ok, out, err) = run(&v_only);
        assert!(ok, "{err}");
        let mut both = args.clone();
        both.extend(["--q", &nominal, "--v", V]);
        assert_eq!(out, run(&both).1, "{args:?}");
    }
}

#[test]
fn bad_input_gets_a_clear_error() {
    let short = &Q[..Q.rfind(',').unwrap()];
    for (args, expected) in [
        (
            vec!["--q", short, "--v", V],
            "--q: expected 18 comma-separated numbers, got 17",
        ),
        (
            vec![
                "--q",
                Q,
                "--v",
                "1,2,x,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18",
            ],
            "--v: item 3 (`x`) is not a number",
        ),
        (
            vec!["--q", Q, "--v", V, "--stance", "LF,XX"],
            "unknown leg `XX`",
        ),
        (
            vec!["--q", Q, "--v", V, "--model", "models/nope.toml"],
            "models/nope.toml",
        ),
    ] {
        let (ok, out, err) = run(&args);
        assert!(!ok, "{args:?} must fail");
        assert!(out.is_empty(), "nothing on stdout on error: {out}");
        assert!(err.contains(expected), "`{err}` lacks `{expected}`");
    }
}

#[test]
fn a_straight_stance_knee_is_refused_not_divided_by() {
    let straight = "0.01,-0.02,0.35,0.1,0.05,-0.03,0,0,0,0,0.6,-1.2,0,0.6,-1.2,0,0.6,-1.2";
    let (ok, _, err) = run(&["--q", straight, "--v", V, "--stance", "LF,RF"]);
    assert!(!ok);
    assert!(err.contains("stance leg LF is singular"), "{err}");
}

#[test]
fn a_closed_output_pipe_is_not_a_crash() {
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .args(["dynamics", "--q", Q, "--v", V])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before the output is written
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

fn states_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("quadbal-states-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn many_states_from_a_file_equal_one_call_each() {
    let other_v = format!("0.7{}", &V[3..]);
    let path = states_file("two.csv", &format!("{Q},{V}\n\n{Q},{other_v}\n"));
    let (ok, out, err) = run(&["--model", GO1, "--states", path.to_str().unwrap()]);
    assert!(ok, "{err}");
    let batch: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(batch.as_array().unwrap().len(), 2);
    for (i, v) in [V, other_v.as_str()].iter().enumerate() {
        let (ok, one, err) = run(&["--model", GO1, "--q", Q, "--v", v]);
        assert!(ok, "{err}");
        let one: Value = serde_json::from_str(&one).unwrap();
        assert_eq!(batch[i], one, "state {i}");
    }
}

#[test]
fn a_bad_states_file_names_the_line() {
    for (text, shown) in [
        (
            format!("{Q},{V}\n{Q}\n"),
            "line 2: 18 numbers, a state is 36 (q then v)",
        ),
        (format!("{Q},{}\n", V.replacen('0', "x", 1)), "line 1: --v"),
    ] {
        let path = states_file("bad.csv", &text);
        let (ok, _, err) = run(&["--states", path.to_str().unwrap()]);
        assert!(!ok);
        assert!(
            err.contains(&format!("--states {}: {shown}", path.display())),
            "{err}"
        );
    }
    let (ok, _, err) = run(&["--states", "no/such/file.csv"]);
    assert!(!ok && err.contains("--states no/such/file.csv: "), "{err}");
    let (ok, _, err) = run(&["--states", "x.csv", "--q", Q]);
    assert!(!ok && err.contains("cannot be used with"), "{err}");
}
