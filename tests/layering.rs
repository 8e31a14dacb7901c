//! The layering of docs/design.md, checked on the source: a module of
//! `src/` may use only modules of the layers below its own. Test code
//! (after `#[cfg(test)]`, or a module's `tests.rs`) may reach further.

use std::collections::BTreeSet;
use std::path::Path;

/// The layers, bottom first; docs/design.md draws the same.
const LAYERS: &[&[&str]] = &[
    &["error"],
    &["state", "integrators", "ranks"],
    &["physics", "neighbours"],
    &["forces", "mobility"],
    &["system", "io"],
    &["scenes", "measures"],
    &["plots", "rundir"],
    &["driver"],
    &["analysis"],
    &["bench", "reproduce", "validation"],
];

fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// The crate modules `text` names (`crate::x`, and `x` inside
/// `use crate::{...}`).
fn used(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (k, _) in text.match_indices("crate::") {
        let rest = &text[k + 7..];
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find("};").unwrap_or(group.len());
            let mut depth = 0;
            let mut start = true;
            for (i, c) in group[..end].char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    ',' if depth == 0 => start = true,
                    c if start && c.is_ascii_lowercase() => {
                        let name: String = group[i..]
                            .chars()
                            .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                            .collect();
                        out.insert(name);
                        start = false;
                    }
                    c if !c.is_whitespace() => start = false,
                    _ => {}
                }
            }
        } else {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                .collect();
            out.insert(name);
        }
    }
    out.remove("");
    out
}

fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_module_uses_one_above_its_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = vec![];
    files(&src, &mut all);
    let mut checked = 0;
    let mut wrong = vec![];
    for path in &all {
        let rel = path.strip_prefix(&src).unwrap();
        let top = rel.iter().next().unwrap().to_str().unwrap().trim_end_matches(".rs");
        if ["lib", "main", "cli"].contains(&top) || path.ends_with("tests.rs") {
            continue;
        }
        let Some(own) = layer(top) else {
            panic!(
                "src/{} is in no layer of LAYERS (tests/layering.rs, docs/design.md)",
                rel.display()
            );
        };
        let text = std::fs::read_to_string(path).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap();
        for m in used(code) {
            if m == top {
                continue;
            }
            match layer(&m) {
                Some(l) if l < own => {}
                _ => wrong.push(format!("src/{} uses crate::{m}", rel.display())),
            }
        }
        checked += 1;
    }
    assert!(checked > 50, "{checked} files");
    assert!(wrong.is_empty(), "imports against the layering:\n{}", wrong.join("\n"));
}

/// The checker sees what it must: a brace group, nested groups and a path.
#[test]
fn the_checker_finds_every_module_named() {
    let text = "use crate::a::X;\nuse crate::{b::{self, Y}, c, d::Z};\nlet x = crate::e::f();";
    let got: Vec<String> = used(text).into_iter().collect();
    assert_eq!(got, ["a", "b", "c", "d", "e"]);
}
