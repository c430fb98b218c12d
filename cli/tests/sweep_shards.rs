//! `quadbal sweep --shard I/N` and `quadbal sweep merge`: the shards' files merged are the
//! files of one run (the CSV byte for byte, the same plots), and a merge that lacks a shard
//! or mixes settings is refused, naming what is wrong.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadbal-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn quadbal(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadbal"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn ok(args: &[&str]) -> String {
    let o = quadbal(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn refused(args: &[&str]) -> String {
    let o = quadbal(args);
    assert_eq!(o.status.code(), Some(1), "{args:?}");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A map of a few seconds: one controller, two robots, one push time in the swing, two
/// directions, a coarse bracket.
const TINY: [&str; 15] = [
    "sweep",
    "--robot",
    "starleth",
    "--robot",
    "go1",
    "--controller",
    "qp",
    "--swing-pushes",
    "1",
    "--directions",
    "2",
    "--resolution",
    "0.5",
    "--threads",
    "1",
];

fn tiny(extra: &[&str]) -> String {
    let mut args = TINY.to_vec();
    args.extend(extra);
    ok(&args)
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn shards_merged_are_the_files_of_one_run() {
    let (whole, parts, merged) = (out_dir("whole"), out_dir("parts"), out_dir("merged"));
    tiny(&["--out", whole.to_str().unwrap()]);
    for i in 1..=3 {
        let shard = format!("{i}/3");
        tiny(&["--shard", &shard, "--out", parts.to_str().unwrap()]);
    }
    // A shard writes its CSV and record, no plot.
    assert_eq!(
        files(&parts),
        (1..=3)
            .flat_map(|i| ["csv", "json"].map(|e| format!("capability.shard-{i}-of-3.{e}")))
            .collect::<Vec<_>>()
    );
    let part = |i: usize, ext: &str| {
        parts
            .join(format!("capability.shard-{i}-of-3.{ext}"))
            .to_str()
            .unwrap()
            .to_owned()
    };
    // CSV or JSON names a part.
    let text = ok(&[
        "sweep",
        "merge",
        "--out",
        merged.to_str().unwrap(),
        &part(2, "csv"),
        &part(1, "json"),
        &part(3, "csv"),
    ]);
    assert!(text.starts_with("merged 3 shards: 8 points"), "{text}");
    assert_eq!(files(&merged), files(&whole));
    assert_eq!(
        files(&whole),
        [
            "capability-go1.png",
            "capability-robots.png",
            "capability-starleth.png",
            "capability.csv",
            "capability.json",
        ]
    );
    let read = |d: &Path| std::fs::read_to_string(d.join("capability.csv")).unwrap();
    assert_eq!(read(&merged), read(&whole));
    for png in ["capability-starleth.png", "capability-robots.png"] {
        let bytes = std::fs::read(merged.join(png)).unwrap();
        let reader = png::Decoder::new(bytes.as_slice()).read_info().unwrap();
        assert_eq!(reader.info().color_type, png::ColorType::Indexed, "{png}");
        assert_eq!(bytes, std::fs::read(whole.join(png)).unwrap(), "{png}");
    }

    // Shard 2 missing.
    let e = refused(&[
        "sweep",
        "merge",
        "--out",
        merged.to_str().unwrap(),
        &part(1, "csv"),
        &part(3, "csv"),
    ]);
    assert!(e.contains("shards [2] of 3 are missing"), "{e}");
    // A shard of another map (another bracket) in place of shard 2.
    let other = out_dir("other");
    tiny(&[
        "--shard",
        "2/3",
        "--max-push",
        "2",
        "--out",
        other.to_str().unwrap(),
    ]);
    let e = refused(&[
        "sweep",
        "merge",
        "--out",
        merged.to_str().unwrap(),
        &part(1, "csv"),
        other.join("capability.shard-2-of-3.csv").to_str().unwrap(),
        &part(3, "csv"),
    ]);
    assert!(e.contains("run with another `max_push` than"), "{e}");
    // A part without its record.
    let e = refused(&[
        "sweep",
        "merge",
        "--out",
        merged.to_str().unwrap(),
        whole.join("nothing.csv").to_str().unwrap(),
    ]);
    assert!(e.contains("nothing.json"), "{e}");
    for d in [whole, parts, merged, other] {
        std::fs::remove_dir_all(d).ok();
    }
}

#[test]
fn a_bad_shard_is_refused_by_name() {
    let o = quadbal(&["sweep", "--shard", "4/3", "--out", "x"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--shard") && e.contains("1 <= I <= N"), "{e}");
}
