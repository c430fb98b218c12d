//! The README's library example is the crate documentation's first doctest, line for line, so
//! `cargo test --doc` runs what the README shows; and it prints the torques as a row.

const README: &str = include_str!("../../README.md");
const LIB: &str = include_str!("../../src/lib.rs");

/// The lines of the first fenced block of `text` that opens with `fence`.
fn first_block<'a>(text: &'a str, fence: &str) -> Vec<&'a str> {
    let start = text
        .find(fence)
        .unwrap_or_else(|| panic!("no {fence} block"))
        + fence.len();
    let body = &text[start..];
    let end = body.find("\n```").expect("the block is closed");
    body[..end].trim_start_matches('\n').lines().collect()
}

#[test]
fn the_readme_example_is_the_crate_doctest() {
    let readme = first_block(README, "```rust\n");
    // The crate documentation's lines, without their `//! ` prefix.
    let docs: String = LIB
        .lines()
        .filter_map(|l| l.strip_prefix("//!"))
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n");
    let doctest = first_block(&docs, "```\n");
    // The doctest's hidden lines (`# ...`) only make `?` compile.
    let shown: Vec<&str> = doctest
        .iter()
        .copied()
        .filter(|l| !l.starts_with("# "))
        .collect();
    assert_eq!(readme, shown);
    assert!(readme.len() >= 8, "{readme:?}");
    let print = readme.last().unwrap();
    assert!(
        print.contains("{:.2?}") && print.contains("command.tau.as_slice()"),
        "{print}"
    );
}
