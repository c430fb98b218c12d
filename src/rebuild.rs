//! What to do about a model file or a robot name that this build has no generated code for.
//!
//! `make codegen ROBOT=x` writes a robot's code into the repository's `generated/` tree; a
//! program that links this library (the `quadbal` command line, the Python package, a user's
//! crate) has that code only once it is rebuilt. So "no generated code" has two causes, with two
//! different remedies: the code was never generated from this very file (run `make codegen`,
//! then rebuild), or it was, after the program was built (rebuild only). The messages tell them
//! apart by looking at the generated tree beside the model file (`<repo>/models/x.toml` next to
//! `<repo>/generated/robots/x/`) or, for a robot given by name, in the current directory; they
//! read a file only when they are built, on an error.
//!
//! How a program is rebuilt is the program's to say: the library cannot know which program it
//! is in. The command line and the Python package call [`set_program`] once at start; any
//! other program gets a message naming both.

use std::path::Path;
use std::sync::OnceLock;

static PROGRAM: OnceLock<&'static str> = OnceLock::new();

/// What the messages name when no program said how it is rebuilt.
const ANY_PROGRAM: &str = "the program that links quadbal: the command line with `cargo build \
     --release -p quadbal-cli` (`cargo install --locked --path cli` for the `quadbal` on your \
     PATH), the Python package with `make python` (or `pip install ./python`)";

/// Says how the running program is rebuilt, as the messages about a model or robot it has no
/// code for should tell the user (e.g. "the command line: `cargo build --release -p
/// quadbal-cli`"). The first call wins; later ones are ignored.
pub fn set_program(how_to_rebuild: &'static str) {
    let _ = PROGRAM.set(how_to_rebuild);
}

/// How to rebuild the running program ([`set_program`], or the commands of both of the
/// project's programs).
pub fn program() -> &'static str {
    PROGRAM.get().copied().unwrap_or(ANY_PROGRAM)
}

/// The SHA-256 that the robot crate at `dir` (`generated/robots/<robot>`) records for the model
/// file its code came from, if there is such a crate.
fn recorded_sha256(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("src").join("lib.rs")).ok()?;
    text.lines()
        .find_map(|l| l.strip_prefix("pub const MODEL_SHA256: &str = \""))
        .and_then(|rest| rest.strip_suffix("\";"))
        .map(str::to_owned)
}

/// The robot `name` is in the generated tree this build was compiled with, but its feature is
/// off in this build.
fn feature_off(name: &str) -> bool {
    let compiled: Vec<&str> = quadbal_generated::ROBOTS.iter().map(|r| r.name).collect();
    indexed_but_not_compiled(name, quadbal_generated::INDEXED, &compiled)
}

fn indexed_but_not_compiled(name: &str, indexed: &[&str], compiled: &[&str]) -> bool {
    indexed.contains(&name) && !compiled.contains(&name)
}

const FEATURE_OFF: &str = "its feature is off in this build: turn on the feature `{name}` of \
     quadbal-generated (or `all-robots` of quadbal, the default)";

/// The remedy for the model file at `path`, of the robot `name`, with hash `sha256`, that no
/// robot's code in this build was generated from: one or two sentences.
pub(crate) fn for_model_file(name: &str, path: &Path, sha256: &str) -> String {
    // The repository the file is in, if it is `<repo>/models/<file>` beside `<repo>/generated`
    // (`<repo>` empty for `models/x.toml`, the current directory).
    let dir = path.parent().unwrap_or(Path::new(""));
    let repo: Option<&Path> = (dir.file_name().is_some_and(|d| d == "models"))
        .then(|| dir.parent().unwrap_or(Path::new("")))
        .filter(|r| {
            let base = if r.as_os_str().is_empty() {
                Path::new(".")
            } else {
                r
            };
            base.join("generated").is_dir()
        });
    let expected = format!("models/{name}.toml");
    let codegen = match &repo {
        Some(_)
            if path
                .file_name()
                .is_some_and(|f| f == format!("{name}.toml").as_str()) =>
        {
            format!("run `make codegen ROBOT={name}`")
        }
        Some(_) => format!(
            "copy it to {expected} (a robot's model file is named after it) and run `make \
             codegen ROBOT={name}`"
        ),
        None => format!(
            "in the quadbal repository, put it at {expected} and run `make codegen ROBOT={name}`"
        ),
    };
    if let Some(repo) = repo {
        let crate_dir = repo.join("generated").join("robots").join(name);
        if recorded_sha256(&crate_dir).as_deref() == Some(sha256) {
            if feature_off(name) {
                return format!(
                    "{} has code for this very file, but {}.",
                    crate_dir.display(),
                    FEATURE_OFF.replace("{name}", name)
                );
            }
            return format!(
                "{} has code for this very file: `make codegen` ran after this program was \
                 built. Rebuild {}.",
                crate_dir.display(),
                program()
            );
        }
    }
    format!(
        "To generate its code, {codegen}; then rebuild {}. (The numeric dynamics run any valid \
         model without generated code.)",
        program()
    )
}

/// The remedy for the robot `name` that this build has no code for, if there is more to say
/// than the list of the robots it has: the robot's crate or model file in the current
/// directory's `generated/` or `models/` (where the project's commands run), or its feature off.
pub(crate) fn for_robot_name(name: &str) -> Option<String> {
    let crate_dir = Path::new("generated").join("robots").join(name);
    let model = Path::new("models").join(format!("{name}.toml"));
    if feature_off(name) {
        Some(format!(
            "`{name}` is generated, but {}",
            FEATURE_OFF.replace("{name}", name)
        ))
    } else if recorded_sha256(&crate_dir).is_some() {
        Some(format!(
            "{} exists: `make codegen` ran after this program was built. Rebuild {}",
            crate_dir.display(),
            program()
        ))
    } else if model.is_file() {
        Some(format!(
            "{} has no generated code yet: run `make codegen ROBOT={name}`, then rebuild {}",
            model.display(),
            program()
        ))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fake repository: `models/<name>.toml` and, if `recorded`, a robot crate recording it.
    fn repo(test: &str, name: &str, recorded: Option<&str>) -> std::path::PathBuf {
        let root =
            std::env::temp_dir().join(format!("quadbal-rebuild-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(root.join("models")).unwrap();
        std::fs::create_dir_all(root.join("generated")).unwrap();
        std::fs::write(root.join("models").join(format!("{name}.toml")), "").unwrap();
        if let Some(sha) = recorded {
            let src = root.join("generated/robots").join(name).join("src");
            std::fs::create_dir_all(&src).unwrap();
            std::fs::write(
                src.join("lib.rs"),
                format!("//! x\npub const MODEL_SHA256: &str = \"{sha}\";\n"),
            )
            .unwrap();
        }
        root
    }

    #[test]
    fn code_generated_after_the_build_asks_for_a_rebuild_only() {
        let root = repo("rebuild", "a9", Some("abc"));
        let msg = for_model_file("a9", &root.join("models/a9.toml"), "abc");
        assert!(
            msg.contains("has code for this very file: `make codegen` ran after this program")
                && msg.contains("Rebuild ")
                && !msg.contains("run `make codegen"),
            "{msg}"
        );
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn no_code_or_code_of_another_version_asks_for_codegen_then_a_rebuild() {
        for recorded in [None, Some("other")] {
            let root = repo("codegen", "a9", recorded);
            let msg = for_model_file("a9", &root.join("models/a9.toml"), "abc");
            assert!(
                msg.contains("run `make codegen ROBOT=a9`; then rebuild "),
                "{recorded:?}: {msg}"
            );
            // A file elsewhere, or named otherwise, says where it must go.
            let msg = for_model_file("a9", &root.join("models/mine.toml"), "abc");
            assert!(msg.contains("copy it to models/a9.toml"), "{msg}");
            let msg = for_model_file("a9", &root.join("a9.toml"), "abc");
            assert!(
                msg.contains("in the quadbal repository, put it at models/a9.toml"),
                "{msg}"
            );
            std::fs::remove_dir_all(&root).unwrap();
        }
    }

    #[test]
    fn the_program_names_how_it_is_rebuilt() {
        // The test binary set nothing: the message names both programs.
        assert!(program().contains("cargo build --release -p quadbal-cli"));
        assert!(program().contains("make python"));
    }

    #[test]
    fn a_robot_of_the_index_is_off_only_when_its_feature_is() {
        let indexed = ["go1", "starleth"];
        assert!(indexed_but_not_compiled("go1", &indexed, &["starleth"]));
        assert!(!indexed_but_not_compiled(
            "go1",
            &indexed,
            &["go1", "starleth"]
        ));
        assert!(!indexed_but_not_compiled("a1", &indexed, &["starleth"]));
        // With every robot's feature on, no robot of the index is off.
        if cfg!(feature = "all-robots") {
            assert!(quadbal_generated::INDEXED.iter().all(|r| !feature_off(r)));
        }
    }

    #[test]
    fn an_unknown_name_with_nothing_on_disk_needs_no_remedy() {
        assert_eq!(for_robot_name("no_such_robot_here"), None);
    }
}
