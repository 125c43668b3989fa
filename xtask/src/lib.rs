//! The packager: builds the FMU cdylibs for every platform and writes `.fmu` archives, usable as
//! a library so the tests package exactly what `cargo xtask fmu` ships.

pub mod bench;
pub mod cross_check;
pub mod darwin;
pub mod documentation;
pub mod package;
pub mod platform;
pub mod toolchain;
pub mod version;
pub mod workspace;

pub use package::{FmuSpec, Options, build_fmus, fmus, target_dir, workspace_root};
pub use platform::Platform;
pub use version::FmiVersion;
