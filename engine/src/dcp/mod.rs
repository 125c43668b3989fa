//! DCP (the Distributed Co-Simulation Protocol, crate `dcp`) in both roles: a remote slave as a
//! participant of a run ([`DcpParticipant`], the `dcp` kind of experiment files), and any FMU
//! served as a DCP slave ([`fmu_slave`]).

pub mod fmu_slave;
mod participant;

pub use participant::{DcpParticipant, Mode};
