//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The crate's folder.
pub fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The committed trimmed recordings.
pub fn fixtures() -> PathBuf {
    crate_dir().join("tests/fixtures")
}

/// `../shared/recordings` beside the project, when it exists.
pub fn shared_recordings() -> Option<PathBuf> {
    let p = crate_dir().join("../shared/recordings");
    p.is_dir().then_some(p)
}

/// Every file below `root` (any depth) that `keep` accepts, sorted.
pub fn files_below(
    root: &std::path::Path,
    keep: impl Fn(&std::path::Path) -> bool,
) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if keep(&p) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Every folder below `root` that holds a server.sexp.
pub fn recording_dirs(root: &std::path::Path) -> Vec<PathBuf> {
    let sexp = |p: &std::path::Path| p.file_name().is_some_and(|n| n == "server.sexp");
    files_below(root, sexp)
        .into_iter()
        .filter_map(|p| p.parent().map(std::path::Path::to_path_buf))
        .collect()
}
