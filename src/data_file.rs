//! Reading data files: every tunable lives in a file with a typed serde
//! struct that refuses unknown fields. A bad file stops start-up with
//! `file:line: what is wrong`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A data file that could not be read or does not fit its struct.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}:{line}: {message}")]
    Invalid {
        path: PathBuf,
        line: usize,
        message: String,
    },
}

/// 1-based line of a byte offset.
pub fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&c| c == b'\n')
        .count()
        + 1
}

/// 1-based line of the header `[table]` in TOML `text` (dotted names as
/// written, e.g. `type.2`), else of its first sub-table's (`[type.2.fast]`
/// written without `[type.2]`), or of the first line when there is none.
pub fn line_of_table(text: &str, table: &str) -> usize {
    let sub = format!("{table}.");
    text.lines()
        .position(|l| table_header(l) == Some(table))
        .or_else(|| {
            text.lines()
                .position(|l| table_header(l).is_some_and(|h| h.starts_with(&sub)))
        })
        .map_or(1, |i| i + 1)
}

/// The field a TOML "unknown field `x`" message names.
fn unknown_field(message: &str) -> Option<&str> {
    let rest = message.split_once("unknown field `")?.1;
    rest.split_once('`').map(|(name, _)| name)
}

/// 1-based line of `key = ...` in TOML `text`: inside `[table]` or its
/// sub-tables when given, else the first such line anywhere; the header
/// `[table.key]` when the key is a sub-table, else the table's header (or
/// the first line) when the key is not written.
pub fn line_of_key(text: &str, table: Option<&str>, key: &str) -> usize {
    let sub = table.map(|t| format!("{t}."));
    let mut current: Option<&str> = None;
    for (i, l) in text.lines().enumerate() {
        if l.trim_start().starts_with("[[") {
            current = None;
            continue;
        }
        if let Some(t) = table_header(l) {
            current = Some(t);
            continue;
        }
        let in_table = table.is_none_or(|t| current == Some(t))
            || sub
                .as_deref()
                .is_some_and(|s| current.is_some_and(|c| c.starts_with(s)));
        let written = l
            .trim_start()
            .strip_prefix(key)
            .is_some_and(|rest| rest.trim_start().starts_with('='));
        if in_table && written {
            return i + 1;
        }
    }
    match table {
        Some(t) => {
            let nested = format!("{t}.{key}");
            text.lines()
                .position(|l| table_header(l) == Some(nested.as_str()))
                .map_or_else(|| line_of_table(text, t), |i| i + 1)
        }
        None => 1,
    }
}

/// The name of a `[table]` header line (not `[[array]]`).
fn table_header(line: &str) -> Option<&str> {
    let l = line.trim();
    let inner = l.strip_prefix('[')?.split(']').next()?;
    (!inner.starts_with('[')).then(|| inner.trim())
}

/// The field a validation message names: its leading identifier
/// (`"step_duration = 0: ..."` -> `step_duration`).
fn named_field(message: &str) -> &str {
    let end = message
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(message.len());
    &message[..end]
}

/// How many robot types a per-type file covers (types 0..4).
pub const ROBOT_TYPES: usize = 5;

/// A file of parameters per robot type: `[default]` holds every field;
/// `[type.N]` blocks override single fields for robot type N.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PerTypeFile<T> {
    default: T,
    #[serde(default)]
    r#type: BTreeMap<String, toml::Table>,
}

/// Parses a per-type parameter file (`params/walk.toml`,
/// `params/kick.toml`) into one `T` per robot type, each checked by
/// `validate`; every error names the line of the field or block at fault.
pub fn parse_per_type<T>(
    path: &Path,
    text: &str,
    validate: impl Fn(&T) -> Result<(), String>,
) -> Result<[T; ROBOT_TYPES], ConfigError>
where
    T: serde::de::DeserializeOwned + serde::Serialize,
{
    let file: PerTypeFile<T> = parse_toml(path, text)?;
    let invalid = |line: usize, message: String| ConfigError::Invalid {
        path: path.to_owned(),
        line,
        message,
    };
    if let Some(k) = file
        .r#type
        .keys()
        .find(|k| !(0..ROBOT_TYPES).any(|t| t.to_string() == **k))
    {
        let table = format!("type.{k}");
        return Err(invalid(
            line_of_table(text, &table),
            format!("{table}: robot types are 0..{}", ROBOT_TYPES - 1),
        ));
    }
    validate(&file.default).map_err(|m| {
        invalid(
            line_of_key(text, Some("default"), named_field(&m)),
            format!("default: {m}"),
        )
    })?;
    let base = toml::Table::try_from(&file.default)
        .map_err(|e| invalid(line_of_table(text, "default"), format!("default: {e}")))?;
    let mut per_type = Vec::with_capacity(ROBOT_TYPES);
    for t in 0..ROBOT_TYPES {
        let table_name = format!("type.{t}");
        let mut table = base.clone();
        for (k, v) in file.r#type.get(&t.to_string()).into_iter().flatten() {
            if table.insert(k.clone(), v.clone()).is_none() {
                return Err(invalid(
                    line_of_key(text, Some(&table_name), k),
                    format!("{table_name}: unknown field `{k}`"),
                ));
            }
        }
        let p: T = table.try_into().map_err(|e: toml::de::Error| {
            // a misspelt field of a sub-table (`[type.2.fast]`): its line
            let line = unknown_field(e.message()).map_or_else(
                || line_of_table(text, &table_name),
                |k| line_of_key(text, Some(&table_name), k),
            );
            invalid(line, format!("{table_name}: {}", e.message()))
        })?;
        validate(&p).map_err(|m| {
            let field = named_field(&m);
            let overridden = file
                .r#type
                .get(&t.to_string())
                .is_some_and(|o| o.contains_key(field));
            let table = if overridden { &table_name } else { "default" };
            invalid(
                line_of_key(text, Some(table), field),
                format!("{table_name}: {m}"),
            )
        })?;
        per_type.push(p);
    }
    per_type
        .try_into()
        .map_err(|_| invalid(1, format!("{ROBOT_TYPES} robot types expected")))
}

/// Reads a TOML file into `T`.
pub fn load_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_toml(path, &text)
}

/// Parses TOML text that came from `path` into `T`.
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    path: &Path,
    text: &str,
) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| ConfigError::Invalid {
        path: path.to_owned(),
        line: e.span().map_or(1, |s| line_of(text, s.start)),
        message: e.message().to_owned(),
    })
}

/// A data file's struct with checks beyond its types (ranges, orderings).
pub trait Validate {
    /// `Err(what is wrong)` naming the field.
    fn validate(&self) -> Result<(), String>;
}

/// Reads a TOML file into `T` and checks it.
pub fn load_checked<T: serde::de::DeserializeOwned + Validate>(
    path: &Path,
) -> Result<T, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_checked(path, &text)
}

/// Parses TOML text that came from `path` into `T` and checks it.
pub fn parse_checked<T: serde::de::DeserializeOwned + Validate>(
    path: &Path,
    text: &str,
) -> Result<T, ConfigError> {
    let value: T = parse_toml(path, text)?;
    value.validate().map_err(|message| ConfigError::Invalid {
        path: path.to_owned(),
        line: line_of_key(text, None, named_field(&message)),
        message,
    })?;
    Ok(value)
}

/// `text` (a per-type file of [`parse_per_type`]) with `line` (`name =
/// value`) in its `[type.N]` block, in place of that block's own line of
/// the same name, if any: for tests of one override.
#[cfg(test)]
pub fn with_type_line(text: &str, robot_type: u8, line: &str) -> String {
    let header = format!("[type.{robot_type}]\n");
    let name = line.split('=').next().unwrap_or("").trim();
    let (head, rest) = text
        .split_once(header.as_str())
        .unwrap_or_else(|| panic!("the file has a {header} block"));
    let end = rest.find("\n[").map_or(rest.len(), |i| i + 1);
    let block: String = rest[..end]
        .lines()
        .filter(|l| l.split('=').next().unwrap_or("").trim() != name)
        .map(|l| format!("{l}\n"))
        .collect();
    format!("{head}{header}{line}\n{block}{}", &rest[end..])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Gains {
        p: f64,
        d: f64,
    }

    #[test]
    fn errors_name_file_and_line() {
        let e =
            parse_toml::<Gains>(Path::new("g.toml"), "p = 1.0\nd = 2.0\nq = 3.0\n").unwrap_err();
        let s = e.to_string();
        assert!(s.starts_with("g.toml:3: "), "{s}");
        assert!(s.contains("unknown field"), "{s}");
        let e = parse_toml::<Gains>(Path::new("g.toml"), "p = 1.0\nd = \"x\"\n").unwrap_err();
        assert!(e.to_string().starts_with("g.toml:2: "), "{e}");
        let e = parse_toml::<Gains>(Path::new("g.toml"), "p = 1.0\n").unwrap_err();
        assert!(e.to_string().contains("missing field"), "{e}");
    }

    #[derive(Debug, serde::Deserialize, serde::Serialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Step {
        length: f64,
        #[serde(default)]
        lift: f64,
    }

    fn step_ok(s: &Step) -> Result<(), String> {
        if s.length > 0.0 {
            Ok(())
        } else {
            Err(format!("length = {}: must be positive", s.length))
        }
    }

    const PER_TYPE: &str = "# steps\n[default]\nlength = 0.1\n\n[type.3]\nlift = 0.02\n";

    #[test]
    fn per_type_files_override_single_fields() {
        let p = parse_per_type(Path::new("s.toml"), PER_TYPE, step_ok).unwrap();
        assert_eq!(
            p[0],
            Step {
                length: 0.1,
                lift: 0.0
            }
        );
        assert_eq!(
            p[3],
            Step {
                length: 0.1,
                lift: 0.02
            }
        );
        assert_eq!(p[4], p[0]);
    }

    #[test]
    fn per_type_errors_name_the_line_at_fault() {
        let at = |text: &str| {
            let e = parse_per_type(Path::new("s.toml"), text, step_ok).unwrap_err();
            match e {
                ConfigError::Invalid { line, message, .. } => (line, message),
                ConfigError::Io { .. } => panic!("{e}"),
            }
        };
        // an unknown field in an override: its own line
        let (line, m) = at(&format!("{PER_TYPE}lenght = 0.2\n"));
        assert_eq!(line, 7, "{m}");
        assert!(m.contains("type.3") && m.contains("lenght"), "{m}");
        // a robot type that does not exist: its header
        let (line, m) = at(&format!("{PER_TYPE}[type.7]\nlift = 0.0\n"));
        assert_eq!(line, 7, "{m}");
        // a value that fails validation in an override: that line
        let (line, m) = at(&format!("{PER_TYPE}length = -1.0\n"));
        assert_eq!(line, 7, "{m}");
        assert!(m.starts_with("type.3: length = -1"), "{m}");
        // ... and in the default block: the default's line
        let (line, m) = at("[default]\nlift = 0.0\nlength = 0.0\n");
        assert_eq!(line, 3, "{m}");
        // a wrong type in an override: the override's header
        let (line, m) = at(&format!("{PER_TYPE}[type.1]\nlength = \"x\"\n"));
        assert_eq!(line, 7, "{m}");
    }

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Gain {
        p: f64,
    }

    impl Validate for Gain {
        fn validate(&self) -> Result<(), String> {
            if self.p < 0.0 {
                return Err(format!("p = {}: must not be negative", self.p));
            }
            Ok(())
        }
    }

    #[test]
    fn validation_errors_name_the_fields_line() {
        let e = parse_checked::<Gain>(Path::new("g.toml"), "# gains\n\np = -1.0\n").unwrap_err();
        assert!(e.to_string().starts_with("g.toml:3: p = -1"), "{e}");
    }

    #[test]
    fn keys_are_found_in_their_table() {
        let text = "a = 1\n[x]\nb = 2\n[[arr]]\nb = 3\n[y]\nbb = 4\nb= 5\n";
        assert_eq!(line_of_key(text, None, "b"), 3);
        assert_eq!(line_of_key(text, Some("y"), "b"), 8);
        assert_eq!(line_of_key(text, Some("x"), "c"), 2);
        assert_eq!(line_of_table(text, "y"), 6);
        assert_eq!(line_of_table(text, "z"), 1);
    }
}
