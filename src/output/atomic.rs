//! Writing a file all at once: to a temporary file in the same folder, then renamed over
//! the target. A failed or interrupted run never leaves a truncated file behind, and never
//! replaces a good file with a broken one. A symbolic link is followed, so the link stays
//! and its target gets the new contents; a target that is not a regular file (a terminal,
//! a pipe, `/dev/stdout`) is written straight through, since it cannot be replaced.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::ground::error::{Error, Result};

/// Checks that `path` can be written: its folder exists and it is not a folder itself.
///
/// # Errors
/// [`Error::Write`] naming the problem.
pub fn check_writable(path: &Path) -> Result<()> {
    let target = resolve(path);
    if is_special(&target) {
        return Ok(());
    }
    let path = target.as_path();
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

/// Where the bytes for `path` really go: symbolic links followed to their final target
/// (a relative link is relative to its own folder). A link that opens but whose target is
/// no path (`/dev/stdout` into a pipe reads `pipe:[…]`) is where the chain stops.
fn resolve(path: &Path) -> PathBuf {
    let mut current = path.to_path_buf();
    // A bound on the chain, as the operating system has one, in case links form a loop.
    for _ in 0..40 {
        let is_link = fs::symlink_metadata(&current).is_ok_and(|m| m.file_type().is_symlink());
        let next = match (is_link, fs::read_link(&current)) {
            (true, Ok(target)) if target.is_absolute() => target,
            (true, Ok(target)) => folder_of(&current).join(target),
            _ => break,
        };
        if fs::symlink_metadata(&next).is_err() && fs::metadata(&current).is_ok() {
            break;
        }
        current = next;
    }
    current
}

/// True when `path` exists and is neither a regular file nor a folder (a device, a pipe).
fn is_special(path: &Path) -> bool {
    fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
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
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes).map_err(|e| file.error(&e))?;
    file.commit()
}

/// A file written piece by piece and put in place all at once: the pieces go to a
/// temporary file beside the target, and [`AtomicFile::commit`] renames it over the target.
/// Dropped without a commit (an error on the way), the temporary file is removed and the
/// target is left as it was. A target that is not a regular file (a device, a pipe) is
/// written straight through.
#[derive(Debug)]
pub struct AtomicFile {
    /// The file the caller named, for messages.
    path: PathBuf,
    /// Where the bytes go in the end (symbolic links followed).
    target: PathBuf,
    /// The temporary file, `None` when writing straight through.
    temporary: Option<PathBuf>,
    file: Option<std::io::BufWriter<fs::File>>,
}

impl AtomicFile {
    /// Opens the temporary file for `path` (or `path` itself when it is a device or pipe).
    ///
    /// # Errors
    /// [`Error::Write`] if the folder is missing or does not take new files.
    pub fn create(path: &Path) -> Result<Self> {
        check_writable(path)?;
        let target = resolve(path);
        let (temporary, opened) = if is_special(&target) {
            (None, fs::OpenOptions::new().write(true).open(&target))
        } else {
            let temporary = temporary_for(&target, "tmp");
            let opened = fs::File::create(&temporary);
            (Some(temporary), opened)
        };
        let file = opened.map_err(|e| Error::Write {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Ok(Self {
            path: path.to_path_buf(),
            target,
            temporary,
            file: Some(std::io::BufWriter::new(file)),
        })
    }

    /// The error for a failed write to this file.
    #[must_use]
    pub fn error(&self, e: &std::io::Error) -> Error {
        Error::Write {
            path: self.path.clone(),
            message: e.to_string(),
        }
    }

    /// Flushes the bytes to disk and puts the file in place of the target.
    ///
    /// # Errors
    /// [`Error::Write`] if flushing or renaming fails; the temporary file is removed.
    pub fn commit(mut self) -> Result<()> {
        let Some(file) = self.file.take() else {
            return Ok(());
        };
        let result = file
            .into_inner()
            .map_err(std::io::IntoInnerError::into_error)
            .and_then(|file| match &self.temporary {
                Some(temporary) => {
                    file.sync_all()?;
                    drop(file);
                    fs::rename(temporary, &self.target)
                }
                None => Ok(()),
            });
        match result {
            Ok(()) => {
                self.temporary = None;
                Ok(())
            }
            Err(e) => Err(Error::Write {
                path: self.target.clone(),
                message: e.to_string(),
            }),
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        match &mut self.file {
            Some(file) => file.write(bytes),
            None => Err(std::io::Error::other("the file is already committed")),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.file {
            Some(file) => file.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        self.file = None;
        if let Some(temporary) = &self.temporary {
            let _ = fs::remove_file(temporary);
        }
    }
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

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_is_followed_and_kept() {
        let dir = std::env::temp_dir().join(format!("whitted-atomic-link-{}", std::process::id()));
        fs::create_dir_all(dir.join("real")).unwrap();
        let link = dir.join("link.png");
        std::os::unix::fs::symlink("real/target.png", &link).unwrap();
        write_atomic(&link, b"picture").unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read(dir.join("real/target.png")).unwrap(), b"picture");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_through_not_replaced() {
        write_atomic(Path::new("/dev/null"), b"nothing").unwrap();
        let kind = fs::symlink_metadata("/dev/null").unwrap().file_type();
        assert!(!kind.is_file(), "/dev/null must stay a device");
    }

    #[test]
    fn an_atomic_file_dropped_without_commit_leaves_the_target_alone() {
        let dir = std::env::temp_dir().join(format!("whitted-atomic-drop-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("lines.jsonl");
        fs::write(&target, b"old").unwrap();
        let mut file = AtomicFile::create(&target).unwrap();
        file.write_all(b"half of the new").unwrap();
        drop(file);
        assert_eq!(fs::read(&target).unwrap(), b"old");
        let mut file = AtomicFile::create(&target).unwrap();
        file.write_all(b"new").unwrap();
        file.commit().unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"new");
        assert_eq!(
            fs::read_dir(&dir).unwrap().count(),
            1,
            "no temporary is left"
        );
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
