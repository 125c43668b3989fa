//! An opened FMU: the unpacked files, the model description read from them and what validation
//! found; the factory for instances.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use modeldesc::{CoSimulation, ModelDescription, Problem, Severity};

use super::archive::Unpacked;
use super::error::ImportError;
use super::findings;
use super::instance::{FmuInstance, InstanceOptions, InstanceSpec};
use super::library::{Capabilities, Fmi2Library};
use super::ports;
use super::process_slot::ProcessSlot;
use super::uri::file_uri;
use crate::participant::{Participant, Port};

/// The platform folder under `binaries/` for the platform this master was built for.
pub const PLATFORM: &str = platform();

/// The file name extension of shared libraries on this platform.
pub const LIBRARY_EXTENSION: &str = std::env::consts::DLL_EXTENSION;

const fn platform() -> &'static str {
    if cfg!(all(target_os = "windows", target_pointer_width = "64")) {
        "win64"
    } else if cfg!(target_os = "windows") {
        "win32"
    } else if cfg!(target_os = "macos") {
        "darwin64"
    } else if cfg!(target_pointer_width = "64") {
        "linux64"
    } else {
        "linux32"
    }
}

/// An FMU, unpacked (into a temporary folder removed when the last user is gone) and read.
#[derive(Debug)]
pub struct Fmu {
    source: PathBuf,
    unpacked: Arc<Unpacked>,
    description: ModelDescription,
    problems: Vec<Problem>,
    /// For an FMI 3.0 FMU: what the FMI 3 importer needs beyond the lowered `description`.
    fmi3: Option<Arc<modeldesc::fmi3::Fmi3Description>>,
}

impl Fmu {
    /// Opens a `.fmu` archive or an already unpacked FMU folder, reads modelDescription.xml and
    /// validates it. Validation problems do not fail here (see [`Fmu::check`]), so `qcar
    /// validate` and `qcar info` can show an invalid FMU.
    pub fn open(path: &Path) -> Result<Self, ImportError> {
        let unpacked = Unpacked::open(path)?;
        let xml_path = unpacked.root().join("modelDescription.xml");
        if !xml_path.is_file() {
            return Err(ImportError::NoModelDescription {
                path: path.to_path_buf(),
            });
        }
        let xml =
            fs::read_to_string(&xml_path).map_err(|source| ImportError::io(&xml_path, source))?;
        // Some tools write a UTF-8 byte order mark; it is not part of the document.
        let xml = xml.strip_prefix('\u{feff}').unwrap_or(&xml);
        let unreadable = |error: modeldesc::ReadError| ImportError::ModelDescription {
            path: xml_path_for(path),
            message: error.to_string(),
        };
        let is_fmi3 = modeldesc::fmi3::fmi_version(xml).is_some_and(|v| v.starts_with("3."));
        let (description, problems, fmi3) = if is_fmi3 {
            let fmi3 = modeldesc::fmi3::read(xml).map_err(unreadable)?;
            let problems = modeldesc::fmi3::validate(&fmi3);
            (fmi3.model.clone(), problems, Some(Arc::new(fmi3)))
        } else {
            let description = modeldesc::read(xml).map_err(unreadable)?;
            let problems = modeldesc::validate(&description);
            (description, problems, None)
        };
        Ok(Self {
            source: path.to_path_buf(),
            unpacked: Arc::new(unpacked),
            description,
            problems,
            fmi3,
        })
    }

    /// The path the FMU was opened from.
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// The folder with modelDescription.xml, binaries/ and resources/.
    pub fn root(&self) -> &Path {
        self.unpacked.root()
    }

    /// The model description; for an FMI 3.0 FMU lowered into the FMI 2.0 types (see
    /// [`modeldesc::fmi3`]).
    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// For an FMI 3.0 FMU, its FMI 3 description (exact types, arrays, capabilities).
    pub fn fmi3(&self) -> Option<&modeldesc::fmi3::Fmi3Description> {
        self.fmi3.as_deref()
    }

    /// Everything validation found, errors and warnings.
    pub fn problems(&self) -> &[Problem] {
        &self.problems
    }

    /// The warnings of validation, to show before running.
    pub fn warnings(&self) -> impl Iterator<Item = &Problem> {
        self.problems
            .iter()
            .filter(|p| p.severity == Severity::Warning)
    }

    /// The warnings as lines to show, one per rule (see [`findings::summarize`]).
    pub fn warning_lines(&self) -> Vec<String> {
        findings::summarize(self.warnings())
    }

    /// Grades the findings for a run: value references shared across causalities are refused
    /// (see [`findings::cross_causality_aliases`]); unless `strict`, only the findings that make
    /// a run impossible stay errors (see [`findings::blocks_a_run`]) and the others become
    /// warnings, as other tools run such FMUs.
    pub fn for_run(mut self, strict: bool) -> Self {
        let md = &self.description;
        let aliases = findings::cross_causality_aliases(md, &self.problems);
        self.problems.extend(aliases);
        if !strict {
            for problem in &mut self.problems {
                if problem.severity == Severity::Error && !findings::blocks_a_run(problem, md) {
                    problem.severity = Severity::Warning;
                }
            }
        }
        self
    }

    /// Fails, listing every error, if validation found any.
    pub fn check(&self) -> Result<(), ImportError> {
        let errors: Vec<String> = self
            .problems
            .iter()
            .filter(|p| p.severity == Severity::Error)
            .map(ToString::to_string)
            .collect();
        if errors.is_empty() {
            Ok(())
        } else {
            Err(ImportError::Invalid {
                path: xml_path_for(&self.source),
                problems: errors,
            })
        }
    }

    /// The `<CoSimulation>` element, or an error naming the FMU.
    pub fn co_simulation(&self) -> Result<&CoSimulation, ImportError> {
        if self.fmi3.is_some() {
            // An FMI 3 FMU without Co-Simulation says why in its findings (Clocks, Scheduled
            // Execution, Model Exchange only).
            self.check()?;
        }
        self.description
            .co_simulation
            .as_ref()
            .ok_or_else(|| ImportError::NotCoSimulation {
                path: self.source.clone(),
            })
    }

    /// The platform folders present under `binaries/`, sorted.
    pub fn platforms(&self) -> Vec<String> {
        let Ok(entries) = fs::read_dir(self.root().join("binaries")) else {
            return Vec::new();
        };
        let mut found: Vec<String> = entries
            .filter_map(Result::ok)
            .filter(|e| e.path().is_dir())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        found.sort();
        found
    }

    /// `binaries/<platform>/<modelIdentifier>.<ext>` for this platform, if it is there (for FMI
    /// 3.0, `binaries/<platform tuple>/`).
    pub fn binary_path(&self) -> Result<PathBuf, ImportError> {
        if let Some(cs) = self.fmi3.as_ref().and_then(|d| d.co_simulation.as_ref()) {
            return super::fmi3::binary_path(self, cs);
        }
        let identifier = &self.co_simulation()?.model_identifier;
        let relative = Path::new("binaries")
            .join(PLATFORM)
            .join(format!("{identifier}.{LIBRARY_EXTENSION}"));
        let path = self.root().join(&relative);
        if path.is_file() {
            Ok(path)
        } else {
            Err(ImportError::MissingBinary {
                fmu: self.source.clone(),
                expected: relative,
                found: self.platforms(),
            })
        }
    }

    /// The ports an instance will offer.
    pub fn ports(&self) -> Vec<Port> {
        ports::ports(&self.description)
    }

    /// Names the binary inside the .fmu the user gave, not inside our temporary folder, in a
    /// loading error.
    pub(super) fn shown(&self, binary: &Path, error: ImportError) -> ImportError {
        let inside = binary.strip_prefix(self.root()).unwrap_or(binary);
        let shown = self.source().join(inside);
        match error {
            ImportError::MissingFunction {
                function, reason, ..
            } => ImportError::MissingFunction {
                library: shown,
                function,
                reason,
            },
            ImportError::Load { source, .. } => ImportError::Load {
                path: shown,
                source,
            },
            other => other,
        }
    }

    /// What an instance keeps alive: the unpacked folder with its library and resources.
    pub(super) fn keep_alive(&self) -> Arc<dyn std::any::Any + Send + Sync> {
        self.unpacked.clone()
    }

    /// Instantiates the FMU, FMI 2.0 or 3.0, as a participant.
    pub fn instantiate_participant(
        &self,
        instance_name: &str,
        options: &InstanceOptions,
    ) -> Result<Box<dyn Participant>, ImportError> {
        match &self.fmi3 {
            Some(fmi3) => {
                let instance = super::fmi3::instantiate(self, fmi3, instance_name, options)?;
                Ok(Box::new(instance))
            }
            None => Ok(Box::new(self.instantiate(instance_name, options)?)),
        }
    }

    /// Loads the binary and instantiates it for Co-Simulation under `instance_name` (FMI 2.0;
    /// [`Fmu::instantiate_participant`] takes either version).
    pub fn instantiate(
        &self,
        instance_name: &str,
        options: &InstanceOptions,
    ) -> Result<FmuInstance, ImportError> {
        if self.fmi3.is_some() {
            return Err(ImportError::ModelDescription {
                path: xml_path_for(&self.source),
                message: "an FMI 3.0 FMU: instantiate it with instantiate_participant".to_owned(),
            });
        }
        self.check()?;
        let cs = self.co_simulation()?;
        let binary = self.binary_path()?;
        let slot = match cs.can_be_instantiated_only_once_per_process {
            false => None,
            true => Some(
                ProcessSlot::take(format!("{} {}", cs.model_identifier, self.description.guid))
                    .ok_or_else(|| ImportError::OncePerProcess {
                        fmu: self.source.clone(),
                    })?,
            ),
        };
        let library = Fmi2Library::load(&binary, capabilities(cs))
            .map_err(|error| self.shown(&binary, error))?;
        let resources = std::path::absolute(self.root().join("resources"))
            .map_err(|source| ImportError::io(self.root(), source))?;
        let spec = InstanceSpec {
            fmu_name: cs.model_identifier.clone(),
            guid: self.description.guid.clone(),
            resource_uri: file_uri(&resources),
            ports: self.ports(),
            enumerations: ports::enumerations(&self.description),
            known: ports::known_references(&self.description),
            keep_alive: self.unpacked.clone(),
            slot,
        };
        FmuInstance::instantiate(library, spec, instance_name, options)
    }
}

fn capabilities(cs: &CoSimulation) -> Capabilities {
    Capabilities {
        get_and_set_state: cs.can_get_and_set_fmu_state,
        serialize_state: cs.can_serialize_fmu_state,
        directional_derivative: cs.provides_directional_derivative,
        interpolate_inputs: cs.can_interpolate_inputs,
        output_derivatives: cs.max_output_derivative_order > 0,
    }
}

/// How to name modelDescription.xml inside the FMU in messages: `model.fmu/modelDescription.xml`.
fn xml_path_for(fmu: &Path) -> PathBuf {
    fmu.join("modelDescription.xml")
}
