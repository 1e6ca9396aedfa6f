//! The files a scenario names (curves, stops, profiles), read once: a sweep validates the
//! scenario of every case, and its cases share one [`FileCache`] so that each file is read from
//! disk once per sweep, not once per case.

use crate::error::Result;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The text of every file read through it, by the path it was read at. The first successful
/// read of a path is kept and handed out from then on, so every case of a sweep sees the same
/// curves even if a file changes on disk while the sweep runs. Failed reads are not kept.
#[derive(Debug, Default)]
pub struct FileCache {
    texts: Mutex<BTreeMap<PathBuf, Arc<str>>>,
    /// Curves parsed from those texts, by path and header (parsing a table costs more than
    /// validating the rest of a scenario).
    curves: Mutex<BTreeMap<(PathBuf, [&'static str; 2]), crate::curve::Curve>>,
}

impl FileCache {
    /// An empty cache.
    pub fn new() -> FileCache {
        FileCache::default()
    }

    /// The text of `path`: from the cache, or read from disk (and kept) the first time.
    pub fn read(&self, path: &Path) -> Result<Arc<str>> {
        if let Some(text) = self.lock().get(path) {
            return Ok(text.clone());
        }
        // Read without holding the lock; if two threads race, the first text stored wins.
        let text: Arc<str> = crate::error::read_text(path)?.into();
        Ok(self
            .lock()
            .entry(path.to_path_buf())
            .or_insert(text)
            .clone())
    }

    /// The curve `path` holds, read as a table with `header`: from the cache, or read and
    /// parsed (and kept) the first time. Malformed tables are not kept.
    pub fn curve(&self, path: &Path, header: [&'static str; 2]) -> Result<crate::curve::Curve> {
        let key = (path.to_path_buf(), header);
        if let Some(c) = self.lock_curves().get(&key) {
            return Ok(c.clone());
        }
        let text = self.read(path)?;
        let curve = crate::curve::Curve::from_csv(&path.display().to_string(), &text, header)?;
        Ok(self.lock_curves().entry(key).or_insert(curve).clone())
    }

    fn lock_curves(
        &self,
    ) -> std::sync::MutexGuard<'_, BTreeMap<(PathBuf, [&'static str; 2]), crate::curve::Curve>>
    {
        self.curves.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The paths read so far and their texts, in path order.
    pub fn texts(&self) -> Vec<(PathBuf, Arc<str>)> {
        self.lock()
            .iter()
            .map(|(p, t)| (p.clone(), t.clone()))
            .collect()
    }

    /// The paths read so far, in order.
    pub fn paths(&self) -> Vec<PathBuf> {
        self.lock().keys().cloned().collect()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, BTreeMap<PathBuf, Arc<str>>> {
        // A panic while the map was held cannot leave it half-updated (one insert), so a
        // poisoned lock is still a valid cache.
        self.texts.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_read_once_and_kept() {
        let dir = tempfile::TempDir::new().unwrap();
        let path = dir.path().join("c.csv");
        std::fs::write(&path, "a").unwrap();
        let cache = FileCache::new();
        assert_eq!(&*cache.read(&path).unwrap(), "a");
        std::fs::write(&path, "b").unwrap();
        assert_eq!(&*cache.read(&path).unwrap(), "a");
        std::fs::remove_file(&path).unwrap();
        assert_eq!(&*cache.read(&path).unwrap(), "a");
        assert_eq!(cache.paths(), vec![path.clone()]);
        assert!(cache.read(&dir.path().join("missing.csv")).is_err());
        assert_eq!(cache.paths(), vec![path]);
    }
}
