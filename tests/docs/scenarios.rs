//! `docs/scenarios.md` documents exactly the keys the scenario parser accepts (each table's list
//! is read from the parser's own error for an unknown key), every value of the named choices, and
//! its examples parse.

use std::collections::BTreeSet;

use quadbal::scenario::Scenario;

const DOC: &str = include_str!("../../docs/scenarios.md");

/// A file with every table; `{table}` is replaced by the lines inserted into that table.
const FULL: &str = r#"
#top
duration = 3.0
control_rate = 1000.0
controller = "qp"
plant = "rigid"

[physics]
#physics
rigid_substep = 0.001

[push]
#push
force = [200.0, 0.0, 0.0]
start = 0.5
duration = 0.1

[gait]
#gait
kind = "crawl"
sequence = ["LF"]
start = 0.0
shift_duration = 0.4
swing_duration = 0.6
step = [0.08, 0.0]
step_height = 0.05
body_margin = 0.05

[recovery]
#recovery

[controller_settings]
#controller_settings

[ground]
#ground

[perturbation]
#perturbation

[sensors]
#sensors
"#;

/// The backquoted words of `text` after its first "expected".
fn expected(text: &str) -> BTreeSet<String> {
    let tail = text
        .split_once("expected")
        .unwrap_or_else(|| panic!("no list in `{text}`"))
        .1;
    tail.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

/// The error of `FULL` with `line` added to `table`.
fn error_with(table: &str, line: &str) -> String {
    let mark = format!("#{table}\n");
    assert!(FULL.contains(&mark), "{table}");
    let text = FULL.replace(&mark, &format!("{line}\n"));
    match Scenario::from_toml_str(&text, "probe.toml") {
        Ok(_) => panic!("`{line}` in [{table}] was accepted"),
        Err(e) => e.to_string(),
    }
}

/// The keys the parser accepts in `table`: the list its error names for an unknown key.
fn accepted(table: &str) -> BTreeSet<String> {
    expected(&error_with(table, "zzz_not_a_key = 1"))
}

/// The keys in the first column of the tables of the doc's section `heading`.
fn documented(heading: &str) -> BTreeSet<String> {
    let start = DOC
        .find(&format!("\n## {heading}\n"))
        .unwrap_or_else(|| panic!("no section `## {heading}`"));
    let body = &DOC[start + heading.len() + 5..];
    let body = &body[..body.find("\n## ").unwrap_or(body.len())];
    body.lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split_once("` |"))
        .map(|(key, _)| key.to_owned())
        .collect()
}

#[test]
fn every_key_the_parser_accepts_is_documented_and_no_other() {
    for (table, heading) in [
        ("top", "Top level"),
        ("physics", "`[physics]`"),
        ("push", "`[push]`"),
        ("gait", "`[gait]`"),
        ("recovery", "`[recovery]`"),
        ("controller_settings", "`[controller_settings]`"),
        ("ground", "`[ground]`"),
        ("perturbation", "`[perturbation]`"),
        ("sensors", "`[sensors]`"),
    ] {
        let mut keys = accepted(table);
        if table == "controller_settings" {
            // The groups' fields by their dotted paths (`integral.gain`): every field of
            // `Settings`, the one definition the overlay reads.
            let groups: BTreeSet<String> = keys.iter().cloned().collect();
            keys = quadbal::controller::Settings::field_paths()
                .into_iter()
                .collect();
            let tops: BTreeSet<String> = keys
                .iter()
                .map(|k| k.split('.').next().unwrap().to_owned())
                .collect();
            assert_eq!(
                tops, groups,
                "the keys the parser names are the fields' first parts"
            );
        }
        if table == "top" {
            // The tables themselves have sections of their own.
            for t in [
                "physics",
                "push",
                "gait",
                "recovery",
                "controller_settings",
                "ground",
                "perturbation",
                "sensors",
            ] {
                assert!(keys.remove(t), "no table {t} in {keys:?}");
            }
        }
        if table == "gait" {
            // The tag is not in the variant's list.
            keys.insert("kind".into());
        }
        assert!(keys.len() >= 2, "[{table}]: {keys:?}");
        assert_eq!(documented(heading), keys, "section {heading}");
    }
}

#[test]
fn a_standing_gait_takes_no_other_key() {
    let text = FULL.replace(
        "kind = \"crawl\"\nsequence = [\"LF\"]",
        "kind = \"stand\"\nsequence = [\"LF\"]",
    );
    assert!(Scenario::from_toml_str(&text, "probe.toml").is_err());
}

#[test]
fn every_value_of_a_choice_is_documented() {
    for (table, key) in [
        ("top", "controller"),
        ("top", "plant"),
        ("gait", "kind"),
        ("controller_settings", "friction_model"),
    ] {
        // The key set to a value it does not take, in place of its line if it has one.
        let text: String = FULL
            .lines()
            .filter(|l| !l.starts_with(&format!("{key} = ")))
            .map(|l| {
                if l == format!("#{table}") {
                    format!("{key} = \"zzz\"\n")
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let e = Scenario::from_toml_str(&text, "probe.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown variant `zzz`"), "{e}");
        let values = expected(&e);
        assert!(values.len() >= 2, "{key}: {e}");
        let row = DOC
            .lines()
            .find(|l| l.starts_with(&format!("| `{key}` |")))
            .unwrap_or_else(|| panic!("no row for {key}"));
        for v in values {
            assert!(row.contains(&format!("`{v}`")), "{key} = {v}: {row}");
        }
    }
}

#[test]
fn the_examples_parse() {
    let blocks: Vec<&str> = DOC
        .split("```toml\n")
        .skip(1)
        .map(|b| b.split_once("```").unwrap().0)
        .collect();
    assert_eq!(blocks.len(), 2);
    for block in blocks {
        Scenario::from_toml_str(block, "example.toml").unwrap_or_else(|e| panic!("{e}\n{block}"));
    }
}

#[test]
fn the_error_examples_are_what_the_parser_says() {
    let base = include_str!("../../scenarios/standing-push.toml");
    let e = Scenario::from_toml_str(
        &base.replace("force_per_weight = ", "forse = "),
        "my-push.toml",
    )
    .unwrap_err()
    .to_string();
    let line = DOC
        .lines()
        .find(|l| l.contains("field `push.forse`"))
        .unwrap();
    // The same message, up to the line number of the key in that file.
    assert_eq!(
        e.rsplit_once(" (line").unwrap().0,
        line.rsplit_once(" (line").unwrap().0
    );
    let e = Scenario::from_toml_str(&base.replace("start = 0.5", "start = 3.5"), "my-push.toml")
        .unwrap_err()
        .to_string();
    assert!(DOC.contains(&e), "{e}");
}
