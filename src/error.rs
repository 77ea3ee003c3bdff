//! The library's one error type, and the exit code each kind of error maps to.

use std::fmt;
use std::path::PathBuf;

/// A problem found while loading an aircraft, tied to a place in a file.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadIssue {
    /// The file the problem is in.
    pub file: PathBuf,
    /// 1-based line of the element (0 when unknown).
    pub line: u32,
    /// The XML element's tag name (empty when not tied to one element).
    pub element: String,
    /// What is wrong, in words.
    pub message: String,
}

impl fmt::Display for LoadIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.element.is_empty() {
            write!(f, "{}:{}: {}", self.file.display(), self.line, self.message)
        } else {
            write!(f, "{}:{}: <{}>: {}", self.file.display(), self.line, self.element, self.message)
        }
    }
}

/// Everything that can go wrong in the library. Callers may branch on a variant (a bad
/// configuration key, no GPU adapter, a trim that did not converge); new variants may be
/// added, so a `match` needs a catch-all arm.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An aircraft (or engine/system) file could not be loaded; every issue found is listed.
    #[error("{} problem(s) loading {}:\n{}", .issues.len(), .aircraft, list_issues(.issues))]
    Load {
        /// The aircraft name or path asked for.
        aircraft: String,
        /// All problems found, in file order.
        issues: Vec<LoadIssue>,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file involved.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The aircraft could not be found under any JSBSim root.
    #[error("aircraft not found: {0}")]
    AircraftNotFound(String),
    /// A trim did not converge.
    #[error("trim failed: {0}")]
    Trim(String),
    /// A controls or other input CSV file is malformed.
    #[error("{file}: {message}")]
    Csv {
        /// The file.
        file: String,
        /// What is wrong, naming row and column.
        message: String,
    },
    /// A property name that the model does not know.
    #[error("unknown property '{0}'")]
    UnknownProperty(String),
    /// A bad command-line value or combination.
    #[error("{0}")]
    Usage(String),
    /// A bad configuration (a file that does not parse, an unknown key, a bad override).
    #[error("config: {0}")]
    Config(String),
    /// A configuration key with a bad value (out of range, not one of the allowed values).
    #[error("config: {key}: {message}")]
    InvalidValue {
        /// The dotted key, e.g. `learning.lambda`.
        key: String,
        /// What is wrong with its value.
        message: String,
    },
    /// No GPU adapter is available (none found, none matches the name asked for, or ftma was
    /// built without the `gpu` feature): a caller may fall back to the CPU executor.
    #[error("{0}")]
    NoAdapter(String),
    /// The GPU backend failed (device, shader, buffer, a dispatch stopped early).
    #[error("{0}")]
    Gpu(String),
    /// A simulation diverged: its state became non-finite (NaN or infinite). What was
    /// recorded up to then is kept (e.g. `ftma fly`'s CSV).
    #[error("the simulation diverged: {0}")]
    Diverged(String),
    /// A long command stopped in order on a signal, its work so far saved (exit 75, as an
    /// interrupted sweep): what was saved and how to go on, in words.
    #[error("{0}")]
    Interrupted(String),
    /// A value could not be serialised (to JSON or TOML) for `what`.
    #[error("cannot serialise {what}: {message}")]
    Serialize {
        /// What was being written.
        what: String,
        /// The serialiser's error.
        message: String,
    },
}

fn list_issues(issues: &[LoadIssue]) -> String {
    issues.iter().map(|i| format!("  {i}")).collect::<Vec<_>>().join("\n")
}

impl Error {
    /// The process exit code for this error (see README, "Exit codes").
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Usage(_) => 2,
            Error::Config(_) | Error::InvalidValue { .. } => 3,
            Error::Load { .. } | Error::AircraftNotFound(_) => 4,
            Error::Trim(_) => 5,
            Error::Csv { .. } | Error::UnknownProperty(_) => 6,
            Error::Io { .. } | Error::Serialize { .. } => 1,
            Error::Gpu(_) | Error::NoAdapter(_) => 7,
            Error::Diverged(_) => 8,
            Error::Interrupted(_) => 75,
        }
    }

    /// A bad value of configuration key `key`.
    pub fn invalid(key: &str, message: impl Into<String>) -> Self {
        Error::InvalidValue { key: key.to_string(), message: message.into() }
    }

    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), source }
    }
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
