//! The setplay part of `nao3d check FILE...` (`crate::agent::check` reads
//! the other data files): validates a setplay XML file, chosen by its root
//! element; another XML kind adds a row to [`XML_CHECKERS`].
//!
//! A definition is checked against the declaration with the same `<Name>`
//! in its folder (an error when there is none) and bound to the setplay of
//! that name when there is one (positions on the field with the deltas
//! added); a declaration against its setplay when there is one.

use std::path::{Path, PathBuf};

use super::bind::{bind, BoundSetplay, Options};
use super::declaration::{read_declaration, Declaration};
use super::definition::{read_definition, Definition};
use super::diagnostic::{read_text, Diagnostic};
use super::model::Setplay;
use super::reader::read_setplay;
use super::validate::{validate_bound, validate_declaration, validate_definition};
use super::xml::{self, Element};

/// What a good file turned out to be.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CheckReport {
    pub kind: &'static str,
    /// One line for the user, e.g. `setplay "Pass and Kick": 2 roles, 3 steps`.
    pub summary: String,
    /// Things worth knowing that are not errors.
    pub notes: Vec<String>,
}

/// Checks one XML file whose root element has been read.
pub type XmlChecker = fn(&Path, &Element) -> Result<CheckReport, Vec<Diagnostic>>;

/// XML files by root element.
pub const XML_CHECKERS: &[(&str, XmlChecker)] = &[
    ("Setplay", check_setplay),
    ("SetplayDeclaration", check_declaration),
    ("SetplayDefinition", check_definition),
];

/// Checks the setplay XML file `path`, whichever of the three kinds it is.
pub fn check_file(path: &Path) -> Result<CheckReport, Vec<Diagnostic>> {
    let text = read_text(path).map_err(|d| vec![d])?;
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if ext != "xml" {
        return Err(vec![Diagnostic::file(
            path,
            format!("unknown file kind .{ext} (setplay files are .xml)"),
        )]);
    }
    let root = xml::parse(path, &text).map_err(|d| vec![d])?;
    match XML_CHECKERS.iter().find(|(name, _)| *name == root.name) {
        Some((_, checker)) => checker(path, &root),
        None => {
            let known: Vec<&str> = XML_CHECKERS.iter().map(|(n, _)| *n).collect();
            Err(vec![root.err(
                path,
                format!(
                    "unknown root element <{}> (expected one of: {})",
                    root.name,
                    known.join(", ")
                ),
            )])
        }
    }
}

fn one<T>(r: Result<T, Diagnostic>) -> Result<T, Vec<Diagnostic>> {
    r.map_err(|d| vec![d])
}

fn check_setplay(path: &Path, root: &Element) -> Result<CheckReport, Vec<Diagnostic>> {
    let sp = one(read_setplay(path, root))?;
    one(check_all_options(&sp, path, None))?;
    let same_id = siblings(path, "Setplay").into_iter().find(|(_, el)| {
        el.attr("Id")
            .is_some_and(|a| a.value.trim().parse() == Ok(sp.id))
            && el.attr("Name").is_some_and(|a| a.value.trim() != sp.name)
    });
    if let Some((other, _)) = same_id {
        let line = root.attr("Id").map_or(root.line, |a| a.line);
        return Err(vec![Diagnostic::at(
            path,
            line,
            format!("Id {} is also used by {} beside it", sp.id, other.display()),
        )]);
    }
    Ok(CheckReport {
        kind: "setplay",
        summary: format!(
            "setplay {:?} (id {}): {} roles, {} steps, {} parameters, {} options",
            sp.name,
            sp.id,
            sp.roles.len(),
            sp.steps.len(),
            sp.parameters.len(),
            sp.options.len()
        ),
        notes: Vec::new(),
    })
}

/// Binds and validates with the file's options and with each option alone.
fn check_all_options(
    sp: &Setplay,
    path: &Path,
    def: Option<(&Definition, &Path)>,
) -> Result<BoundSetplay, Diagnostic> {
    let b = bind(sp, path, def, Options::FromFile)?;
    validate_bound(&b, path, def)?;
    for o in &sp.options {
        let only = [o.name.as_str()];
        let other = bind(sp, path, def, Options::Only(&only))?;
        validate_bound(&other, path, def)?;
    }
    Ok(b)
}

fn check_declaration(path: &Path, root: &Element) -> Result<CheckReport, Vec<Diagnostic>> {
    let decl = one(read_declaration(path, root))?;
    let mut notes = Vec::new();
    match find_setplay(path, &decl.name) {
        Some((sp_path, sp)) => {
            one(validate_declaration(&decl, path, &sp, &sp_path))?;
            notes.push(format!("checked against setplay {}", sp_path.display()));
        }
        None => notes.push(format!(
            "no setplay named {:?} beside it; parameters not checked against one",
            decl.name
        )),
    }
    Ok(CheckReport {
        kind: "declaration",
        summary: format!(
            "declaration {:?}: {} parameters ({} values), {} players",
            decl.name,
            decl.parameters.len(),
            decl.parameters.iter().map(|p| p.count).sum::<usize>(),
            decl.players.len()
        ),
        notes,
    })
}

fn check_definition(path: &Path, root: &Element) -> Result<CheckReport, Vec<Diagnostic>> {
    let def = one(read_definition(path, root))?;
    let Some((decl_path, decl)) = find_declaration(path, &def.name) else {
        return Err(vec![Diagnostic::at(
            path,
            def.line,
            format!(
                "no <SetplayDeclaration> named {:?} in this folder to check the definition against",
                def.name
            ),
        )]);
    };
    one(validate_definition(&def, path, &decl, &decl_path))?;
    let mut notes = vec![format!(
        "checked against declaration {}",
        decl_path.display()
    )];
    if let Some((sp_path, sp)) = find_setplay(path, &def.name) {
        one(check_all_options(&sp, &sp_path, Some((&def, path))))?;
        notes.push(format!("bound to setplay {}", sp_path.display()));
    }
    Ok(CheckReport {
        kind: "definition",
        summary: format!(
            "definition {:?}: {} parameters, {} values",
            def.name,
            def.parameters.len(),
            def.parameters.iter().map(|p| p.values.len()).sum::<usize>()
        ),
        notes,
    })
}

/// The `.xml` files in the folder of `path` with root `root`, sorted, parsed
/// (files that do not parse are skipped: they are checked on their own).
fn siblings(path: &Path, root: &str) -> Vec<(PathBuf, Element)> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    files_in(&dir, root, Some(path))
}

/// The `.xml` files in `dir` with root `root` (but `except`), sorted, parsed.
fn files_in(dir: &Path, root: &str, except: Option<&Path>) -> Vec<(PathBuf, Element)> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "xml") && Some(p.as_path()) != except)
        .collect();
    files.sort();
    files
        .into_iter()
        .filter_map(|p| {
            let text = std::fs::read_to_string(&p).ok()?;
            let el = xml::parse(&p, &text).ok()?;
            (el.name == root).then_some((p, el))
        })
        .collect()
}

/// The setplay named `name` beside `path`.
pub fn find_setplay(path: &Path, name: &str) -> Option<(PathBuf, Setplay)> {
    siblings(path, "Setplay")
        .into_iter()
        .filter(|(_, el)| el.attr("Name").is_some_and(|a| a.value.trim() == name))
        .find_map(|(p, el)| read_setplay(&p, &el).ok().map(|sp| (p, sp)))
}

/// The setplay named `name` among the `.xml` files of `dir` (sorted, the
/// first wins); unlike [`find_setplay`], a file of that name that does not
/// read is an error, not skipped.
pub fn find_setplay_in(dir: &Path, name: &str) -> Result<Option<(PathBuf, Setplay)>, Diagnostic> {
    files_in(dir, "Setplay", None)
        .into_iter()
        .find(|(_, el)| el.attr("Name").is_some_and(|a| a.value.trim() == name))
        .map(|(p, el)| read_setplay(&p, &el).map(|sp| (p, sp)))
        .transpose()
}

/// The declaration named `name` beside `path`.
pub fn find_declaration(path: &Path, name: &str) -> Option<(PathBuf, Declaration)> {
    siblings(path, "SetplayDeclaration")
        .into_iter()
        .find_map(|(p, el)| {
            read_declaration(&p, &el)
                .ok()
                .filter(|d| d.name == name)
                .map(|d| (p, d))
        })
}

/// Loads one setplay file for the executor, bound to the definition of the
/// same name beside it if any (else the base model; checked against the
/// declaration of that name if there is one), with the options the file
/// enables.
pub fn load_setplay(path: &Path) -> Result<BoundSetplay, Diagnostic> {
    let text = read_text(path)?;
    let sp = read_setplay(path, &xml::parse(path, &text)?)?;
    let def = siblings(path, "SetplayDefinition")
        .into_iter()
        .find(|(_, d)| {
            d.children
                .iter()
                .any(|c| c.name == "Name" && c.text == sp.name)
        })
        .map(|(p, d)| read_definition(&p, &d).map(|def| (p, def)))
        .transpose()?;
    let def_ref = def.as_ref().map(|(p, d)| (d, p.as_path()));
    if let (Some((dp, d)), Some((decl_path, decl))) = (&def, find_declaration(path, &sp.name)) {
        validate_definition(d, dp, &decl, &decl_path)?;
    }
    let b = bind(&sp, path, def_ref, Options::FromFile)?;
    validate_bound(&b, path, def_ref)?;
    Ok(b)
}

/// Loads every setplay in `dir` ([`load_setplay`] each, in name order);
/// their ids must be distinct.
pub fn load_setplays(dir: &Path) -> Result<Vec<BoundSetplay>, Diagnostic> {
    let mut out: Vec<(PathBuf, BoundSetplay)> = Vec::new();
    for (path, _) in files_in(dir, "Setplay", None) {
        let b = load_setplay(&path)?;
        if let Some((other, _)) = out.iter().find(|(_, o)| o.setplay.id == b.setplay.id) {
            return Err(Diagnostic::at(
                &path,
                b.setplay.line,
                format!("Id {} is also used by {}", b.setplay.id, other.display()),
            ));
        }
        out.push((path, b));
    }
    Ok(out.into_iter().map(|(_, b)| b).collect())
}
