//! Sweep and shard files (`sweep.json`, `shard-K-of-N.json`) as `vdyn merge` and
//! `vdyn plot sweep` read them.
//!
//! Input: one to four files separated by NUL bytes. Each is read with
//! `vdyn::sweep::CaseReader::from_bytes` (the same reader `CaseReader::open` uses on disk: the
//! streamed one-case-per-line layout, or any other JSON layout read whole), checked as a sweep
//! figure's data (`SweepResults::new`) and drawn into a figure description (no file written).
//! Then all of them are written to a scratch directory and merged with `vdyn::sweep::merge`,
//! as `vdyn merge` does.
//!
//! Checked: no panic; a failed merge leaves no file behind (no `sweep.*`, no `.partial`); a
//! merged sweep reads back with every case in order, and merging it again gives the same bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use vdyn::figures::sweep::{amplitude_figure, SweepResults};
use vdyn::sweep::{merge, CaseReader, SweepFile};

/// Most files one input is split into.
const MAX_FILES: usize = 4;

/// This process' scratch directory, under `fuzz/target/` (libFuzzer's -jobs/-workers run
/// several processes).
fn scratch() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("target/scratch")
            .join(format!("sweep-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("scratch directory");
        dir
    })
}

/// Every case of a file, or the first error.
fn read_all(mut reader: CaseReader) -> vdyn::Result<SweepFile> {
    let mut cases = Vec::new();
    while let Some((case, _line)) = reader.next_case()? {
        cases.push(case);
    }
    let mut file = reader.header().clone();
    file.cases = cases;
    Ok(file)
}

fn clear(dir: &Path) {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).expect("scratch directory");
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("scratch directory")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fuzz_target!(|data: &[u8]| {
    let parts: Vec<&[u8]> = data.split(|b| *b == 0).collect();
    if parts.len() > MAX_FILES {
        return;
    }
    let root = scratch();
    let (input, out, again) = (root.join("in"), root.join("out"), root.join("again"));
    let mut paths = Vec::new();
    let mut readable = true;
    for (k, part) in parts.iter().enumerate() {
        let path = input.join(format!("shard-{k}.json"));
        match CaseReader::from_bytes(&path, part.to_vec()) {
            Ok(reader) => {
                if let Ok(file) = read_all(reader) {
                    if let Ok(results) = SweepResults::new(file, &path) {
                        let figure = amplitude_figure(&results);
                        assert_eq!(figure.panels.len(), vdyn::DOF);
                    }
                }
            }
            Err(_) => readable = false,
        }
        paths.push((path, part));
    }
    // A merge opens every file with the reader just tried (from disk): it fails on the first
    // whose header does not read. Only the others are worth the files and the merge.
    if !readable {
        return;
    }
    clear(&input);
    clear(&out);
    for (path, part) in &paths {
        std::fs::write(path, part).expect("scratch file");
    }
    let paths: Vec<PathBuf> = paths.into_iter().map(|(p, _)| p).collect();
    match merge(&paths, &out) {
        Err(_) => {
            let left = entries(&out);
            assert!(left.is_empty(), "a failed merge left {left:?}");
        }
        Ok(merged) => {
            let json = out.join(vdyn::sweep::JSON_NAME);
            let file = read_all(CaseReader::open(&json).expect("merged sweep.json"))
                .expect("merged sweep.json reads back");
            assert_eq!(file.cases.len(), merged.cases);
            assert_eq!(file.total_cases, merged.cases);
            assert!(file.cases.iter().enumerate().all(|(i, c)| c.case == i));
            let failed = file
                .cases
                .iter()
                .filter(|c| c.status == vdyn::sweep::CaseStatus::Failed);
            assert_eq!(failed.count(), merged.failed);
            clear(&again);
            merge(&[json.clone()], &again).expect("a merged sweep merges again");
            for name in [vdyn::sweep::JSON_NAME, vdyn::sweep::CSV_NAME] {
                let (a, b) = (
                    std::fs::read(out.join(name)),
                    std::fs::read(again.join(name)),
                );
                assert!(a.unwrap() == b.unwrap(), "merging {name} again changed it");
            }
        }
    }
});
