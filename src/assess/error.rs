//! Why an assessment is refused: every error names the file, and where it can the line and
//! the column of the offending value. All of them are bad input (`gspm assess` exits 2 and
//! writes nothing).

use crate::run::bounded_read::BoundedReadError;
use std::fmt;

/// Where in an input file a value sits (1-based line and column; `None` where the error is
/// about the file or a column as a whole).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file as it was given.
    pub file: String,
    /// Line, 1-based.
    pub line: Option<usize>,
    /// Column: its number (1-based) or its header name.
    pub column: Option<String>,
}

impl Location {
    /// A whole file.
    pub fn file(file: &str) -> Self {
        Self {
            file: file.into(),
            line: None,
            column: None,
        }
    }

    /// A line of a file.
    pub fn line(file: &str, line: usize) -> Self {
        Self {
            line: Some(line),
            ..Self::file(file)
        }
    }

    /// A cell of a file.
    pub fn cell(file: &str, line: usize, column: impl Into<String>) -> Self {
        Self {
            column: Some(column.into()),
            ..Self::line(file, line)
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, " line {line}")?;
        }
        if let Some(column) = &self.column {
            write!(f, " column {column}")?;
        }
        Ok(())
    }
}

/// Why a state cannot be assessed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AssessError {
    /// Something wrong at a place in an input file.
    #[error("{at}: {message}")]
    At {
        /// Where.
        at: Location,
        /// What.
        message: String,
    },
    /// An input file that was not read (missing, not a regular file, larger than its limit,
    /// not UTF-8).
    #[error(transparent)]
    Read(#[from] BoundedReadError),
    /// A command-line value (`--columns`, `--t`, `--input`) that cannot be used.
    #[error("{option} {value}: {message}")]
    Option {
        /// The option.
        option: &'static str,
        /// Its value as given.
        value: String,
        /// Why not.
        message: String,
    },
    /// A state whose measurement is not finite ([`super::states::assess_states`]).
    #[error("{0} of this state is not finite: it cannot be measured")]
    NotFinite(String),
}

impl AssessError {
    /// An error at `at`.
    pub fn at(at: Location, message: impl Into<String>) -> Self {
        Self::At {
            at,
            message: message.into(),
        }
    }

    /// An error of an option's value.
    pub fn option(
        option: &'static str,
        value: impl fmt::Display,
        message: impl Into<String>,
    ) -> Self {
        Self::Option {
            option,
            value: value.to_string(),
            message: message.into(),
        }
    }
}
