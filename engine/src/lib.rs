//! The co-simulation engine: it imports any FMI 2.0 Co-Simulation FMU (`importer`), couples
//! participants (`system`) with a co-simulation `algorithm`, feeds them from built-in `road`
//! sources and input tables, reads experiment files (`experiment`) and streams `results`.
//!
//! It knows FMI and systems, never the quarter car: the studies and the `qcar` command line sit
//! on top of it, in the `master` crate.

/// `eprintln!` that drops the message when standard error cannot take it (`qcar ... 2>&1 |
/// head` closes the pipe): `eprintln!` would panic there and end a run half-way, and a
/// diagnostic nobody can read is no reason to lose results.
#[macro_export]
macro_rules! eprintln_or_drop {
    ($($arg:tt)*) => {{
        use ::std::io::Write as _;
        let _ = ::std::writeln!(::std::io::stderr(), $($arg)*);
    }};
}

/// `eprint!`, likewise.
#[macro_export]
macro_rules! eprint_or_drop {
    ($($arg:tt)*) => {{
        use ::std::io::Write as _;
        let _ = ::std::write!(::std::io::stderr(), $($arg)*);
    }};
}

pub mod algorithm;
pub mod crosscheck;
pub mod dcp;
pub mod experiment;
pub mod importer;
pub mod input;
pub mod isolate;
pub mod loader;
pub mod map;
pub mod pacer;
pub mod participant;
pub mod pass;
pub mod results;
pub mod road;
pub mod sensors;
pub mod spec_value;
pub mod ssp;
pub mod system;
pub mod system_file;
pub mod transform;
