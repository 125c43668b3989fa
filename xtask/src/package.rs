//! Building the cdylibs for every platform and zipping them with their modelDescription.xml and
//! documentation.

use anyhow::{Context, Result, bail};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use zip::write::SimpleFileOptions;

use crate::platform::{Platform, extension};
pub use crate::workspace::{target_dir, workspace_root};
use crate::{darwin, toolchain};

/// One FMU the workspace ships.
pub struct FmuSpec {
    /// The Cargo package that builds it.
    pub package: &'static str,
    /// The library's file stem as Cargo writes it (`lib<name>.so`).
    pub library: &'static str,
    pub model_identifier: &'static str,
    pub model_description: fn() -> Result<String, fmi_export::XmlError>,
    pub documentation: fn() -> Result<String>,
}

/// Every FMU of the workspace.
pub fn fmus() -> Vec<FmuSpec> {
    use fmi_export::Model;
    use fmu_controller::SuspensionController;
    use fmu_estimator::RoadEstimator;
    use fmu_plant::QuarterCar;
    vec![
        FmuSpec {
            package: "fmu-plant-binary",
            library: "quarter_car",
            model_identifier: QuarterCar::INFO.model_identifier,
            model_description: fmi_export::model_description_xml::<QuarterCar>,
            documentation: crate::documentation::page::<QuarterCar>,
        },
        FmuSpec {
            package: "fmu-controller-binary",
            library: "suspension_controller",
            model_identifier: SuspensionController::INFO.model_identifier,
            model_description: fmi_export::model_description_xml::<SuspensionController>,
            documentation: crate::documentation::page::<SuspensionController>,
        },
        FmuSpec {
            package: "fmu-estimator-binary",
            library: "road_estimator",
            model_identifier: RoadEstimator::INFO.model_identifier,
            model_description: fmi_export::model_description_xml::<RoadEstimator>,
            documentation: crate::documentation::page::<RoadEstimator>,
        },
    ]
}

/// A binary built elsewhere: `[FMU:]PLATFORM=PATH`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtraBinary {
    pub fmu: Option<String>,
    pub platform: String,
    pub path: PathBuf,
}

impl FromStr for ExtraBinary {
    type Err = anyhow::Error;

    fn from_str(text: &str) -> Result<Self> {
        let (target, path) = text
            .split_once('=')
            .with_context(|| format!("--extra-binary `{text}`: expected [FMU:]PLATFORM=PATH"))?;
        let (fmu, platform) = match target.split_once(':') {
            Some((fmu, platform)) => (Some(fmu.to_owned()), platform),
            None => (None, target),
        };
        if extension(platform).is_none() {
            bail!(
                "--extra-binary `{text}`: unknown platform `{platform}` (linux64, win64, darwin64, linux32, win32)"
            );
        }
        Ok(ExtraBinary {
            fmu,
            platform: platform.to_owned(),
            path: PathBuf::from(path),
        })
    }
}

impl ExtraBinary {
    /// Whether this binary belongs in the FMU `model_identifier`: named so, or with that stem.
    fn belongs_to(&self, model_identifier: &str) -> bool {
        match &self.fmu {
            Some(fmu) => fmu == model_identifier,
            None => self
                .path
                .file_stem()
                .is_some_and(|stem| stem == model_identifier),
        }
    }
}

#[derive(Debug, Clone)]
pub struct Options {
    pub release: bool,
    /// Default: `<target>/fmu`.
    pub out_dir: Option<PathBuf>,
    /// The platforms to build (default: all of them, as the archives ship).
    pub platforms: Vec<Platform>,
    /// Binaries built elsewhere; one for a platform that is also built takes the built one's
    /// place in its FMU.
    pub extra_binaries: Vec<ExtraBinary>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            release: true,
            out_dir: None,
            platforms: Platform::ALL.to_vec(),
            extra_binaries: Vec::new(),
        }
    }
}

/// Builds every FMU library for every platform of `options` and writes one `.fmu` per model;
/// returns their paths.
pub fn build_fmus(options: &Options) -> Result<Vec<PathBuf>> {
    let specs = fmus();
    for extra in &options.extra_binaries {
        if !specs.iter().any(|s| extra.belongs_to(s.model_identifier)) {
            bail!(
                "--extra-binary {}: no FMU of that name (name it FMU:PLATFORM=PATH)",
                extra.path.display()
            );
        }
    }
    let packages: Vec<&str> = specs.iter().map(|spec| spec.package).collect();
    let libraries: Vec<&str> = specs.iter().map(|spec| spec.library).collect();
    for &platform in &options.platforms {
        match platform {
            Platform::Darwin64 => darwin::build(&packages, &libraries, options.release)?,
            Platform::Linux64 | Platform::Win64 => {
                toolchain::build(platform, &packages, options.release)?
            }
        }
    }
    let profile = if options.release { "release" } else { "debug" };
    let out_dir = options
        .out_dir
        .clone()
        .unwrap_or_else(|| target_dir().join("fmu"));
    std::fs::create_dir_all(&out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    specs
        .iter()
        .map(|spec| {
            let binaries = binaries_of(spec, options, profile);
            let path = out_dir.join(format!("{}.fmu", spec.model_identifier));
            write_fmu(spec, &binaries, &path)?;
            Ok(path)
        })
        .collect()
}

/// The binaries of one FMU by platform folder: the ones built, then the extra ones (which
/// replace a built one of the same folder).
fn binaries_of(spec: &FmuSpec, options: &Options, profile: &str) -> BTreeMap<String, PathBuf> {
    let target = target_dir();
    let mut binaries: BTreeMap<String, PathBuf> = options
        .platforms
        .iter()
        .map(|p| {
            let built = p.built_library(&target, profile, spec.library);
            (p.folder().to_owned(), built)
        })
        .collect();
    for extra in &options.extra_binaries {
        if extra.belongs_to(spec.model_identifier) {
            binaries.insert(extra.platform.clone(), extra.path.clone());
        }
    }
    binaries
}

/// Writes one archive. Entries carry a fixed timestamp so the same sources give the same bytes.
fn write_fmu(spec: &FmuSpec, binaries: &BTreeMap<String, PathBuf>, path: &Path) -> Result<()> {
    let xml = (spec.model_description)()
        .with_context(|| format!("{}: modelDescription.xml", spec.model_identifier))?;
    let docs = (spec.documentation)()?;
    let file =
        std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    let mut add = |name: &str, bytes: &[u8]| -> Result<()> {
        zip.start_file(name, options)
            .with_context(|| format!("adding {name}"))?;
        zip.write_all(bytes)
            .with_context(|| format!("writing {name}"))?;
        Ok(())
    };
    add("modelDescription.xml", xml.as_bytes())?;
    for (folder, library) in binaries {
        let bytes =
            std::fs::read(library).with_context(|| format!("reading {}", library.display()))?;
        let ext = extension(folder).unwrap_or("so");
        add(
            &format!("binaries/{folder}/{}.{ext}", spec.model_identifier),
            &bytes,
        )?;
    }
    add("documentation/index.html", docs.as_bytes())?;
    zip.finish()
        .with_context(|| format!("finishing {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extra_binaries_name_their_fmu_or_take_it_from_the_file() {
        let named: ExtraBinary = "SuspensionController:win64=out/x.dll".parse().unwrap();
        assert!(named.belongs_to("SuspensionController"));
        let by_stem: ExtraBinary = "darwin64=out/QuarterCar.dylib".parse().unwrap();
        assert!(by_stem.belongs_to("QuarterCar"));
        assert!(!by_stem.belongs_to("SuspensionController"));
        assert!("beos=x".parse::<ExtraBinary>().is_err());
        assert!("win64".parse::<ExtraBinary>().is_err());
    }
}
