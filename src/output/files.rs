//! Files that appear complete or not at all.

use crate::error::{Error, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file written under a temporary name and renamed into place by [`AtomicFile::commit`], so
/// that an interrupted or failed write never leaves a file that looks complete. Dropping it
/// without committing removes the temporary file.
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
    /// Bytes written since the kernel was last asked to start writing them back.
    unflushed: usize,
}

/// Every this many bytes, an [`AtomicFile`] asks the kernel to start writing the file back to
/// disk, so that the `fsync` of [`AtomicFile::commit`] waits for little more than the tail.
const WRITEBACK_EVERY: usize = 8 << 20;

impl AtomicFile {
    /// Create `<target>.partial` for writing.
    pub fn create(target: &Path) -> Result<AtomicFile> {
        let mut name = target.file_name().unwrap_or_default().to_os_string();
        name.push(".partial");
        let temp = target.with_file_name(name);
        let file = File::create(&temp).map_err(|source| Error::Write {
            path: temp.clone(),
            error: source,
        })?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            temp,
            writer: Some(BufWriter::with_capacity(1 << 16, file)),
            unflushed: 0,
        })
    }

    /// The buffered writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("writer present until commit")
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flush, sync and rename into place. On failure the `.partial` file is removed: nothing
    /// half-written stays behind.
    pub fn commit(mut self) -> Result<()> {
        let err = |path: &Path, source| Error::Write {
            path: path.to_path_buf(),
            error: source,
        };
        let writer = self.writer.take().expect("writer present until commit");
        let result = writer
            .into_inner()
            .map_err(|e| err(&self.temp, e.into_error()))
            .and_then(|file| file.sync_all().map_err(|e| err(&self.temp, e)))
            .and_then(|()| {
                std::fs::rename(&self.temp, &self.target).map_err(|e| err(&self.target, e))
            });
        if result.is_err() {
            // The writer is gone, so `Drop` no longer knows the file is ours to remove.
            let _ = std::fs::remove_file(&self.temp);
        }
        result
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.writer().write(buf)?;
        self.unflushed += n;
        if self.unflushed >= WRITEBACK_EVERY {
            self.unflushed = 0;
            let w = self.writer();
            w.flush()?;
            start_writeback(w.get_ref());
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

/// Ask the kernel to start writing `file`'s dirty pages to disk, without waiting for it.
#[cfg(target_os = "linux")]
fn start_writeback(file: &File) {
    use std::os::fd::AsRawFd;
    // SAFETY: sync_file_range only reads its integer arguments; the descriptor is open for the
    // lifetime of `file`. It is a hint: a failure only means the later fsync has more to do.
    unsafe {
        libc::sync_file_range(file.as_raw_fd(), 0, 0, libc::SYNC_FILE_RANGE_WRITE);
    }
}

/// Elsewhere the final fsync does all the work.
#[cfg(not(target_os = "linux"))]
fn start_writeback(_file: &File) {}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.is_some() {
            self.writer = None;
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Write `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.writer().write_all(bytes).map_err(|source| Error::Write {
        path: path.to_path_buf(),
        error: source,
    })?;
    f.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A commit that cannot rename (the target is a directory) fails and leaves no `.partial`.
    #[test]
    fn a_failed_commit_leaves_no_partial_file() {
        let dir = tempfile::TempDir::new().unwrap();
        let target = dir.path().join("summary.csv");
        std::fs::create_dir(&target).unwrap();
        let mut f = AtomicFile::create(&target).unwrap();
        f.writer().write_all(b"a,b\n").unwrap();
        assert!(dir.path().join("summary.csv.partial").exists());
        assert!(f.commit().is_err());
        assert!(!dir.path().join("summary.csv.partial").exists());
        assert!(target.is_dir());
    }
}
