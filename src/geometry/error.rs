//! Why a triangle mesh could not be read, built or written.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

/// A mesh that could not be read, built from arrays, or written; [`MeshError::path`] names the
/// file when there is one, [`MeshError::kind`] says what is wrong.
#[derive(Debug)]
pub struct MeshError {
    path: Option<PathBuf>,
    kind: MeshErrorKind,
}

/// What is wrong with a mesh.
#[derive(Debug)]
pub enum MeshErrorKind {
    /// The file could not be opened or read (missing, a directory, no permission, ...).
    Read(io::Error),
    /// The file could not be written.
    Write(io::Error),
    /// The file's extension names no supported format.
    UnsupportedFormat {
        /// The extension found, without the dot; `None` when the name has none.
        extension: Option<String>,
    },
    /// The content is not a valid mesh of its format; the reason is the parser's own message or
    /// that of graspmc's size checks.
    Malformed(String),
    /// The mesh has no triangles (none in the file, or none left after dropping the degenerate
    /// ones).
    NoTriangles,
    /// A vertex coordinate is NaN or infinite (after scaling, when a scale was applied).
    NonFiniteVertex {
        /// The vertex's index in the mesh as given (for mesh-loader's soup: 3 × triangle + corner).
        vertex: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// The triangle's index.
        triangle: usize,
        /// The offending vertex index.
        index: u32,
        /// The number of vertices.
        vertex_count: usize,
    },
    /// A flat coordinate or index array whose length is not a multiple of 3.
    ArrayLength {
        /// `"vertex"` or `"index"`.
        array: &'static str,
        /// The length found.
        length: usize,
    },
    /// A scale with a zero, NaN or infinite component.
    InvalidScale([f64; 3]),
    /// More vertices or triangles than 32-bit indices can address.
    TooLarge {
        /// The number of vertices or triangles.
        count: usize,
    },
}

impl MeshError {
    /// An error about the file at `path`.
    pub(crate) fn in_file(path: &Path, kind: MeshErrorKind) -> Self {
        Self {
            path: Some(path.to_path_buf()),
            kind,
        }
    }

    /// An error about a mesh given in memory.
    pub(crate) fn in_memory(kind: MeshErrorKind) -> Self {
        Self { path: None, kind }
    }

    /// The same error, now naming `path` (errors found while building a loaded mesh).
    pub(crate) fn with_path(self, path: &Path) -> Self {
        Self::in_file(path, self.kind)
    }

    /// The file concerned, if the mesh came from (or was going to) a file.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// What is wrong.
    pub fn kind(&self) -> &MeshErrorKind {
        &self.kind
    }
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.path {
            Some(path) => write!(f, "mesh file {}: {}", path.display(), self.kind),
            None => write!(f, "mesh: {}", self.kind),
        }
    }
}

impl fmt::Display for MeshErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshErrorKind::Read(error) => write!(f, "cannot read it: {error}"),
            MeshErrorKind::Write(error) => write!(f, "cannot write it: {error}"),
            MeshErrorKind::UnsupportedFormat {
                extension: Some(extension),
            } => write!(
                f,
                "unsupported extension `.{extension}` (supported: .stl, .obj, .dae, in any case)"
            ),
            MeshErrorKind::UnsupportedFormat { extension: None } => {
                write!(f, "no file extension (supported: .stl, .obj, .dae, in any case)")
            }
            MeshErrorKind::Malformed(reason) => write!(f, "malformed content: {reason}"),
            MeshErrorKind::NoTriangles => write!(f, "the mesh has no (non-degenerate) triangles"),
            MeshErrorKind::NonFiniteVertex { vertex } => {
                write!(f, "vertex {vertex} has a NaN or infinite coordinate")
            }
            MeshErrorKind::IndexOutOfRange {
                triangle,
                index,
                vertex_count,
            } => write!(
                f,
                "triangle {triangle} refers to vertex {index}, but there are only {vertex_count} vertices"
            ),
            MeshErrorKind::ArrayLength { array, length } => {
                write!(f, "the {array} array has {length} entries, not a multiple of 3")
            }
            MeshErrorKind::InvalidScale(scale) => {
                write!(f, "scale {scale:?} must have finite, non-zero components")
            }
            MeshErrorKind::TooLarge { count } => {
                write!(
                    f,
                    "{count} vertices or triangles are more than 32-bit indices can address"
                )
            }
        }
    }
}

impl std::error::Error for MeshError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            MeshErrorKind::Read(error) | MeshErrorKind::Write(error) => Some(error),
            _ => None,
        }
    }
}
