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
    pub fn commit(self) -> Result<()> {
        self.finish()?.place()
    }

    /// Flush and sync, leaving the file under its temporary name for [`Finished::place`] or an
    /// [`OutputSet`]. On failure the `.partial` file is removed.
    pub fn finish(mut self) -> Result<Finished> {
        let writer = self.writer.take().expect("writer present until commit");
        // The writer is gone, so `Drop` no longer removes the file: `Finished` does from here.
        let finished = Finished {
            temp: std::mem::take(&mut self.temp),
            target: std::mem::take(&mut self.target),
        };
        writer
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|file| file.sync_all())
            .map_err(|error| Error::Write {
                path: finished.temp.clone(),
                error,
            })?;
        Ok(finished)
    }
}

/// A file written in full and synced, under its temporary name until [`Finished::place`] (or an
/// [`OutputSet`]) renames it into place; dropped before that, it is removed.
#[derive(Debug)]
pub struct Finished {
    temp: PathBuf,
    target: PathBuf,
}

impl Finished {
    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The temporary file, complete: readable before it is placed (figures drawn from a
    /// history that is not yet in place).
    pub fn temp(&self) -> &Path {
        &self.temp
    }

    /// Rename into place.
    pub fn place(mut self) -> Result<()> {
        let result = std::fs::rename(&self.temp, &self.target).map_err(|error| Error::Write {
            path: self.target.clone(),
            error,
        });
        if result.is_ok() {
            self.temp = PathBuf::new();
        }
        result
    }
}

impl Drop for Finished {
    fn drop(&mut self) {
        if !self.temp.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// The outputs of one command in one directory, replacing that directory's previous outputs
/// together: [`OutputSet::commit`] renames every file into place and removes the files the
/// command owns but this time did not write, or, when any step fails, restores the previous set
/// as it was. A directory therefore always holds one complete, consistent set of outputs: the
/// old one or the new one, never a mixture.
///
/// The previous files are first renamed to `<name>.previous`; they are removed once every new
/// file is in place. (A `.previous` file left by a process killed in that instant is removed by
/// the next commit, as a stale file.)
#[derive(Debug, Default)]
pub struct OutputSet {
    files: Vec<Finished>,
    stale: Vec<PathBuf>,
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> OutputSet {
        OutputSet::default()
    }

    /// Add a finished file.
    pub fn add(&mut self, file: Finished) {
        self.files.push(file);
    }

    /// Remove `path`, if it is a file, when the set is committed: an output this command owns
    /// that this run does not write. A path the set also writes is kept, of course. The
    /// `.partial` and `.previous` files a killed process may have left beside it go too.
    pub fn remove(&mut self, path: PathBuf) {
        for suffix in [".partial", ".previous"] {
            let mut name = path.file_name().unwrap_or_default().to_os_string();
            name.push(suffix);
            self.stale.push(path.with_file_name(name));
        }
        self.stale.push(path);
    }

    /// Targets of the set's files, in the order added.
    pub fn targets(&self) -> impl Iterator<Item = &Path> {
        self.files.iter().map(Finished::target)
    }

    /// Put every file in place and remove the stale ones; on failure restore the previous set.
    pub fn commit(self) -> Result<()> {
        self.commit_with(&mut |from, to| std::fs::rename(from, to))
    }

    /// [`OutputSet::commit`] with the rename operation given (tests inject failures).
    fn commit_with(
        mut self,
        rename: &mut dyn FnMut(&Path, &Path) -> std::io::Result<()>,
    ) -> Result<()> {
        let write_err = |path: &Path, error| Error::Write {
            path: path.to_path_buf(),
            error,
        };
        // A target that is a directory cannot be replaced by a file: fail before moving anything.
        for f in &self.files {
            if f.target.is_dir() {
                return Err(write_err(
                    &f.target,
                    std::io::Error::new(
                        std::io::ErrorKind::IsADirectory,
                        "a directory is in the way of this output file",
                    ),
                ));
            }
        }
        let targets: Vec<&Path> = self.files.iter().map(|f| f.target.as_path()).collect();
        let temps: Vec<&Path> = self.files.iter().map(|f| f.temp.as_path()).collect();
        // A target's own `.previous` is where it is moved aside below, not a stale file.
        let asides: Vec<PathBuf> = targets.iter().map(|p| aside_name(p)).collect();
        self.stale.retain(|p| {
            !targets.contains(&p.as_path()) && !temps.contains(&p.as_path()) && !asides.contains(p)
        });
        self.stale.dedup();
        let n_targets = targets.len();
        let mut previous: Vec<PathBuf> = targets.iter().map(|p| p.to_path_buf()).collect();
        previous.extend(self.stale.iter().cloned());
        // A commit killed between moving the previous files aside and placing the new ones
        // left `<name>.previous` without `<name>`: that is the previous set, put it back first.
        for path in &previous {
            recover(path);
        }
        // 1. Move the previous outputs aside.
        let mut moved: Vec<(PathBuf, PathBuf)> = Vec::new();
        let restore =
            |moved: &[(PathBuf, PathBuf)],
             rename: &mut dyn FnMut(&Path, &Path) -> std::io::Result<()>| {
                for (path, aside) in moved.iter().rev() {
                    let _ = rename(aside, path);
                }
            };
        for (k, path) in previous.into_iter().enumerate() {
            let is_file = path.symlink_metadata().is_ok_and(|m| !m.is_dir());
            if !is_file {
                continue;
            }
            let aside = aside_name(&path);
            match rename(&path, &aside) {
                Ok(()) => moved.push((path, aside)),
                // A stale file another process (a sibling shard) removed meanwhile.
                Err(e) if k >= n_targets && e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => {
                    restore(&moved, rename);
                    return Err(write_err(&path, e));
                }
            }
        }
        // 2. Put the new files in place.
        let mut placed: Vec<usize> = Vec::new();
        for (k, f) in self.files.iter().enumerate() {
            if let Err(e) = rename(&f.temp, &f.target) {
                // Back to the previous set: the placed files return to their temporary names
                // (removed when the set drops), the previous ones to their own.
                for &j in placed.iter().rev() {
                    let g = &self.files[j];
                    if rename(&g.target, &g.temp).is_err() {
                        let _ = std::fs::remove_file(&g.target);
                    }
                }
                restore(&moved, rename);
                return Err(write_err(&f.target, e));
            }
            placed.push(k);
        }
        for f in &mut self.files {
            f.temp = PathBuf::new();
        }
        // 3. The previous outputs are no longer needed.
        for (_, aside) in &moved {
            let _ = std::fs::remove_file(aside);
        }
        Ok(())
    }
}

/// Put back `path` from `<path>.previous` when only the latter exists: what a commit killed
/// half-way leaves ([`OutputSet`]). Readers of a previous output (`vdyn sweep --resume`) call
/// it before they look.
pub fn recover(path: &Path) {
    let aside = aside_name(path);
    if path.symlink_metadata().is_err() && aside.is_file() {
        let _ = std::fs::rename(&aside, path);
    }
}

/// Where [`OutputSet::commit`] keeps a previous output until the new set is in place.
fn aside_name(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".previous");
    path.with_file_name(name)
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

/// `bytes`, written and synced under `path`'s temporary name, for an [`OutputSet`].
pub fn finished(path: &Path, bytes: &[u8]) -> Result<Finished> {
    let mut f = AtomicFile::create(path)?;
    f.writer().write_all(bytes).map_err(|source| Error::Write {
        path: path.to_path_buf(),
        error: source,
    })?;
    f.finish()
}

/// Write `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    finished(path, bytes)?.place()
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

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn read(dir: &Path, name: &str) -> String {
        std::fs::read_to_string(dir.join(name)).unwrap()
    }

    /// A directory with the previous outputs `a` and `b` and a stale `c`.
    fn previous() -> tempfile::TempDir {
        let dir = tempfile::TempDir::new().unwrap();
        for (name, text) in [("a", "old a"), ("b", "old b"), ("c", "old c")] {
            std::fs::write(dir.path().join(name), text).unwrap();
        }
        dir
    }

    fn new_set(dir: &Path) -> OutputSet {
        let mut set = OutputSet::new();
        set.add(finished(&dir.join("a"), b"new a").unwrap());
        set.add(finished(&dir.join("b"), b"new b").unwrap());
        set.add(finished(&dir.join("d"), b"new d").unwrap());
        set.remove(dir.join("c"));
        set.remove(dir.join("never-written"));
        // Owned names this run writes: their leftovers go, its own temporary files stay.
        set.remove(dir.join("a"));
        set
    }

    #[test]
    fn a_committed_set_replaces_the_previous_one_and_removes_its_stale_files() {
        let dir = previous();
        let d = dir.path();
        std::fs::write(d.join("c.partial"), "left by a killed run").unwrap();
        std::fs::write(d.join("b.previous"), "left by a killed commit").unwrap();
        new_set(d).commit().unwrap();
        assert_eq!(names(d), ["a", "b", "d"]);
        assert_eq!(read(d, "a"), "new a");
        assert_eq!(read(d, "d"), "new d");
    }

    /// Whichever rename fails, the directory holds the previous set exactly, and nothing else.
    #[test]
    fn a_failed_commit_restores_the_previous_set() {
        // Renames in a commit: 3 moved aside (a, b, c), then 3 placed (a, b, d).
        for fail_at in 0..6 {
            let dir = previous();
            let d = dir.path();
            let mut calls = 0;
            let mut rename = |from: &Path, to: &Path| {
                calls += 1;
                if calls == fail_at + 1 {
                    Err(std::io::Error::other("injected"))
                } else {
                    std::fs::rename(from, to)
                }
            };
            let result = new_set(d).commit_with(&mut rename);
            assert!(result.is_err(), "failure at rename {fail_at}");
            assert_eq!(names(d), ["a", "b", "c"], "failure at rename {fail_at}");
            for n in ["a", "b", "c"] {
                assert_eq!(
                    read(d, n),
                    format!("old {n}"),
                    "failure at rename {fail_at}"
                );
            }
        }
    }

    /// A commit killed after moving the previous files aside: the next commit puts them back
    /// first, so that the previous set is what it replaces (and a stale one is still removed).
    #[test]
    fn a_commit_killed_half_way_is_recovered_by_the_next() {
        let dir = previous();
        let d = dir.path();
        std::fs::rename(d.join("a"), d.join("a.previous")).unwrap();
        std::fs::rename(d.join("c"), d.join("c.previous")).unwrap();
        recover(&d.join("a"));
        assert_eq!(read(d, "a"), "old a");
        std::fs::rename(d.join("a"), d.join("a.previous")).unwrap();
        new_set(d).commit().unwrap();
        assert_eq!(names(d), ["a", "b", "d"]);
        assert_eq!(read(d, "a"), "new a");
    }

    #[test]
    fn a_directory_in_the_way_fails_the_commit_before_anything_moves() {
        let dir = previous();
        let d = dir.path();
        std::fs::create_dir(d.join("d")).unwrap();
        assert!(new_set(d).commit().is_err());
        assert_eq!(names(d), ["a", "b", "c", "d"]);
        assert_eq!(read(d, "a"), "old a");
        assert!(d.join("d").is_dir());
    }

    #[test]
    fn a_finished_file_dropped_before_it_is_placed_is_removed() {
        let dir = tempfile::TempDir::new().unwrap();
        let f = finished(&dir.path().join("x"), b"x").unwrap();
        assert!(f.temp().exists());
        drop(f);
        assert!(names(dir.path()).is_empty());
    }
}
