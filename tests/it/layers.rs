//! The architecture's rules, checked from the code itself: the crate's top-level modules are
//! layers (ARCHITECTURE.md, "Layers"), each importing only from the layers below it, and no
//! two files import each other, directly or around a circle. Every `use` statement (braces
//! expanded) and every `crate::`/`super::`/`self::` path in the code is read, comments
//! aside, and resolved to the file of the module it names.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, bottom first: a module may import from its own layer and those before it.
const LAYERS: &[&[&str]] = &[
    &["error", "rng", "stats", "host", "hash"],
    &["log"],
    &["store"],
    &["fdm"],
    &["task"],
    &["agent"],
    &["config"],
    &["backend"],
    &["train"],
    &["sweep"],
    &["report"],
    &["cli"],
    &["commands"],
    &["main"],
];

fn layer_of(top: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&top))
}

/// Every .rs file under src/ as (module path, text); `lib.rs` is the crate root, `main.rs`
/// the binary (module `main`).
fn sources(src: &Path) -> BTreeMap<Vec<String>, String> {
    fn walk(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let mut files = vec![];
    walk(src, &mut files);
    files
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(src).unwrap().with_extension("");
            let mut path: Vec<String> = rel.components().map(|c| c.as_os_str().to_string_lossy().to_string()).collect();
            if path.last().is_some_and(|s| s == "mod" || s == "lib") {
                path.pop();
            }
            (path, std::fs::read_to_string(&p).unwrap())
        })
        .collect()
}

/// The text without `//` comments (doc comments included) and string literals.
fn code_of(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let mut in_str = false;
        let mut prev = ' ';
        let mut kept = String::new();
        let chars: Vec<char> = line.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            let c = chars[i];
            if in_str {
                if c == '"' && prev != '\\' {
                    in_str = false;
                }
            } else if c == '"' {
                in_str = true;
            } else if c == '/' && chars.get(i + 1) == Some(&'/') {
                break;
            } else {
                kept.push(c);
            }
            prev = if prev == '\\' && c == '\\' { ' ' } else { c };
            i += 1;
        }
        out.push_str(&kept);
        out.push('\n');
    }
    out
}

/// The paths a `use` tree names (`a::{b, c::{d, e}}` → a::b, a::c::d, a::c::e).
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    match tree.find('{') {
        None => vec![tree.split(" as ").next().unwrap_or("").trim().to_string()],
        Some(i) => {
            let prefix = tree[..i].trim_end_matches("::").trim();
            let inner = &tree[i + 1..tree.rfind('}').unwrap_or(tree.len())];
            let mut parts = vec![];
            let (mut depth, mut start) = (0, 0);
            for (k, c) in inner.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        parts.push(&inner[start..k]);
                        start = k + 1;
                    }
                    _ => {}
                }
            }
            parts.push(&inner[start..]);
            parts
                .into_iter()
                .filter(|p| !p.trim().is_empty())
                .flat_map(expand)
                .map(|p| if p == "self" { prefix.to_string() } else { format!("{prefix}::{p}") })
                .collect()
        }
    }
}

/// The inline module (`mod name { ... }`, e.g. a file's `mod tests`) each line of `code` is
/// in, as the path of names below the file's module.
fn inline_modules(code: &str) -> Vec<Vec<String>> {
    let mut out = vec![];
    let mut stack: Vec<(String, usize)> = vec![];
    let mut depth = 0usize;
    for line in code.lines() {
        out.push(stack.iter().map(|(n, _)| n.clone()).collect());
        let words: Vec<&str> =
            line.split(|c: char| !(c.is_alphanumeric() || c == '_' || c == '{' || c == '}')).filter(|w| !w.is_empty()).collect();
        for (k, w) in words.iter().enumerate() {
            if *w == "mod" {
                if let (Some(name), Some(next)) = (words.get(k + 1), words.get(k + 2)) {
                    if next.starts_with('{') {
                        stack.push((name.to_string(), depth));
                    }
                }
            }
        }
        for c in line.chars() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth = depth.saturating_sub(1);
                    if stack.last().is_some_and(|(_, d)| *d == depth) {
                        stack.pop();
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// The paths a file names, each with the inline module it is named in: its `use` trees, and
/// `crate::`/`super::`/`self::` paths elsewhere.
fn named_paths(code: &str) -> Vec<(Vec<String>, String)> {
    let inline = inline_modules(code);
    let mut out = vec![];
    let mut pending: Option<(Vec<String>, String)> = None;
    for (n, line) in code.lines().enumerate() {
        let t = line.trim_start();
        if let Some((m, p)) = pending.as_mut() {
            p.push_str(line);
            if line.contains(';') {
                out.extend(expand(p.split(';').next().unwrap_or("")).into_iter().map(|x| (m.clone(), x)));
                pending = None;
            }
            continue;
        }
        let stmt = t.strip_prefix("pub(crate) use ").or_else(|| t.strip_prefix("pub use ")).or_else(|| t.strip_prefix("use "));
        match stmt {
            Some(s) if s.contains(';') => out.extend(expand(s.split(';').next().unwrap_or("")).into_iter().map(|x| (inline[n].clone(), x))),
            Some(s) => pending = Some((inline[n].clone(), s.to_string())),
            None => {
                let chars: Vec<char> = line.chars().collect();
                let mut i = 0;
                while i < chars.len() {
                    let at_word = i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_' || chars[i - 1] == ':');
                    let tail: String = chars[i..chars.len().min(i + 7)].iter().collect();
                    if at_word && (tail.starts_with("crate::") || tail.starts_with("super::") || tail.starts_with("self::")) {
                        let mut j = i;
                        while j < chars.len() && (chars[j].is_alphanumeric() || chars[j] == '_' || chars[j] == ':') {
                            j += 1;
                        }
                        out.push((inline[n].clone(), chars[i..j].iter().collect::<String>().trim_end_matches(':').to_string()));
                        i = j;
                    } else {
                        i += 1;
                    }
                }
            }
        }
    }
    out
}

/// The module file a path names from module `here` (its longest prefix that is a module).
fn resolve(path: &str, here: &[String], modules: &BTreeSet<Vec<String>>) -> Option<Vec<String>> {
    let segs: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
    let mut base: Vec<String> = match segs.first()? {
        &"crate" => vec![],
        &"self" => here.to_vec(),
        &"super" => {
            let mut b = here.to_vec();
            b.pop();
            b
        }
        first => {
            // A child module of this one (`use lane::Lane;` after `mod lane;`).
            let mut child = here.to_vec();
            child.push(first.to_string());
            if !modules.contains(&child) {
                return None;
            }
            here.to_vec()
        }
    };
    let mut k = if matches!(segs[0], "crate" | "self" | "super") { 1 } else { 0 };
    while k < segs.len() && segs[k] == "super" {
        base.pop();
        k += 1;
    }
    let mut found = if modules.contains(&base) { Some(base.clone()) } else { None };
    for s in &segs[k..] {
        base.push(s.to_string());
        if modules.contains(&base) {
            found = Some(base.clone());
        } else {
            break;
        }
    }
    found
}

/// File → files it imports (module paths), the crate root aside.
fn graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = sources(&src);
    let modules: BTreeSet<Vec<String>> = files.keys().cloned().collect();
    let mut g = BTreeMap::new();
    for (m, text) in &files {
        if m.is_empty() {
            continue;
        }
        let deps: BTreeSet<Vec<String>> = named_paths(&code_of(text))
            .iter()
            .filter_map(|(inline, p)| resolve(p, &[m.clone(), inline.clone()].concat(), &modules))
            .filter(|d| d != m && !d.is_empty())
            .collect();
        g.insert(m.clone(), deps);
    }
    g
}

#[test]
fn every_layer_imports_only_from_the_layers_below() {
    let g = graph();
    assert!(g.len() > 50, "the source tree was not read: {} files", g.len());
    let mut upward = vec![];
    for (from, deps) in &g {
        let lf = layer_of(&from[0])
            .unwrap_or_else(|| panic!("src/{}: module `{}` is in no layer of tests/it/layers.rs", from.join("/"), from[0]));
        for to in deps {
            let lt = layer_of(&to[0]).unwrap_or_else(|| panic!("module `{}` is in no layer", to[0]));
            if lt > lf {
                upward.push(format!("{} -> {}", from.join("::"), to.join("::")));
            }
        }
    }
    assert!(upward.is_empty(), "imports that run up a layer:\n  {}", upward.join("\n  "));
}

#[test]
fn no_files_import_each_other_in_a_circle() {
    let g = graph();
    // Tarjan's strongly connected components.
    struct T<'a> {
        g: &'a BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        index: BTreeMap<&'a [String], usize>,
        low: BTreeMap<&'a [String], usize>,
        stack: Vec<&'a [String]>,
        on: BTreeSet<&'a [String]>,
        next: usize,
        cycles: Vec<Vec<String>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a [String]) {
        t.index.insert(v, t.next);
        t.low.insert(v, t.next);
        t.next += 1;
        t.stack.push(v);
        t.on.insert(v);
        for w in t.g.get(v).into_iter().flatten() {
            let w: &'a [String] = w.as_slice();
            if !t.g.contains_key(w) {
                continue;
            }
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                let lv = t.low[v];
                t.low.insert(v, lv.min(lw));
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low[v];
                t.low.insert(v, lv.min(iw));
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = vec![];
            while let Some(w) = t.stack.pop() {
                t.on.remove(w);
                comp.push(w.join("::"));
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                t.cycles.push(comp);
            }
        }
    }
    let mut t = T { g: &g, index: BTreeMap::new(), low: BTreeMap::new(), stack: vec![], on: BTreeSet::new(), next: 0, cycles: vec![] };
    for v in g.keys() {
        if !t.index.contains_key(v.as_slice()) {
            visit(&mut t, v.as_slice());
        }
    }
    let text: Vec<String> = t.cycles.iter().map(|c| c.join(" <-> ")).collect();
    assert!(text.is_empty(), "files that import each other (directly or around a circle):\n  {}", text.join("\n  "));
}

#[test]
fn the_checker_reads_use_trees_and_relative_paths() {
    assert_eq!(expand("crate::a::{b, c::{d, e as f}, self}"), vec!["crate::a::b", "crate::a::c::d", "crate::a::c::e", "crate::a"]);
    let modules: BTreeSet<Vec<String>> =
        [vec!["x"], vec!["x", "y"], vec!["x", "z"]].into_iter().map(|v| v.into_iter().map(String::from).collect()).collect();
    let here: Vec<String> = vec!["x".into(), "y".into()];
    assert_eq!(resolve("super::z::Thing", &here, &modules), Some(vec!["x".to_string(), "z".to_string()]));
    assert_eq!(resolve("crate::x::Thing", &here, &modules), Some(vec!["x".to_string()]));
    assert_eq!(named_paths(&code_of("let a = crate::x::y::f(); // crate::x::z\n")), vec![(vec![], "crate::x::y::f".to_string())]);
    // `super` in a file's inline `mod tests` is the file's own module.
    let paths = named_paths(&code_of("fn f() {}\n#[cfg(test)]\nmod tests {\n    use super::*;\n}\n"));
    assert_eq!(paths, vec![(vec!["tests".to_string()], "super::*".to_string())]);
    let here: Vec<String> = vec!["x".into(), "y".into(), "tests".into()];
    assert_eq!(resolve("super::*", &here, &modules), Some(vec!["x".to_string(), "y".to_string()]));
}
