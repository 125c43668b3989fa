//! Limits on what a pass and a query may carry: an upload is untrusted input, and a map that
//! took a road of 10 000 km or a height of 1e300 m would be wrong for every car that reads it.

/// The limits every pass and query are checked against, in the store (so the embedded file and
/// the server refuse the same things) and, for the body size, in the server.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest HTTP body in bytes (16 MiB: a 1 km pass sampled every 2 cm is about 3 MB).
    pub max_body_bytes: usize,
    /// Most samples in one pass (400 000: 8 km at 2 cm).
    pub max_samples: usize,
    /// Positions lie in [min_position, max_position] m: a road starts at 0 m (a few metres
    /// before it for a GNSS error) and is at most 100 km long.
    pub min_position: f64,
    pub max_position: f64,
    /// Longest stretch one pass may cover, m (20 km: the alignment's cost grows with it).
    pub max_pass_length: f64,
    /// Largest |height| in m (10 m: far beyond any road, and keeps squares finite).
    pub max_height: f64,
    /// Sigmas lie in (0, max_sigma] m.
    pub max_sigma: f64,
    /// Speeds lie in (0, max_speed] m/s.
    pub max_speed: f64,
    /// Longest profile a query returns, in m (20 km: 400 000 cells of 5 cm).
    pub max_query_length: f64,
    /// Longest vehicle or road id, in characters.
    pub max_id_chars: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_body_bytes: 16 << 20,
            max_samples: 400_000,
            min_position: -1_000.0,
            max_position: 100_000.0,
            max_pass_length: 20_000.0,
            max_height: 10.0,
            max_sigma: 1.0,
            max_speed: 100.0,
            max_query_length: 20_000.0,
            max_id_chars: 64,
        }
    }
}
