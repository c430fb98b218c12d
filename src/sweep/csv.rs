//! The map's CSV: one row per point, in the points' fixed order; and its reading back, for
//! [`merge`](super::merge).
//!
//! Numbers are written with Rust's shortest round-trip formatting, so a row read back and
//! written again is the same text: a merged map is byte-identical to one run. There is no
//! timing column (the wall time is in the JSON record), for the same reason.

use super::points::{Point, SweepPoint};

/// The CSV's header line (without its newline).
pub const HEADER: &str = "robot,weight_n,controller,case,push_start_s,direction_deg,\
max_push_weights,failed_at_weights,max_push_n,failed_at_n,runs";

/// The CSV of `points`.
pub fn to_csv(points: &[SweepPoint]) -> String {
    let mut out = format!("{HEADER}\n");
    for p in points {
        let q = &p.point;
        let or_empty = |x: Option<f64>| x.map_or(String::new(), |x| x.to_string());
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{}\n",
            q.robot,
            p.weight_n,
            q.controller.name(),
            q.case,
            q.push_start,
            q.direction_deg,
            p.max_push,
            or_empty(p.failed_at),
            p.max_push_n(),
            or_empty(p.failed_at.map(|f| f * p.weight_n)),
            p.runs
        ));
    }
    out
}

/// A CSV that [`from_csv`] cannot read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct CsvError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong with it.
    pub message: String,
}

/// The points of a CSV written by [`to_csv`]. The newton columns are derived from the weight
/// columns, so they are not read.
pub fn from_csv(text: &str) -> Result<Vec<SweepPoint>, CsvError> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h == HEADER => {}
        _ => {
            return Err(CsvError {
                line: 1,
                message: format!("expected the header `{HEADER}`"),
            })
        }
    }
    lines
        .map(|(i, line)| {
            row(line).map_err(|message| CsvError {
                line: i + 1,
                message,
            })
        })
        .collect()
}

fn row(line: &str) -> Result<SweepPoint, String> {
    let f: Vec<&str> = line.split(',').collect();
    if f.len() != 11 {
        return Err(format!("expected 11 fields, got {}", f.len()));
    }
    let number = |i: usize| -> Result<f64, String> {
        f[i].parse::<f64>()
            .map_err(|_| format!("field {} (`{}`) is not a number", i + 1, f[i]))
    };
    Ok(SweepPoint {
        point: Point {
            robot: f[0].to_owned(),
            controller: f[2]
                .parse()
                .map_err(|_| format!("field 3 (`{}`) is not a controller", f[2]))?,
            case: f[3].to_owned(),
            push_start: number(4)?,
            direction_deg: number(5)?,
        },
        weight_n: number(1)?,
        max_push: number(6)?,
        failed_at: if f[7].is_empty() {
            None
        } else {
            Some(number(7)?)
        },
        runs: f[10]
            .parse()
            .map_err(|_| format!("field 11 (`{}`) is not a count", f[10]))?,
    })
}
