//! DCP 1.0, the Modelica Association's Distributed Co-Simulation Protocol, over UDP/IPv4, as its
//! reference implementation DCPLib puts it on the wire: the PDUs ([`pdu`]), their values
//! ([`value`]), the slave description ([`dcpx`]), the slave's state machine and UDP server
//! ([`slave`]) and the master's side of a session ([`master`]).
//!
//! The crate knows the protocol and nothing of what a slave computes: a slave serves anything
//! implementing [`slave::Model`].

pub mod constants;
pub mod dcpx;
pub mod master;
pub mod pdu;
pub mod slave;
pub mod value;

pub use constants::{DataType, ErrorCode, OpMode, State};
pub use dcpx::{SlaveDescription, Uuid};
pub use pdu::{DecodeError, Pdu, StcKind};
pub use value::Value;
