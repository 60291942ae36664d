//! Why a measure could not be taken.

use std::fmt;

use crate::evaluate::EvaluateError;

/// Why a reference set could not be made, read or used.
#[derive(Debug)]
pub enum MeasureError {
    /// An option out of its domain, by name.
    InvalidOption {
        /// The option.
        parameter: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A coverage needs at least one reference grasp.
    EmptyReference,
    /// The object's surface has no area to draw points from.
    NoSurface,
    /// The evaluator failed (a quality Qhull cannot score is an invalid grasp, not this).
    Evaluate(EvaluateError),
    /// The progress callback asked to stop.
    Cancelled,
    /// A reference file could not be read or written.
    Io {
        /// The file.
        path: String,
        /// The system's message.
        message: String,
    },
    /// A reference file is not one `ReferenceSet::write` wrote.
    Malformed {
        /// The file.
        path: String,
        /// Its line (from 1).
        line: usize,
        /// What is wrong there.
        reason: String,
    },
}

impl fmt::Display for MeasureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeasureError::InvalidOption { parameter, reason } => write!(f, "{parameter} {reason}"),
            MeasureError::EmptyReference => write!(f, "the reference grasp set is empty"),
            MeasureError::NoSurface => write!(f, "the object's surface has no area to draw points from"),
            MeasureError::Evaluate(error) => write!(f, "evaluating a reference candidate failed: {error}"),
            MeasureError::Cancelled => write!(f, "cancelled by the progress callback"),
            MeasureError::Io { path, message } => write!(f, "{path}: {message}"),
            MeasureError::Malformed { path, line, reason } => write!(f, "{path}, line {line}: {reason}"),
        }
    }
}

impl std::error::Error for MeasureError {}
