//! What can go wrong in the map, split by who is to blame: the input (a refused pass or query,
//! answered with a 4xx by the server) or the store.

use thiserror::Error;

/// An error of the map.
#[derive(Debug, Error)]
pub enum MapError {
    /// The input breaks a rule: the message names the field and the rule. The server answers
    /// 422 (400 for malformed JSON, 413 for a body over the limit).
    #[error("{0}")]
    Invalid(String),
    /// The road has no pass yet (a query of an unknown road; 404 from the server).
    #[error("no road `{0}` in the map")]
    UnknownRoad(String),
    /// The file is a map of another version or shape.
    #[error("{path}: {message}")]
    Schema { path: String, message: String },
    /// SQLite failed.
    #[error("SQLite: {0}")]
    Sqlite(#[from] rusqlite::Error),
    /// The server could not listen.
    #[error("cannot serve on {address}: {source}")]
    Listen {
        address: String,
        source: std::io::Error,
    },
    /// A stored blob that does not decode (a damaged file).
    #[error("damaged map: {0}")]
    Damaged(String),
}
