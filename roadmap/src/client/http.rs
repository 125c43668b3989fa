//! The V2I server as a [`MapClient`]: the JSON of the server's schema over plain HTTP/1.1.

use std::time::Duration;

use serde::de::DeserializeOwned;
use ureq::Agent;

use super::{ClientError, MapClient};
use crate::json;
use crate::pass::{Pass, PassReceipt, PassSummary};
use crate::profile::Profile;

/// Longest a request may take, connection included.
const TIMEOUT: Duration = Duration::from_secs(60);

/// Largest answer read, bytes (a profile of 400 000 cells is about 30 MB).
const MAX_ANSWER: u64 = 256 << 20;

/// A client of one map server.
#[derive(Debug, Clone)]
pub struct HttpClient {
    base: String,
    agent: Agent,
}

/// The error body of the server.
#[derive(serde::Deserialize)]
struct ErrorBody {
    error: String,
}

impl HttpClient {
    /// A client of the server at `base` (`http://127.0.0.1:8080`).
    pub fn new(base: &str) -> Result<Self, ClientError> {
        let base = base.trim_end_matches('/').to_owned();
        if base.starts_with("https://") {
            return Err(ClientError::Transport {
                url: base,
                message: "the map server speaks plain HTTP (put a TLS proxy in front of it)"
                    .to_owned(),
            });
        }
        let config = Agent::config_builder()
            .http_status_as_error(false)
            .timeout_global(Some(TIMEOUT))
            .build();
        Ok(Self {
            base,
            agent: Agent::new_with_config(config),
        })
    }

    fn url(&self, road: &str, what: &str) -> String {
        format!("{}/roads/{road}/{what}", self.base)
    }

    fn transport(&self, error: impl std::fmt::Display) -> ClientError {
        ClientError::Transport {
            url: self.base.clone(),
            message: error.to_string(),
        }
    }

    /// The answer's body as a `T` if the status is 2xx, else the server's message as an error.
    fn answer<T: DeserializeOwned>(
        &self,
        road: &str,
        result: Result<ureq::http::Response<ureq::Body>, ureq::Error>,
    ) -> Result<T, ClientError> {
        let mut response = result.map_err(|e| self.transport(e))?;
        let status = response.status().as_u16();
        let body = response
            .body_mut()
            .with_config()
            .limit(MAX_ANSWER)
            .read_to_vec()
            .map_err(|e| self.transport(e))?;
        if (200..300).contains(&status) {
            return json::parse(&body).map_err(|e| self.transport(format!("its answer: {e}")));
        }
        let message = serde_json::from_slice::<ErrorBody>(&body)
            .map(|b| b.error)
            .unwrap_or_else(|_| String::from_utf8_lossy(&body).into_owned());
        Err(match status {
            404 if message.starts_with("no road") => ClientError::UnknownRoad(road.to_owned()),
            400..=499 => ClientError::Refused(message),
            _ => ClientError::Map(format!("HTTP {status}: {message}")),
        })
    }
}

impl MapClient for HttpClient {
    fn upload(&mut self, road: &str, pass: &Pass) -> Result<PassReceipt, ClientError> {
        let body = json::to_vec(pass);
        let result = self
            .agent
            .post(&self.url(road, "passes"))
            .content_type("application/json")
            .send(&body[..]);
        self.answer(road, result)
    }

    fn profile(&mut self, road: &str, range: Option<(f64, f64)>) -> Result<Profile, ClientError> {
        let mut request = self.agent.get(&self.url(road, "profile"));
        if let Some((from, to)) = range {
            request = request
                .query("from", from.to_string())
                .query("to", to.to_string());
        }
        let result = request.call();
        self.answer(road, result)
    }

    fn passes(&mut self, road: &str) -> Result<Vec<PassSummary>, ClientError> {
        let result = self.agent.get(&self.url(road, "passes")).call();
        self.answer(road, result)
    }

    fn describe(&self) -> String {
        self.base.clone()
    }
}
