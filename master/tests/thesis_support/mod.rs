//! The packaged FMUs for the thesis tests: built and packaged by the packager itself
//! (`xtask::build_fmus`) once per test process, into a folder of this process, so no test
//! reads a `.fmu` left by an earlier build.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use master::cli::thesis::Fmus;

pub fn fmus() -> &'static Fmus {
    static FMUS: OnceLock<Fmus> = OnceLock::new();
    FMUS.get_or_init(|| {
        let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("thesis-fmus-{}", std::process::id()));
        let options = xtask::Options {
            out_dir: Some(out_dir),
            // The FMI 2.0 archives are all these tests run; the FMI 3.0 ones would only cost
            // build time.
            fmi: vec![xtask::FmiVersion::Fmi2],
            ..xtask::Options::default()
        };
        let paths = xtask::build_fmus(&options).expect("packaging the FMUs");
        let find = |stem: &str| -> PathBuf {
            paths
                .iter()
                .find(|p| p.file_stem().is_some_and(|s| s == stem))
                .cloned()
                .unwrap_or_else(|| panic!("{stem}.fmu was not packaged"))
        };
        Fmus {
            plant: find("QuarterCar"),
            controller: find("SuspensionController"),
        }
    })
}
