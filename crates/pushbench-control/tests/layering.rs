//! Honest layering: controllers and perception see the world only through the task spec and
//! observations. Every `src/**/*.rs` of this crate, with its `#[cfg(test)]` items, comments and
//! string literals removed, may name only these paths of the world crate (`pushbench_sim`):
//!
//! - `spec`: the task specification (geometry and physics redacted to the visibility level);
//! - `task`: the task enum, its success rule, step limit and default goal (public knowledge);
//! - `render`: the observation image type and the camera's look (what every frame shows);
//! - `geometry`: a re-export of `pushbench_planar::geometry` (plain 2-D maths);
//! - `coverage`: exact polygon overlap (plain geometry, applied to the spec's polygon);
//! - `physics`: the Chipmunk world builder. A controller's twin is its own physics hypothesis,
//!   built from plain data it holds (the spec's pieces, its own estimates of mass, moment and
//!   centre of gravity, the stated or default pusher drive); it never reaches the evaluation
//!   world;
//! - `SimError`: the world crate's error type.
//!
//! Never `env`, `world`, `block`, `letters`, `chipmunk` or anything else: those hold the true
//! block (mass properties included) and the running simulation. Tests may use them (they play
//! the harness).

use std::path::{Path, PathBuf};

const ALLOWED: &[&str] = &[
    "spec", "task", "render", "geometry", "coverage", "physics", "SimError",
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The code with comments, string and character literals blanked (newlines kept), so that
/// braces and paths are only those of the code itself.
fn code_only(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let blank = |out: &mut Vec<u8>, s: &[u8]| {
        out.extend(s.iter().map(|&c| if c == b'\n' { b'\n' } else { b' ' }));
    };
    let mut i = 0;
    while i < b.len() {
        let rest = &b[i..];
        if rest.starts_with(b"//") {
            let end = rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
            blank(&mut out, &rest[..end]);
            i += end;
        } else if rest.starts_with(b"/*") {
            let (mut depth, mut k) = (0usize, 0);
            while k < rest.len() {
                if rest[k..].starts_with(b"/*") {
                    depth += 1;
                    k += 2;
                } else if rest[k..].starts_with(b"*/") {
                    depth -= 1;
                    k += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    k += 1;
                }
            }
            blank(&mut out, &rest[..k]);
            i += k;
        } else if let Some(len) = raw_string_len(rest) {
            blank(&mut out, &rest[..len]);
            i += len;
        } else if rest[0] == b'"' {
            let mut k = 1;
            while k < rest.len() && rest[k] != b'"' {
                k += if rest[k] == b'\\' { 2 } else { 1 };
            }
            let k = (k + 1).min(rest.len());
            blank(&mut out, &rest[..k]);
            i += k;
        } else if rest[0] == b'\'' {
            // A character literal ('x', '\n', '\'', '\u{..}'), or else a lifetime ('a).
            let len = if rest.get(1) == Some(&b'\\') {
                rest[3..]
                    .iter()
                    .position(|&c| c == b'\'')
                    .map_or(1, |p| p + 4)
            } else {
                let s = &src[i + 1..];
                s.chars()
                    .next()
                    .map(char::len_utf8)
                    .filter(|&n| s[n..].starts_with('\''))
                    .map_or(1, |n| n + 2)
            };
            blank(&mut out, &rest[..len]);
            i += len;
        } else {
            out.push(rest[0]);
            i += 1;
        }
    }
    String::from_utf8(out).expect("blanking keeps UTF-8")
}

/// Length of a raw string literal (`r"…"`, `r#"…"#`, `br"…"`) at the start of `s`.
fn raw_string_len(s: &[u8]) -> Option<usize> {
    let start = if s.starts_with(b"br") {
        2
    } else if s.starts_with(b"r") {
        1
    } else {
        return None;
    };
    let hashes = s[start..].iter().take_while(|&&c| c == b'#').count();
    if s.get(start + hashes) != Some(&b'"') {
        return None;
    }
    let mut close = vec![b'"'];
    close.extend(std::iter::repeat_n(b'#', hashes));
    let body = start + hashes + 1;
    let end = s[body..]
        .windows(close.len())
        .position(|w| w == close.as_slice())?;
    Some(body + end + close.len())
}

/// The code with every item carrying `#[cfg(test)]` blanked (through its matching brace, or
/// its `;` for a brace-less item such as a `use`; newlines kept).
fn strip_cfg_test(code: &str) -> String {
    let mut out = String::with_capacity(code.len());
    let mut rest = code;
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let item = &rest[at..];
        let b = item.as_bytes();
        let (brace, semi) = (item.find('{'), item.find(';'));
        let end = match (brace, semi) {
            (Some(o), s) if s.is_none_or(|s| o < s) => {
                let mut depth = 0usize;
                let mut k = o;
                loop {
                    match b.get(k) {
                        Some(b'{') => depth += 1,
                        Some(b'}') => {
                            depth -= 1;
                            if depth == 0 {
                                break k + 1;
                            }
                        }
                        Some(_) => {}
                        None => panic!("unbalanced braces after #[cfg(test)]"),
                    }
                    k += 1;
                }
            }
            (_, Some(s)) => s + 1,
            _ => item.len(),
        };
        // Keep the line count, so that reported lines are the file's.
        out.extend(item[..end].chars().filter(|&c| c == '\n'));
        rest = &item[end..];
    }
    out.push_str(rest);
    out
}

/// The first path segments named after each `pushbench_sim` in `code` (groups expanded one
/// level: `pushbench_sim::{spec::TaskSpec, env}` names `spec` and `env`); `None` for a
/// `pushbench_sim` not followed by `::` (an alias or a bare crate import).
fn world_paths(code: &str) -> Vec<(usize, Option<String>)> {
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut found = Vec::new();
    for (at, _) in code.match_indices("pushbench_sim") {
        let before = code[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let line = code[..at].matches('\n').count() + 1;
        let after = code[at + "pushbench_sim".len()..].trim_start();
        let Some(path) = after.strip_prefix("::") else {
            found.push((line, None));
            continue;
        };
        let path = path.trim_start();
        if let Some(group) = path.strip_prefix('{') {
            let mut depth = 0usize;
            let mut item_start = true;
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && depth == 0 && !c.is_whitespace() => {
                        found.push((line, Some(ident(&group[k..]))));
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            found.push((line, Some(ident(path))));
        }
    }
    found
}

fn violations(code: &str) -> Vec<String> {
    world_paths(&strip_cfg_test(&code_only(code)))
        .into_iter()
        .filter_map(|(line, seg)| match seg {
            Some(s) if ALLOWED.contains(&s.as_str()) => None,
            Some(s) => Some(format!("line {line}: pushbench_sim::{s}")),
            None => Some(format!("line {line}: pushbench_sim without a path")),
        })
        .collect()
}

#[test]
fn controllers_and_perception_import_only_the_spec_task_and_observation_types() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    assert!(files.len() > 20, "found only {} source files", files.len());
    let mut bad = Vec::new();
    for f in &files {
        let src = std::fs::read_to_string(f).unwrap();
        for v in violations(&src) {
            bad.push(format!("{}: {v}", f.strip_prefix(&root).unwrap().display()));
        }
    }
    assert!(
        bad.is_empty(),
        "pushbench-control reaches past the task spec (allowed: {ALLOWED:?}):\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_scanner_sees_grouped_and_aliased_paths_and_skips_tests_comments_and_strings() {
    let src = r##"
use pushbench_sim::spec::TaskSpec;
use pushbench_sim::{task::Task, env::Env};
use pushbench_sim as sim;
// use pushbench_sim::world::World;
/* pushbench_sim::block { */
const S: &str = "pushbench_sim::letters {";
const R: &str = r#"pushbench_sim::chipmunk"#;
const C: char = '{';
fn f<'a>(x: &'a str) -> &'a str { x }
#[cfg(test)]
mod tests {
    use pushbench_sim::env::Env;
    fn g() { if true { let _ = '}'; } }
}
#[cfg(test)]
use pushbench_sim::world::World;
fn h() -> pushbench_sim::block::BlockGeometry { todo!() }
"##;
    let v = violations(src);
    assert_eq!(v.len(), 3, "{v:?}");
    assert!(v[0].starts_with("line 3:") && v[0].ends_with("pushbench_sim::env"));
    assert!(v[1].starts_with("line 4:") && v[1].ends_with("without a path"));
    assert!(v[2].starts_with("line 18:") && v[2].ends_with("pushbench_sim::block"));
}
