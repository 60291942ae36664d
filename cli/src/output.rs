//! Output files, written atomically: into a temporary file in the destination's folder, then
//! renamed over the destination, so a reader never sees half a file and an interrupted run
//! leaves the old file (or none).

use std::fs;
use std::io::Write;
use std::path::Path;

use crate::error::{CliError, CliResult};

/// Makes `path` atomically: `write` gets a temporary path in the same folder (which is created
/// if needed) and writes the file there; it is then renamed to `path`. The temporary file is
/// removed when `write` or the rename fails.
pub fn write_via(path: &Path, write: impl FnOnce(&Path) -> Result<(), String>) -> CliResult<()> {
    let failed = |what: &str, error: &dyn std::fmt::Display| {
        CliError::failure(format!("cannot write {}: {what}: {error}", path.display()))
    };
    let folder = match path.parent() {
        Some(folder) if !folder.as_os_str().is_empty() => folder,
        _ => Path::new("."),
    };
    fs::create_dir_all(folder).map_err(|e| failed("cannot create its folder", &e))?;
    let name = path
        .file_name()
        .ok_or_else(|| CliError::failure(format!("cannot write {}: not a file name", path.display())))?;
    // The name keeps its extension: some writers (the PNG encoder) choose the format by it.
    let temporary = folder.join(format!(".tmp-{}-{}", std::process::id(), name.to_string_lossy()));
    let result = write(&temporary)
        .map_err(|e| failed("writing the temporary file", &e))
        .and_then(|()| fs::rename(&temporary, path).map_err(|e| failed("renaming the temporary file", &e)));
    if result.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    result
}

/// Writes `text` to `path` atomically.
pub fn write_text(path: &Path, text: &str) -> CliResult<()> {
    write_via(path, |temporary| {
        fs::File::create(temporary)
            .and_then(|mut file| {
                file.write_all(text.as_bytes())?;
                file.sync_all()
            })
            .map_err(|e| e.to_string())
    })
}
