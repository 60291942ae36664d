//! Why a gripper could not be loaded.

use std::fmt;
use std::path::PathBuf;

/// A gripper description that could not be loaded, naming the file and the element.
#[derive(Debug)]
pub struct GripperError {
    /// The URDF (or sidecar) file, or `<string>` for text given in memory.
    pub file: String,
    /// The element concerned, e.g. `link "finger" collision 2`; empty for the whole file.
    pub element: String,
    /// What went wrong.
    pub kind: GripperErrorKind,
}

/// The kinds of [`GripperError`].
#[derive(Debug)]
pub enum GripperErrorKind {
    /// The file could not be read.
    Io(std::io::Error),
    /// The XML (or sidecar text) is malformed or is not a URDF.
    Malformed(String),
    /// A `package://` URI names a package found in no search path.
    UnknownPackage {
        /// The package name.
        package: String,
        /// The folders that were searched.
        searched: Vec<PathBuf>,
    },
    /// A mesh file does not exist at any candidate location.
    MissingMesh {
        /// The URI as written in the URDF.
        uri: String,
        /// Every path that was tried.
        tried: Vec<PathBuf>,
    },
    /// A mesh file exists but could not be read as a mesh, or has no triangles.
    BadMesh(String),
    /// A value out of its domain: a negative size, a zero axis, a NaN, ...
    InvalidValue(String),
    /// The links and joints do not form a single tree.
    BadTree(String),
    /// A joint type graspmc does not model (floating, planar, ...).
    UnsupportedJoint(String),
    /// A grasp spec that does not fit the gripper.
    BadSpec(String),
}

impl GripperError {
    /// An error about `element` of `file`.
    pub(crate) fn new(file: &str, element: impl Into<String>, kind: GripperErrorKind) -> Self {
        Self {
            file: file.to_owned(),
            element: element.into(),
            kind,
        }
    }

    /// Whether the failure is about reaching a file rather than about its content.
    pub fn is_io(&self) -> bool {
        matches!(
            self.kind,
            GripperErrorKind::Io(_)
                | GripperErrorKind::MissingMesh { .. }
                | GripperErrorKind::UnknownPackage { .. }
        )
    }
}

fn paths(list: &[PathBuf]) -> String {
    let names: Vec<String> = list.iter().map(|p| p.display().to_string()).collect();
    names.join(", ")
}

impl fmt::Display for GripperError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if !self.element.is_empty() {
            write!(f, ": {}", self.element)?;
        }
        match &self.kind {
            GripperErrorKind::Io(error) => write!(f, ": cannot read: {error}"),
            GripperErrorKind::Malformed(reason) => write!(f, ": malformed: {reason}"),
            GripperErrorKind::UnknownPackage { package, searched } => write!(
                f,
                ": unknown package `{package}` (searched: {})",
                if searched.is_empty() {
                    "no search paths given".to_owned()
                } else {
                    paths(searched)
                }
            ),
            GripperErrorKind::MissingMesh { uri, tried } => {
                write!(f, ": mesh file `{uri}` not found (tried: {})", paths(tried))
            }
            GripperErrorKind::BadMesh(reason)
            | GripperErrorKind::InvalidValue(reason)
            | GripperErrorKind::BadTree(reason)
            | GripperErrorKind::UnsupportedJoint(reason)
            | GripperErrorKind::BadSpec(reason) => write!(f, ": {reason}"),
        }
    }
}

impl std::error::Error for GripperError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            GripperErrorKind::Io(error) => Some(error),
            _ => None,
        }
    }
}
