//! The road map: road profiles learnt from many passes of vehicles over the same road.
//!
//! A vehicle that estimates the road under its wheel (a height and its standard deviation every
//! few centimetres, positions from GNSS) uploads the profile as a [`Pass`]. The map keeps, per road
//! id, a fixed grid of cells along the road (5 cm by default); each cell holds the
//! inverse-variance weighted mean of every pass over it, its variance and the number of passes
//! ([`fuse`]). GNSS positions are off by metres, so before a pass is fused it is aligned to the map
//! by cross-correlating its profile with the map's ([`align`]); the offset found and a confidence
//! are recorded, and a pass whose correlation is too weak is stored but not fused.
//!
//! Everything lives in one SQLite file ([`store`]), schema versioned by numbered migrations. The
//! V2I service (`server`, feature `server`) serves the same store over HTTP, and one client
//! trait ([`client::MapClient`]) uploads and queries either the file or the server, so a vehicle
//! in an experiment runs the same code whichever it is given.
//!
//! This crate knows neither FMI nor the quarter car.

pub mod align;
pub mod client;
pub mod error;
pub mod evaluate;
pub mod fuse;
pub mod json;
pub mod limits;
pub mod pass;
pub mod profile;
pub mod resample;
pub mod road_id;
#[cfg(feature = "server")]
pub mod server;
pub mod store;
pub mod synthetic;

pub use align::AlignConfig;
pub use client::{ClientError, MapClient, connect};
pub use error::MapError;
pub use limits::Limits;
pub use pass::{Pass, PassReceipt, PassStatus, PassSummary};
pub use profile::Profile;
pub use store::{DEFAULT_CELL_SIZE, Store};
