//! The relative links of the documentation in `docs/` lead to files of the repository.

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
