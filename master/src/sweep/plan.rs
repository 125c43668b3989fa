//! A study planned before it runs: its identity (what `study.json` in the output folder holds,
//! so a rerun or a merge can tell whether a folder is the same study), every run's values, and
//! the shard this process runs.
//!
//! Runs are numbered 0.. in the order of the design; shard `I/N` takes the runs whose number is
//! I modulo N. Dealt out like cards, every shard gets runs from every corner of a grid, so the
//! shards of a study take about the same time.

use std::path::Path;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use thiserror::Error;

use super::design::{self, Design};
use super::spec::{Axis, SpecError, Value};
use super::table::Schema;

/// `--shard I/N`: the I-th (from 0) of N slices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether run `run` is in this shard.
    pub fn holds(&self, run: usize) -> bool {
        run % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let bad = || format!("`{text}` is not I/N with 0 <= I < N (e.g. 0/4)");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

/// What makes two folders the same study: written to `study.json`, compared on a rerun and a
/// merge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identity {
    /// SHA-256 of the experiment file's bytes, 16 hex digits (the `experiment_hash` column).
    pub experiment_hash: String,
    pub design: Design,
    /// Samples of an LHS or random design (0 for a grid).
    pub samples: usize,
    pub seed: u64,
    /// The `--vary` arguments as given.
    pub vary: Vec<String>,
    /// The metric columns.
    pub metrics: Vec<String>,
    /// Runs of the whole study (every shard).
    pub runs: usize,
}

/// `study.json`: the identity, which shard the folder holds, and the experiment it came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyFile {
    pub identity: Identity,
    /// `None` for a whole (or merged) study.
    pub shard: Option<Shard>,
    /// The experiment file as given, for people reading the folder.
    pub experiment: String,
}

/// Why a study cannot be planned or a folder is not the study.
#[derive(Debug, Error)]
pub enum PlanError {
    #[error(transparent)]
    Spec(#[from] SpecError),
    #[error("--design {0:?} needs --samples N (at least 1)")]
    NeedsSamples(Design),
    #[error("--samples goes with --design lhs or random; a grid runs every combination")]
    SamplesWithGrid,
    #[error("no --vary: a study varies at least one variable")]
    NothingVaried,
    #[error("`{0}` is varied twice")]
    VariedTwice(String),
    #[error("{path}: {message}")]
    File { path: String, message: String },
    #[error(
        "{folder} holds another study ({what} differ): use another --output, or delete it to \
         start over"
    )]
    OtherStudy { folder: String, what: String },
}

/// A study: its identity and every run's values.
#[derive(Debug, Clone)]
pub struct Plan {
    pub identity: Identity,
    pub axes: Vec<Axis>,
    /// Every run of the study, by run number.
    pub points: Vec<Vec<Value>>,
}

impl Plan {
    /// Plans the study of `experiment` (its bytes give the hash).
    pub fn new(
        experiment_bytes: &[u8],
        axes: Vec<Axis>,
        design: Design,
        samples: Option<usize>,
        seed: u64,
        metrics: Vec<String>,
    ) -> Result<Self, PlanError> {
        if axes.is_empty() {
            return Err(PlanError::NothingVaried);
        }
        for (i, axis) in axes.iter().enumerate() {
            if axes[..i].iter().any(|a| a.name() == axis.name()) {
                return Err(PlanError::VariedTwice(axis.name()));
            }
        }
        let samples = match (design, samples) {
            (Design::Grid, None) => 0,
            (Design::Grid, Some(_)) => return Err(PlanError::SamplesWithGrid),
            (_, Some(n)) if n >= 1 => n,
            (d, _) => return Err(PlanError::NeedsSamples(d)),
        };
        let points = design::points(design, &axes, samples, seed)?;
        let identity = Identity {
            experiment_hash: hash(experiment_bytes),
            design,
            samples,
            seed,
            vary: axes.iter().map(|a| a.written.clone()).collect(),
            metrics,
            runs: points.len(),
        };
        Ok(Self {
            identity,
            axes,
            points,
        })
    }

    /// The run numbers of `shard`, in order.
    pub fn runs_of(&self, shard: Shard) -> Vec<usize> {
        (0..self.points.len()).filter(|&r| shard.holds(r)).collect()
    }
}

/// The table's columns of the study `identity`.
pub fn schema(identity: &Identity) -> Result<Schema, SpecError> {
    let axes = identity
        .vary
        .iter()
        .map(|arg| Axis::parse(arg).map(|a| (a.name(), a.is_numeric())))
        .collect::<Result<Vec<_>, _>>()?;
    let metrics: Vec<&str> = identity.metrics.iter().map(String::as_str).collect();
    Ok(Schema::new(&axes, &metrics, &identity.experiment_hash))
}

/// 16 hex digits of the SHA-256 of `bytes`.
pub fn hash(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    digest.iter().take(8).map(|b| format!("{b:02x}")).collect()
}

/// Reads `folder/study.json`, `None` if there is none.
pub fn read_study(folder: &Path) -> Result<Option<StudyFile>, PlanError> {
    let path = folder.join("study.json");
    let error = |message: String| PlanError::File {
        path: path.display().to_string(),
        message,
    };
    match std::fs::read_to_string(&path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| error(e.to_string())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(error(e.to_string())),
    }
}

/// Writes `folder/study.json`.
pub fn write_study(folder: &Path, study: &StudyFile) -> Result<(), PlanError> {
    let path = folder.join("study.json");
    let error = |message: String| PlanError::File {
        path: path.display().to_string(),
        message,
    };
    let text = serde_json::to_string_pretty(study).map_err(|e| error(e.to_string()))?;
    std::fs::write(&path, text + "\n").map_err(|e| error(e.to_string()))
}

/// Checks that `found` (a folder's study) is `wanted`, naming what differs.
pub fn same_study(folder: &Path, found: &StudyFile, wanted: &StudyFile) -> Result<(), PlanError> {
    let (a, b) = (&found.identity, &wanted.identity);
    let mut what = Vec::new();
    if a.experiment_hash != b.experiment_hash {
        what.push("the experiment files");
    }
    if (a.design, a.samples, a.seed) != (b.design, b.samples, b.seed) {
        what.push("the designs");
    }
    if a.vary != b.vary {
        what.push("the --vary arguments");
    }
    if a.metrics != b.metrics {
        what.push("the metrics");
    }
    if found.shard != wanted.shard {
        what.push("the shards");
    }
    if what.is_empty() {
        return Ok(());
    }
    Err(PlanError::OtherStudy {
        folder: folder.display().to_string(),
        what: what.join(", "),
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn shards_are_disjoint_and_cover_the_study() {
        let axes = vec![Axis::parse("c.kb=-15000:-1000:57").unwrap()];
        let plan = Plan::new(b"x", axes, Design::Grid, None, 0, Vec::new()).unwrap();
        let mut all: Vec<usize> = (0..4)
            .flat_map(|i| plan.runs_of(Shard { index: i, count: 4 }))
            .collect();
        all.sort_unstable();
        assert_eq!(all, (0..57).collect::<Vec<_>>());
        assert_eq!("3/4".parse(), Ok(Shard { index: 3, count: 4 }));
        assert!("4/4".parse::<Shard>().is_err() && "1/0".parse::<Shard>().is_err());
    }

    #[test]
    fn the_hash_is_sha256() {
        // SHA-256("abc") = ba7816bf8f01cfea 414140de5dae2223 ... (FIPS 180-2, appendix B.1).
        assert_eq!(hash(b"abc"), "ba7816bf8f01cfea");
    }
}
