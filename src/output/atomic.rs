//! Writing a file all at once: to a temporary file in the same folder, then renamed over
//! the target. A failed or interrupted run never leaves a truncated file behind, and never
//! replaces a good file with a broken one.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Checks that `path` can be written: its folder exists and it is not a folder itself.
///
/// # Errors
/// [`Error::Write`] naming the problem.
pub fn check_writable(path: &Path) -> Result<()> {
    let fail = |message: &str| {
        Err(Error::Write {
            path: path.to_path_buf(),
            message: message.to_string(),
        })
    };
    if path.as_os_str().is_empty() {
        return fail("the path is empty");
    }
    if path.is_dir() {
        return fail("it is a folder");
    }
    let parent = folder_of(path);
    if parent.exists() && !parent.is_dir() {
        return fail(&format!("{} is a file, not a folder", parent.display()));
    }
    if !parent.is_dir() {
        return fail(&format!(
            "the folder {} does not exist; create it first",
            parent.display()
        ));
    }
    // The only sure test that the folder takes new files is to make one.
    let probe = temporary_for(path, "probe");
    match fs::File::create(&probe) {
        Ok(_) => {
            let _ = fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => fail(&format!(
            "the folder {} does not take new files: {e}",
            parent.display()
        )),
    }
}

/// A hidden file next to `path`, unique to this process: `.NAME.PID.KIND`.
fn temporary_for(path: &Path, kind: &str) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    folder_of(path).join(format!(".{name}.{}.{kind}", std::process::id()))
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Writes `bytes` to `path` atomically.
///
/// # Errors
/// [`Error::Write`] if the folder is missing or not writable, or the rename fails; the
/// temporary file is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    check_writable(path)?;
    let temporary = temporary_for(path, "tmp");
    let result = (|| -> std::io::Result<()> {
        let mut file = fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        fs::rename(&temporary, path)
    })();
    result.map_err(|e| {
        let _ = fs::remove_file(&temporary);
        Error::Write {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_replaces_without_leaving_temporaries() {
        let dir = std::env::temp_dir().join(format!("whitted-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("a.txt");
        write_atomic(&target, b"one").unwrap();
        write_atomic(&target, b"two").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"two");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_folder_is_an_error_and_writes_nothing() {
        let target = std::env::temp_dir().join("whitted-no-such-folder/x.png");
        assert!(matches!(
            write_atomic(&target, b"x"),
            Err(Error::Write { .. })
        ));
        assert!(!target.exists());
    }

    #[test]
    fn a_file_in_place_of_the_folder_is_named() {
        let dir = std::env::temp_dir().join(format!("whitted-atomic-file-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let file = dir.join("plain");
        fs::write(&file, b"x").unwrap();
        match check_writable(&file.join("x.png")) {
            Err(Error::Write { message, .. }) => {
                assert!(
                    message.ends_with("plain is a file, not a folder"),
                    "{message}"
                );
            }
            other => panic!("expected a write error, got {other:?}"),
        }
        assert!(
            check_writable(&dir).is_err(),
            "a folder is not a file to write"
        );
        check_writable(&dir.join("new.png")).unwrap();
        assert_eq!(
            fs::read_dir(&dir).unwrap().count(),
            1,
            "the probe is removed"
        );
        fs::remove_dir_all(&dir).unwrap();
    }
}
