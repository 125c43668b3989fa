//! One client for the map, whether it is the embedded file or the V2I server: a vehicle uploads
//! its passes and reads profiles through [`MapClient`], and [`connect`] picks the kind from the
//! address, so the code of an experiment does not change when the map moves to a server.

mod embedded;
#[cfg(feature = "http")]
mod http;

use std::path::Path;

use thiserror::Error;

use crate::error::MapError;
use crate::pass::{Pass, PassReceipt, PassSummary};
use crate::profile::Profile;
use crate::store::{Options, Store};

pub use embedded::EmbeddedClient;
#[cfg(feature = "http")]
pub use http::HttpClient;

/// Why a request to the map failed, the same for both kinds of map.
#[derive(Debug, Error)]
pub enum ClientError {
    /// The map refused the request for its content (a 4xx from the server; the same checks in
    /// the file); the message names the problem.
    #[error("the map refused the request: {0}")]
    Refused(String),
    /// The road is not in the map.
    #[error("no road `{0}` in the map")]
    UnknownRoad(String),
    /// The map failed (the file, or a 5xx from the server).
    #[error("the map failed: {0}")]
    Map(String),
    /// The server could not be reached or answered nonsense.
    #[error("cannot talk to the map server {url}: {message}")]
    Transport { url: String, message: String },
}

impl From<MapError> for ClientError {
    fn from(error: MapError) -> Self {
        match error {
            MapError::Invalid(m) => ClientError::Refused(m),
            MapError::UnknownRoad(r) => ClientError::UnknownRoad(r),
            other => ClientError::Map(other.to_string()),
        }
    }
}

/// The map as a vehicle sees it.
pub trait MapClient: Send {
    /// Uploads one pass of road `road`.
    fn upload(&mut self, road: &str, pass: &Pass) -> Result<PassReceipt, ClientError>;

    /// The fused profile of `road` between `range` = (from, to) m, or all of it.
    fn profile(&mut self, road: &str, range: Option<(f64, f64)>) -> Result<Profile, ClientError>;

    /// The passes of `road`, oldest first.
    fn passes(&mut self, road: &str) -> Result<Vec<PassSummary>, ClientError>;

    /// Where the map is, for messages.
    fn describe(&self) -> String;
}

/// Opens the map at `address`: `http://HOST:PORT` is the V2I server, anything else a map file
/// (made if missing) opened with `options`.
pub fn connect(address: &str, options: &Options) -> Result<Box<dyn MapClient>, ClientError> {
    if address.starts_with("http://") || address.starts_with("https://") {
        return http_client(address);
    }
    Ok(Box::new(EmbeddedClient::new(Store::open_with(
        Path::new(address),
        options,
    )?)))
}

#[cfg(feature = "http")]
fn http_client(address: &str) -> Result<Box<dyn MapClient>, ClientError> {
    Ok(Box::new(HttpClient::new(address)?))
}

#[cfg(not(feature = "http"))]
fn http_client(address: &str) -> Result<Box<dyn MapClient>, ClientError> {
    Err(ClientError::Transport {
        url: address.to_owned(),
        message: "this build has no HTTP client (feature `http`)".to_owned(),
    })
}
