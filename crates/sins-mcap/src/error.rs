//! [`Error`]: what writing or reading a log can fail with, as one line for the user.

use std::fmt;
use std::path::Path;

/// Whose the error is, so that a command line can pick its exit status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// The user's: an unreadable, truncated or foreign file given as input.
    Usage,
    /// Not the user's: a write that failed, a writer thread that died.
    Failure,
    /// The user's Ctrl-C, while the reader waited for a FIFO's writer.
    Interrupted,
}

/// An error of the log, with a message naming the file and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// Whose the error is.
    pub kind: ErrorKind,
    /// One line naming the file, the value and what is allowed.
    pub message: String,
}

impl Error {
    /// A user error.
    pub fn usage(message: impl Into<String>) -> Self {
        Self {
            kind: ErrorKind::Usage,
            message: message.into(),
        }
    }

    /// A failure that is not the user's.
    pub fn failure(message: impl Into<String>) -> Self {
        Self {
            kind: ErrorKind::Failure,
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

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

impl From<sins_core::limits::InputError> for Error {
    /// A refused or unreadable input file is the user's error (it names the file and, for a
    /// limit, the limit and the flag that raises it); an interrupted wait is its own kind.
    fn from(e: sins_core::limits::InputError) -> Self {
        let kind = match e {
            sins_core::limits::InputError::Interrupted { .. } => ErrorKind::Interrupted,
            _ => ErrorKind::Usage,
        };
        Self {
            kind,
            message: e.to_string(),
        }
    }
}
