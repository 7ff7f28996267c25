//! One writer per output folder: a run (and a sweep or optimisation) holds an exclusive lock
//! on `<folder>/.fescycle.lock` while it writes there, so a second run into the same folder,
//! from this process or another, is refused at once instead of interleaving its rows with the
//! first's. The lock is the operating system's (`flock` on Unix, `LockFileEx` on Windows,
//! through `File::try_lock`): it is released when the holder drops it or its process ends,
//! however it ends, so a crashed run leaves no stale lock (the empty file stays).

use crate::error::{Error, Location, Result};
use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};

/// The lock file's name inside an output folder.
pub const LOCK_FILE: &str = ".fescycle.lock";

/// An output folder held for writing; released on drop.
#[derive(Debug)]
pub struct OutputLock {
    _file: File,
    dir: PathBuf,
}

impl OutputLock {
    /// Create `dir` if needed and take its lock; an error naming the folder when another
    /// writer holds it.
    pub fn acquire(dir: &Path) -> Result<OutputLock> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, "create the output directory", e))?;
        let path = dir.join(LOCK_FILE);
        let file = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .map_err(|e| Error::io(&path, "open the output folder's lock file", e))?;
        match file.try_lock() {
            Ok(()) => Ok(OutputLock { _file: file, dir: dir.to_path_buf() }),
            Err(TryLockError::WouldBlock) => Err(Error::Invalid {
                at: Location { file: dir.to_path_buf(), line: 0, key: String::new() },
                message: format!(
                    "another fescycle run is writing into this output folder (it holds {LOCK_FILE}); wait for it to end or choose another folder"
                ),
            }),
            Err(TryLockError::Error(e)) => Err(Error::io(&path, "lock the output folder", e)),
        }
    }

    /// The folder held.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_writer_is_refused_until_the_first_ends() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let first = OutputLock::acquire(&out).unwrap();
        let e = OutputLock::acquire(&out).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}: another fescycle run is writing into this output folder", out.display())), "{e}");
        drop(first);
        OutputLock::acquire(&out).expect("released on drop");
    }
}
