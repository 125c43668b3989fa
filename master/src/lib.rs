//! qcar, the application: the command line (`cli`) and the studies of the thesis on top of the
//! co-simulation [`engine`]: metrics (ISO 2631 comfort, tire load, travel), plots, the report
//! and parameter sweeps.

pub use engine::{eprint_or_drop, eprintln_or_drop};

pub mod cli;
pub mod fleet;
pub mod metrics;
pub mod plot;
pub mod report;
pub mod sweep;
