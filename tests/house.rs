//! The house's size limits (docs/design.md), checked on the source: no
//! file in `src/` over 450 lines, and no function over 100 lines unless its
//! doc comment says, in words beginning "over 100 lines", why it is whole.

mod common;
use common::source::files;
use std::path::Path;

const MAX_FILE_LINES: usize = 450;
const MAX_FN_LINES: usize = 100;

/// A line's code, without its comment and the insides of its string and
/// character literals (so their braces do not count).
fn code(line: &str) -> String {
    let mut out = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '/' if chars.peek() == Some(&'/') => break,
            '"' => {
                while let Some(d) = chars.next() {
                    match d {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
            }
            // A character literal ('{', '\n'); a lifetime ('a) has no
            // closing quote right after.
            '\'' => {
                let skip = if chars.peek() == Some(&'\\') { 3 } else { 2 };
                let mut probe = chars.clone();
                let closes = (0..skip).filter_map(|_| probe.next()).last() == Some('\'');
                if closes {
                    for _ in 0..skip {
                        chars.next();
                    }
                }
            }
            c => out.push(c),
        }
    }
    out
}

/// The name of the function a line starts, if it starts one.
fn starts_fn(line: &str) -> Option<&str> {
    let t = line.trim_start();
    let t = t
        .strip_prefix("pub(crate) ")
        .or_else(|| t.strip_prefix("pub(super) "))
        .unwrap_or(t);
    let t = t.strip_prefix("pub ").unwrap_or(t);
    let t = t.strip_prefix("const ").unwrap_or(t);
    let t = t.strip_prefix("unsafe ").unwrap_or(t);
    let rest = t.strip_prefix("fn ")?;
    let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_'))?;
    Some(&rest[..end])
}

/// Every function of `text` over `MAX_FN_LINES` lines without a reason: its
/// name, first line and length. A multi-line string's braces are not seen
/// through; none of `src/` is so written.
fn long_functions(text: &str) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = vec![];
    for (i, line) in lines.iter().enumerate() {
        let Some(name) = starts_fn(line) else { continue };
        let (mut depth, mut opened) = (0i64, false);
        let mut end = None;
        for (j, l) in lines.iter().enumerate().skip(i) {
            let c = code(l);
            if !opened && c.trim_end().ends_with(';') {
                break; // A declaration without a body.
            }
            for ch in c.chars() {
                match ch {
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
            }
            if opened && depth == 0 {
                end = Some(j);
                break;
            }
        }
        let Some(end) = end else { continue };
        let length = end - i + 1;
        let reason = lines[..i]
            .iter()
            .rev()
            .take_while(|l| {
                let t = l.trim_start();
                t.starts_with("///") || t.starts_with("#[")
            })
            .any(|l| l.to_lowercase().contains("over 100 lines"));
        if length > MAX_FN_LINES && !reason {
            out.push((name.to_string(), i + 1, length));
        }
    }
    out
}

#[test]
fn no_file_or_function_is_too_long() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = vec![];
    files(&src, &mut all);
    all.sort();
    let mut faults = vec![];
    for p in &all {
        let text = std::fs::read_to_string(p).unwrap();
        let rel = p.strip_prefix(&src).unwrap().display();
        let n = text.lines().count();
        if n > MAX_FILE_LINES {
            faults.push(format!("src/{rel}: {n} lines (at most {MAX_FILE_LINES})"));
        }
        for (name, at, length) in long_functions(&text) {
            faults.push(format!(
                "src/{rel}:{at}: fn {name} is {length} lines (at most {MAX_FN_LINES}, or a doc comment saying why it is over 100 lines)"
            ));
        }
    }
    assert!(faults.is_empty(), "too long:\n{}", faults.join("\n"));
}

/// The checker measures what it must: a function's body across nested
/// braces, not fooled by braces in strings, characters or comments, and a
/// stated reason exempts it.
#[test]
fn the_length_checker_measures_functions() {
    let body = |n: usize| "    let x = '{'; // }\n    let s = \"}}\";\n".repeat(n / 2);
    let long = format!(
        "/// A sum.\npub fn long(a: u8) -> u8 {{\n    if a > 0 {{\n{}    }}\n    a\n}}\n",
        body(100)
    );
    let found = long_functions(&long);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!((found[0].0.as_str(), found[0].1, found[0].2), ("long", 2, 105));
    let short = format!("fn short<'a>(a: &'a u8) {{\n{}}}\nfn next() {{}}\n", body(98));
    assert!(long_functions(&short).is_empty());
    let excused = format!("/// Over 100 lines on purpose: one algorithm.\n{long}");
    let excused = excused.replacen("/// A sum.\n", "", 1);
    assert!(long_functions(&excused).is_empty());
    assert_eq!(long_functions("trait T {\n    fn f(&self);\n}\n"), vec![]);
}
