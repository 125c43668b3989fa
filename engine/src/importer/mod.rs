//! Importing any FMI 2.0 Co-Simulation FMU: unpack it safely, read and validate its model
//! description, load its binary, and drive an instance through the [`Participant`] interface.
//!
//! ```no_run
//! use engine::importer::{Fmu, InstanceOptions};
//! use engine::participant::Participant;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let fmu = Fmu::open("QuarterCar.fmu".as_ref())?; // unpacked to a temporary folder
//! for warning in fmu.warnings() {
//!     eprintln!("{warning}");
//! }
//! let mut plant = fmu.instantiate("plant", &InstanceOptions::default())?; // refuses errors
//! plant.initialize(0.0, Some(10.0))?;
//! plant.do_step(0.0, 1e-3)?;
//! # Ok(())
//! # }
//! ```
//!
//! The way through: [`archive`] unpacks (refusing entries that would escape), [`fmu`] reads and
//! validates modelDescription.xml and finds the binary, [`library`] resolves the C functions (their
//! types are `fmi_abi::fmi2`'s, shared with the export side), [`instance`] owns one component and checks every status, [`logger`] attributes the
//! FMU's messages, [`ports`] derives the participant's ports and feedthrough.
//!
//! All `unsafe` of the master lives in this module, each block with the reason it is sound.
//!
//! [`Participant`]: crate::participant::Participant

pub mod archive;
mod deferred;
pub mod error;
pub mod findings;
pub mod fmi3;
pub mod fmu;
mod foreign_box;
pub mod instance;
pub mod library;
pub mod logger;
pub mod ports;
mod process_slot;
pub mod uri;

pub use error::ImportError;
pub use fmu::{Fmu, PLATFORM};
pub use instance::{FmuInstance, InstanceOptions};
pub use logger::{LogMessage, MessageSink, StderrSink};
