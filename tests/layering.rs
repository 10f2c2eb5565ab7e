//! The layering of docs/architecture.md, kept honest: a module of the
//! library refers only to the modules below it (magmaOffenburg keeps such a
//! test). A cycle flows down protocol -> world -> strategy -> skills, the
//! agent owns the loop over them, the trainer drives agents; a lower layer
//! reaching up (say, a skill reading the agent's files) fails here.

mod common;

use std::collections::BTreeSet;
use std::path::PathBuf;

/// The library's modules from the bottom up: a module may use
/// (`crate::NAME`) the modules of the rows below its own, never its own
/// row's others nor a higher row's.
const LAYERS: &[&[&str]] = &[
    &["data_file", "protocol"],
    &["world"],
    &["skills", "setplay"],
    &["strategy"],
    &["agent"],
    &["trainer"],
];

/// The modules `module` may use.
fn allowed(module: &str) -> Vec<&'static str> {
    let row = LAYERS.iter().position(|r| r.contains(&module)).unwrap_or(0);
    LAYERS[..row]
        .iter()
        .flat_map(|r| r.iter().copied())
        .collect()
}

fn src() -> PathBuf {
    common::crate_dir().join("src")
}

/// Every `.rs` file of module `name` (`src/NAME.rs` or `src/NAME/**`).
fn files_of(name: &str) -> Vec<PathBuf> {
    let file = src().join(format!("{name}.rs"));
    let mut out: Vec<PathBuf> = Some(file.clone())
        .filter(|f| f.is_file())
        .into_iter()
        .collect();
    out.extend(common::files_below(&src().join(name), |p| {
        p.extension().is_some_and(|x| x == "rs")
    }));
    out
}

/// The code of a Rust file without its comments (line, doc and block):
/// a doc link to a higher layer is not a dependency.
fn code_of(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while !rest.is_empty() {
        if rest.starts_with("//") {
            let end = rest.find('\n').unwrap_or(rest.len());
            rest = &rest[end..];
        } else if rest.starts_with("/*") {
            let end = rest.find("*/").map_or(rest.len(), |i| i + 2);
            rest = &rest[end..];
        } else if rest.starts_with("'\"'") {
            // the character '"', not a string
            out.push_str("' '");
            rest = &rest[3..];
        } else if let Some(raw) = raw_string_end(rest) {
            out.push_str("\"\"");
            rest = &rest[raw..];
        } else if rest.starts_with('"') {
            // a string literal (no layering in it), escapes skipped
            let mut chars = rest.char_indices().skip(1);
            let mut end = rest.len();
            while let Some((i, c)) = chars.next() {
                match c {
                    '\\' => {
                        chars.next();
                    }
                    '"' => {
                        end = i + 1;
                        break;
                    }
                    _ => {}
                }
            }
            out.push_str("\"\"");
            rest = &rest[end..];
        } else {
            let c = rest.chars().next().unwrap_or(' ');
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

/// The length of a raw string literal (`r"..."`, `r#"..."#`) at the start
/// of `code`.
fn raw_string_end(code: &str) -> Option<usize> {
    let body = code.strip_prefix('r')?;
    let hashes = body.len() - body.trim_start_matches('#').len();
    let open = &body[hashes..];
    let inner = open.strip_prefix('"')?;
    let close = format!("\"{}", "#".repeat(hashes));
    let end = inner.find(&close)?;
    Some(1 + hashes + 1 + end + close.len())
}

/// The top-level modules a piece of code names through `crate::`.
fn crate_uses(code: &str) -> BTreeSet<String> {
    let mut used = BTreeSet::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        let before = rest[..i].chars().next_back();
        rest = &rest[i + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            continue; // e.g. `my_crate::`, `x::crate::`: not a path of ours
        }
        let names: Vec<&str> = if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            group[..end]
                .split(',')
                .map(|n| n.trim().split("::").next().unwrap_or("").trim())
                .collect()
        } else {
            let end = rest
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            vec![&rest[..end]]
        };
        used.extend(
            names
                .into_iter()
                .filter(|n| !n.is_empty())
                .map(str::to_owned),
        );
    }
    used
}

#[test]
fn every_module_of_the_library_is_in_the_table() {
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    let declared: BTreeSet<&str> = lib
        .lines()
        .filter_map(|l| l.trim().strip_prefix("pub mod "))
        .map(|l| l.trim_end_matches(';'))
        .collect();
    let table: BTreeSet<&str> = LAYERS.iter().flat_map(|r| r.iter().copied()).collect();
    assert_eq!(declared, table, "src/lib.rs modules vs this test's table");
}

#[test]
fn lower_layers_never_use_higher_ones() {
    let mut wrong = Vec::new();
    let mut files = 0;
    for module in LAYERS.iter().flat_map(|r| r.iter().copied()) {
        let allowed = allowed(module);
        for path in files_of(module) {
            files += 1;
            let text = std::fs::read_to_string(&path).unwrap();
            for used in crate_uses(&code_of(&text)) {
                if used != module && !allowed.contains(&used.as_str()) {
                    wrong.push(format!(
                        "{} ({module}) uses crate::{used}",
                        path.strip_prefix(src()).unwrap_or(&path).display()
                    ));
                }
            }
        }
    }
    assert!(files > 50, "only {files} source files found");
    assert!(wrong.is_empty(), "layering broken:\n{}", wrong.join("\n"));
}

#[test]
fn the_scanner_sees_uses_and_ignores_comments_and_strings() {
    let code = code_of(
        "//! see [`crate::agent`]\nuse crate::world::field;\n/* crate::trainer */\n\
         let s = \"crate::strategy\";\nuse crate::{protocol::Beam, skills};\nx::crate::no;\n\
         let q = '\"'; let r = r#\"crate::agent \"quoted\"\"#;\n",
    );
    let used = crate_uses(&code);
    let want: BTreeSet<String> = ["world", "protocol", "skills"]
        .into_iter()
        .map(str::to_owned)
        .collect();
    assert_eq!(used, want);
}
