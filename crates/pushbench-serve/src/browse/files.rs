//! Serving files of the run folder and nothing else.
//!
//! A request names a path relative to the folder. It is refused unless every component is a
//! plain name (no `..`, `.`, empty part, absolute path, backslash or NUL), and unless the
//! file it resolves to — symlinks followed — is a regular file inside the folder. So neither
//! `../` (in any encoding: the router decodes before this check) nor a symlink pointing out
//! of the folder reaches anything else.

use std::path::{Component, Path, PathBuf};

/// Why a file is not served.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refusal {
    /// The path is not a plain relative path, or leads out of the folder.
    Forbidden(String),
    /// Nothing (no regular file) is there.
    NotFound,
}

/// The file `rel` names inside `root` (a canonical folder), if it may be served.
pub fn resolve(root: &Path, rel: &str) -> Result<PathBuf, Refusal> {
    if rel.is_empty() || rel.contains('\0') || rel.contains('\\') {
        return Err(Refusal::Forbidden(format!("bad path {rel:?}")));
    }
    let rel_path = Path::new(rel);
    let plain = rel
        .split('/')
        .all(|part| !part.is_empty() && part != "." && part != "..")
        && rel_path
            .components()
            .all(|c| matches!(c, Component::Normal(_)));
    if !plain {
        return Err(Refusal::Forbidden(format!("bad path {rel:?}")));
    }
    let joined = root.join(rel_path);
    let real = match joined.canonicalize() {
        Ok(p) => p,
        Err(_) => return Err(Refusal::NotFound),
    };
    if !real.starts_with(root) {
        return Err(Refusal::Forbidden(format!(
            "{rel:?} leads out of the run folder"
        )));
    }
    match std::fs::metadata(&real) {
        Ok(m) if m.is_file() => Ok(real),
        _ => Err(Refusal::NotFound),
    }
}

/// The `Content-Type` of a served file, by extension.
pub fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("png") => "image/png",
        Some("gif") => "image/gif",
        Some("json") => "application/json",
        Some("jsonl") => "application/x-ndjson",
        Some("csv") => "text/csv; charset=utf-8",
        Some("txt") | Some("md") => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_paths_to_regular_files_inside() {
        let base = std::env::temp_dir().join(format!("pbserve-files-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        let root = base.join("run");
        std::fs::create_dir_all(root.join("videos")).unwrap();
        std::fs::write(root.join("summary.json"), "{}").unwrap();
        std::fs::write(root.join("videos/a.gif"), "GIF").unwrap();
        std::fs::write(base.join("secret.txt"), "no").unwrap();
        std::os::unix::fs::symlink(base.join("secret.txt"), root.join("out.txt")).unwrap();
        std::os::unix::fs::symlink(root.join("summary.json"), root.join("in.json")).unwrap();
        std::os::unix::fs::symlink(&base, root.join("up")).unwrap();
        let root = root.canonicalize().unwrap();
        assert!(resolve(&root, "summary.json").is_ok());
        assert!(resolve(&root, "videos/a.gif").is_ok());
        assert!(resolve(&root, "in.json").is_ok());
        for bad in [
            "../secret.txt",
            "videos/../../secret.txt",
            "/etc/passwd",
            "./summary.json",
            "videos//a.gif",
            "a\\b",
            "x\0y",
            "",
            "..",
        ] {
            assert!(
                matches!(resolve(&root, bad), Err(Refusal::Forbidden(_))),
                "{bad:?}"
            );
        }
        assert!(matches!(
            resolve(&root, "out.txt"),
            Err(Refusal::Forbidden(_))
        ));
        assert!(matches!(
            resolve(&root, "up/secret.txt"),
            Err(Refusal::Forbidden(_))
        ));
        assert_eq!(resolve(&root, "videos"), Err(Refusal::NotFound));
        assert_eq!(resolve(&root, "missing.png"), Err(Refusal::NotFound));
        let _ = std::fs::remove_dir_all(&base);
    }
}
