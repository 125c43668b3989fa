//! RoadEstimator.fmu: the road height under the wheel, estimated from what a car measures.
//!
//! The estimation is plain Rust in [`model`], usable as a library: a Kalman filter on the linear
//! quarter car with the road as an augmented state (an ISO 8608 shaping filter), and a fixed-lag
//! smoother for the profile a car uploads. [`fmu`] declares the FMU's variables and serves them
//! through the shared export layer; the shared library is built by the `binary/` crate beside
//! this one, so this crate stays a plain library.

pub mod fmu;
pub mod model;

pub use fmu::RoadEstimator;
pub use model::{Estimator, EstimatorParams};
