//! The kinds of participant an experiment file can name (`kind = "..."`), one module each: the
//! spec its table deserializes into and how it builds the participant. They are listed in
//! [`super::Registry::standard`].

pub mod dcp;
pub mod fmu;
pub mod map;
pub mod pass;
pub mod road;
pub mod sensors;
pub mod table;
