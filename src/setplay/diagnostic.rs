//! One problem found in a data file, as `file:line: what is wrong` (the
//! project's error style, see [`crate::data_file::ConfigError`]).

use std::fmt;
use std::path::{Path, PathBuf};

use crate::data_file::ConfigError;

/// A problem in a file; `line` is 1-based, `None` when the file could not be
/// read at all.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    pub path: PathBuf,
    pub line: Option<usize>,
    pub message: String,
}

impl Diagnostic {
    /// A problem at `line` of `path`.
    pub fn at(path: &Path, line: usize, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            path: path.to_owned(),
            line: Some(line),
            message: message.into(),
        }
    }

    /// A problem with the file as a whole (cannot be read).
    pub fn file(path: &Path, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            path: path.to_owned(),
            line: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.path.display(), line, self.message),
            None => write!(f, "{}: {}", self.path.display(), self.message),
        }
    }
}

impl std::error::Error for Diagnostic {}

impl From<Diagnostic> for ConfigError {
    fn from(d: Diagnostic) -> ConfigError {
        match d.line {
            Some(line) => ConfigError::Invalid {
                path: d.path,
                line,
                message: d.message,
            },
            None => ConfigError::Io {
                path: d.path,
                source: std::io::Error::other(d.message),
            },
        }
    }
}

/// Reads a whole file as text, as a [`Diagnostic`] on failure.
pub fn read_text(path: &Path) -> Result<String, Diagnostic> {
    std::fs::read_to_string(path).map_err(|e| Diagnostic::file(path, format!("cannot read: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_file_and_line() {
        let d = Diagnostic::at(Path::new("a/b.xml"), 7, "unknown element <Foo>");
        assert_eq!(d.to_string(), "a/b.xml:7: unknown element <Foo>");
        let c: ConfigError = d.into();
        assert_eq!(c.to_string(), "a/b.xml:7: unknown element <Foo>");
        let d = Diagnostic::file(Path::new("x.xml"), "cannot read: gone");
        assert_eq!(d.to_string(), "x.xml: cannot read: gone");
    }
}
