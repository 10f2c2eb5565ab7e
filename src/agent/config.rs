//! Reading data files: every tunable lives in a file with a typed serde
//! struct that refuses unknown fields. A bad file stops start-up with
//! `file:line: what is wrong`.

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
    checked(path, load_toml(path)?)
}

/// Parses TOML text that came from `path` into `T` and checks it.
pub fn parse_checked<T: serde::de::DeserializeOwned + Validate>(
    path: &Path,
    text: &str,
) -> Result<T, ConfigError> {
    checked(path, parse_toml(path, text)?)
}

fn checked<T: Validate>(path: &Path, value: T) -> Result<T, ConfigError> {
    value.validate().map_err(|message| ConfigError::Invalid {
        path: path.to_owned(),
        line: 1,
        message,
    })?;
    Ok(value)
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
}
