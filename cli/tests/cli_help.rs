//! `--help` lists the values of `--controller` (and, for `simulate`, `--plant`) with what each
//! is, and `-h` lists them in one line.

use std::process::Command;

fn help(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .args(args)
        .output()
        .expect("the binary runs");
    assert!(out.status.success(), "{args:?}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn help_lists_the_controllers() {
    for command in ["simulate", "solve", "sweep"] {
        let long = help(&[command, "--help"]);
        for value in ["- qp:", "- pseudo-inverse:"] {
            assert!(
                long.contains(value),
                "{command} --help lacks `{value}`:\n{long}"
            );
        }
        let short = help(&[command, "-h"]);
        assert!(
            short.contains("[possible values: qp, pseudo-inverse]"),
            "{command} -h:\n{short}"
        );
    }
}

#[test]
fn a_value_not_listed_is_rejected_with_the_list() {
    let out = Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .args(["solve", "--controller", "lqr"])
        .output()
        .expect("the binary runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("invalid value 'lqr'"), "{err}");
    assert!(
        err.contains("[possible values: qp, pseudo-inverse]"),
        "{err}"
    );
}

#[test]
fn simulate_help_lists_the_plants() {
    let long = help(&["simulate", "--help"]);
    for value in ["- rigid:", "- compliant:"] {
        assert!(
            long.contains(value),
            "simulate --help lacks `{value}`:\n{long}"
        );
    }
    let short = help(&["simulate", "-h"]);
    assert!(
        short.contains("[possible values: rigid, compliant]"),
        "simulate -h:\n{short}"
    );
}
