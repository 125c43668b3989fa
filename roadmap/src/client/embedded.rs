//! The map file as a [`MapClient`].

use super::{ClientError, MapClient};
use crate::pass::{Pass, PassReceipt, PassSummary};
use crate::profile::Profile;
use crate::store::Store;

/// A map file opened in this process.
#[derive(Debug)]
pub struct EmbeddedClient {
    store: Store,
}

impl EmbeddedClient {
    pub fn new(store: Store) -> Self {
        Self { store }
    }

    pub fn store(&self) -> &Store {
        &self.store
    }
}

impl MapClient for EmbeddedClient {
    fn upload(&mut self, road: &str, pass: &Pass) -> Result<PassReceipt, ClientError> {
        Ok(self.store.upload(road, pass)?)
    }

    fn profile(&mut self, road: &str, range: Option<(f64, f64)>) -> Result<Profile, ClientError> {
        Ok(self.store.profile(road, range)?)
    }

    fn passes(&mut self, road: &str) -> Result<Vec<PassSummary>, ClientError> {
        Ok(self.store.passes(road)?)
    }

    fn describe(&self) -> String {
        format!("the file {}", self.store.path())
    }
}
