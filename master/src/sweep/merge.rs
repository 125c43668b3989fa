//! `qcar sweep-merge`: the shards of one study joined into the table the unsharded study gives.
//!
//! Every folder must hold the same study (the same `study.json` identity) and a different shard
//! of the same count; the rows are written in run order, as the unsharded study writes them,
//! so the merged `runs.csv` is byte for byte the unsharded one.

use std::path::{Path, PathBuf};

use thiserror::Error;

use super::plan::{self, PlanError, Shard, StudyFile};
use super::spec::SpecError;
use super::table::{self, TableError};

/// What a merge found.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// Rows in the merged table.
    pub rows: usize,
    /// Runs of the whole study.
    pub runs: usize,
    /// Shards (of `count`) no folder held.
    pub missing_shards: Vec<usize>,
    pub count: usize,
}

/// Why shards cannot be merged.
#[derive(Debug, Error)]
pub enum MergeError {
    #[error("{0} holds no study (no study.json): is it the --output of a qcar sweep?")]
    NoStudy(String),
    #[error("{0} holds a whole study, not a shard")]
    NotAShard(String),
    #[error("{first} is shard {a} and {second} is shard {b}: not of one split")]
    OtherSplit {
        first: String,
        second: String,
        a: String,
        b: String,
    },
    #[error("{0} is one of the shards: merge into another folder")]
    OutputIsAShard(String),
    #[error(transparent)]
    Plan(#[from] PlanError),
    #[error(transparent)]
    Spec(#[from] SpecError),
    #[error(transparent)]
    Table(#[from] TableError),
    #[error("{path}: {message}")]
    Io { path: String, message: String },
}

/// Merges the shard folders `folders` into `out`.
pub fn merge(folders: &[PathBuf], out: &Path) -> Result<Merged, MergeError> {
    let mut studies: Vec<(StudyFile, Shard)> = Vec::new();
    for folder in folders {
        let shown = folder.display().to_string();
        let study = plan::read_study(folder)?.ok_or_else(|| MergeError::NoStudy(shown.clone()))?;
        let shard = study
            .shard
            .ok_or_else(|| MergeError::NotAShard(shown.clone()))?;
        if let Some((first, first_shard)) = studies.first() {
            let as_first = StudyFile {
                shard: Some(*first_shard),
                ..study.clone()
            };
            plan::same_study(folder, &as_first, first)?;
        }
        for (i, (_, other)) in studies.iter().enumerate() {
            if other.count != shard.count || other.index == shard.index {
                return Err(MergeError::OtherSplit {
                    first: folders[i].display().to_string(),
                    second: shown,
                    a: format!("{}/{}", other.index, other.count),
                    b: format!("{}/{}", shard.index, shard.count),
                });
            }
        }
        studies.push((study, shard));
    }
    let Some((first, first_shard)) = studies.first().cloned() else {
        return Err(MergeError::NoStudy("(no folder given)".to_owned()));
    };
    std::fs::create_dir_all(out).map_err(|e| MergeError::Io {
        path: out.display().to_string(),
        message: e.to_string(),
    })?;
    for folder in folders {
        if same_folder(folder, out) {
            return Err(MergeError::OutputIsAShard(out.display().to_string()));
        }
    }
    let schema = plan::schema(&first.identity)?;
    let sources: Vec<PathBuf> = folders.iter().map(|f| f.join("runs.csv")).collect();
    let csv = out.join("runs.csv");
    let rows = table::write_sorted(&sources, &csv, &schema)?;
    super::parquet::write(&csv, &out.join("runs.parquet"), &schema)?;
    let merged = StudyFile {
        shard: None,
        ..first.clone()
    };
    plan::write_study(out, &merged)?;
    let count = first_shard.count;
    let missing_shards = (0..count)
        .filter(|i| !studies.iter().any(|(_, s)| s.index == *i))
        .collect();
    Ok(Merged {
        rows,
        runs: first.identity.runs,
        missing_shards,
        count,
    })
}

fn same_folder(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}
