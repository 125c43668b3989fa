//! Shared by the tests of the dcp crate.
#![allow(dead_code)]

pub mod trace;
