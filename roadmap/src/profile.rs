//! A stretch of a road's fused profile, as `GET /roads/{id}/profile` returns it.

use serde::{Deserialize, Serialize};

/// The fused cells of a road between two positions, one entry per cell that has a pass,
/// in columns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    pub road: String,
    /// m.
    pub cell_size: f64,
    /// The map's datum in m: the mean offset of its fused passes, the best estimate of how far
    /// the cells' frame (the first pass's GNSS frame) lies from the true one. Positions below are
    /// already corrected by it (rounded to whole cells).
    pub datum: f64,
    /// Passes fused into the road.
    pub fused_passes: u64,
    /// Cell centres, m along the road.
    pub positions: Vec<f64>,
    /// Fused heights, m.
    pub heights: Vec<f64>,
    /// Their standard deviations, m.
    pub sigmas: Vec<f64>,
    /// Passes in each cell.
    pub counts: Vec<u32>,
}
