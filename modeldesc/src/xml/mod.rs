//! The XML layer between quick-xml events and the typed model: a small element tree with line
//! numbers for reading, and an indenting emitter for writing.

pub(crate) mod access;
pub(crate) mod dom;
pub mod emit;
