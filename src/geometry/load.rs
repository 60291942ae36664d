//! Reading STL (ASCII and binary), Wavefront OBJ and COLLADA (DAE) files through mesh-loader.

use std::fmt;
use std::fs::File;
use std::io::{self, Read};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use nalgebra::Vector3;

use super::guard::{check_collada, check_stl};
use super::mesh::check_scale;
use super::{MeshError, MeshErrorKind, TriangleMesh};

/// The largest mesh file graspmc reads (1 GiB); larger files are refused before reading.
pub const MAX_MESH_FILE_BYTES: u64 = 1 << 30;

/// A mesh file format: [`TriangleMesh::load`] takes it from the file's extension,
/// [`TriangleMesh::from_bytes`] from its caller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// STL, ASCII or binary (`.stl`).
    Stl,
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// COLLADA (`.dae`).
    Collada,
}

impl MeshFormat {
    /// The format of a file name's extension, in any case: `.stl`, `.obj` or `.dae`.
    pub fn of(path: &Path) -> Result<MeshFormat, MeshErrorKind> {
        let extension = path.extension().map(|e| e.to_string_lossy().into_owned());
        match extension.as_deref().map(str::to_ascii_lowercase).as_deref() {
            Some("stl") => Ok(MeshFormat::Stl),
            Some("obj") => Ok(MeshFormat::Obj),
            Some("dae") => Ok(MeshFormat::Collada),
            _ => Err(MeshErrorKind::UnsupportedFormat { extension }),
        }
    }

    /// A file name of this format, for mesh-loader's messages about a mesh given in memory.
    fn placeholder_path(self) -> &'static Path {
        Path::new(match self {
            MeshFormat::Stl => "mesh.stl",
            MeshFormat::Obj => "mesh.obj",
            MeshFormat::Collada => "mesh.dae",
        })
    }
}

impl fmt::Display for MeshFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            MeshFormat::Stl => "STL",
            MeshFormat::Obj => "OBJ",
            MeshFormat::Collada => "COLLADA",
        })
    }
}

impl TriangleMesh {
    /// Loads a mesh file, scales it per axis and welds it ([`TriangleMesh::welded`]).
    ///
    /// The format follows the extension, in any case: `.stl` (ASCII or binary), `.obj`
    /// (`v x y z r g b` colour lines are fine; materials are never read, so a missing `.mtl`
    /// does not matter), `.dae` (COLLADA; its `<unit>` and node transforms are applied, its
    /// `up_axis` is not, so a `Y_UP` file keeps its axes as written). All sub-meshes are merged.
    /// `scale` is applied per axis as by [`TriangleMesh::scaled`] (a URDF `<mesh scale>`; pass
    /// `Vector3::repeat(1.0)` for none), before welding.
    ///
    /// Errors name the file: it cannot be read (with the system's reason), is larger than
    /// [`MAX_MESH_FILE_BYTES`], has an unknown extension, is malformed (the parser's message; also
    /// a binary STL whose size is not `84 + 50·n` for the `n` triangles of its header, or a
    /// COLLADA file declaring more elements than its size can hold), has a NaN or infinite
    /// coordinate, or has no non-degenerate triangle. No input makes it panic or allocate much
    /// more than the file's size (mesh-loader's own panics on malformed COLLADA are caught and
    /// returned as malformed content; the panic hook still prints them).
    pub fn load(path: &Path, scale: Vector3<f64>) -> Result<TriangleMesh, MeshError> {
        let in_file = |kind| MeshError::in_file(path, kind);
        check_scale(&scale).map_err(in_file)?;
        let format = MeshFormat::of(path).map_err(in_file)?;
        let bytes = read_bounded(path).map_err(|error| in_file(MeshErrorKind::Read(error)))?;
        Self::parsed(format, &bytes, path, scale).map_err(|error| error.with_path(path))
    }

    /// Reads a mesh of `format` from the bytes of a file, scales and welds it, as
    /// [`TriangleMesh::load`] does; its errors name no file.
    pub fn from_bytes(
        bytes: &[u8],
        format: MeshFormat,
        scale: Vector3<f64>,
    ) -> Result<TriangleMesh, MeshError> {
        check_scale(&scale).map_err(MeshError::in_memory)?;
        Self::parsed(format, bytes, format.placeholder_path(), scale)
    }

    /// Parses, scales and welds `bytes`; `path` names them in mesh-loader's messages.
    fn parsed(
        format: MeshFormat,
        bytes: &[u8],
        path: &Path,
        scale: Vector3<f64>,
    ) -> Result<TriangleMesh, MeshError> {
        let (vertices, triangles) = parse(format, bytes, path)
            .map_err(|reason| MeshError::in_memory(MeshErrorKind::Malformed(reason)))?;
        TriangleMesh::from_parts(vertices, triangles)
            .and_then(|mesh| mesh.scaled(scale))
            .and_then(|mesh| mesh.welded())
    }
}

/// The whole file, if it is a regular file of at most [`MAX_MESH_FILE_BYTES`].
fn read_bounded(path: &Path) -> io::Result<Vec<u8>> {
    let file = File::open(path)?;
    let metadata = file.metadata()?;
    if !metadata.is_file() {
        return Err(io::Error::other("it is not a regular file"));
    }
    let too_large = |length: u64| {
        io::Error::other(format!(
            "it has {length} bytes, more than the {MAX_MESH_FILE_BYTES} graspmc reads"
        ))
    };
    if metadata.len() > MAX_MESH_FILE_BYTES {
        return Err(too_large(metadata.len()));
    }
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    file.take(MAX_MESH_FILE_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_MESH_FILE_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// Vertices and triangles as read, before any validation.
type Soup = (Vec<Vector3<f64>>, Vec<[u32; 3]>);

/// The merged triangle soup of every sub-mesh, in f64, or why the file is malformed.
fn parse(format: MeshFormat, bytes: &[u8], path: &Path) -> Result<Soup, String> {
    match format {
        MeshFormat::Stl => check_stl(bytes)?,
        MeshFormat::Collada => check_collada(bytes)?,
        MeshFormat::Obj => {}
    }
    let loader = mesh_loader::Loader::default();
    // mesh-loader panics on some malformed COLLADA (dangling references, `todo!()` paths); the
    // checks above prevent the allocations that would abort, this turns the panics into errors.
    let parsed = catch_unwind(AssertUnwindSafe(|| match format {
        MeshFormat::Stl => loader.load_stl_from_slice(bytes, path),
        // Materials are not needed: the reader refuses every `mtllib`, which mesh-loader ignores.
        MeshFormat::Obj => loader.load_obj_from_slice_with_reader(bytes, path, |_| {
            Err(io::Error::from(io::ErrorKind::Unsupported))
        }),
        MeshFormat::Collada => loader.load_collada_from_slice(bytes, path),
    }));
    let scene = match parsed {
        Ok(result) => result.map_err(|error| error.to_string())?,
        Err(panic) => {
            let message = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            return Err(format!(
                "the {format} parser (mesh-loader) failed on it: {message}"
            ));
        }
    };
    let vertex_count: usize = scene.meshes.iter().map(|mesh| mesh.vertices.len()).sum();
    if u32::try_from(vertex_count).is_err() {
        return Err(format!(
            "{vertex_count} vertices are more than 32-bit indices can address"
        ));
    }
    let mut vertices = Vec::with_capacity(vertex_count);
    let mut triangles = Vec::new();
    for mesh in &scene.meshes {
        let offset = vertices.len() as u32;
        vertices.extend(
            mesh.vertices
                .iter()
                .map(|v| Vector3::new(v[0], v[1], v[2]).cast::<f64>()),
        );
        // Saturating: an index out of its sub-mesh stays out of range and is reported as such.
        triangles.extend(
            mesh.faces
                .iter()
                .map(|face| face.map(|i| i.saturating_add(offset))),
        );
    }
    Ok((vertices, triangles))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_follows_the_extension_in_any_case() {
        assert!(matches!(
            MeshFormat::of(Path::new("a/b.STL")),
            Ok(MeshFormat::Stl)
        ));
        assert!(matches!(MeshFormat::of(Path::new("b.Obj")), Ok(MeshFormat::Obj)));
        assert!(matches!(
            MeshFormat::of(Path::new("c.dae")),
            Ok(MeshFormat::Collada)
        ));
        assert!(matches!(
            MeshFormat::of(Path::new("d.ply")),
            Err(MeshErrorKind::UnsupportedFormat { extension: Some(e) }) if e == "ply"
        ));
        assert!(matches!(
            MeshFormat::of(Path::new("noextension")),
            Err(MeshErrorKind::UnsupportedFormat { extension: None })
        ));
    }
}
