//! Road ids: short, printable and safe in a URL path and a file name.

use crate::error::MapError;

/// Checks a road id: 1 to `max_chars` characters out of `A-Z a-z 0-9 . _ -`.
pub fn check(id: &str, max_chars: usize) -> Result<(), MapError> {
    check_id("road id", id, max_chars)
}

/// The same rule for any id (`vehicle_id` too), named `what` in the message.
pub fn check_id(what: &str, id: &str, max_chars: usize) -> Result<(), MapError> {
    if id.is_empty() {
        return Err(MapError::Invalid(format!("{what} is empty")));
    }
    let count = id.chars().count();
    if count > max_chars {
        return Err(MapError::Invalid(format!(
            "{what} has {count} characters, more than the limit of {max_chars}"
        )));
    }
    if let Some(bad) = id
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-')))
    {
        return Err(MapError::Invalid(format!(
            "{what} `{}` has the character {bad:?}; only A-Z, a-z, 0-9, `.`, `_` and `-` are allowed",
            id.escape_default()
        )));
    }
    Ok(())
}
