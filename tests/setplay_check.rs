//! `nao3d check` on good and broken setplay, declaration and definition
//! files: exit 0 on good files; on each broken variant in
//! tests/fixtures/setplay_bad/ a non-zero exit and exactly one
//! `file:line: what is wrong` naming the problem.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn check(files: &[PathBuf]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_nao3d"))
        .arg("check")
        .args(files)
        .current_dir(root())
        .output()
        .expect("run nao3d");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Lines of the form `path:LINE: message`.
fn diagnostics(stderr: &str) -> Vec<(String, usize, String)> {
    stderr
        .lines()
        .filter_map(|l| {
            let (path, rest) = l.split_once(".xml:")?;
            let (line, msg) = rest.split_once(": ")?;
            Some((format!("{path}.xml"), line.parse().ok()?, msg.to_owned()))
        })
        .collect()
}

fn xml_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("fixture dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    v.sort();
    v
}

#[test]
fn good_files_pass() {
    let mut files = xml_files(&root().join("setplays"));
    files.extend(xml_files(&root().join("tests/fixtures/thesis")));
    let bad = root().join("tests/fixtures/setplay_bad");
    files.push(bad.join("good-kickoff.xml"));
    files.push(bad.join("good-pass-and-kick.declaration.xml"));
    assert!(files.len() >= 10, "{files:?}");
    let (code, err) = check(&files);
    assert_eq!(code, 0, "{err}");
    assert!(diagnostics(&err).is_empty(), "{err}");
    assert_eq!(
        err.lines().filter(|l| l.contains(": ok, ")).count(),
        files.len(),
        "{err}"
    );
}

/// (file, line, words the message must contain)
const BAD: &[(&str, usize, &str)] = &[
    (
        "missing-parameter.definition.xml",
        4,
        "missing parameter \"PositionBallKick\"",
    ),
    (
        "wrong-count.definition.xml",
        9,
        "has 3 values, its declaration",
    ),
    (
        "unknown-name.definition.xml",
        13,
        "unknown parameter \"PositionBallPas\"",
    ),
    ("off-field.definition.xml", 5, "off the field"),
    ("not-finite.definition.xml", 24, "finite number"),
    ("bad-xml.definition.xml", 12, "bad XML"),
    ("twelve-players.declaration.xml", 32, "at most 11 players"),
    (
        "unknown-attribute.declaration.xml",
        6,
        "unknown attribute Min",
    ),
    ("off-field.xml", 74, "off the field"),
    ("unknown-element.xml", 58, "unknown element <RunTo>"),
    ("double-touch.xml", 74, "touches the ball again"),
    ("too-many-roles.xml", 47, "at most 11 players"),
];

#[test]
fn each_broken_variant_gives_one_clear_error() {
    let dir = root().join("tests/fixtures/setplay_bad");
    for (file, line, words) in BAD {
        let path = dir.join(file);
        let (code, err) = check(std::slice::from_ref(&path));
        assert_ne!(code, 0, "{file} passed: {err}");
        let d = diagnostics(&err);
        assert_eq!(d.len(), 1, "{file}: want one diagnostic, got:\n{err}");
        assert_eq!(err.lines().count(), 1, "{file}: {err}");
        let (p, l, msg) = &d[0];
        assert!(p.ends_with(file), "{file}: diagnostic names {p}");
        assert_eq!(l, line, "{file}: {err}");
        assert!(msg.contains(words), "{file}: {msg:?} should say {words:?}");
    }
}

#[test]
fn every_fixture_is_listed() {
    for path in xml_files(&root().join("tests/fixtures/setplay_bad")) {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        assert!(
            name.starts_with("good-") || BAD.iter().any(|(f, _, _)| *f == name),
            "{name} is neither a good- companion nor listed in BAD"
        );
    }
}

#[test]
fn bad_and_good_together_fail_but_report_all() {
    let dir = root().join("tests/fixtures/setplay_bad");
    let (code, err) = check(&[
        dir.join("good-kickoff.xml"),
        dir.join("wrong-count.definition.xml"),
        dir.join("off-field.xml"),
    ]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(diagnostics(&err).len(), 2, "{err}");
    assert!(err.contains("good-kickoff.xml: ok"), "{err}");
}

#[test]
fn unreadable_and_unknown_files_fail() {
    let (code, err) = check(&[root().join("tests/fixtures/setplay_bad/does-not-exist.xml")]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read"), "{err}");
    let (code, err) = check(&[root().join("Cargo.lock")]);
    assert_eq!(code, 1);
    assert!(err.contains("unknown file kind"), "{err}");
}

/// The copies in tests/fixtures/thesis are the thesis's listings byte for
/// byte, and the originals pass too (when ../shared is there).
#[test]
fn thesis_listings_are_the_originals() {
    let seed = root().join("../shared/seed");
    if !seed.exists() {
        eprintln!("skipped: {} not found", seed.display());
        return;
    }
    for name in ["listing-3.1-declaration.xml", "listing-3.2-definition.xml"] {
        let a = std::fs::read(seed.join(name)).expect("seed listing");
        let b = std::fs::read(root().join("tests/fixtures/thesis").join(name)).expect("fixture");
        assert_eq!(a, b, "{name} differs from the seed");
    }
    let (code, err) = check(&[
        seed.join("listing-3.1-declaration.xml"),
        seed.join("listing-3.2-definition.xml"),
    ]);
    assert_eq!(code, 0, "{err}");
}
