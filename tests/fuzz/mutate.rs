//! Seeded mutation fuzzing of TOML input text, shared by the fuzz tests of the library
//! (`tests/fuzz/scenario.rs`, `tests/fuzz/model.rs`) and the CLI
//! (`cli/tests/fuzz_cli.rs`): proptest generates a few mutations (a number replaced by an
//! extreme one or scaled, a line dropped or doubled, a key renamed, a byte changed) and applies
//! them to a shipped file.
//!
//! The run is seeded (`QUADBAL_FUZZ_SEED`, default 15) and its size set by
//! `QUADBAL_FUZZ_CASES` (each test has its default), so that a failure reproduces and a longer
//! run is one variable away. Failures are not persisted to files.

#![allow(dead_code)]

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Numbers that broke, or could break, a validator: extremes, float edges, off-by-a-sign.
pub const EXTREMES: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1",
    "0.43",
    "1e-300",
    "-1e-300",
    "1e-9",
    "1e-7",
    "1e-4",
    "1000",
    "1e7",
    "1e9",
    "1e154",
    "1e155",
    "1e200",
    "1e300",
    "-1e300",
    "1.7976931348623157e308",
    "5e-324",
    "nan",
    "inf",
    "-inf",
    "1000000000000",
    "\"x\"",
    "true",
    "[]",
    "[1.0, 2.0]",
];

/// One edit of the text.
#[derive(Debug, Clone)]
pub enum Mutation {
    /// The `k`-th number of line `line` replaced by `value`.
    Number {
        line: Index,
        k: Index,
        value: String,
    },
    /// The `k`-th number of line `line` multiplied by 10^`exp`.
    Scale { line: Index, k: Index, exp: i32 },
    /// Line `line` removed.
    DropLine(Index),
    /// Line `line` written twice.
    DoubleLine(Index),
    /// The key of line `line` with a character appended.
    RenameKey(Index),
    /// The byte at `at` replaced by `byte`.
    Byte { at: Index, byte: u8 },
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => proptest::sample::select(EXTREMES).prop_map(str::to_owned),
        1 => any::<f64>().prop_map(|x| format!("{x:e}")),
        1 => (-1e3..1e3f64).prop_map(|x| format!("{x}")),
        1 => any::<i64>().prop_map(|x| x.to_string()),
    ]
}

/// One mutation.
pub fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => (any::<Index>(), any::<Index>(), value())
            .prop_map(|(line, k, value)| Mutation::Number { line, k, value }),
        3 => (any::<Index>(), any::<Index>(), -320..320i32)
            .prop_map(|(line, k, exp)| Mutation::Scale { line, k, exp }),
        1 => any::<Index>().prop_map(Mutation::DropLine),
        1 => any::<Index>().prop_map(Mutation::DoubleLine),
        1 => any::<Index>().prop_map(Mutation::RenameKey),
        1 => (any::<Index>(), any::<u8>()).prop_map(|(at, byte)| Mutation::Byte { at, byte }),
    ]
}

/// One to three mutations.
pub fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    proptest::collection::vec(mutation(), 1..=3)
}

/// The byte spans of the numbers in `line` (outside a comment).
fn numbers(line: &str) -> Vec<(usize, usize)> {
    let code = line.split('#').next().unwrap_or("");
    let Some(eq) = code.find('=') else {
        return Vec::new();
    };
    let b = code.as_bytes();
    let mut spans = Vec::new();
    let mut i = eq + 1;
    let mut quoted = false;
    while i < b.len() {
        if b[i] == b'"' {
            quoted = !quoted;
        }
        if quoted {
            i += 1;
            continue;
        }
        let starts = b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len());
        if starts {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b".+-_".contains(&b[i])) {
                i += 1;
            }
            spans.push((s, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// `text` with `m` applied.
pub fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    if lines.is_empty() {
        return text.to_owned();
    }
    let numbered: Vec<usize> = (0..lines.len())
        .filter(|&i| !numbers(&lines[i]).is_empty())
        .collect();
    let edit_number =
        |lines: &mut Vec<String>, line: &Index, k: &Index, f: &dyn Fn(&str) -> String| {
            if numbered.is_empty() {
                return;
            }
            let i = numbered[line.index(numbered.len())];
            let spans = numbers(&lines[i]);
            let (s, e) = spans[k.index(spans.len())];
            let new = f(&lines[i][s..e]);
            lines[i].replace_range(s..e, &new);
        };
    match m {
        Mutation::Number { line, k, value } => {
            edit_number(&mut lines, line, k, &|_| value.clone());
        }
        Mutation::Scale { line, k, exp } => {
            edit_number(&mut lines, line, k, &|old| match old.parse::<f64>() {
                Ok(x) => format!("{:e}", x * 10f64.powi(*exp)),
                Err(_) => old.to_owned(),
            });
        }
        Mutation::DropLine(i) => {
            lines.remove(i.index(lines.len()));
        }
        Mutation::DoubleLine(i) => {
            let i = i.index(lines.len());
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        Mutation::RenameKey(i) => {
            let i = i.index(lines.len());
            if let Some(eq) = lines[i].find('=') {
                let key_end = lines[i][..eq].trim_end().len();
                lines[i].insert(key_end, 'x');
            }
        }
        Mutation::Byte { at, byte } => {
            let mut bytes = lines.join("\n").into_bytes();
            let i = at.index(bytes.len());
            bytes[i] = *byte;
            return String::from_utf8_lossy(&bytes).into_owned();
        }
    }
    lines.join("\n") + "\n"
}

/// `text` with every mutation of `ms` applied in order.
pub fn apply_all(text: &str, ms: &[Mutation]) -> String {
    ms.iter().fold(text.to_owned(), |t, m| apply(&t, m))
}

/// `key = old` replaced by `key = new` on the first line whose key is `key` (a regression
/// case: a shipped file plus one change). Panics if there is no such line.
pub fn set(text: &str, key: &str, new: &str) -> String {
    let mut done = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            let k = l.split('=').next().unwrap_or("").trim();
            if !done && l.contains('=') && k == key {
                done = true;
                format!("{key} = {new}")
            } else {
                l.to_owned()
            }
        })
        .collect();
    assert!(done, "no line `{key} = ...`");
    out.join("\n") + "\n"
}

/// `text` with `key = value` added after the line `[table]` (the table must exist).
pub fn add(text: &str, table: &str, key: &str, value: &str) -> String {
    let header = format!("[{table}]");
    assert!(text.lines().any(|l| l.trim() == header), "no {header}");
    text.lines()
        .flat_map(|l| {
            if l.trim() == header {
                vec![l.to_owned(), format!("{key} = {value}")]
            } else {
                vec![l.to_owned()]
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// The number of cases: `QUADBAL_FUZZ_CASES`, or `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("QUADBAL_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// A runner of `cases` cases seeded by `QUADBAL_FUZZ_SEED` (default 15) and `salt` (one
/// stream per test), that does not shrink for long nor write failure files.
pub fn runner(cases: u32, salt: u8) -> TestRunner {
    let seed: u64 = std::env::var("QUADBAL_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    let mut bytes = [salt; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 64,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
}

/// Whether an error message names the file and where in it the input is wrong: a field
/// (`<path>: field `...``, `<path>: missing field `...``) or, for a file that is not TOML, the
/// line (`<path>: TOML syntax error at line N, column M: ...`).
pub fn names_file_and_place(message: &str, path: &str) -> bool {
    let Some(rest) = message
        .strip_prefix(path)
        .and_then(|r| r.strip_prefix(": "))
    else {
        return false;
    };
    rest.starts_with("field `")
        || rest.starts_with("missing field `")
        || rest.starts_with("TOML syntax error at line ")
}
