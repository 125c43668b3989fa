//! The end of a pass: the recorded profile made comparable with other passes (a uniform grid,
//! the high-pass) and uploaded through the map's client; its receipt as a line for stderr.

use std::io::Write;

use super::high_pass::high_pass;
use super::{PassRecorder, Recorded};

/// The profile a pass uploads: the recorded samples laid on a uniform grid of their mean
/// spacing (linear interpolation of heights and sigmas; the same samples when they are uniform
/// already), the heights high-passed at `cutoff` m (0: not). Positions, heights, sigmas in m.
pub fn profile_for_upload(recorded: &Recorded, cutoff: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = recorded.positions.len();
    let (Some(&first), Some(&last)) = (recorded.positions.first(), recorded.positions.last())
    else {
        return (Vec::new(), Vec::new(), Vec::new());
    };
    if n < 2 {
        return (
            recorded.positions.clone(),
            recorded.heights.clone(),
            recorded.sigmas.clone(),
        );
    }
    let spacing = (last - first) / (n - 1) as f64;
    let positions: Vec<f64> = (0..n).map(|i| first + i as f64 * spacing).collect();
    let mut heights = Vec::with_capacity(n);
    let mut sigmas = Vec::with_capacity(n);
    let mut j = 0;
    for &x in &positions {
        while j + 2 < n && recorded.positions[j + 1] < x {
            j += 1;
        }
        let (x0, x1) = (recorded.positions[j], recorded.positions[j + 1]);
        let w = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
        heights.push(recorded.heights[j] + w * (recorded.heights[j + 1] - recorded.heights[j]));
        sigmas.push(recorded.sigmas[j] + w * (recorded.sigmas[j + 1] - recorded.sigmas[j]));
    }
    (positions, high_pass(&heights, spacing, cutoff), sigmas)
}

/// Uploads the recorder's pass; the receipt as one line, or why it failed.
pub(super) fn upload(recorder: &PassRecorder) -> Result<String, String> {
    let spec = &recorder.spec;
    let recorded = &recorder.recorded;
    if recorded.positions.len() < 2 {
        return Err(format!(
            "recorded {} samples ({} dropped: height not finite, sigma not positive): a pass needs \
             at least 2; are `height` and `sigma` connected?",
            recorded.positions.len(),
            recorded.dropped
        ));
    }
    let (positions, heights, sigmas) = profile_for_upload(recorded, spec.high_pass);
    let pass = roadmap::Pass {
        vehicle_id: spec.vehicle_id.clone(),
        time: recorder.started,
        speed: spec.speed,
        positions,
        heights,
        sigmas,
    };
    let (from, to) = pass.span();
    let samples = pass.positions.len();
    let mut map = roadmap::connect(&spec.map, &roadmap::store::Options::default())
        .map_err(|e| format!("cannot open the map {}: {e}", spec.map))?;
    let receipt = map
        .upload(&spec.road_id, &pass)
        .map_err(|e| format!("uploading the pass to {}: {e}", map.describe()))?;
    let metres = |value: Option<f64>| value.map_or("none".to_owned(), |v| format!("{v:.3} m"));
    let confidence = receipt
        .confidence
        .map_or("none".to_owned(), |r| format!("{r:.3}"));
    Ok(format!(
        "{}: pass {} of road {} by {} ({samples} samples, {from:.2} m to {to:.2} m, GNSS error \
         {:.3} m, high-pass {} m) uploaded to {}: status {}, offset found {}, confidence {}, \
         {} cells fused{}",
        recorder.name,
        receipt.pass_id,
        spec.road_id,
        spec.vehicle_id,
        recorder.gnss_error,
        spec.high_pass,
        map.describe(),
        receipt.status.as_str(),
        metres(receipt.offset),
        confidence,
        receipt.cells_fused,
        receipt
            .reason
            .as_ref()
            .map_or(String::new(), |r| format!(" ({r})")),
    ))
}

/// A line on stderr; dropped if stderr is gone (a closed pipe must not end the run).
pub(super) fn note(line: &str) {
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// Now, s since 1970.
pub(super) fn wall_clock() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}
