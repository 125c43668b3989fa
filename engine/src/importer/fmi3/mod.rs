//! Importing FMI 3.0 Co-Simulation FMUs: the binary under `binaries/<platform tuple>/`, the
//! C functions ([`library`]), and the instance behind the shared [`Participant`] interface
//! ([`instance`]). The archive, the description (lowered by [`modeldesc::fmi3`]), the ports and
//! the grading of findings are shared with FMI 2.0 (see [`super::fmu`]).
//!
//! [`Participant`]: crate::participant::Participant

pub mod instance;
pub mod library;
mod number;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use modeldesc::ValueType;
use modeldesc::fmi3::{Fmi3CoSimulation, Fmi3Description};

use super::error::ImportError;
use super::fmu::{Fmu, LIBRARY_EXTENSION};
use super::instance::InstanceOptions;
use super::ports;
use super::process_slot::ProcessSlot;
pub use instance::{Fmi3Instance, Fmi3Spec};
use library::Fmi3Library;

/// The FMI 3 platform tuple of this build: the folder under `binaries/`.
pub const PLATFORM_TUPLE: &str = platform_tuple();

const fn platform_tuple() -> &'static str {
    let windows = cfg!(target_os = "windows");
    let macos = cfg!(target_os = "macos");
    if cfg!(target_arch = "aarch64") {
        if windows {
            "aarch64-windows"
        } else if macos {
            "aarch64-darwin"
        } else {
            "aarch64-linux"
        }
    } else if cfg!(target_arch = "x86") {
        if windows { "x86-windows" } else { "x86-linux" }
    } else if windows {
        "x86_64-windows"
    } else if macos {
        "x86_64-darwin"
    } else {
        "x86_64-linux"
    }
}

/// `binaries/<platform tuple>/<modelIdentifier>.<ext>`, if it is there.
pub fn binary_path(fmu: &Fmu, cs: &Fmi3CoSimulation) -> Result<PathBuf, ImportError> {
    let relative = Path::new("binaries")
        .join(PLATFORM_TUPLE)
        .join(format!("{}.{LIBRARY_EXTENSION}", cs.model_identifier));
    let path = fmu.root().join(&relative);
    if path.is_file() {
        Ok(path)
    } else {
        Err(ImportError::MissingBinary {
            fmu: fmu.source().to_path_buf(),
            expected: relative,
            found: fmu.platforms(),
        })
    }
}

/// Loads the binary and instantiates it for Co-Simulation under `instance_name`.
pub fn instantiate(
    fmu: &Fmu,
    description: &Fmi3Description,
    instance_name: &str,
    options: &InstanceOptions,
) -> Result<Fmi3Instance, ImportError> {
    fmu.check()?;
    let cs = description
        .co_simulation
        .as_ref()
        .ok_or_else(|| ImportError::NotCoSimulation {
            path: fmu.source().to_path_buf(),
        })?;
    let binary = binary_path(fmu, cs)?;
    let md = &description.model;
    let slot = match cs.can_be_instantiated_only_once_per_process {
        false => None,
        true => Some(
            ProcessSlot::take(format!("{} {}", cs.model_identifier, md.guid)).ok_or_else(|| {
                ImportError::OncePerProcess {
                    fmu: fmu.source().to_path_buf(),
                }
            })?,
        ),
    };
    let library = Fmi3Library::load(&binary, cs).map_err(|error| fmu.shown(&binary, error))?;
    let resources = std::path::absolute(fmu.root().join("resources"))
        .map_err(|source| ImportError::io(fmu.root(), source))?;
    let mut resource_path = resources.to_string_lossy().into_owned();
    resource_path.push(std::path::MAIN_SEPARATOR);
    let ports = ports::ports(md);
    let spec = Fmi3Spec {
        fmu_name: cs.model_identifier.clone(),
        instantiation_token: md.guid.clone(),
        resource_path,
        elements: elements(description),
        array_starts: array_starts(description),
        enumerations: ports::enumerations(md),
        ports,
        event_mode: cs.has_event_mode && options.event_mode,
        keep_alive: fmu.keep_alive(),
        slot,
    };
    Fmi3Instance::instantiate(library, spec, instance_name, options)
}

/// Per (port type, lowered reference): where the value lives.
fn elements(
    description: &Fmi3Description,
) -> HashMap<(crate::participant::PortType, u32), modeldesc::fmi3::ElementRef> {
    description
        .model
        .model_variables
        .iter()
        .zip(&description.elements)
        .map(|(v, e)| ((ports::port_type(v.value_type()), v.value_reference), *e))
        .collect()
}

/// The start values of every numeric array, by FMI 3 value reference, in element order.
fn array_starts(description: &Fmi3Description) -> HashMap<u32, Vec<f64>> {
    let mut starts: HashMap<u32, Vec<f64>> = HashMap::new();
    for (v, e) in description
        .model
        .model_variables
        .iter()
        .zip(&description.elements)
    {
        if e.count < 2 {
            continue;
        }
        let start = match (&v.kind, v.value_type()) {
            (modeldesc::VariableKind::Real(r), _) => r.start,
            (modeldesc::VariableKind::Integer(i), _) => i.start.map(f64::from),
            (modeldesc::VariableKind::Enumeration(i), _) => i.start.map(f64::from),
            (modeldesc::VariableKind::Boolean(b), ValueType::Boolean) => {
                b.start.map(|b| if b { 1.0 } else { 0.0 })
            }
            _ => None,
        };
        let values = starts
            .entry(e.value_reference)
            .or_insert_with(|| vec![0.0; e.count]);
        if let (Some(slot), Some(start)) = (values.get_mut(e.offset), start) {
            *slot = start;
        }
    }
    starts
}
