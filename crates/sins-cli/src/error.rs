//! The CLI's one error type: a message for the user and the exit status.

use std::fmt;
use std::path::Path;

/// Exit status for user errors (bad flag, bad scenario key, unreadable input).
pub const EXIT_USAGE: i32 = 2;
/// Exit status for failures that are not the user's (a write that failed).
pub const EXIT_FAILURE: i32 = 1;
/// Exit status after Ctrl-C.
pub const EXIT_INTERRUPTED: i32 = 130;

/// An error to print as one line on stderr, with the exit status to leave with.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// Exit status.
    pub code: i32,
    /// One line naming the flag, key or file, the value and what is allowed.
    pub message: String,
}

impl CliError {
    /// A user error (exit status 2).
    pub fn usage(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_USAGE,
            message: message.into(),
        }
    }
    /// A failure that is not the user's (exit status 1).
    pub fn failure(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_FAILURE,
            message: message.into(),
        }
    }
    /// An input file that cannot be read (a user error).
    pub fn read(path: &Path, e: &std::io::Error) -> Self {
        Self::usage(format!("cannot read `{}`: {e}", path.display()))
    }
    /// An output file that cannot be written.
    pub fn write(path: &Path, e: &std::io::Error) -> Self {
        Self::failure(format!("cannot write `{}`: {e}", path.display()))
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {}

impl From<sins_mcap::Error> for CliError {
    /// A log's error with the exit status of its kind.
    fn from(e: sins_mcap::Error) -> Self {
        match e.kind {
            sins_mcap::ErrorKind::Usage => Self::usage(e.message),
            sins_mcap::ErrorKind::Failure => Self::failure(e.message),
            sins_mcap::ErrorKind::Interrupted => Self {
                code: EXIT_INTERRUPTED,
                message: e.message,
            },
        }
    }
}

impl From<sins_core::limits::InputError> for CliError {
    /// A refused or unreadable input is a user error (exit 2), naming the file and, for a
    /// limit, the limit and `--max-input-mib`; an interrupted wait for a FIFO's writer
    /// exits as Ctrl-C does.
    fn from(e: sins_core::limits::InputError) -> Self {
        match e {
            sins_core::limits::InputError::Interrupted { .. } => Self {
                code: EXIT_INTERRUPTED,
                message: e.to_string(),
            },
            _ => Self::usage(e.to_string()),
        }
    }
}

impl From<sins_core::scenario::ScenarioError> for CliError {
    fn from(e: sins_core::scenario::ScenarioError) -> Self {
        Self::usage(e.to_string())
    }
}
