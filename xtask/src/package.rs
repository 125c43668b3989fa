//! Building the cdylibs for every platform and zipping them with their modelDescription.xml and
//! documentation.

use anyhow::{Context, Result, bail};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use zip::write::SimpleFileOptions;

use crate::platform::{Platform, extension, fmi3_extension};
use crate::version::FmiVersion;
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
    /// The FMI 3.0 build of the same model: its Cargo package, library stem, description and
    /// documentation page.
    pub fmi3_package: &'static str,
    pub fmi3_library: &'static str,
    pub fmi3_model_description: fn() -> Result<String, fmi_export::XmlError>,
    pub fmi3_documentation: fn() -> Result<String>,
}

impl FmuSpec {
    /// The Cargo package and library stem of the `version` build.
    fn build_of(&self, version: FmiVersion) -> (&'static str, &'static str) {
        match version {
            FmiVersion::Fmi2 => (self.package, self.library),
            FmiVersion::Fmi3 => (self.fmi3_package, self.fmi3_library),
        }
    }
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
            fmi3_package: "fmu-plant-binary-fmi3",
            fmi3_library: "quarter_car_fmi3",
            fmi3_model_description: fmi_export::fmi3::model_description_xml::<QuarterCar>,
            fmi3_documentation: crate::documentation::page_fmi3::<QuarterCar>,
        },
        FmuSpec {
            package: "fmu-controller-binary",
            library: "suspension_controller",
            model_identifier: SuspensionController::INFO.model_identifier,
            model_description: fmi_export::model_description_xml::<SuspensionController>,
            documentation: crate::documentation::page::<SuspensionController>,
            fmi3_package: "fmu-controller-binary-fmi3",
            fmi3_library: "suspension_controller_fmi3",
            fmi3_model_description: fmi_export::fmi3::model_description_xml::<SuspensionController>,
            fmi3_documentation: crate::documentation::page_fmi3::<SuspensionController>,
        },
        FmuSpec {
            package: "fmu-estimator-binary",
            library: "road_estimator",
            model_identifier: RoadEstimator::INFO.model_identifier,
            model_description: fmi_export::model_description_xml::<RoadEstimator>,
            documentation: crate::documentation::page::<RoadEstimator>,
            fmi3_package: "fmu-estimator-binary-fmi3",
            fmi3_library: "road_estimator_fmi3",
            fmi3_model_description: fmi_export::fmi3::model_description_xml::<RoadEstimator>,
            fmi3_documentation: crate::documentation::page_fmi3::<RoadEstimator>,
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
                "--extra-binary `{text}`: unknown platform `{platform}` (FMI 2.0: linux64, \
                 win64, darwin64, linux32, win32; FMI 3.0: x86_64-linux, x86_64-windows, \
                 x86_64-darwin, aarch64-darwin, aarch64-linux, x86-linux, x86-windows, \
                 aarch64-windows)"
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
    /// The FMI version whose archive takes this binary: an FMI 3.0 platform tuple goes into
    /// `<FMU>-fmi3.fmu`, an FMI 2.0 folder into `<FMU>.fmu`.
    fn version(&self) -> FmiVersion {
        if fmi3_extension(&self.platform).is_some() {
            FmiVersion::Fmi3
        } else {
            FmiVersion::Fmi2
        }
    }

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
    /// The FMI versions to write (default: both, `QuarterCar.fmu` and `QuarterCar-fmi3.fmu`).
    pub fmi: Vec<FmiVersion>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            release: true,
            out_dir: None,
            platforms: Platform::ALL.to_vec(),
            extra_binaries: Vec::new(),
            fmi: FmiVersion::ALL.to_vec(),
        }
    }
}

/// Builds every FMU library for every platform and FMI version of `options` and writes one
/// `.fmu` per model and version (the FMI 2.0 ones first); returns their paths.
pub fn build_fmus(options: &Options) -> Result<Vec<PathBuf>> {
    let specs = fmus();
    if options.fmi.is_empty() {
        bail!("no FMI version to build (--fmi 2, 3 or all)");
    }
    for extra in &options.extra_binaries {
        if !specs.iter().any(|s| extra.belongs_to(s.model_identifier)) {
            bail!(
                "--extra-binary {}: no FMU of that name (name it FMU:PLATFORM=PATH)",
                extra.path.display()
            );
        }
        if !options.fmi.contains(&extra.version()) {
            bail!(
                "--extra-binary {}: {} is a platform folder of {:?}, which is not being built",
                extra.path.display(),
                extra.platform,
                extra.version()
            );
        }
    }
    let builds: Vec<(&str, &str, FmiVersion)> = options
        .fmi
        .iter()
        .flat_map(|&version| {
            specs.iter().map(move |spec| {
                let (package, library) = spec.build_of(version);
                (package, library, version)
            })
        })
        .collect();
    let packages: Vec<&str> = builds.iter().map(|(package, ..)| *package).collect();
    // Only the FMI 2.0 libraries become universal binaries (darwin64); FMI 3.0 ships the slices.
    let universal: Vec<&str> = builds
        .iter()
        .filter(|(.., version)| *version == FmiVersion::Fmi2)
        .map(|(_, library, _)| *library)
        .collect();
    for &platform in &options.platforms {
        match platform {
            Platform::Darwin64 => darwin::build(&packages, &universal, options.release)?,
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
    let mut written = Vec::new();
    for &version in &options.fmi {
        for spec in &specs {
            let binaries = binaries_of(spec, version, options, profile);
            let name = format!("{}{}.fmu", spec.model_identifier, version.file_suffix());
            let path = out_dir.join(name);
            write_fmu(spec, version, &binaries, &path)?;
            written.push(path);
        }
    }
    Ok(written)
}

/// The binaries of one FMU by platform folder: the ones built, then the extra ones (which
/// replace a built one of the same folder).
fn binaries_of(
    spec: &FmuSpec,
    version: FmiVersion,
    options: &Options,
    profile: &str,
) -> BTreeMap<String, PathBuf> {
    let target = target_dir();
    let (_, library) = spec.build_of(version);
    let mut binaries: BTreeMap<String, PathBuf> = BTreeMap::new();
    for platform in &options.platforms {
        match version {
            FmiVersion::Fmi2 => {
                let built = platform.built_library(&target, profile, library);
                binaries.insert(platform.folder().to_owned(), built);
            }
            FmiVersion::Fmi3 => {
                for (folder, built) in platform.fmi3_libraries(&target, profile, library) {
                    binaries.insert(folder.to_owned(), built);
                }
            }
        }
    }
    for extra in &options.extra_binaries {
        if extra.belongs_to(spec.model_identifier) && extra.version() == version {
            binaries.insert(extra.platform.clone(), extra.path.clone());
        }
    }
    binaries
}

/// Writes one archive. Entries carry a fixed timestamp so the same sources give the same bytes.
fn write_fmu(
    spec: &FmuSpec,
    version: FmiVersion,
    binaries: &BTreeMap<String, PathBuf>,
    path: &Path,
) -> Result<()> {
    let (describe, document) = match version {
        FmiVersion::Fmi2 => (spec.model_description, spec.documentation),
        FmiVersion::Fmi3 => (spec.fmi3_model_description, spec.fmi3_documentation),
    };
    let xml = describe().with_context(|| {
        format!(
            "{}{}: modelDescription.xml",
            spec.model_identifier,
            version.file_suffix()
        )
    })?;
    let docs = document()?;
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

    #[test]
    fn extra_binaries_in_a_platform_tuple_folder_go_into_the_fmi3_archive() {
        let fmi3: ExtraBinary = "QuarterCar:aarch64-linux=out/q.so".parse().unwrap();
        assert_eq!(fmi3.version(), FmiVersion::Fmi3);
        let fmi2: ExtraBinary = "QuarterCar:linux64=out/q.so".parse().unwrap();
        assert_eq!(fmi2.version(), FmiVersion::Fmi2);
    }
}
