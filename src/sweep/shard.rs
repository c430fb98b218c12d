//! Shares of a map, to run as separate processes (a Slurm array, a Kubernetes Indexed Job),
//! and their merge into the map one process would have written.
//!
//! Shard `i` of `n` holds the points `k` of the fixed enumeration ([`ConfigRecord::points`](super::ConfigRecord::points))
//! with `k mod n = i - 1`: deterministic, the same on every machine, and round-robin so that
//! every shard gets a similar mix of cheap points (early failures) and dear ones.

use super::csv::{from_csv, CsvError};
use super::points::{Point, SweepPoint};
use super::record::{Shard, SweepRecord};

impl std::fmt::Display for Point {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} {} {} push at {} s toward {} deg",
            self.robot,
            self.controller.name(),
            self.case,
            self.push_start,
            self.direction_deg
        )
    }
}

/// One part to merge: its record, its CSV text, and a name for messages (its path).
#[derive(Debug, Clone)]
pub struct Part {
    /// How messages name the part.
    pub name: String,
    /// Its JSON record.
    pub record: SweepRecord,
    /// Its CSV.
    pub csv: String,
}

/// Why parts do not merge into one map.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// No parts were given.
    #[error("no parts to merge")]
    NoParts,
    /// A part is a whole map, not a shard.
    #[error("{part}: a whole map, not a shard (its record has no `shard`)")]
    NotAShard {
        /// The part.
        part: String,
    },
    /// Two parts were run with different settings or versions.
    #[error("{part}: run with another {field} than {first}")]
    Config {
        /// The part that differs.
        part: String,
        /// The first part, which the others are compared with.
        first: String,
        /// The first field that differs (`version`, `robots`, `max_push`, ...).
        field: String,
    },
    /// Two parts were cut into different numbers of shards.
    #[error("{part}: shard {shard}, but {first} is one of {count}")]
    ShardCount {
        /// The part.
        part: String,
        /// Its shard.
        shard: Shard,
        /// The first part.
        first: String,
        /// The first part's count.
        count: usize,
    },
    /// Two parts are the same shard.
    #[error("shard {shard} is given twice: {first} and {second}")]
    Duplicate {
        /// The shard.
        shard: Shard,
        /// The first part that is it.
        first: String,
        /// The second.
        second: String,
    },
    /// Shards are missing.
    #[error("shards {missing:?} of {count} are missing")]
    Missing {
        /// Their indices.
        missing: Vec<usize>,
        /// The shard count.
        count: usize,
    },
    /// A part's CSV cannot be read.
    #[error("{part}: {source}")]
    Csv {
        /// The part.
        part: String,
        /// Why.
        source: CsvError,
    },
    /// A part's rows are not its shard's points.
    #[error("{part}: {message}")]
    Rows {
        /// The part.
        part: String,
        /// What differs.
        message: String,
    },
}

/// The map that `parts`, the shards of one configuration, make together: its record (shard
/// `None`, simulations and wall time summed) and its points in the map's order, as one run
/// would have found them.
pub fn merge(parts: &[Part]) -> Result<(SweepRecord, Vec<SweepPoint>), MergeError> {
    let first = parts.first().ok_or(MergeError::NoParts)?;
    let shard_of = |p: &Part| {
        p.record.shard.ok_or_else(|| MergeError::NotAShard {
            part: p.name.clone(),
        })
    };
    let count = shard_of(first)?.count;
    let mut by_index: Vec<Option<&Part>> = vec![None; count];
    for part in parts {
        let shard = shard_of(part)?;
        if let Some(field) = difference(&first.record, &part.record) {
            return Err(MergeError::Config {
                part: part.name.clone(),
                first: first.name.clone(),
                field,
            });
        }
        if shard.count != count {
            return Err(MergeError::ShardCount {
                part: part.name.clone(),
                shard,
                first: first.name.clone(),
                count,
            });
        }
        match by_index[shard.index - 1] {
            Some(earlier) => {
                return Err(MergeError::Duplicate {
                    shard,
                    first: earlier.name.clone(),
                    second: part.name.clone(),
                })
            }
            None => by_index[shard.index - 1] = Some(part),
        }
    }
    let missing: Vec<usize> = (1..=count).filter(|i| by_index[i - 1].is_none()).collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing { missing, count });
    }

    let expected = first.record.config.points();
    let mut merged: Vec<Option<SweepPoint>> = vec![None; expected.len()];
    for part in parts {
        let shard = shard_of(part)?;
        let rows = from_csv(&part.csv).map_err(|source| MergeError::Csv {
            part: part.name.clone(),
            source,
        })?;
        let mine: Vec<usize> = (0..expected.len()).filter(|&k| shard.takes(k)).collect();
        let rows_error = |message: String| MergeError::Rows {
            part: part.name.clone(),
            message,
        };
        if rows.len() != mine.len() {
            return Err(rows_error(format!(
                "{} rows, but shard {shard} has {} points",
                rows.len(),
                mine.len()
            )));
        }
        for (row, &k) in rows.into_iter().zip(&mine) {
            if row.point != expected[k] {
                return Err(rows_error(format!(
                    "a row is `{}` where shard {shard} has `{}`",
                    row.point, expected[k]
                )));
            }
            merged[k] = Some(row);
        }
    }
    let record = SweepRecord {
        shard: None,
        simulations: parts.iter().map(|p| p.record.simulations).sum(),
        wall_s: parts.iter().map(|p| p.record.wall_s).sum(),
        ..first.record.clone()
    };
    let points = merged
        .into_iter()
        .map(|p| p.expect("every shard present, every row checked"))
        .collect();
    Ok((record, points))
}

/// The first field in which two parts' version or configuration differ, if any.
fn difference(a: &SweepRecord, b: &SweepRecord) -> Option<String> {
    if a.version != b.version {
        return Some("version".to_owned());
    }
    if a.config == b.config {
        return None;
    }
    let (serde_json::Value::Object(a), serde_json::Value::Object(b)) = (
        serde_json::to_value(&a.config).expect("a record serialises"),
        serde_json::to_value(&b.config).expect("a record serialises"),
    ) else {
        unreachable!("a struct serialises to an object")
    };
    let field = a.iter().find(|(k, v)| b.get(*k) != Some(v)).map(|(k, _)| k);
    Some(field.map_or("configuration".to_owned(), |k| format!("`{k}`")))
}
