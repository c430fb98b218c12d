//! The relative links of the documentation in `docs/` lead to files of the repository, and so
//! does every path quoted in backticks in the docs and the sources' comments.

use std::path::Path;

#[test]
fn relative_links_in_docs_resolve() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    for entry in std::fs::read_dir(root.join("docs")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("md") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        for target in text.split("](").skip(1).filter_map(|t| t.split_once(')')) {
            let link = target.0.split('#').next().unwrap();
            if link.is_empty() || link.contains("://") {
                continue;
            }
            let to = path.parent().unwrap().join(link);
            assert!(to.exists(), "{}: no {link}", path.display());
            checked += 1;
        }
    }
    assert!(checked >= 5, "{checked} links");
}

/// Top-level entries of the repository a quoted path may start with (`target/`, `out/` and the
/// like are written by runs, not committed).
const TOP: [&str; 16] = [
    "src/",
    "tests/",
    "docs/",
    "scripts/",
    "cli/",
    "python/",
    "codegen/",
    "benches/",
    "examples/",
    "models/",
    "scenarios/",
    "generated/",
    "assets/",
    "model/",
    "qp/",
    "vendor/",
];

/// Names the docs use for a file that is an example, not in the repository
/// (`models/myrobot.toml`, `scenarios/NAME.toml`).
const PLACEHOLDERS: [&str; 5] = ["myrobot", "NAME", "x", "go1x", "go1_probe"];

/// `a/{b,c}.rs` as `a/b.rs`, `a/c.rs` (one brace group).
fn expand(path: &str) -> Vec<String> {
    match (path.find('{'), path.find('}')) {
        (Some(i), Some(j)) if i < j => path[i + 1..j]
            .split(',')
            .map(|alt| format!("{}{alt}{}", &path[..i], &path[j + 1..]))
            .collect(),
        _ => vec![path.to_owned()],
    }
}

/// The files whose prose quotes paths: the docs, and the sources' comments.
fn quoting_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap();
        if path.is_dir() {
            if !name.starts_with('.')
                && ![
                    "target",
                    "vendor",
                    "generated",
                    "node_modules",
                    "__pycache__",
                ]
                .contains(&name)
            {
                quoting_files(&path, out);
            }
        } else if ["md", "rs", "py", "sh", "toml", "pyi"]
            .iter()
            .any(|e| name.ends_with(&format!(".{e}")))
            || name == "Makefile"
        {
            out.push(path);
        }
    }
}

#[test]
fn quoted_paths_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    quoting_files(root, &mut files);
    let mut checked = 0;
    let mut missing = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        for quoted in text.split('`').skip(1).step_by(2) {
            let quoted = quoted.split(':').next().unwrap().trim_end_matches('/');
            if !TOP.iter().any(|t| quoted.starts_with(t))
                || !quoted
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-./{},".contains(c))
            {
                continue;
            }
            for path in expand(quoted) {
                if path
                    .split(['/', '.'])
                    .any(|part| PLACEHOLDERS.contains(&part))
                {
                    continue;
                }
                checked += 1;
                // From the root, or from a crate's directory (`assets/fonts` in cli/src/).
                let found = file
                    .ancestors()
                    .take_while(|dir| dir.starts_with(root))
                    .any(|dir| dir.join(&path).exists());
                if !found {
                    missing.push(format!(
                        "{}: `{path}`",
                        file.strip_prefix(root).unwrap().display()
                    ));
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "quoted paths that do not exist:\n{}",
        missing.join("\n")
    );
    assert!(checked >= 100, "{checked} quoted paths");
}
