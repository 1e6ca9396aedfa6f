//! `vdyn merge`: shard files found and merged; the work is in `vdyn::sweep::merge`.

use super::UsageError;
use crate::cli::MergeArgs;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use vdyn::sweep;

/// The shard files named by `path`: the file itself, or every shard file
/// ([`sweep::shard_of_file_name`]) in a directory, in name order.
fn shard_files(path: &Path) -> Result<Vec<PathBuf>> {
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|error| vdyn::Error::Read {
            path: path.to_path_buf(),
            error,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .and_then(sweep::shard_of_file_name)
                .is_some()
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(UsageError(format!(
            "{}: no {} files in this directory",
            path.display(),
            sweep::shard_file_pattern()
        ))
        .into());
    }
    Ok(files)
}

pub fn run(args: &MergeArgs) -> Result<ExitCode> {
    let mut files = Vec::new();
    for p in &args.shards {
        files.extend(shard_files(p)?);
    }
    let created = !args.output.exists();
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;
    let lock = vdyn::output::OutputLock::exclusive(&args.output)?;
    let merged = sweep::merge(&files, &args.output);
    drop(lock);
    let merged = match merged {
        Ok(m) => m,
        Err(e) => {
            if created {
                // Only removes the directory if nothing else is in it.
                let _ = std::fs::remove_dir(&args.output);
            }
            return Err(e.into());
        }
    };
    if !args.quiet {
        println!(
            "merged {} cases ({} failed) -> {}",
            merged.cases,
            merged.failed,
            merged.paths[0].display()
        );
        super::print_warning_kinds(&merged.axes, &merged.warnings);
    }
    if let Some(e) = super::denied(&merged.warnings, "case").filter(|_| args.deny_warnings) {
        return Err(e);
    }
    Ok(if merged.failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
