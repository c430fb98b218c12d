//! No two source files of a crate import each other, directly or in a circle: every crate of the
//! workspace is a tree of files whose imports point one way, so that a file can be read (and
//! changed) after the ones it uses, never together with them.
//!
//! Read from the sources, not the compiler: each file is a module (`a/b.rs` and `a/b/mod.rs` are
//! `a::b`), and it uses the module that a `crate::`, `super::` or `self::` path in its code (a
//! `use` tree, or a path written inline) names; a name re-exported by a `pub use` is followed to
//! the file that defines it, so that importing `crate::controller::Settings` is an import of
//! `controller/settings.rs`, not of `controller/mod.rs`. Comments are left out (doc links are
//! not imports); a module's `mod` declarations of its children are not imports either.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type Module = Vec<String>;

/// The workspace crates checked: their `src` folders.
const CRATES: [&str; 6] = [
    "src",
    "cli/src",
    "model/src",
    "codegen/src",
    "python/src",
    "qp/src",
];

#[test]
fn no_source_files_import_each_other_in_a_circle() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut report = Vec::new();
    for krate in CRATES {
        let graph = Graph::read(&root.join(krate));
        assert!(graph.files.len() > 1, "{krate}: no source files found");
        for cycle in graph.cycles() {
            let names: Vec<String> = cycle.iter().map(display).collect();
            let mut lines = vec![format!("{krate}: {}", names.join(", "))];
            for m in &cycle {
                let inside: Vec<String> = graph.edges[m]
                    .iter()
                    .filter(|t| cycle.contains(t))
                    .map(display)
                    .collect();
                lines.push(format!("    {} uses {}", display(m), inside.join(", ")));
            }
            report.push(lines.join("\n"));
        }
    }
    assert!(
        report.is_empty(),
        "source files that import each other:\n{}",
        report.join("\n")
    );
}

/// The checker itself: a circle through a re-export is found, a one-way chain is not.
#[test]
fn the_checker_finds_a_circle_through_a_re_export() {
    let dir = std::env::temp_dir().join(format!("quadbal-module-graph-{}", std::process::id()));
    let write = |path: &str, text: &str| {
        let p = dir.join(path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    };
    write("lib.rs", "pub mod a;\npub mod b;\n");
    write(
        "a/mod.rs",
        "mod x;\nmod y;\npub use x::{X, Other};\npub use y::Y;\n",
    );
    write(
        "a/x.rs",
        "// crate::b::B in a comment is no import\npub struct X;\n",
    );
    write("a/y.rs", "use super::X;\npub struct Y(X);\n");
    write("b.rs", "use crate::a::{X, Y};\npub struct B(X, Y);\n");
    let graph = Graph::read(&dir);
    assert!(graph.cycles().is_empty(), "{:?}", graph.edges);
    assert!(graph.edges[&module("a::y")].contains(&module("a::x")));
    assert!(graph.edges[&module("b")].contains(&module("a::y")));
    write("a/x.rs", "pub struct X(Box<crate::b::B>);\n");
    let cycles = Graph::read(&dir).cycles();
    assert_eq!(cycles.len(), 1, "{cycles:?}");
    assert!(cycles[0].contains(&module("a::x")) && cycles[0].contains(&module("b")));
    // A parent using its child by a relative path (`use y::Y`, no `self::`) while the child
    // uses what the parent defines.
    write("a/x.rs", "pub struct X;\n");
    write(
        "a/mod.rs",
        "mod x;\nmod y;\npub use x::{X, Other};\nuse y::Y;\npub struct Z(Y);\n",
    );
    write("a/y.rs", "use super::Z;\npub struct Y(Box<Z>);\n");
    let cycles = Graph::read(&dir).cycles();
    assert_eq!(cycles.len(), 1, "{cycles:?}");
    assert!(cycles[0].contains(&module("a")) && cycles[0].contains(&module("a::y")));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn module(path: &str) -> Module {
    path.split("::").map(str::to_owned).collect()
}

fn display(m: &Module) -> String {
    if m.is_empty() {
        "the crate root".to_owned()
    } else {
        m.join("::")
    }
}

struct Graph {
    files: BTreeMap<Module, PathBuf>,
    edges: BTreeMap<Module, BTreeSet<Module>>,
}

impl Graph {
    fn read(src: &Path) -> Graph {
        let mut files = BTreeMap::new();
        collect(src, src, &mut files);
        let code: BTreeMap<Module, String> = files
            .iter()
            .map(|(m, p)| {
                let text = strip_comments(&std::fs::read_to_string(p).unwrap());
                // A file's inline test module (`#[cfg(test)] mod tests { use super::*; ... }`)
                // is a child of the file's own module, not an import of its parent.
                let text = match text.find("#[cfg(test)]\nmod ") {
                    Some(i) => text[..i].to_owned(),
                    None => text,
                };
                (m.clone(), text)
            })
            .collect();
        // `pub use a::b::{C, D as E}` in module M: M::C is a::b::C (relative to M).
        let mut reexports: BTreeMap<(Module, String), Module> = BTreeMap::new();
        for (m, text) in &code {
            for Leaf { path, name, public } in use_paths(text) {
                if public && path.len() >= 2 && !matches!(path[0].as_str(), "crate" | "super") {
                    let mut full = m.clone();
                    full.extend(path.into_iter().skip_while(|s| s == "self"));
                    reexports.insert((m.clone(), name), full);
                }
            }
        }
        let mut edges = BTreeMap::new();
        for (m, text) in &code {
            let mut used = BTreeSet::new();
            // A `pub use` re-exports (followed above) rather than uses, when it names a child
            // by a relative path.
            let mut paths: Vec<(Vec<String>, bool)> = use_paths(text)
                .into_iter()
                .map(|l| (l.path, l.public))
                .collect();
            paths.extend(inline_paths(text).into_iter().map(|p| (p, false)));
            for (path, public) in paths {
                let absolute = match path.first().map(String::as_str) {
                    Some("crate") => path[1..].to_vec(),
                    Some("super") => {
                        // `super` of a/b.rs and of a/b/mod.rs (both module a::b) is a.
                        let mut base = m.clone();
                        base.pop();
                        let mut rest = &path[1..];
                        while rest.first().map(String::as_str) == Some("super") {
                            base.pop();
                            rest = &rest[1..];
                        }
                        base.extend(rest.iter().cloned());
                        base
                    }
                    Some("self") => {
                        let mut base = m.clone();
                        base.extend(path[1..].iter().cloned());
                        base
                    }
                    // A relative path into one of this module's children (`use draw::*` in
                    // plots/mod.rs): edition 2018 paths need no `self::`.
                    Some(first)
                        if !public
                            && files
                                .contains_key(&[m.as_slice(), &[first.to_owned()]].concat()) =>
                    {
                        let mut base = m.clone();
                        base.extend(path.iter().cloned());
                        base
                    }
                    _ => continue,
                };
                if let Some(target) = resolve(&files, &reexports, absolute) {
                    if &target != m && !target.is_empty() {
                        used.insert(target);
                    }
                }
            }
            edges.insert(m.clone(), used);
        }
        Graph { files, edges }
    }

    /// The strongly connected components of more than one file (Tarjan).
    fn cycles(&self) -> Vec<Vec<Module>> {
        struct Walk<'a> {
            g: &'a Graph,
            index: BTreeMap<Module, usize>,
            low: BTreeMap<Module, usize>,
            stack: Vec<Module>,
            found: Vec<Vec<Module>>,
        }
        fn visit(w: &mut Walk, v: &Module) {
            let i = w.index.len();
            w.index.insert(v.clone(), i);
            w.low.insert(v.clone(), i);
            w.stack.push(v.clone());
            for t in w.g.edges[v].clone() {
                if !w.g.edges.contains_key(&t) {
                    continue;
                }
                if !w.index.contains_key(&t) {
                    visit(w, &t);
                    let l = w.low[&t].min(w.low[v]);
                    w.low.insert(v.clone(), l);
                } else if w.stack.contains(&t) {
                    let l = w.index[&t].min(w.low[v]);
                    w.low.insert(v.clone(), l);
                }
            }
            if w.low[v] == w.index[v] {
                let mut comp = Vec::new();
                loop {
                    let t = w.stack.pop().unwrap();
                    let done = &t == v;
                    comp.push(t);
                    if done {
                        break;
                    }
                }
                if comp.len() > 1 {
                    comp.sort();
                    w.found.push(comp);
                }
            }
        }
        let mut w = Walk {
            g: self,
            index: BTreeMap::new(),
            low: BTreeMap::new(),
            stack: Vec::new(),
            found: Vec::new(),
        };
        for m in self.edges.keys() {
            if !w.index.contains_key(m) {
                visit(&mut w, m);
            }
        }
        w.found
    }
}

fn collect(src: &Path, dir: &Path, files: &mut BTreeMap<Module, PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            collect(src, &path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let rel = path.strip_prefix(src).unwrap().with_extension("");
            let mut m: Module = rel
                .iter()
                .map(|s| s.to_string_lossy().into_owned())
                .collect();
            if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                m.pop();
            }
            files.insert(m, path);
        }
    }
}

/// The file a path's module prefix names, following re-exports; None outside the crate's files.
fn resolve(
    files: &BTreeMap<Module, PathBuf>,
    reexports: &BTreeMap<(Module, String), Module>,
    mut path: Module,
) -> Option<Module> {
    for _ in 0..8 {
        let k = (0..=path.len())
            .rev()
            .find(|&k| files.contains_key(&path[..k]))?;
        let (module, rest) = (path[..k].to_vec(), &path[k..]);
        match rest
            .first()
            .and_then(|name| reexports.get(&(module.clone(), name.clone())))
        {
            Some(target) => {
                let mut next = target.clone();
                next.extend(rest[1..].iter().cloned());
                if next == path {
                    return Some(module);
                }
                path = next;
            }
            None => return Some(module),
        }
    }
    None
}

/// The code without `//` and `/* */` comments and without string literals' contents.
fn strip_comments(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            i += 2;
            while i < b.len() && !b[i..].starts_with(b"*/") {
                i += 1;
            }
            i += 2;
        } else if b[i] == b'"' {
            out.push('"');
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            out.push('"');
            i += 1;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// One imported item of a `use` tree: its path, the name it takes here, whether it is `pub`.
struct Leaf {
    path: Vec<String>,
    name: String,
    public: bool,
}

/// Every leaf of every `use` tree.
fn use_paths(text: &str) -> Vec<Leaf> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(at) = find_word(rest, "use") {
        let before = rest[..at].trim_end();
        let public = before.ends_with("pub") || before.ends_with(')');
        let tail = &rest[at + 3..];
        let end = tail.find(';').unwrap_or(tail.len());
        let mut tokens = tokenize(&tail[..end]).into_iter().peekable();
        let mut leaves = Vec::new();
        use_tree(&mut tokens, Vec::new(), &mut leaves);
        out.extend(
            leaves
                .into_iter()
                .map(|(path, name)| Leaf { path, name, public }),
        );
        rest = &tail[end.min(tail.len())..];
    }
    out
}

fn use_tree(
    tokens: &mut std::iter::Peekable<std::vec::IntoIter<String>>,
    mut prefix: Vec<String>,
    leaves: &mut Vec<(Vec<String>, String)>,
) {
    let leaf = |prefix: Vec<String>, name: Option<String>| {
        let name = name.or_else(|| prefix.last().cloned()).unwrap_or_default();
        (prefix, name)
    };
    while let Some(t) = tokens.next() {
        match t.as_str() {
            "::" => continue,
            "{" => {
                loop {
                    use_tree(tokens, prefix.clone(), leaves);
                    match tokens.next().as_deref() {
                        Some(",") => {
                            if tokens.peek().map(String::as_str) == Some("}") {
                                tokens.next();
                                break;
                            }
                        }
                        _ => break,
                    }
                }
                return;
            }
            "as" => {
                // `x as y`: the path is x's, the name here y.
                let alias = tokens.next();
                leaves.push(leaf(prefix, alias));
                return;
            }
            "," | "}" => {
                leaves.push(leaf(prefix, None));
                // Give the separator back to the caller's loop.
                put_back(tokens, t);
                return;
            }
            _ => prefix.push(t),
        }
    }
    if !prefix.is_empty() {
        leaves.push(leaf(prefix, None));
    }
}

fn put_back(tokens: &mut std::iter::Peekable<std::vec::IntoIter<String>>, t: String) {
    let rest: Vec<String> = std::iter::once(t).chain(tokens.by_ref()).collect();
    *tokens = rest.into_iter().peekable();
}

fn tokenize(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut chars = s.chars().peekable();
    while let Some(&c) = chars.peek() {
        if c.is_alphanumeric() || c == '_' {
            let mut w = String::new();
            while let Some(&c) = chars.peek() {
                if c.is_alphanumeric() || c == '_' {
                    w.push(c);
                    chars.next();
                } else {
                    break;
                }
            }
            out.push(w);
        } else if c == ':' {
            chars.next();
            if chars.peek() == Some(&':') {
                chars.next();
                out.push("::".into());
            }
        } else if matches!(c, '{' | '}' | ',' | '*') {
            out.push(c.to_string());
            chars.next();
        } else {
            chars.next();
        }
    }
    out
}

/// Paths written in code: `crate::a::b::C`, `super::x::y`, `self::z`.
fn inline_paths(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for head in ["crate", "super", "self"] {
        let mut rest = text;
        while let Some(at) = find_word(rest, head) {
            let tail = &rest[at..];
            let mut path = Vec::new();
            let mut s = tail;
            loop {
                let len = s
                    .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .unwrap_or(s.len());
                if len == 0 {
                    break;
                }
                path.push(s[..len].to_owned());
                s = &s[len..];
                match s.strip_prefix("::") {
                    Some(next) if next.starts_with(|c: char| c.is_alphanumeric() || c == '_') => {
                        s = next
                    }
                    _ => break,
                }
            }
            if path.len() > 1 {
                out.push(path);
            }
            rest = &tail[head.len()..];
        }
    }
    out
}

/// The byte offset of `word` as a whole word in `text`.
fn find_word(text: &str, word: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(i) = text[from..].find(word) {
        let at = from + i;
        let before = text[..at].chars().next_back();
        let after = text[at + word.len()..].chars().next();
        let ident = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
        if !ident(before) && !ident(after) {
            return Some(at);
        }
        from = at + word.len();
    }
    None
}
