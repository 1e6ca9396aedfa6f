//! One writer per output set: an advisory lock (`flock`) on a lock file beside the outputs.
//!
//! Two commands writing the same outputs at once would share their temporary names
//! (`history.csv.partial`) and commit a mixture. Each command that writes a set of outputs
//! holds an [`OutputLock`] while it writes and commits them: `.vdyn.lock` in the output
//! directory, exclusive for a run, `spectral`, `road`, a whole sweep and `merge`; a shard of a
//! sweep holds it shared (its siblings write into the same directory by design) plus its own
//! exclusive `.vdyn-shard-K-of-N.lock`, and `.vdyn-split-N.lock` shared: a shard of another
//! split M that finds it held is refused (the command checks, [`OutputLock::held`]). The locks
//! are not waited for: a second writer is refused within 0.1 s ([`Error::Locked`]).
//!
//! The kernel releases a lock when its process ends, however it ends, so a lock is never
//! stale. The lock file is removed by the last holder on release; one left by a killed process
//! is empty and harmless (the next command locks and removes it).

use crate::error::{Error, Result};
use std::fs::File;
use std::path::{Path, PathBuf};

/// The lock file of a directory's outputs.
pub const LOCK_NAME: &str = ".vdyn.lock";

/// A held lock on a lock file; released (and the file removed, when no one else holds it) on
/// drop.
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
    file: Option<File>,
}

impl OutputLock {
    /// Exclusive lock of `dir`'s outputs (`dir/.vdyn.lock`).
    pub fn exclusive(dir: &Path) -> Result<OutputLock> {
        OutputLock::take(dir, LOCK_NAME, true, "")
    }

    /// Shared lock of `dir`'s outputs: other shared holders may write their own files there,
    /// an exclusive one may not.
    pub fn shared(dir: &Path) -> Result<OutputLock> {
        OutputLock::take(dir, LOCK_NAME, false, "")
    }

    /// Exclusive lock of the lock file `name` in `dir`, for one file set among several there;
    /// `what` names that set in the message of a refusal (`shard 1/4`).
    pub fn exclusive_named(dir: &Path, name: &str, what: &str) -> Result<OutputLock> {
        OutputLock::take(dir, name, true, what)
    }

    /// Shared lock of the lock file `name` in `dir` (`what` as for
    /// [`OutputLock::exclusive_named`]).
    pub fn shared_named(dir: &Path, name: &str, what: &str) -> Result<OutputLock> {
        OutputLock::take(dir, name, false, what)
    }

    /// Whether some process holds a lock on `dir/name` now (a lock file that does not exist is
    /// not held). Taking and releasing an exclusive lock at once, it may itself make a
    /// concurrent taker of that lock fail: only for locks that must not be taken beside ours.
    /// A lock file that no one holds is removed (as its last holder would have).
    pub fn held(dir: &Path, name: &str) -> bool {
        let path = dir.join(name);
        match File::open(&path) {
            Ok(f) if try_flock(&f, libc::LOCK_EX) => {
                if same_file(&f, &path) {
                    let _ = std::fs::remove_file(&path);
                }
                false
            }
            Ok(_) => true,
            Err(_) => false,
        }
    }

    fn take(dir: &Path, name: &str, exclusive: bool, what: &str) -> Result<OutputLock> {
        let path = dir.join(name);
        let op = if exclusive {
            libc::LOCK_EX
        } else {
            libc::LOCK_SH
        };
        // A holder that releases removes the file: a lock taken on a file that was removed (or
        // replaced) meanwhile locks nothing, so then take it again on the file now there.
        for _ in 0..100 {
            let file = std::fs::OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path)
                .map_err(|error| Error::Write {
                    path: path.clone(),
                    error,
                })?;
            if !flock_soon(&file, op) {
                return Err(Error::Locked {
                    dir: dir.to_path_buf(),
                    lock: path,
                    what: what.to_string(),
                });
            }
            if same_file(&file, &path) {
                return Ok(OutputLock {
                    path,
                    file: Some(file),
                });
            }
        }
        Err(Error::Locked {
            dir: dir.to_path_buf(),
            lock: path,
            what: what.to_string(),
        })
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        if let Some(file) = self.file.take() {
            // Alone on it (exclusive now): remove the file, then release by closing. Others
            // still holding it shared keep it.
            if try_flock(&file, libc::LOCK_EX) && same_file(&file, &self.path) {
                let _ = std::fs::remove_file(&self.path);
            }
        }
    }
}

/// [`try_flock`], tried again for a moment: a holder that is ending takes the lock exclusively
/// for an instant to remove its file ([`OutputLock`]'s drop), which must not refuse a shard
/// starting beside it. A writer that is under way holds it far longer and is refused.
fn flock_soon(file: &File, op: libc::c_int) -> bool {
    for _ in 0..10 {
        if try_flock(file, op) {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    false
}

/// `flock(file, op | LOCK_NB)`: true when the lock was taken.
#[cfg(unix)]
fn try_flock(file: &File, op: libc::c_int) -> bool {
    use std::os::fd::AsRawFd;
    // SAFETY: flock only reads its integer arguments; the descriptor is open for the lifetime
    // of `file`.
    unsafe { libc::flock(file.as_raw_fd(), op | libc::LOCK_NB) == 0 }
}

/// Without flock there is no lock: every writer proceeds, as before locks existed.
#[cfg(not(unix))]
fn try_flock(_file: &File, _op: i32) -> bool {
    true
}

/// Whether `path` still names the open `file` (not removed or replaced since it was opened).
#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_file: &File, path: &Path) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exclusive_lock_excludes_every_other_and_its_file_goes_on_release() {
        let dir = tempfile::TempDir::new().unwrap();
        let d = dir.path();
        let a = OutputLock::exclusive(d).unwrap();
        assert!(d.join(LOCK_NAME).is_file());
        assert!(matches!(
            OutputLock::exclusive(d),
            Err(Error::Locked { .. })
        ));
        assert!(OutputLock::shared(d).is_err());
        drop(a);
        assert!(!d.join(LOCK_NAME).exists());
        drop(OutputLock::exclusive(d).unwrap());
        assert!(!d.join(LOCK_NAME).exists());
    }

    #[test]
    fn shared_locks_coexist_and_the_last_removes_the_file() {
        let dir = tempfile::TempDir::new().unwrap();
        let d = dir.path();
        let a = OutputLock::shared(d).unwrap();
        let b = OutputLock::shared(d).unwrap();
        assert!(OutputLock::exclusive(d).is_err());
        drop(a);
        assert!(d.join(LOCK_NAME).is_file(), "b still holds it");
        assert!(OutputLock::exclusive(d).is_err());
        drop(b);
        assert!(!d.join(LOCK_NAME).exists());
        assert!(!OutputLock::held(d, LOCK_NAME));
    }

    /// A lock file left by a killed process (nobody holds it) is taken as if it were new.
    #[test]
    fn a_left_over_lock_file_is_no_lock() {
        let dir = tempfile::TempDir::new().unwrap();
        let d = dir.path();
        std::fs::write(d.join(LOCK_NAME), "").unwrap();
        assert!(!OutputLock::held(d, LOCK_NAME));
        drop(OutputLock::exclusive(d).unwrap());
        assert!(!d.join(LOCK_NAME).exists());
    }
}
