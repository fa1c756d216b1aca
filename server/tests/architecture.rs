//! The module graph of `felis-server` as ARCHITECTURE.md promises it: no two modules name each
//! other (`crate::`, `super::` paths outside comments, parent–child pairs aside), and the runtime
//! (`mission`, `serve`, `control`, `policy`) imports nothing from the trainer.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Every module's source without comment lines, by module path (`mission::orchestrator`).
fn modules() -> BTreeMap<String, String> {
    fn walk(dir: &Path, root: &Path, out: &mut BTreeMap<String, String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, root, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(root).unwrap().with_extension("");
                let mut parts: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
                if matches!(parts.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                    parts.pop();
                }
                let text = std::fs::read_to_string(&path).unwrap();
                let code: Vec<&str> = text.lines().filter(|l| !l.trim_start().starts_with("//")).collect();
                out.insert(parts.join("::"), code.join("\n"));
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = BTreeMap::new();
    walk(&root, &root, &mut out);
    out
}

/// The module a `crate::…` / `super::…` path in module `from` names: its longest prefix that is a
/// module.
fn target(from: &str, path: &str, modules: &BTreeMap<String, String>) -> Option<String> {
    let mut base: Vec<&str> = if from.is_empty() { Vec::new() } else { from.split("::").collect() };
    let mut segs = path.split("::").peekable();
    match segs.peek().copied() {
        Some("crate") => {
            base.clear();
            segs.next();
        }
        Some("super") => {
            while segs.peek() == Some(&"super") {
                base.pop();
                segs.next();
            }
        }
        _ => return None,
    }
    let full: Vec<&str> = base.into_iter().chain(segs).collect();
    (1..=full.len()).rev().map(|k| full[..k].join("::")).find(|m| modules.contains_key(m))
}

/// Which modules each module names.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let modules = modules();
    let mut deps: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, code) in &modules {
        for (i, _) in code.match_indices("crate::").chain(code.match_indices("super::")) {
            if i > 0 && code.as_bytes()[i - 1].is_ascii_alphanumeric() {
                continue;
            }
            let end = code[i..].find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')).map_or(code.len(), |e| i + e);
            if let Some(t) = target(m, code[i..end].trim_end_matches(':'), &modules) {
                let related = t == *m || m.starts_with(&format!("{t}::")) || t.starts_with(&format!("{m}::"));
                if !related {
                    deps.entry(m.clone()).or_default().insert(t);
                }
            }
        }
    }
    deps
}

#[test]
fn no_two_modules_import_each_other() {
    let deps = graph();
    let circles: Vec<(&String, &String)> =
        deps.iter().flat_map(|(a, bs)| bs.iter().filter(|b| *a < **b && deps.get(*b).is_some_and(|d| d.contains(a))).map(move |b| (a, b))).collect();
    assert!(circles.is_empty(), "modules that import each other: {circles:?}");
    // The scan sees imports: the mission names its orchestrator's pieces.
    assert!(deps["mission::orchestrator"].contains("mission::transition"), "{:?}", deps["mission::orchestrator"]);
}

#[test]
fn the_runtime_imports_nothing_from_the_trainer() {
    let deps = graph();
    for (m, bs) in &deps {
        let runtime = ["mission", "serve", "control", "policy"].iter().any(|r| m == r || m.starts_with(&format!("{r}::")));
        if runtime {
            assert!(!bs.iter().any(|b| b == "train" || b.starts_with("train::")), "{m} imports {bs:?}");
        }
    }
    assert!(deps["train::navigation"].iter().any(|b| b.starts_with("policy")), "the scan sees train's imports of policy");
}
