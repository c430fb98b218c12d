//! The outputs of a simulation: the per-tick record ([`record`]), `timeseries.csv`
//! ([`timeseries`]), `summary.json` ([`summary`]) and the 3-D `replay.html` ([`replay`]), each
//! written atomically (a temporary file in the same directory, then a rename).

pub mod record;
pub mod replay;
pub mod summary;
pub mod timeseries;

pub use record::{Recorder, RunInfo, Sample, Tick};
pub use summary::Summary;

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically: a temporary file beside it, then a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".to_owned());
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
