//! The data model of modelDescription.xml, one element family per file.

pub mod annotation;
pub mod combinations;
pub mod enums;
pub mod interface;
pub mod model;
pub mod simple_type;
pub mod structure;
pub mod units;
pub mod variable;
