//! The slave.
