//! The FMI 2.0 platforms the FMUs ship binaries for, and how each is built.
//!
//! FMI 2.0 names a platform folder by system and pointer width only (`binaries/linux64`,
//! `win64`, `darwin64`), so every folder holds what the importers of that system load:
//! - `linux64`: an x86_64 `.so` linked by zig against the glibc 2.17 symbol set (cargo-zigbuild's
//!   `x86_64-unknown-linux-gnu.2.17`), so it loads on every glibc system since 2012 (RHEL 7,
//!   Ubuntu 14.04), not only on the build machine's glibc;
//! - `win64`: an x86_64 `.dll` linked by mingw-w64 against the system DLLs of Windows 10;
//! - `darwin64`: one universal (fat) Mach-O with an x86_64 and an arm64 slice (darwin.rs says
//!   how it is linked without a Mac). FMI 2.0 has no standard folder for arm64
//!   macOS (2.0.4 suggests FMI 3's `aarch64-darwin`, which FMI 2.0 importers do not look in),
//!   while fmpy, MATLAB and OMSimulator on Apple silicon load `darwin64` natively: the fat
//!   binary serves both kinds of Mac from the one folder they all read.

use anyhow::{Result, bail};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// A platform folder of `binaries/` that `cargo xtask fmu` builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
}

impl Platform {
    /// Every platform, in the order the archives list them.
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    /// The folder under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    /// The `--target` handed to the build (darwin64 builds two, see darwin.rs).
    pub fn target(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-unknown-linux-gnu.2.17",
            Platform::Win64 => "x86_64-pc-windows-gnu",
            Platform::Darwin64 => "x86_64-apple-darwin,aarch64-apple-darwin",
        }
    }

    /// The Rust targets the build needs installed (`rustup target add`).
    pub fn rust_targets(self) -> &'static [&'static str] {
        match self {
            Platform::Linux64 => &["x86_64-unknown-linux-gnu"],
            Platform::Win64 => &["x86_64-pc-windows-gnu"],
            Platform::Darwin64 => &["x86_64-apple-darwin", "aarch64-apple-darwin"],
        }
    }

    /// The folder under the target folder that the build writes to (cargo-zigbuild drops the
    /// glibc suffix of the target; the universal macOS binary is merged into a folder of its
    /// own).
    fn target_folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-unknown-linux-gnu",
            Platform::Win64 => "x86_64-pc-windows-gnu",
            Platform::Darwin64 => crate::darwin::OUTPUT_FOLDER,
        }
    }

    /// The FMI 3.0 platform tuple folders of this platform, each with the library that goes in
    /// it: FMI 3 names architectures, so the Mac slices get a folder each (`x86_64-darwin`,
    /// `aarch64-darwin`) instead of darwin64's universal binary.
    pub fn fmi3_libraries(
        self,
        target_dir: &Path,
        profile: &str,
        library: &str,
    ) -> Vec<(&'static str, PathBuf)> {
        match self {
            Platform::Linux64 => vec![(
                "x86_64-linux",
                self.built_library(target_dir, profile, library),
            )],
            Platform::Win64 => vec![(
                "x86_64-windows",
                self.built_library(target_dir, profile, library),
            )],
            Platform::Darwin64 => crate::darwin::SLICES
                .iter()
                .zip(["x86_64-darwin", "aarch64-darwin"])
                .map(|(slice, folder)| {
                    let thin = target_dir
                        .join(slice)
                        .join(profile)
                        .join(format!("lib{library}.dylib"));
                    (folder, thin)
                })
                .collect(),
        }
    }

    /// The library Cargo writes for the crate `library` (`lib` prefix except on Windows).
    pub fn built_library(self, target_dir: &Path, profile: &str, library: &str) -> PathBuf {
        let file = match self {
            Platform::Linux64 => format!("lib{library}.so"),
            Platform::Win64 => format!("{library}.dll"),
            Platform::Darwin64 => format!("lib{library}.dylib"),
        };
        target_dir
            .join(self.target_folder())
            .join(profile)
            .join(file)
    }
}

/// The shared-library extension FMI 2.0 prescribes for a platform folder, also for the folders
/// only `--extra-binary` fills.
pub fn extension(folder: &str) -> Option<&'static str> {
    match folder {
        "linux64" | "linux32" => Some("so"),
        "win64" | "win32" => Some("dll"),
        "darwin64" => Some("dylib"),
        _ => fmi3_extension(folder),
    }
}

/// The shared-library extension of an FMI 3.0 platform tuple folder (`x86_64-linux`, ...).
pub fn fmi3_extension(folder: &str) -> Option<&'static str> {
    match folder {
        "x86_64-linux" | "aarch64-linux" | "x86-linux" => Some("so"),
        "x86_64-windows" | "aarch64-windows" | "x86-windows" => Some("dll"),
        "x86_64-darwin" | "aarch64-darwin" => Some("dylib"),
        _ => None,
    }
}

impl fmt::Display for Platform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.folder())
    }
}

impl FromStr for Platform {
    type Err = anyhow::Error;

    fn from_str(text: &str) -> Result<Self> {
        match Platform::ALL.into_iter().find(|p| p.folder() == text) {
            Some(platform) => Ok(platform),
            None => bail!("unknown platform `{text}` (linux64, win64, darwin64)"),
        }
    }
}

/// `linux64,win64` or `all`: the platforms of a `--platform` argument.
pub fn parse_list(text: &str) -> Result<Vec<Platform>> {
    if text == "all" {
        return Ok(Platform::ALL.to_vec());
    }
    let mut platforms = text
        .split(',')
        .map(str::parse)
        .collect::<Result<Vec<Platform>>>()?;
    platforms.sort();
    platforms.dedup();
    Ok(platforms)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_name_folders_or_all() {
        assert_eq!(parse_list("all").unwrap(), Platform::ALL.to_vec());
        assert_eq!(
            parse_list("darwin64,linux64,darwin64").unwrap(),
            vec![Platform::Linux64, Platform::Darwin64]
        );
        assert!(parse_list("linux64,beos").is_err());
        assert!(parse_list("").is_err());
    }

    #[test]
    fn each_platform_writes_its_library_where_cargo_puts_it() {
        let target = Path::new("/t");
        assert_eq!(
            Platform::Win64.built_library(target, "release", "quarter_car"),
            Path::new("/t/x86_64-pc-windows-gnu/release/quarter_car.dll")
        );
        assert_eq!(
            Platform::Linux64.built_library(target, "debug", "quarter_car"),
            Path::new("/t/x86_64-unknown-linux-gnu/debug/libquarter_car.so")
        );
        for platform in Platform::ALL {
            let built = platform.built_library(target, "release", "x");
            assert_eq!(
                built.extension().and_then(|e| e.to_str()),
                extension(platform.folder())
            );
        }
    }
}
