//! The FMI versions `cargo xtask fmu` writes: FMI 2.0 (`QuarterCar.fmu`) and FMI 3.0
//! (`QuarterCar-fmi3.fmu`), both by default, from the same model crates.

use anyhow::{Result, bail};

/// One version of the standard the archives are written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

impl FmiVersion {
    pub const ALL: [FmiVersion; 2] = [FmiVersion::Fmi2, FmiVersion::Fmi3];

    /// What the archive's file name adds to the model identifier (`QuarterCar-fmi3.fmu`).
    pub fn file_suffix(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "",
            FmiVersion::Fmi3 => "-fmi3",
        }
    }
}

/// `2`, `3`, `2,3` or `all`: the versions of an `--fmi` argument.
pub fn parse_list(text: &str) -> Result<Vec<FmiVersion>> {
    if text == "all" {
        return Ok(FmiVersion::ALL.to_vec());
    }
    let mut versions = text
        .split(',')
        .map(|part| match part.trim() {
            "2" | "2.0" => Ok(FmiVersion::Fmi2),
            "3" | "3.0" => Ok(FmiVersion::Fmi3),
            other => bail!("unknown FMI version `{other}` (2, 3 or all)"),
        })
        .collect::<Result<Vec<_>>>()?;
    versions.sort();
    versions.dedup();
    Ok(versions)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_name_versions_or_all() {
        assert_eq!(parse_list("3").unwrap(), vec![FmiVersion::Fmi3]);
        assert_eq!(parse_list("3,2").unwrap(), FmiVersion::ALL.to_vec());
        assert_eq!(parse_list("all").unwrap(), FmiVersion::ALL.to_vec());
        assert!(parse_list("1").is_err());
        assert!(parse_list("").is_err());
    }
}
