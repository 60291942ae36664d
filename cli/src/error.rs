//! The two ways a command fails, and the exit code of each.

use std::fmt;

/// Why a command stopped.
#[derive(Debug)]
pub enum CliError {
    /// The arguments make no sense together (exit code 2, as clap's own usage errors).
    Usage(String),
    /// A file could not be read or written, or the work failed (exit code 1).
    Failure(String),
}

impl CliError {
    /// A failure with this message.
    pub fn failure(message: impl Into<String>) -> Self {
        CliError::Failure(message.into())
    }

    /// The process exit code: 2 for usage errors, 1 for failures.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) => 2,
            CliError::Failure(_) => 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(message) | CliError::Failure(message) => f.write_str(message),
        }
    }
}

/// The result of a command.
pub type CliResult<T> = Result<T, CliError>;
