//! `qcar sweep-merge DIR... --output DIR`: the shards of a study joined into one table, the
//! rows (and bytes) of `runs.csv` as the unsharded study writes them.

use std::path::PathBuf;

/// Arguments of `qcar sweep-merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The shards' folders (the --output of each `qcar sweep --shard I/N`).
    #[arg(required = true, num_args = 1..)]
    pub shards: Vec<PathBuf>,
    /// The merged study's folder.
    #[arg(long)]
    pub output: PathBuf,
}

/// Runs `qcar sweep-merge`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let merged = crate::sweep::merge::merge(&args.shards, &args.output)?;
    crate::eprintln_or_drop!(
        "qcar sweep-merge: {} shards of {}, {} of {} runs, in {} (runs.csv, runs.parquet)",
        args.shards.len(),
        merged.count,
        merged.rows,
        merged.runs,
        args.output.display()
    );
    if !merged.missing_shards.is_empty() {
        let list: Vec<String> = merged
            .missing_shards
            .iter()
            .map(|i| format!("{i}/{}", merged.count))
            .collect();
        crate::eprintln_or_drop!(
            "qcar sweep-merge: warning: no folder holds shard {}: the table lacks their runs",
            list.join(", ")
        );
    } else if merged.rows < merged.runs {
        crate::eprintln_or_drop!(
            "qcar sweep-merge: warning: {} runs are in no shard's table: rerun the shards that \
             stopped early (they continue where they stopped), then merge again",
            merged.runs - merged.rows
        );
    }
    Ok(())
}
