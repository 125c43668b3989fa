//! The one instance per process that an FMU with canBeInstantiatedOnlyOncePerProcess allows.
//!
//! Such an FMU keeps global state in its binary, so a second instance in the same process
//! (say, on another thread of a parameter sweep) would corrupt the first. The slot is taken
//! at instantiation and given back when the instance is dropped; a second request fails with
//! an error instead of a corrupted run.

use std::collections::HashSet;
use std::sync::{Mutex, PoisonError};

static TAKEN: Mutex<Option<HashSet<String>>> = Mutex::new(None);

/// Holds the process's slot for one FMU (keyed by model identifier and GUID) while it lives.
#[derive(Debug)]
pub struct ProcessSlot(String);

impl ProcessSlot {
    /// The slot for `key`, or `None` if an instance holds it already.
    pub fn take(key: String) -> Option<Self> {
        let mut taken = TAKEN.lock().unwrap_or_else(PoisonError::into_inner);
        let inserted = taken.get_or_insert_with(HashSet::new).insert(key.clone());
        drop(taken);
        // `then`, not `then_some`: a slot built and dropped here would give back a key it
        // never had (and lock the set again).
        inserted.then(|| Self(key))
    }
}

impl Drop for ProcessSlot {
    fn drop(&mut self) {
        let mut taken = TAKEN.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(set) = taken.as_mut() {
            set.remove(&self.0);
        }
    }
}
