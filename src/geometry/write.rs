//! Writing a mesh as Wavefront OBJ or binary STL, to any writer or atomically to a file.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::{MeshError, MeshErrorKind, TriangleMesh};

impl TriangleMesh {
    /// Writes the mesh as Wavefront OBJ text: one `v x y z` line per vertex (shortest exact
    /// decimal of each f64), then one `f a b c` line per triangle with 1-based indices.
    ///
    /// Loading the file back ([`TriangleMesh::load`]) gives the same triangles on a welded mesh,
    /// with coordinates rounded to f32 (mesh-loader's precision).
    pub fn write_obj(&self, out: impl Write) -> io::Result<()> {
        let mut out = BufWriter::new(out);
        writeln!(
            out,
            "# graspmc: {} vertices, {} triangles",
            self.vertices().len(),
            self.triangles().len()
        )?;
        for v in self.vertices() {
            writeln!(out, "v {} {} {}", v.x, v.y, v.z)?;
        }
        for [a, b, c] in self.triangles() {
            writeln!(out, "f {} {} {}", a + 1, b + 1, c + 1)?;
        }
        out.flush()
    }

    /// Writes the mesh as binary STL (coordinates and facet normals in f32).
    ///
    /// Fails with `InvalidInput` when there are more triangles than the format's `u32` count.
    pub fn write_stl(&self, out: impl Write) -> io::Result<()> {
        let count = u32::try_from(self.triangles().len())
            .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "too many triangles for STL"))?;
        let mut out = BufWriter::new(out);
        let mut header = [b' '; 80];
        header[..17].copy_from_slice(b"graspmc STL mesh ");
        out.write_all(&header)?;
        out.write_all(&count.to_le_bytes())?;
        for [a, b, c] in self.corners() {
            let normal = (b - a).cross(&(c - a)).try_normalize(0.0).unwrap_or_default();
            for v in [normal, a, b, c] {
                for component in v.iter() {
                    out.write_all(&(*component as f32).to_le_bytes())?;
                }
            }
            out.write_all(&[0, 0])?;
        }
        out.flush()
    }

    /// Writes [`TriangleMesh::write_obj`]'s text to `path`, atomically: into a temporary file
    /// beside it, then renamed over it, so readers never see a partial file.
    pub fn save_obj(&self, path: &Path) -> Result<(), MeshError> {
        write_atomically(path, |file| self.write_obj(file))
            .map_err(|error| MeshError::in_file(path, MeshErrorKind::Write(error)))
    }

    /// Writes [`TriangleMesh::write_stl`]'s bytes to `path`, atomically (see
    /// [`TriangleMesh::save_obj`]).
    pub fn save_stl(&self, path: &Path) -> Result<(), MeshError> {
        write_atomically(path, |file| self.write_stl(file))
            .map_err(|error| MeshError::in_file(path, MeshErrorKind::Write(error)))
    }
}

/// Writes a file through a temporary sibling (`.<name>.tmp-<pid>-<n>`), synced, then renamed
/// over `path`; on failure the temporary file is removed and `path` is left as it was.
fn write_atomically(path: &Path, write: impl FnOnce(&mut File) -> io::Result<()>) -> io::Result<()> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path names no file"))?;
    let temporary: PathBuf = path.with_file_name(format!(
        ".{}.tmp-{}-{}",
        name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let result = File::create(&temporary).and_then(|mut file| {
        write(&mut file)?;
        file.sync_all()?;
        fs::rename(&temporary, path)
    });
    if result.is_err() {
        // Best effort: the temporary file may not even exist; the original error is what matters.
        let _ = fs::remove_file(&temporary);
    }
    result
}
