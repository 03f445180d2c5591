//! Writing results: to stdout, or atomically to a file (a temporary file renamed into place, so a
//! failed run never leaves a partly written output).

use std::io::Write;
use std::path::Path;

use crate::CliError;

/// Writes `contents` to `path` atomically: into a temporary file in the same directory, then
/// renamed over the destination.
pub fn write_file_atomic(path: &Path, contents: &[u8]) -> Result<(), CliError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    // A temporary file is private (0600) by default; the output should get the permissions
    // of any file the user creates (0666 less the umask).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(|e| CliError::io(path, &e))?;
    tmp.write_all(contents)
        .map_err(|e| CliError::io(path, &e))?;
    tmp.flush().map_err(|e| CliError::io(path, &e))?;
    tmp.persist(path)
        .map_err(|e| CliError::io(path, &e.error))?;
    Ok(())
}

/// Writes JSON text to `path` if given, else to stdout, followed by a newline.
pub fn emit_json(path: Option<&Path>, json: &str) -> Result<(), CliError> {
    match path {
        Some(p) => write_file_atomic(p, format!("{json}\n").as_bytes()),
        None => {
            let stdout = std::io::stdout();
            let mut lock = stdout.lock();
            // A closed pipe (e.g. `| head`) is not an input error; stop quietly.
            let _ = writeln!(lock, "{json}");
            Ok(())
        }
    }
}
