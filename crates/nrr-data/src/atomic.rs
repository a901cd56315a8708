//! Writing a file so that readers see either the old content or the complete new one.

use crate::error::DataError;
use std::io::Write as _;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file in the same directory, synced and then
/// renamed over `path`; on failure the temporary file is removed and `path` is untouched.
/// On Unix the file gets mode `0644` (a temporary file would otherwise keep `0600`).
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> Result<(), DataError> {
    let io_err = |source: std::io::Error| DataError::Io {
        path: path.to_path_buf(),
        source,
    };
    if path.file_name().is_none() {
        return Err(io_err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the path does not name a file",
        )));
    }
    let dir = parent_dir(path);
    let mut builder = tempfile::Builder::new();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(io_err)?;
    tmp.write_all(bytes)
        .and_then(|()| tmp.as_file().sync_all())
        .map_err(io_err)?;
    tmp.persist(path).map_err(|e| io_err(e.error))?;
    Ok(())
}

/// The folder a file at `path` lives in (`.` for a bare file name).
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Checks, before any work is spent, that [`write_file_atomic`] could write `path` now: it
/// names a file (not a folder), its folder exists, and a file can be created in that folder
/// (a probe file is created and removed again). `path` itself is neither created nor touched.
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// nrr_data::check_writable(&dir.path().join("best.sol")).unwrap();
/// assert!(nrr_data::check_writable(dir.path()).is_err()); // a folder
/// assert!(nrr_data::check_writable(&dir.path().join("missing/best.sol")).is_err());
/// ```
pub fn check_writable(path: &Path) -> Result<(), DataError> {
    let io_err = |source: std::io::Error| DataError::Io {
        path: path.to_path_buf(),
        source,
    };
    let invalid = |message: &str| {
        io_err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            message.to_string(),
        ))
    };
    if path.file_name().is_none() || path.is_dir() {
        return Err(invalid("the path names a folder, not a file"));
    }
    let dir = parent_dir(path);
    if !dir.is_dir() {
        return Err(io_err(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!("its folder {} does not exist", dir.display()),
        )));
    }
    tempfile::Builder::new()
        .prefix(".nrr-write-probe-")
        .tempfile_in(dir)
        .map(drop)
        .map_err(io_err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_the_bytes_readable_by_others() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_file_atomic(&path, b"one").unwrap();
        write_file_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt as _;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode();
            assert_eq!(mode & 0o777, 0o644);
        }
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn check_writable_leaves_nothing_behind_and_names_the_problem() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.sol");
        check_writable(&path).unwrap();
        assert!(!path.exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);

        let missing = dir.path().join("no/such/out.sol");
        let e = check_writable(&missing).unwrap_err().to_string();
        assert!(e.contains("does not exist") && e.contains("no/such"), "{e}");
        let e = check_writable(dir.path()).unwrap_err().to_string();
        assert!(e.contains("folder"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn check_writable_refuses_a_read_only_folder() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = tempfile::tempdir().unwrap();
        let locked = dir.path().join("locked");
        std::fs::create_dir(&locked).unwrap();
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o555)).unwrap();
        let probe = locked.join("probe");
        // root writes into read-only folders anyway; the check is only meaningful otherwise.
        let writable_anyway = std::fs::write(&probe, b"").is_ok();
        let _ = std::fs::remove_file(&probe);
        let result = check_writable(&locked.join("out.sol"));
        assert_eq!(result.is_ok(), writable_anyway, "{result:?}");
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
}
