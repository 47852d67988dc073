//! Honest layering: controllers and perception see the world only through the task spec and
//! observations. Every `src/**/*.rs` of this crate, parsed with `syn` and with its
//! `#[cfg(test)]` items left out, may name only these paths of the world crate
//! (`pushbench_sim`):
//!
//! - `spec`: the task specification (geometry and physics redacted to the visibility level);
//! - `task`: the task enum, its success rule, step limit and default goal (public knowledge);
//! - `render`: the observation image type and the camera's look (what every frame shows);
//! - `geometry`, `coverage`: re-exports of `pushbench_planar` (plain 2-D maths, polygon
//!   overlap applied to the spec's polygon);
//! - `physics`: the Chipmunk world builder. A controller's twin is its own physics hypothesis,
//!   built from plain data it holds (the spec's pieces, its own estimates of mass, moment and
//!   centre of gravity, the stated or default pusher drive); it never reaches the evaluation
//!   world;
//! - `SimError`: the world crate's error type.
//!
//! Never `env`, `world`, `block`, `letters` or anything else: those hold the true block (mass
//! properties included) and the running simulation. Tests may use them (they play the
//! harness).

use std::path::{Path, PathBuf};

use proc_macro2::{TokenStream, TokenTree};
use syn::visit::{self, Visit};

const ALLOWED: &[&str] = &[
    "spec", "task", "render", "geometry", "coverage", "physics", "SimError",
];
const WORLD: &str = "pushbench_sim";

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

/// Whether attributes include `#[cfg(test)]`.
fn is_test_only(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().is_ident("cfg") && a.parse_args::<syn::Ident>().is_ok_and(|i| i == "test")
    })
}

/// Collects the segment named after every `pushbench_sim` (in paths, `use` trees and macro
/// bodies), with its line; `None` for an alias or a bare crate import.
#[derive(Default)]
struct WorldPaths(Vec<(usize, Option<String>)>);

impl WorldPaths {
    fn tokens(&mut self, tokens: TokenStream) {
        let tt: Vec<TokenTree> = tokens.into_iter().collect();
        for (k, t) in tt.iter().enumerate() {
            match t {
                TokenTree::Group(g) => self.tokens(g.stream()),
                TokenTree::Ident(i) if i == WORLD => {
                    let next = match (tt.get(k + 1), tt.get(k + 2), tt.get(k + 3)) {
                        (Some(TokenTree::Punct(a)), Some(TokenTree::Punct(b)), Some(seg))
                            if a.as_char() == ':' && b.as_char() == ':' =>
                        {
                            Some(seg.to_string())
                        }
                        _ => None,
                    };
                    self.0.push((i.span().start().line, next));
                }
                _ => {}
            }
        }
    }

    fn use_tree(&mut self, line: usize, tree: &syn::UseTree) {
        match tree {
            syn::UseTree::Path(p) => self.0.push((line, Some(p.ident.to_string()))),
            syn::UseTree::Name(n) => self.0.push((line, Some(n.ident.to_string()))),
            syn::UseTree::Rename(r) => self.0.push((line, Some(r.ident.to_string()))),
            syn::UseTree::Glob(_) => self.0.push((line, Some("*".into()))),
            syn::UseTree::Group(g) => g.items.iter().for_each(|t| self.use_tree(line, t)),
        }
    }
}

impl<'ast> Visit<'ast> for WorldPaths {
    fn visit_item(&mut self, i: &'ast syn::Item) {
        let attrs = match i {
            syn::Item::Const(x) => &x.attrs,
            syn::Item::Enum(x) => &x.attrs,
            syn::Item::ExternCrate(x) => &x.attrs,
            syn::Item::Fn(x) => &x.attrs,
            syn::Item::Impl(x) => &x.attrs,
            syn::Item::Macro(x) => &x.attrs,
            syn::Item::Mod(x) => &x.attrs,
            syn::Item::Static(x) => &x.attrs,
            syn::Item::Struct(x) => &x.attrs,
            syn::Item::Trait(x) => &x.attrs,
            syn::Item::Type(x) => &x.attrs,
            syn::Item::Union(x) => &x.attrs,
            syn::Item::Use(x) => &x.attrs,
            _ => return visit::visit_item(self, i),
        };
        if !is_test_only(attrs) {
            visit::visit_item(self, i);
        }
    }

    fn visit_impl_item(&mut self, i: &'ast syn::ImplItem) {
        if let syn::ImplItem::Fn(f) = i
            && is_test_only(&f.attrs)
        {
            return;
        }
        visit::visit_impl_item(self, i);
    }

    fn visit_item_use(&mut self, u: &'ast syn::ItemUse) {
        let mut tree = &u.tree;
        // `use ::pushbench_sim…` and `use pushbench_sim…` alike; groups at the top level too.
        let line = u.use_token.span.start().line;
        let mut roots = vec![tree];
        if let syn::UseTree::Group(g) = tree {
            roots = g.items.iter().collect();
        }
        for root in roots {
            tree = root;
            match tree {
                syn::UseTree::Path(p) if p.ident == WORLD => self.use_tree(line, &p.tree),
                syn::UseTree::Name(n) if n.ident == WORLD => self.0.push((line, None)),
                syn::UseTree::Rename(r) if r.ident == WORLD => self.0.push((line, None)),
                _ => {}
            }
        }
    }

    fn visit_path(&mut self, p: &'ast syn::Path) {
        let segs: Vec<_> = p.segments.iter().collect();
        if segs.first().is_some_and(|s| s.ident == WORLD) {
            let line = segs[0].ident.span().start().line;
            self.0
                .push((line, segs.get(1).map(|s| s.ident.to_string())));
        }
        visit::visit_path(self, p);
    }

    fn visit_macro(&mut self, m: &'ast syn::Macro) {
        self.tokens(m.tokens.clone());
        visit::visit_macro(self, m);
    }

    fn visit_item_extern_crate(&mut self, e: &'ast syn::ItemExternCrate) {
        if e.ident == WORLD {
            self.0.push((e.ident.span().start().line, None));
        }
    }
}

fn violations(src: &str) -> Vec<String> {
    let file = syn::parse_file(src).expect("a source file syn can parse");
    let mut found = WorldPaths::default();
    found.visit_file(&file);
    found
        .0
        .into_iter()
        .filter_map(|(line, seg)| match seg {
            Some(s) if ALLOWED.contains(&s.as_str()) => None,
            Some(s) => Some(format!("line {line}: {WORLD}::{s}")),
            None => Some(format!(
                "line {line}: {WORLD} without a path (alias or crate import)"
            )),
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
fn the_scanner_sees_grouped_aliased_and_macro_paths_and_skips_tests_and_comments() {
    let src = r##"
use pushbench_sim::spec::TaskSpec;
use pushbench_sim::{task::Task, env::Env};
use pushbench_sim as sim;
// use pushbench_sim::world::World;
const S: &str = "pushbench_sim::letters";
#[cfg(test)]
mod tests {
    use pushbench_sim::env::Env;
}
#[cfg(test)]
use pushbench_sim::world::World;
fn h() -> pushbench_sim::block::BlockGeometry { todo!() }
fn g() { let _ = format!("{:?}", pushbench_sim::world::WALLS); }
struct X;
impl X {
    #[cfg(test)]
    fn t() { let _ = pushbench_sim::letters::LETTERS; }
}
"##;
    let v = violations(src);
    assert_eq!(v.len(), 4, "{v:?}");
    assert!(v[0].starts_with("line 3:") && v[0].ends_with("pushbench_sim::env"));
    assert!(v[1].starts_with("line 4:") && v[1].contains("without a path"));
    assert!(v[2].starts_with("line 13:") && v[2].ends_with("pushbench_sim::block"));
    assert!(v[3].starts_with("line 14:") && v[3].ends_with("pushbench_sim::world"));
}
