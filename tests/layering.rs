//! The layering of docs/design.md, checked on the source: a module of
//! `src/` may use only modules of the layers below its own. Test code
//! (after `#[cfg(test)]`, or a module's `tests.rs`) may reach further.

mod common;
use common::source::files;
use std::collections::BTreeSet;
use std::path::Path;

/// The layers, bottom first; docs/design.md draws the same.
const LAYERS: &[&[&str]] = &[
    &["error"],
    &["state", "ranks"],
    &["integrators", "physics", "neighbours"],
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

/// What a file of room `room` (a folder of `src/`) imports of the room's
/// other parts: `crate::room::x`, and `super::x` where super is the room
/// (a file directly in it, or a part's `mod.rs`).
fn room_uses(room: &str, rel: &Path, code: &str) -> BTreeSet<String> {
    let depth = rel.components().count();
    let part_root = depth == 2 || rel.ends_with("mod.rs") && depth == 3;
    let name = |rest: &str| -> String {
        rest.chars()
            .take_while(|c| c.is_ascii_lowercase() || *c == '_')
            .collect()
    };
    let mut out = BTreeSet::new();
    for (k, _) in code.match_indices(&format!("crate::{room}::")) {
        out.insert(name(&code[k + room.len() + 9..]));
    }
    if part_root {
        for (k, _) in code.match_indices("super::") {
            // `super::{a, b}` names several parts.
            let rest = &code[k + 7..];
            match rest.strip_prefix('{') {
                Some(group) => {
                    for item in group[..group.find('}').unwrap_or(0)].split(',') {
                        out.insert(name(item.trim()));
                    }
                }
                None => {
                    out.insert(name(rest));
                }
            }
        }
    }
    out.remove("");
    out
}

/// Within a room, the parts (its files and folders) import one another
/// without a circle: a newcomer can read them bottom up.
#[test]
fn no_room_has_an_import_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut circles = vec![];
    for room in std::fs::read_dir(&src)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
    {
        let name = room.file_name().unwrap().to_str().unwrap().to_string();
        let mut all = vec![];
        files(&room, &mut all);
        let part = |p: &Path| -> String {
            let rel = p.strip_prefix(&room).unwrap();
            rel.iter()
                .next()
                .unwrap()
                .to_str()
                .unwrap()
                .trim_end_matches(".rs")
                .to_string()
        };
        let parts: BTreeSet<String> = all.iter().map(|p| part(p)).filter(|p| p != "mod").collect();
        let mut edges: BTreeSet<(String, String)> = BTreeSet::new();
        for path in &all {
            let from = part(path);
            if from == "mod" || path.ends_with("tests.rs") {
                continue;
            }
            let text = std::fs::read_to_string(path).unwrap();
            let code = text.split("#[cfg(test)]").next().unwrap();
            let rel = path.strip_prefix(&src).unwrap();
            for to in room_uses(&name, rel, code) {
                if to != from && parts.contains(&to) {
                    edges.insert((from.clone(), to));
                }
            }
        }
        // A circle: some part reaches itself.
        for start in &parts {
            let mut seen = BTreeSet::new();
            let mut stack: Vec<String> = edges
                .iter()
                .filter(|(a, _)| a == start)
                .map(|(_, b)| b.clone())
                .collect();
            while let Some(p) = stack.pop() {
                if &p == start {
                    circles.push(format!("src/{name}: {start} reaches itself"));
                    break;
                }
                if seen.insert(p.clone()) {
                    stack.extend(edges.iter().filter(|(a, _)| *a == p).map(|(_, b)| b.clone()));
                }
            }
        }
    }
    assert!(
        circles.is_empty(),
        "import circles inside a room:\n{}",
        circles.join("\n")
    );
}

/// The circle checker sees the imports it must: by `crate::room::`, by a
/// part's `super::` (one or a group), and not a part's own `super::`.
#[test]
fn the_circle_checker_finds_the_parts_named() {
    let code = "use super::{frames::Frame, pictures};\nuse crate::analysis::run::Findings;";
    let top: Vec<String> = room_uses("analysis", Path::new("analysis/render.rs"), code)
        .into_iter()
        .collect();
    assert_eq!(top, ["frames", "pictures", "run"]);
    let inner: Vec<String> = room_uses("analysis", Path::new("analysis/run/side_view.rs"), code)
        .into_iter()
        .collect();
    assert_eq!(inner, ["run"]);
}
