//! Shared by the tests of the dcp crate.
#![allow(dead_code)]

pub mod echo;
pub mod proxy;
pub mod trace;
