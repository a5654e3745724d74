//! The house's layout: no module of a crate uses, through `crate::` or `super::` paths, a module that
//! uses it back (directly or around a circle), so that each file can be read after the files it
//! uses; and the layout docs/layout.md and `../shared/DESIGN.md` describe is the tree's.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The workspace's members, as Cargo.toml lists them (`.` for the root package).
fn members() -> Vec<String> {
    let manifest = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    let list = manifest.split("members = [").nth(1).and_then(|s| s.split(']').next()).unwrap();
    list.split(',').map(|m| m.trim().trim_matches('"').to_string()).filter(|m| !m.is_empty()).collect()
}

/// The modules under `src` by path (`a::b`; the crate root is ``) and their files.
fn modules(src: &Path) -> BTreeMap<String, PathBuf> {
    fn walk(dir: &Path, src: &Path, out: &mut BTreeMap<String, PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                walk(&path, src, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let relative = path.strip_prefix(src).unwrap().with_extension("");
                let mut name = relative.to_string_lossy().replace('/', "::");
                if let Some(stripped) = name.strip_suffix("::mod") {
                    name = stripped.to_string();
                }
                if name == "lib" || name == "main" {
                    name.clear();
                }
                out.insert(name, path);
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(src, src, &mut out);
    out
}

/// The longest module path among `modules` that `path` (`a::b::Item`) starts with.
fn module_of(path: &str, modules: &BTreeMap<String, PathBuf>) -> Option<String> {
    let parts: Vec<&str> = path.split("::").collect();
    (1..=parts.len()).rev().map(|k| parts[..k].join("::")).find(|m| modules.contains_key(m))
}

/// The paths that follow `prefix` in the code (comments left out), a group `prefix{a::X, b}` giving
/// each of its members.
fn paths_after(code: &str, prefix: &str) -> Vec<String> {
    let path_end =
        |rest: &str| rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':')).unwrap_or(rest.len());
    let mut paths = Vec::new();
    for (at, _) in code.match_indices(prefix) {
        if at > 0 && (code.as_bytes()[at - 1].is_ascii_alphanumeric() || code.as_bytes()[at - 1] == b'_') {
            continue;
        }
        let rest = &code[at + prefix.len()..];
        match rest.strip_prefix('{') {
            Some(group) => {
                let inner = &group[..group.find('}').unwrap_or(group.len())];
                for member in inner.split(',').map(str::trim) {
                    paths.push(member[..path_end(member)].trim_end_matches(':').to_string());
                }
            }
            None => paths.push(rest[..path_end(rest)].trim_end_matches(':').to_string()),
        }
    }
    paths
}

/// Each module's uses of its crate's other modules.
fn uses(modules: &BTreeMap<String, PathBuf>) -> BTreeMap<String, BTreeSet<String>> {
    let mut graph = BTreeMap::new();
    for (name, file) in modules {
        let text = std::fs::read_to_string(file).unwrap();
        let code: String = text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
        let mut used = BTreeSet::new();
        for path in paths_after(&code, "crate::") {
            used.extend(module_of(&path, modules));
        }
        let parent = name.rsplit_once("::").map_or("", |(p, _)| p);
        for path in paths_after(&code, "super::") {
            let full = if parent.is_empty() { path.to_string() } else { format!("{parent}::{path}") };
            used.extend(module_of(&full, modules));
        }
        // A module's own submodules are its parts, not its peers; the crate root only re-exports.
        let own = format!("{name}::");
        used.retain(|m: &String| !name.is_empty() && m != name && !m.is_empty() && !m.starts_with(&own));
        graph.insert(name.clone(), used);
    }
    graph
}

/// The circles of the graph (Tarjan's strongly connected components of more than one module).
fn circles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct Search<'a> {
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        found: Vec<Vec<String>>,
    }
    impl<'a> Search<'a> {
        fn visit(&mut self, v: &'a str) {
            let i = self.index.len();
            self.index.insert(v, i);
            self.low.insert(v, i);
            self.stack.push(v);
            for w in self.graph.get(v).into_iter().flatten() {
                let w = w.as_str();
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let lw = self.low[w];
                    self.low.insert(v, self.low[v].min(lw));
                } else if self.stack.contains(&w) {
                    let iw = self.index[w];
                    self.low.insert(v, self.low[v].min(iw));
                }
            }
            if self.low[v] == self.index[v] {
                let at = self.stack.iter().rposition(|x| *x == v).unwrap();
                let component: Vec<String> = self.stack.drain(at..).map(String::from).collect();
                if component.len() > 1 {
                    self.found.push(component);
                }
            }
        }
    }
    let mut search = Search { graph, index: BTreeMap::new(), low: BTreeMap::new(), stack: vec![], found: vec![] };
    for v in graph.keys() {
        if !search.index.contains_key(v.as_str()) {
            search.visit(v);
        }
    }
    search.found
}

#[test]
fn no_module_uses_a_module_that_uses_it_back() {
    let mut found = Vec::new();
    for member in members() {
        let dir = root().join(&member).join("src");
        assert!(dir.is_dir(), "{member}/src is not in the tree");
        for circle in circles(&uses(&modules(&dir))) {
            found.push(format!("{member}/src: {}", circle.join(" → ")));
        }
    }
    assert!(found.is_empty(), "import circles:\n{}", found.join("\n"));
}

/// The check itself finds a circle where there is one.
#[test]
fn the_circle_check_finds_a_circle() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("lib.rs"), "mod a;\nmod b;\n").unwrap();
    std::fs::write(dir.path().join("a.rs"), "use crate::{c, b::Thing};\n").unwrap();
    std::fs::write(dir.path().join("b.rs"), "pub struct Thing;\nfn f() { super::a::g() } // crate::c\n").unwrap();
    let found = circles(&uses(&modules(dir.path())));
    assert_eq!(found.len(), 1, "{found:?}");
    std::fs::write(dir.path().join("b.rs"), "pub struct Thing;\n// super::a::g()\n").unwrap();
    assert!(circles(&uses(&modules(dir.path()))).is_empty());
}

/// Every crate folder the workspace lists is in docs/layout.md's layout, and every folder
/// DESIGN.md's layout names is in the tree.
#[test]
fn the_documented_layout_is_the_tree() {
    let members: Vec<String> = members().into_iter().filter(|m| m != ".").collect();
    let readme = std::fs::read_to_string(root().join("docs/layout.md")).unwrap();
    let layout = readme.split("# Layout").nth(1).expect("docs/layout.md has a Layout section");
    let layout = layout.split("\n## ").next().unwrap();
    for member in &members {
        assert!(layout.contains(&format!("{member}/")), "docs/layout.md does not list {member}/");
    }
    // What DESIGN.md's layout names is in the tree (but what it marks as to come).
    let design = std::fs::read_to_string(root().join("../shared/DESIGN.md")).expect("../shared/DESIGN.md");
    let block = design.split("## Layout\n```\n").nth(1).and_then(|s| s.split("```").next()).expect("its layout");
    for line in block.lines().filter(|l| !l.contains("(to come)")) {
        let Some(entry) = line.split_whitespace().next() else { continue };
        let folder = entry.trim_end_matches('/').trim_end_matches('*');
        if entry.ends_with('/') && !folder.is_empty() {
            let found = if entry.contains('*') {
                let (parent, stem) = folder.rsplit_once('/').unwrap_or(("", folder));
                std::fs::read_dir(root().join(parent))
                    .unwrap()
                    .flatten()
                    .any(|e| e.file_name().to_string_lossy().starts_with(stem))
            } else {
                root().join(folder).is_dir()
            };
            assert!(found, "DESIGN.md's layout names {entry}, which is not in the tree");
        }
    }
}
