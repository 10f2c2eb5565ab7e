//! `nao3d check FILE...`: every data file a player reads, checked exactly as
//! the player reads it, so an optimizer's output can be validated before a
//! match or a trial. Setplay XML (setplays, declarations, definitions) goes
//! to [`crate::setplay::check_file`]; TOML files are told apart by their
//! contents (a keyframe motion has `[[frame]]`s) or their name (the
//! `params/` and `formations/` files of [`super::data::PlayerData`]); a
//! folder with a `params/` in it is read as a whole data folder (`--data
//! DIR`), any other folder (`params/`, `motions/`) file by file.

use std::path::Path;

use super::data::PlayerData;
use crate::data_file::ConfigError;
use crate::protocol::RobotType;
use crate::setplay::diagnostic::Diagnostic;
use crate::setplay::CheckReport;
use crate::skills::getup::GetUpParams;
use crate::skills::joint_control::JointControlGains;
use crate::skills::keyframe::Motion;
use crate::skills::kick::KickParameterSet;
use crate::skills::pose::LegPoseParams;
use crate::skills::stand::StandPose;
use crate::skills::walk::{WalkParameterSet, WalkToParams};
use crate::strategy::behaviour::BehaviourParams;
use crate::strategy::formation::BeamFormation;

/// A parameter file's loader: what the player calls on that file.
type Loader = fn(&Path) -> Result<(), ConfigError>;

/// The parameter files by name, with what they hold.
const PARAMETER_FILES: &[(&str, &str, Loader)] = &[
    ("walk.toml", "walk", |p| WalkParameterSet::load(p).map(drop)),
    ("walk_to.toml", "walk-to", |p| {
        WalkToParams::load(p).map(drop)
    }),
    ("kick.toml", "kick", |p| KickParameterSet::load(p).map(drop)),
    ("getup.toml", "get-up", |p| GetUpParams::load(p).map(drop)),
    ("crouch.toml", "pose", |p| LegPoseParams::load(p).map(drop)),
    ("stand_pose.toml", "pose", |p| {
        LegPoseParams::load(p).map(drop)
    }),
    ("stand.toml", "stand", |p| StandPose::load(p).map(drop)),
    ("joint_control.toml", "joint control", |p| {
        JointControlGains::load(p).map(drop)
    }),
    ("behaviour.toml", "behaviour", |p| {
        BehaviourParams::load(p).map(drop)
    }),
    ("beam.toml", "formation", |p| {
        BeamFormation::load(p).map(drop)
    }),
];

/// Checks `path`: a data folder, a TOML data file or a setplay XML file.
pub fn check_file(path: &Path) -> Result<CheckReport, Vec<Diagnostic>> {
    if path.is_dir() {
        return if path.join("params").is_dir() {
            check_data_folder(path)
        } else {
            check_folder_of_files(path)
        };
    }
    match path.extension().and_then(|e| e.to_str()) {
        Some("toml") => check_toml(path),
        _ => crate::setplay::check_file(path),
    }
}

/// A whole data folder, as `nao3d player --data DIR` reads it.
fn check_data_folder(dir: &Path) -> Result<CheckReport, Vec<Diagnostic>> {
    let data = PlayerData::load(dir).map_err(|e| {
        e.lines()
            .map(|line| diagnostic_of(dir, line))
            .collect::<Vec<_>>()
    })?;
    Ok(CheckReport {
        kind: "data folder",
        summary: format!(
            "data folder: params, formation, motions and {} setplays",
            data.setplays.len()
        ),
        notes: Vec::new(),
    })
}

/// A folder that is not a data folder (no `params/` in it), such as
/// `params/`, `motions/` or `setplays/`: each of its `.toml` and `.xml` files,
/// in name order, as [`check_file`] checks it alone.
fn check_folder_of_files(dir: &Path) -> Result<CheckReport, Vec<Diagnostic>> {
    let entries = std::fs::read_dir(dir).map_err(|e| vec![Diagnostic::file(dir, e.to_string())])?;
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.is_file() && matches!(p.extension().and_then(|e| e.to_str()), Some("toml" | "xml"))
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(vec![Diagnostic::file(
            dir,
            "neither a data folder (it has no params/) nor a folder of .toml or .xml data files",
        )]);
    }
    let mut errors = Vec::new();
    for f in &files {
        if let Err(mut e) = check_file(f) {
            errors.append(&mut e);
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(CheckReport {
        kind: "folder",
        summary: match files.len() {
            1 => "1 data file".to_owned(),
            n => format!("{n} data files"),
        },
        notes: Vec::new(),
    })
}

/// A `file:line: message` string (the loaders' style) as a [`Diagnostic`];
/// `fallback` is the file named when the text names none.
fn diagnostic_of(fallback: &Path, text: &str) -> Diagnostic {
    let (file, rest) = match text.split_once(": ") {
        Some((head, rest)) => match head.rsplit_once(':') {
            Some((file, line)) if line.parse::<usize>().is_ok() => {
                let line = line.parse().unwrap_or(1);
                return Diagnostic::at(Path::new(file), line, rest);
            }
            _ => (Path::new(head), rest),
        },
        None => (fallback, text),
    };
    Diagnostic::file(file, rest)
}

/// TOML data files: keyframe motions (checked as the player loads them,
/// joint speeds for every type included) and the parameter files by name.
fn check_toml(path: &Path) -> Result<CheckReport, Vec<Diagnostic>> {
    let text = crate::setplay::diagnostic::read_text(path).map_err(|d| vec![d])?;
    let is_motion = toml::from_str::<toml::Table>(&text)
        .map(|t| t.contains_key("frame"))
        .unwrap_or(path.parent().and_then(|p| p.file_name()) == Some("motions".as_ref()));
    if is_motion {
        let m = Motion::parse(path, &text)
            .map_err(|e| e.iter().map(|d| diagnostic_of(path, d)).collect::<Vec<_>>())?;
        let times: Vec<String> = RobotType::ALL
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
    let Some((_, kind, load)) = PARAMETER_FILES.iter().find(|(n, _, _)| *n == name) else {
        let known: Vec<&str> = PARAMETER_FILES.iter().map(|(n, _, _)| *n).collect();
        return Err(vec![Diagnostic::file(
            path,
            format!(
                "unknown TOML file (nao3d check reads motions and {})",
                known.join(", ")
            ),
        )]);
    };
    load(path).map_err(|e| vec![diagnostic_of(path, &e.to_string())])?;
    Ok(CheckReport {
        kind,
        summary: format!("{kind} parameters"),
        notes: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn temp(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("nao3d-check-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    fn root() -> &'static Path {
        Path::new(env!("CARGO_MANIFEST_DIR"))
    }

    #[test]
    fn every_shipped_data_file_passes() {
        let mut files: Vec<PathBuf> = ["params", "motions"]
            .iter()
            .flat_map(|d| std::fs::read_dir(root().join(d)).unwrap())
            .map(|e| e.unwrap().path())
            .collect();
        files.push(root().join("formations/beam.toml"));
        assert!(files.len() >= 15, "{files:?}");
        for f in &files {
            let r = check_file(f);
            assert!(r.is_ok(), "{}: {r:?}", f.display());
        }
        // the repository is itself a data folder
        let r = check_file(root()).unwrap();
        assert_eq!(r.kind, "data folder");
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
        let e = check_file(&p).unwrap_err();
        assert!(e[0].message.contains("walk.toml"), "{e:?}");
    }

    #[test]
    fn a_walk_file_with_an_unknown_field_is_refused_at_its_line() {
        let good = std::fs::read_to_string(root().join("params/walk.toml")).unwrap();
        // a misspelt field in the last [type.N] block (a type override)
        let (head, last) = good.rsplit_once("\n[type.").expect("a [type.N] block");
        let line = head.lines().count() + 2;
        let bad = format!(
            "{head}\n[type.{}",
            last.replacen('\n', "\nstep_lenght = 0.1\n", 1)
        );
        let p = temp("walk.toml", &bad);
        let e = check_file(&p).unwrap_err();
        assert_eq!(e[0].path, p, "{e:?}");
        assert_eq!(e[0].line, Some(line), "{e:?}");
        assert!(e[0].message.contains("step_lenght"), "{e:?}");
    }

    #[test]
    fn a_folder_of_data_files_is_checked_file_by_file() {
        let r = check_file(&root().join("motions")).unwrap();
        assert_eq!(r.kind, "folder");
        let motions = std::fs::read_dir(root().join("motions")).unwrap().count();
        assert_eq!(r.summary, format!("{motions} data files"));
        let dir = std::env::temp_dir().join(format!("nao3d-check-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("getup.toml"), "settle_time = 0.1\nbogus = 1\n").unwrap();
        std::fs::write(dir.join("notes.txt"), "not data").unwrap();
        let e = check_file(&dir).unwrap_err();
        assert_eq!(e.len(), 1, "{e:?}");
        assert!(e[0].path.ends_with("getup.toml"), "{e:?}");
        std::fs::remove_file(dir.join("getup.toml")).unwrap();
        let e = check_file(&dir).unwrap_err();
        assert!(e[0].message.contains("neither a data folder"), "{e:?}");
    }

    #[test]
    fn a_bad_data_folder_names_the_bad_file() {
        let dir = std::env::temp_dir().join(format!("nao3d-check-dir-{}", std::process::id()));
        for d in ["params", "motions", "formations", "setplays"] {
            let from = root().join(d);
            std::fs::create_dir_all(dir.join(d)).unwrap();
            for e in std::fs::read_dir(&from).unwrap() {
                let e = e.unwrap();
                if e.path().is_file() {
                    std::fs::copy(e.path(), dir.join(d).join(e.file_name())).unwrap();
                }
            }
        }
        assert!(check_file(&dir).is_ok());
        std::fs::write(dir.join("params/kick.toml"), "[default]\npower = \"x\"\n").unwrap();
        let e = check_file(&dir).unwrap_err();
        assert!(e[0].path.ends_with("params/kick.toml"), "{e:?}");
        assert!(e[0].line.is_some(), "{e:?}");
    }
}
