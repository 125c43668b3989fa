//! What the command-line tests share: running `qcar` as a user does, and the decay FMU (built
//! from C by the engine's importer tests) in a scratch folder of its own.

#![allow(dead_code)] // each test file uses its own part

use std::path::PathBuf;
use std::process::{Command, Output};

use super::importer_support::{FmuFiles, Scratch, scratch};

/// `qcar ARGS`, its exit status and both outputs.
pub fn qcar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(args)
        .output()
        .unwrap()
}

/// An output stream as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The decay FMU written to a new scratch folder `name`.
pub fn decay_fmu(name: &str) -> (Scratch, PathBuf) {
    let dir = scratch(name);
    let fmu = FmuFiles::decay().write(&dir.join("decay.fmu"));
    (dir, fmu)
}
