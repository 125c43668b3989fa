//! The master's side of a session.
