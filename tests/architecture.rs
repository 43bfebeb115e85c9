//! The layering of rrss-core, checked on its source.
//!
//! Every `crate::`, `super::` and `self::` path in the code of a module
//! (comments and doc links left out) is resolved to the module file it
//! names, through the `pub use` re-exports of `lib.rs` and the folders'
//! `mod.rs`. Then:
//!
//! * the motion side (`motion/`) names nothing of the robot, the plan or
//!   the stream, and the robot side (`robot/`) nothing of motion, plan or
//!   stream; `plan/` names nothing of `stream/`; the root modules
//!   (`real`, `lanes`, `error`, ...) name no folder;
//! * no module depends on itself through others (no import cycle).
//!
//! The checker is run on a small made-up crate with one violation of each
//! kind first, so that a checker that finds nothing fails too.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// A module path, `["plan", "gate"]`; the crate root is `[]`.
type Module = Vec<String>;

/// Which modules a module may name, by the first segment of the target
/// (`""` for a root module such as `real`).
fn allowed(from: &str, to: &str) -> bool {
    let root = |m: &str| !["motion", "robot", "plan", "stream"].contains(&m);
    match from {
        "motion" => to == "motion" || root(to),
        "robot" => to == "robot" || root(to),
        "plan" => to != "stream",
        "stream" => true,
        _ => root(to),
    }
}

/// The source files of a crate: module path -> text.
struct Crate {
    files: BTreeMap<Module, String>,
}

impl Crate {
    fn read(src: &Path) -> Crate {
        let mut files = BTreeMap::new();
        let mut stack = vec![src.to_path_buf()];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).expect("source folder") {
                let path = entry.expect("entry").path();
                if path.is_dir() {
                    stack.push(path);
                    continue;
                }
                if path.extension().is_none_or(|e| e != "rs") {
                    continue;
                }
                let rel = path.strip_prefix(src).expect("under src");
                let mut module: Module = rel
                    .iter()
                    .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
                    .collect();
                if matches!(module.last().map(String::as_str), Some("mod" | "lib")) {
                    module.pop();
                }
                files.insert(module, std::fs::read_to_string(&path).expect("read"));
            }
        }
        Crate { files }
    }

    fn is_folder(&self, m: &Module) -> bool {
        m.is_empty()
            || self
                .files
                .keys()
                .any(|k| k.len() > m.len() && k.starts_with(m))
    }
}

/// The code of a file without comments, doc comments and `#[cfg(test)]`
/// modules (tests may reach anywhere).
fn code(text: &str) -> String {
    let mut out = String::new();
    let mut in_tests = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") {
            in_tests = true;
        }
        if in_tests || t.starts_with("//") {
            continue;
        }
        out.push_str(line.split("//").next().unwrap_or(""));
        out.push('\n');
    }
    out
}

/// Every path of a `use` tree (`a::{b, c::{d, e}}` -> a::b, a::c::d, a::c::e).
fn expand(tree: &str, prefix: &str, out: &mut Vec<String>) {
    let tree = tree.trim();
    if let Some(open) = tree.find('{') {
        let head = format!("{prefix}{}", &tree[..open]);
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let (mut depth, mut start) = (0, 0);
        for (i, ch) in inner.char_indices() {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand(&inner[start..i], &head, out);
                    start = i + 1;
                }
                _ => {}
            }
        }
        expand(&inner[start..], &head, out);
    } else if !tree.is_empty() {
        let path = tree.split(" as ").next().unwrap_or(tree).trim();
        out.push(format!("{prefix}{path}"));
    }
}

/// Every path a file's code names: its `use` trees expanded, and the
/// `crate::`/`super::`/`self::` paths written inline.
fn paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("use ") {
        let before = rest[..i].chars().last();
        let after = &rest[i + 4..];
        let end = after.find(';').unwrap_or(after.len());
        if before.is_none_or(|c| !c.is_alphanumeric() && c != '_') {
            expand(&after[..end], "", &mut out);
        }
        rest = &after[end..];
    }
    let bytes: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let word_start = i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_');
        let tail: String = bytes[i..bytes.len().min(i + 7)].iter().collect();
        if word_start
            && ["crate::", "super::", "self::"]
                .iter()
                .any(|p| tail.starts_with(p))
        {
            let mut j = i;
            while j < bytes.len()
                && (bytes[j].is_alphanumeric() || bytes[j] == '_' || bytes[j] == ':')
            {
                j += 1;
            }
            out.push(bytes[i..j].iter().collect());
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The module a path written in `from` names, or `None` for paths
/// outside the crate (`core::`, `nalgebra::`, a local item).
fn resolve(krate: &Crate, from: &Module, path: &str, depth: usize) -> Option<Module> {
    let mut segs = path.split("::").filter(|s| !s.is_empty()).peekable();
    // The module whose items `self::` names: a folder's mod.rs is the
    // folder itself, a file is itself.
    let mut at: Module = match *segs.peek()? {
        "crate" => Vec::new(),
        "self" => from.clone(),
        "super" => from.clone(),
        _ => return None,
    };
    let mut first = true;
    for seg in segs {
        match seg {
            "crate" | "self" if first => {}
            "super" => {
                at.pop();
            }
            name => {
                let mut child = at.clone();
                child.push(name.to_string());
                if krate.files.contains_key(&child) {
                    at = child;
                } else if krate.is_folder(&at) && depth < 8 {
                    // A re-export of the folder (`pub use child::{Name, ..}`).
                    return reexport(krate, &at, name, depth).or(Some(at));
                } else {
                    return Some(at);
                }
            }
        }
        first = false;
    }
    Some(at)
}

/// The module that folder `folder` re-exports `name` from.
fn reexport(krate: &Crate, folder: &Module, name: &str, depth: usize) -> Option<Module> {
    let code = code(krate.files.get(folder)?);
    let mut used = Vec::new();
    for line in code.split(';') {
        if let Some(tree) = line.trim().strip_prefix("pub use ") {
            expand(tree, "", &mut used);
        }
    }
    let target = used.iter().find(|p| p.rsplit("::").next() == Some(name))?;
    resolve(krate, folder, &format!("self::{target}"), depth + 1)
}

/// The dependency graph between modules (a folder's mod.rs and lib.rs
/// naming their own children is declaration, not dependency).
fn graph(krate: &Crate) -> BTreeMap<Module, BTreeSet<Module>> {
    let mut edges = BTreeMap::new();
    for (module, text) in &krate.files {
        let mut deps = BTreeSet::new();
        for path in paths(&code(text)) {
            let Some(to) = resolve(krate, module, &path, 0) else {
                continue;
            };
            let own_child = krate.is_folder(module) && to.starts_with(module);
            if to != *module && !own_child && !module.is_empty() {
                deps.insert(to);
            }
        }
        edges.insert(module.clone(), deps);
    }
    edges
}

/// Every broken rule, as sentences.
fn violations(krate: &Crate) -> Vec<String> {
    let edges = graph(krate);
    let side = |m: &Module| {
        if krate.is_folder(&m[..1.min(m.len())].to_vec()) && !m.is_empty() {
            m[0].clone()
        } else {
            String::new()
        }
    };
    let mut out = Vec::new();
    for (from, deps) in &edges {
        for to in deps {
            if !allowed(&side(from), &side(to)) {
                out.push(format!("{} names {}", from.join("/"), to.join("/")));
            }
        }
    }
    // Cycles: depth-first search, reporting each back edge.
    fn visit(
        m: &Module,
        edges: &BTreeMap<Module, BTreeSet<Module>>,
        state: &mut BTreeMap<Module, u8>,
        out: &mut Vec<String>,
    ) {
        state.insert(m.clone(), 1);
        for to in edges.get(m).into_iter().flatten() {
            match state.get(to).copied().unwrap_or(0) {
                0 => visit(to, edges, state, out),
                1 => out.push(format!("cycle: {} and {}", m.join("/"), to.join("/"))),
                _ => {}
            }
        }
        state.insert(m.clone(), 2);
    }
    let mut state = BTreeMap::new();
    for m in edges.keys() {
        if !state.contains_key(m) {
            visit(m, &edges, &mut state, &mut out);
        }
    }
    out
}

#[test]
fn the_checker_finds_violations_and_cycles() {
    let file =
        |m: &[&str], text: &str| (m.iter().map(|s| s.to_string()).collect(), text.to_string());
    let krate = Crate {
        files: BTreeMap::from([
            file(
                &[],
                "pub mod motion;\npub mod robot;\npub use robot::Robot;\n",
            ),
            file(
                &["motion"],
                "pub mod law;\npub mod profile;\npub use profile::Profile;\n",
            ),
            // Names the robot through the root's re-export, in code only.
            file(
                &["motion", "law"],
                "//! [`crate::Robot`] in a doc is fine.\nfn f(r: &crate::Robot) {}\n",
            ),
            file(&["motion", "profile"], "use super::law::f;\n"),
            file(&["robot"], "pub mod geometry;\npub use geometry::Robot;\n"),
            file(
                &["robot", "geometry"],
                "use crate::motion::Profile;\npub struct Robot;\n",
            ),
            file(&["real"], "use crate::robot::{geometry::{Robot}};\n"),
            file(&["error"], "use crate::real::X;\n"),
            // A cycle among root modules.
            file(&["lanes"], "use crate::elementary::Y;\n"),
            file(&["elementary"], "use {crate::lanes::Z};\n"),
        ]),
    };
    let found = violations(&krate);
    for expected in [
        "motion/law names robot/geometry",
        "robot/geometry names motion/profile",
        "real names robot/geometry",
        "cycle: lanes and elementary",
    ] {
        assert!(
            found.iter().any(|f| f.starts_with(expected)
                || f.starts_with("cycle: elementary and lanes") && expected.starts_with("cycle")),
            "missed `{expected}` in {found:?}"
        );
    }
    assert!(!found.iter().any(|f| f.contains("error")), "{found:?}");
}

#[test]
fn rrss_core_keeps_its_layers_and_has_no_cycles() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/rrss-core/src");
    let krate = Crate::read(&src);
    for side in ["motion", "robot", "plan", "stream"] {
        assert!(
            krate.is_folder(&vec![side.to_string()]),
            "no folder {side}/"
        );
    }
    let found = violations(&krate);
    assert!(
        found.is_empty(),
        "rrss-core breaks its layering:\n{}",
        found.join("\n")
    );
    // The graph is not empty: the checker does see the crate's imports.
    let edges = graph(&krate);
    let plan_gate = vec!["plan".to_string(), "gate".to_string()];
    assert!(edges[&plan_gate].contains(&vec!["motion".to_string(), "profile".to_string()]));
}
