//! The repository stands on its own: no file refers to a place outside it, and every relative
//! link of its Markdown files reaches a file or directory that is tracked in it. Its crates' rooms
//! import each other without a circle.

use std::path::{Component, Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The tracked files (the repository as a clone has it).
fn tracked() -> Vec<String> {
    let out = Command::new("git").arg("ls-files").current_dir(root()).output().expect("git ls-files runs");
    assert!(out.status.success(), "git ls-files: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("UTF-8 paths").lines().map(str::to_string).collect()
}

/// `path` with `.` and `..` resolved lexically; `None` when it climbs above the start.
fn normalise(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::Normal(p) => out.push(p),
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(out)
}

/// The targets of the inline links `[text](target)` and images `![alt](target)` of Markdown text.
fn link_targets(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        if let Some(j) = rest.find(')') {
            let target = rest[..j].split_whitespace().next().unwrap_or("").to_string();
            out.push(target);
            rest = &rest[j..];
        }
    }
    out
}

#[test]
fn no_file_refers_outside_the_repository() {
    // Built here so that this file does not match itself.
    let outside = [format!("..{}shared", '/'), format!("/work{}", '/')];
    let mut found = Vec::new();
    for f in tracked() {
        let Ok(text) = std::fs::read_to_string(root().join(&f)) else { continue };
        for (n, line) in text.lines().enumerate() {
            if outside.iter().any(|o| line.contains(o.as_str())) {
                found.push(format!("{f}:{}: {}", n + 1, line.trim()));
            }
        }
    }
    assert!(found.is_empty(), "references outside the repository:\n{}", found.join("\n"));
}

#[test]
fn every_relative_markdown_link_reaches_a_tracked_file() {
    let files = tracked();
    let dirs: Vec<String> =
        files.iter().flat_map(|f| Path::new(f).ancestors().skip(1).map(|a| a.display().to_string())).collect();
    let mut broken = Vec::new();
    let mut checked = 0;
    for f in files.iter().filter(|f| f.ends_with(".md")) {
        let text = std::fs::read_to_string(root().join(f)).expect("a tracked Markdown file reads");
        let base = Path::new(f).parent().unwrap_or(Path::new(""));
        for target in link_targets(&text) {
            let path = target.split('#').next().unwrap_or("");
            if path.is_empty() || path.contains("://") || path.starts_with("mailto:") {
                continue;
            }
            checked += 1;
            let resolved = normalise(&base.join(path)).map(|p| p.display().to_string());
            let ok = resolved.as_ref().is_some_and(|p| files.contains(p) || dirs.contains(p));
            if !ok {
                broken.push(format!("{f}: ({target})"));
            }
        }
    }
    assert!(checked > 50, "only {checked} relative links found: is the link parser right?");
    assert!(broken.is_empty(), "links that reach no tracked file:\n{}", broken.join("\n"));
}

#[test]
fn the_link_parser_finds_links_and_images() {
    let t = "see [a](docs/model.md#x) and ![p](docs/field/depth.gif), [web](https://x.org), `[x](y)`";
    assert_eq!(link_targets(t), ["docs/model.md#x", "docs/field/depth.gif", "https://x.org", "y"]);
    assert_eq!(normalise(Path::new("tests/data/../../docs/model.md")), Some(PathBuf::from("docs/model.md")));
    assert_eq!(normalise(Path::new("../elsewhere/x")), None);
}

/// The workspace's one version, `[workspace.package] version` of the root `Cargo.toml`.
fn workspace_version() -> String {
    let text = std::fs::read_to_string(root().join("Cargo.toml")).expect("Cargo.toml reads");
    let table = text.split("[workspace.package]").nth(1).expect("a [workspace.package] table");
    let table = table.split("\n[").next().unwrap_or_default();
    let line = table.lines().find(|l| l.starts_with("version = ")).expect("a version in [workspace.package]");
    line.trim_start_matches("version = ").trim_matches('"').to_string()
}

#[test]
fn the_cli_reports_the_workspace_version() {
    let out = Command::new(env!("CARGO_BIN_EXE_avalanche-simsol")).arg("--version").output().expect("the CLI runs");
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout), format!("avalanche-simsol {}\n", workspace_version()));
}

#[test]
fn every_crate_takes_the_workspace_version() {
    let workspace = std::fs::read_to_string(root().join("Cargo.toml")).expect("Cargo.toml reads");
    let members = workspace.split("members = [").nth(1).and_then(|m| m.split(']').next()).expect("workspace members");
    let members: Vec<&str> = members.split(',').map(|m| m.trim().trim_matches('"')).filter(|m| !m.is_empty()).collect();
    assert!(members.len() >= 6, "{members:?}");
    for member in members {
        let manifest = format!("{member}/Cargo.toml");
        let text = std::fs::read_to_string(root().join(&manifest)).expect("a manifest reads");
        let package = text.split("[package]").nth(1).expect("a [package] table");
        let package = package.split("\n[").next().unwrap_or_default();
        assert!(
            package.lines().any(|l| l == "version.workspace = true"),
            "{manifest}: [package] version.workspace = true"
        );
    }
    let pyproject = std::fs::read_to_string(root().join("python/pyproject.toml")).expect("pyproject.toml reads");
    assert!(pyproject.contains("dynamic = [\"version\"]"), "python/pyproject.toml: the version comes from Cargo");
}

#[test]
fn the_changelog_and_the_citation_name_the_workspace_version() {
    let version = workspace_version();
    let changelog = std::fs::read_to_string(root().join("CHANGELOG.md")).expect("CHANGELOG.md reads");
    let newest = changelog.lines().find(|l| l.starts_with("## [")).expect("a version heading");
    assert!(newest.starts_with(&format!("## [{version}] - ")), "the newest CHANGELOG entry is {newest:?}");
    let cff = std::fs::read_to_string(root().join("CITATION.cff")).expect("CITATION.cff reads");
    assert!(cff.lines().any(|l| l == format!("version: \"{version}\"")), "CITATION.cff names version {version}");
}

/// The imports between the rooms of the crate whose sources are under `src` (a room: a top-level
/// module, a folder or a file; `skip` rooms left out, such as the command-line program): each
/// `crate::ROOM` that the code of another room names, its doc comments and its unit tests (after
/// `#[cfg(test)]`) aside.
fn room_imports(src: &Path, skip: &[&str]) -> std::collections::BTreeSet<(String, String)> {
    let room = |p: &Path| {
        let first = p.strip_prefix(src).unwrap().components().next().unwrap();
        first.as_os_str().to_string_lossy().trim_end_matches(".rs").to_string()
    };
    let mut files = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") && !skip.contains(&room(&p).as_str()) {
                files.push(p);
            }
        }
    }
    let rooms: std::collections::BTreeSet<String> = files.iter().map(|f| room(f)).collect();
    let mut edges = std::collections::BTreeSet::new();
    for f in &files {
        let from = room(f);
        let text = std::fs::read_to_string(f).unwrap();
        for line in text.lines().take_while(|l| l.trim() != "#[cfg(test)]") {
            let code = line.trim_start();
            if code.starts_with("//") {
                continue;
            }
            for (i, _) in code.match_indices("crate::") {
                let to: String = code[i + 7..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
                if to != from && rooms.contains(&to) {
                    edges.insert((from.clone(), to));
                }
            }
        }
    }
    edges
}

/// A circle among `edges`, as the rooms along it; `None` if there is none.
fn circle(edges: &std::collections::BTreeSet<(String, String)>) -> Option<Vec<String>> {
    fn visit(
        r: &str,
        edges: &std::collections::BTreeSet<(String, String)>,
        path: &mut Vec<String>,
        done: &mut std::collections::BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(k) = path.iter().position(|p| p == r) {
            let mut c = path[k..].to_vec();
            c.push(r.to_string());
            return Some(c);
        }
        if done.contains(r) {
            return None;
        }
        path.push(r.to_string());
        for (_, to) in edges.iter().filter(|(f, _)| f == r) {
            if let Some(c) = visit(to, edges, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(r.to_string());
        None
    }
    let mut done = std::collections::BTreeSet::new();
    edges.iter().find_map(|(from, _)| visit(from, edges, &mut Vec::new(), &mut done))
}

/// Each room can be read knowing only the rooms below it: in the physics crate (model, solver,
/// simulation, conditioning, trajectory, continuous) and in the root crate (the field, the
/// outputs, the scenario, the runner, the ensembles' maps, the pictures; the program in `src/bin`
/// sits above them all).
#[test]
fn the_rooms_of_each_crate_import_each_other_without_a_circle() {
    for (src, skip) in [(root().join("core/src"), &[][..]), (root().join("src"), &["bin"][..])] {
        let edges = room_imports(&src, skip);
        assert!(edges.len() >= 5, "{}: the test reads the imports ({edges:?})", src.display());
        if let Some(c) = circle(&edges) {
            panic!("{}: the rooms import each other in a circle: {}", src.display(), c.join(" -> "));
        }
    }
    let mut with_circle = std::collections::BTreeSet::new();
    with_circle.insert(("a".to_string(), "b".to_string()));
    with_circle.insert(("b".to_string(), "a".to_string()));
    assert!(circle(&with_circle).is_some(), "a circle is found");
}
