//! Design studies: many independent runs of one experiment with parameters varied, reduced to
//! one row of metrics each (`qcar sweep`).
//!
//! A study is planned first ([`plan`]: the axes of `--vary`, the design, the shard), then run
//! on a pool of threads ([`runner`]): each run is the experiment with its values applied
//! ([`variant`]), recorded in memory only for as long as its metrics take ([`metric`]), and
//! dropped. Rows go to `runs.csv` as each run ends ([`table`]), so a study of any size keeps
//! flat memory and a rerun skips what is there; at the end the table is rewritten in run order
//! and as `runs.parquet` ([`parquet`]). Shards of one study ([`merge`]) join into the table the
//! unsharded study gives.

pub mod design;
pub mod merge;
pub mod metric;
pub mod one_value;
pub mod pareto;
pub mod parquet;
pub mod plan;
pub mod runner;
pub mod spec;
pub mod table;
pub mod variant;

pub use one_value::{RunSummary, SweepError, SweepReport, Variation, sweep, with_start_value};
