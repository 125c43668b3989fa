//! The errors of reading and writing, beneath both the XML layer and the reader and writer
//! that use it, so that neither `xml` nor `read`/`write` depends on the other for them.

pub mod read;
pub mod write;
