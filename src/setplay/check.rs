//! `nao3d check FILE...`: validates a data file, chosen by its root element
//! (XML) or its extension. Setplays, declarations and definitions live
//! here; other file kinds add a row to [`XML_CHECKERS`] or
//! [`EXTENSION_CHECKERS`].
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
/// Checks one file of another format from its text.
pub type TextChecker = fn(&Path, &str) -> Result<CheckReport, Vec<Diagnostic>>;

/// XML files by root element.
pub const XML_CHECKERS: &[(&str, XmlChecker)] = &[
    ("Setplay", check_setplay),
    ("SetplayDeclaration", check_declaration),
    ("SetplayDefinition", check_definition),
];

/// Files other than XML, by extension.
pub const EXTENSION_CHECKERS: &[(&str, TextChecker)] = &[("toml", check_toml)];

/// A `file:line: message` string (the motion and params loaders' style)
/// as a [`Diagnostic`] of `path`.
fn diagnostic_of(path: &Path, text: &str) -> Diagnostic {
    let prefix = format!("{}:", path.display());
    let rest = text.strip_prefix(&prefix).unwrap_or(text);
    match rest.split_once(": ") {
        Some((line, message)) => match line.parse() {
            Ok(line) => Diagnostic::at(path, line, message),
            Err(_) => Diagnostic::file(path, rest),
        },
        None => Diagnostic::file(path, rest),
    }
}

/// TOML data files: keyframe motions (a file with `[[frame]]`s, checked
/// as the player loads it, joint speeds for every type included) and the
/// motion core's parameter files, by name.
fn check_toml(path: &Path, text: &str) -> Result<CheckReport, Vec<Diagnostic>> {
    use crate::skills::getup::GetUpParams;
    use crate::skills::keyframe::Motion;
    use crate::skills::pose::LegPoseParams;
    let is_motion = toml::from_str::<toml::Table>(text)
        .map(|t| t.contains_key("frame"))
        .unwrap_or(path.parent().and_then(|p| p.file_name()) == Some("motions".as_ref()));
    if is_motion {
        let m = Motion::parse(path, text)
            .map_err(|e| e.iter().map(|d| diagnostic_of(path, d)).collect::<Vec<_>>())?;
        let times: Vec<String> = crate::protocol::RobotType::ALL
            .iter()
            .map(|t| format!("{:.2}", m.duration(*t)))
            .collect();
        return Ok(CheckReport {
            kind: "motion",
            summary: format!(
                "motion {:?}: {} frames, {} s (types 0-4)",
                m.name,
                m.frames.len(),
                times.join("/")
            ),
            notes: Vec::new(),
        });
    }
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let parsed = match name {
        "getup.toml" => crate::agent::config::parse_toml::<GetUpParams>(path, text).map(|_| "get-up"),
        "crouch.toml" | "stand_pose.toml" => {
            crate::agent::config::parse_toml::<LegPoseParams>(path, text).map(|_| "pose")
        }
        _ => {
            return Err(vec![Diagnostic::file(
                path,
                "unknown TOML file (nao3d check reads motions and getup.toml, crouch.toml, stand_pose.toml)",
            )])
        }
    };
    match parsed {
        Ok(kind) => Ok(CheckReport {
            kind,
            summary: format!("{kind} parameters"),
            notes: Vec::new(),
        }),
        Err(e) => Err(vec![diagnostic_of(path, &e.to_string())]),
    }
}

/// Checks `path`, whatever kind of file it is.
pub fn check_file(path: &Path) -> Result<CheckReport, Vec<Diagnostic>> {
    let text = read_text(path).map_err(|d| vec![d])?;
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if let Some((_, checker)) = EXTENSION_CHECKERS.iter().find(|(e, _)| *e == ext) {
        return checker(path, &text);
    }
    if ext != "xml" {
        return Err(vec![Diagnostic::file(
            path,
            format!("unknown file kind .{ext} (nao3d check reads .xml and .toml files)"),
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

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("nao3d-check-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn the_motion_core_files_pass() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        for f in [
            "motions/getup_front.toml",
            "motions/getup_back.toml",
            "motions/roll_side.toml",
            "motions/fall_protect.toml",
            "params/getup.toml",
            "params/crouch.toml",
            "params/stand_pose.toml",
        ] {
            let r = check_file(&root.join(f));
            assert!(r.is_ok(), "{f}: {r:?}");
        }
    }

    #[test]
    fn bad_toml_files_name_file_and_line() {
        let p = temp(
            "bad_motion.toml",
            "name = \"x\"\n[[frame]]\nduration = 0.5\njoints = { knee_pitch = 20.0 }\n",
        );
        let e = check_file(&p).unwrap_err();
        assert_eq!(e[0].line, Some(4), "{e:?}");
        assert!(e[0].to_string().contains("knee_pitch"), "{e:?}");
        let p = temp("getup.toml", "settle_time = 0.1\nbogus = 1\n");
        let e = check_file(&p).unwrap_err();
        assert_eq!(e[0].path, p);
        assert!(e[0].line.is_some(), "{e:?}");
        let p = temp("other.toml", "a = 1\n");
        assert!(check_file(&p).is_err());
    }
}
